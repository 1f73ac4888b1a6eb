//! The data of a sweep plot: quantities of the analysis against one varied parameter.

use crate::analysis::{analyse, GraspAnalysis, Options, StabilityCondition};
use crate::error::{GraspError, Result};
use crate::model::{Grasp, JointKind};

/// One curve of a panel. `NaN` marks a sample without a value (its evaluation failed);
/// the curve is broken there. See [`SweepPlot`] for an example.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSeries {
    /// Legend text, e.g. `"f_x"`.
    pub name: String,
    /// One value per sample of [`SweepPlot::values`].
    pub values: Vec<f64>,
}

/// One panel: one quantity (one or more curves of the same unit) against the parameter.
/// See [`SweepPlot`] for an example.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPanel {
    /// Panel title, e.g. `"contact force Lf1 f (finger-1)"`.
    pub title: String,
    /// Unit of the vertical axis, e.g. `"N"`.
    pub unit: String,
    /// The curves.
    pub series: Vec<SweepSeries>,
    /// True for a stability quantity (an eigenvalue, a finger condition): positive
    /// means stable, so its zero crossings locate the stability boundary, and a panel
    /// whose range leaves out zero says "> 0 throughout" (or "< 0") in its title.
    pub stability: bool,
}

/// A sweep ready to plot with [`super::sweep_svg`]: the varied parameter, its samples,
/// the panels, and the verdict at each sample.
///
/// ```
/// use graspstab_core::draw::{SweepPanel, SweepPlot, SweepSeries};
/// let mut plot = SweepPlot::new("grip sweep", "f", "N", vec![0.0, 5.0, 10.0]);
/// plot.panels.push(SweepPanel {
///     title: "eigenvalue λ3".into(),
///     unit: "N·m/rad".into(),
///     series: vec![SweepSeries { name: "λ3".into(), values: vec![-1.0, 0.5, 2.0] }],
///     stability: true,
/// });
/// plot.stable = vec![Some(false), Some(true), Some(true)];
/// assert!(plot.check().is_ok());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPlot {
    /// Title above all panels.
    pub title: String,
    /// Name of the varied parameter, e.g. `"m_o"`.
    pub parameter: String,
    /// Its unit, e.g. `"kg"`.
    pub unit: String,
    /// The parameter values, in sweep order.
    pub values: Vec<f64>,
    /// The panels, drawn row by row.
    pub panels: Vec<SweepPanel>,
    /// The verdict at each sample (`None`: not evaluated); may be empty (no stability
    /// shading). The unstable ranges are shaded and their boundaries marked; samples
    /// that were not evaluated are hatched.
    pub stable: Vec<Option<bool>>,
    /// Why a sample could not be evaluated (`None` where it was), for the legend of the
    /// hatched samples; may be empty (the legend then gives no reason).
    pub failures: Vec<Option<String>>,
}

impl SweepPlot {
    /// An empty plot over `values` of `parameter` (no panels yet).
    pub fn new(
        title: impl Into<String>,
        parameter: impl Into<String>,
        unit: impl Into<String>,
        values: Vec<f64>,
    ) -> Self {
        SweepPlot {
            title: title.into(),
            parameter: parameter.into(),
            unit: unit.into(),
            values,
            panels: Vec::new(),
            stable: Vec::new(),
            failures: Vec::new(),
        }
    }

    /// The plot with `failures[i]`, why sample i could not be evaluated (`None` where it
    /// was), named in the legend of the hatched samples.
    ///
    /// ```
    /// use graspstab_core::draw::SweepPlot;
    /// let plot = SweepPlot::new("t", "m_o", "kg", vec![0.0, 1.0])
    ///     .with_failures(vec![None, Some("finger 'left': the finger Jacobian is singular".into())]);
    /// assert_eq!(plot.failures.len(), 2);
    /// ```
    pub fn with_failures(mut self, failures: Vec<Option<String>>) -> Self {
        self.failures = failures;
        self
    }

    /// The panels of Yamada 2015, Figs 3c-h, from one analysis per sample (`None` for a
    /// sample whose evaluation failed): per finger the contact force `Lfk f` (N), the
    /// joint torques τ_sk (eq 41) and the finger stability condition (eqs 21, 30), then
    /// one panel per eigenvalue of H (eq 40). `finger_names` label the panels.
    ///
    /// Errors when the lengths disagree, no sample was analysed, or a finger's joint
    /// count changes along the sweep.
    ///
    /// ```
    /// use graspstab_core::{analyse, draw::SweepPlot, examples::yamada_example};
    /// let masses = vec![0.0, 0.5, 1.0];
    /// let analyses: Vec<_> = masses
    ///     .iter()
    ///     .map(|&m| analyse(&yamada_example(2, m).unwrap(), &Default::default()).ok())
    ///     .collect();
    /// let names = ["finger-1", "finger-2"];
    /// let plot = SweepPlot::from_analyses("Example 2", "m_o", "kg", masses, &names, &analyses).unwrap();
    /// assert_eq!(plot.panels.len(), 2 * 3 + 3);
    /// ```
    pub fn from_analyses(
        title: impl Into<String>,
        parameter: impl Into<String>,
        unit: impl Into<String>,
        values: Vec<f64>,
        finger_names: &[impl AsRef<str>],
        analyses: &[Option<GraspAnalysis>],
    ) -> Result<SweepPlot> {
        if analyses.len() != values.len() {
            return Err(GraspError::Invalid(format!(
                "sweep plot: {} parameter values but {} analyses",
                values.len(),
                analyses.len()
            )));
        }
        let first = analyses.iter().flatten().next().ok_or_else(|| {
            GraspError::Invalid("sweep plot: no sample of the sweep could be analysed".into())
        })?;
        let mut plot = SweepPlot::new(title, parameter, unit, values);
        let name = |k: usize| {
            finger_names
                .get(k)
                .map(|n| n.as_ref().to_string())
                .unwrap_or_else(|| format!("finger {}", k + 1))
        };
        let column = |f: &dyn Fn(&GraspAnalysis) -> Option<f64>| -> Vec<f64> {
            analyses
                .iter()
                .map(|a| a.as_ref().and_then(f).unwrap_or(f64::NAN))
                .collect()
        };
        for (k, fa) in first.fingers.iter().enumerate() {
            let finger = name(k);
            let series = ["f_x", "f_y"]
                .iter()
                .enumerate()
                .map(|(i, n)| SweepSeries {
                    name: (*n).into(),
                    values: column(&|a| a.fingers.get(k).map(|f| f.force[i])),
                })
                .collect();
            plot.panels.push(SweepPanel {
                title: format!("contact force Lf{} f ({finger})", k + 1),
                unit: "N".into(),
                series,
                stability: false,
            });
            let n = fa.joint_torques.len();
            for a in analyses.iter().flatten() {
                if let Some(f) = a.fingers.get(k) {
                    if f.joint_torques.len() != n {
                        return Err(GraspError::Invalid(format!(
                            "sweep plot: finger '{finger}' changes from {n} to {} joints along the sweep",
                            f.joint_torques.len()
                        )));
                    }
                }
            }
            let series = (0..n)
                .map(|l| SweepSeries {
                    name: format!("τ{}", l + 1),
                    values: column(&|a| a.fingers.get(k).map(|f| f.joint_torques[l])),
                })
                .collect();
            plot.panels.push(SweepPanel {
                title: format!("joint torques τ_s{} ({finger})", k + 1),
                unit: torque_unit(&[]).into(),
                series,
                stability: false,
            });
            let (title, unit, names): (String, &str, Vec<String>) = match &fa.condition {
                StabilityCondition::Rolling(_) => (
                    format!("finger stability condition U^r_αα ({finger})"),
                    "N/m",
                    vec!["U^r_αα".into()],
                ),
                StabilityCondition::Sliding(_) => (
                    format!("finger stability condition: eigenvalues of U_αα ({finger})"),
                    "N/m",
                    vec!["smaller".into(), "larger".into()],
                ),
                // n ≠ 3 joints: the energy Hessian on the closure manifold, in
                // orthonormal tangent coordinates (none when the manifold is a point).
                other => (
                    format!("finger stability condition: tangent Hessian ({finger})"),
                    "mixed units",
                    (1..=other.eigenvalues().len())
                        .map(|i| format!("μ{i}"))
                        .collect(),
                ),
            };
            let names_empty = names.is_empty();
            let series = names
                .into_iter()
                .enumerate()
                .map(|(i, n)| SweepSeries {
                    name: n,
                    values: column(&|a| {
                        a.fingers
                            .get(k)
                            .and_then(|f| f.condition.eigenvalues().get(i).copied())
                    }),
                })
                .collect();
            if !names_empty {
                plot.panels.push(SweepPanel {
                    title,
                    unit: unit.into(),
                    series,
                    stability: true,
                });
            }
        }
        for i in 0..3 {
            let v = first.eigenvectors.column(i);
            let (what, unit) = if v[2].abs() > 0.5 {
                ("mostly rotation ζ", "N·m/rad")
            } else if v[0].abs() > v[1].abs() {
                ("mostly x", "N/m")
            } else {
                ("mostly y", "N/m")
            };
            plot.panels.push(SweepPanel {
                title: format!("eigenvalue λ{} of H ({what})", i + 1),
                unit: unit.into(),
                series: vec![SweepSeries {
                    name: format!("λ{}", i + 1),
                    values: column(&|a| Some(a.eigenvalues[i])),
                }],
                stability: true,
            });
        }
        plot.stable = analyses
            .iter()
            .map(|a| a.as_ref().map(GraspAnalysis::stable))
            .collect();
        Ok(plot)
    }

    /// Sets the torque units from the joint kinds of `grasp` (N·m for revolute, N for
    /// prismatic joints, "N·m | N" when a finger has both).
    ///
    /// ```
    /// use graspstab_core::{analyse, draw::SweepPlot, examples::yamada_example, JointKind};
    /// let mut grasp = yamada_example(1, 0.0).unwrap();
    /// let a = analyse(&grasp, &Default::default()).ok();
    /// let names = ["finger-1".to_string(), "finger-2".to_string()];
    /// let plot = SweepPlot::from_analyses("t", "m_o", "kg", vec![0.0], &names, &[a]).unwrap();
    /// grasp.fingers[0].joints[1].kind = JointKind::Prismatic;
    /// let plot = plot.with_joint_units(&grasp);
    /// assert_eq!(plot.panels[1].unit, "N·m | N");
    /// assert_eq!(plot.panels[4].unit, "N·m");
    /// ```
    pub fn with_joint_units(mut self, grasp: &Grasp) -> Self {
        for (k, f) in grasp.fingers.iter().enumerate() {
            let kinds: Vec<JointKind> = f.joints.iter().map(|j| j.kind).collect();
            let prefix = format!("joint torques τ_s{} ", k + 1);
            for p in &mut self.panels {
                if p.title.starts_with(&prefix) {
                    p.unit = torque_unit(&kinds).into();
                }
            }
        }
        self
    }

    /// Checks that every series has one value per sample and that the parameter values
    /// are finite.
    pub fn check(&self) -> Result<()> {
        if self.values.is_empty() {
            return Err(GraspError::Invalid(
                "sweep plot: no parameter values".into(),
            ));
        }
        if let Some(v) = self.values.iter().find(|v| !v.is_finite()) {
            return Err(GraspError::NonFinite {
                key: format!("sweep plot: {}", self.parameter),
                value: *v,
            });
        }
        for p in &self.panels {
            for s in &p.series {
                if s.values.len() != self.values.len() {
                    return Err(GraspError::Invalid(format!(
                        "sweep plot: panel '{}', series '{}' has {} values for {} samples",
                        p.title,
                        s.name,
                        s.values.len(),
                        self.values.len()
                    )));
                }
            }
        }
        if !(self.failures.is_empty() || self.failures.len() == self.values.len()) {
            return Err(GraspError::Invalid(format!(
                "sweep plot: {} failure reasons for {} samples",
                self.failures.len(),
                self.values.len()
            )));
        }
        if !(self.stable.is_empty() || self.stable.len() == self.values.len()) {
            return Err(GraspError::Invalid(format!(
                "sweep plot: {} verdicts for {} samples",
                self.stable.len(),
                self.values.len()
            )));
        }
        Ok(())
    }
}

fn torque_unit(kinds: &[JointKind]) -> &'static str {
    let revolute = kinds.contains(&JointKind::Revolute);
    let prismatic = kinds.contains(&JointKind::Prismatic);
    match (revolute, prismatic) {
        (true, true) => "N·m | N",
        (false, true) => "N",
        _ => "N·m",
    }
}

/// Evaluates the grasps `build(v)` for every `v` in `values` and collects the panels of
/// [`SweepPlot::from_analyses`]. A sample whose analysis fails is left out of the
/// curves (a gap, hatched in the plot, its error kept in [`SweepPlot::failures`]), and so
/// is a value `build` rejects; the sweep fails only when no value could be built.
///
/// ```
/// use graspstab_core::{draw, examples::yamada_example};
/// let masses: Vec<f64> = (0..=10).map(|i| 0.1 * i as f64).collect();
/// let plot = draw::sweep("Example 2", "m_o", "kg", masses, |m| yamada_example(2, m), &Default::default()).unwrap();
/// assert!(plot.stable.iter().all(|s| *s == Some(true)));
/// ```
pub fn sweep(
    title: impl Into<String>,
    parameter: impl Into<String>,
    unit: impl Into<String>,
    values: Vec<f64>,
    mut build: impl FnMut(f64) -> Result<Grasp>,
    options: &Options,
) -> Result<SweepPlot> {
    let mut samples = Vec::with_capacity(values.len());
    let mut last = None;
    for &v in &values {
        // A value the grasp cannot take (e.g. κ_o + κ_f <= 0) is a failed sample, drawn
        // hatched with its reason, like one whose analysis fails.
        let grasp = match build(v) {
            Ok(grasp) => grasp,
            Err(e) => {
                samples.push(Err(e.to_string()));
                continue;
            }
        };
        samples.push(analyse(&grasp, options).map_err(|e| e.to_string()));
        last = Some(grasp);
    }
    let grasp = last.ok_or_else(|| match samples.iter().find_map(|s| s.as_ref().err()) {
        Some(reason) => GraspError::Invalid(format!("sweep plot: no value could be set: {reason}")),
        None => GraspError::Invalid("sweep plot: no parameter values".into()),
    })?;
    SweepPlot::from_samples(title, parameter, unit, values, &grasp, samples)
}

impl SweepPlot {
    /// The plot of samples evaluated elsewhere (as `graspstab sweep --plot` does on its
    /// grid): per value of `values` its analysis, or why it could not be evaluated
    /// (hatched, the reason in the legend). The finger names and joint units come from
    /// `grasp` (the grasp of the sweep); the panels are those of
    /// [`SweepPlot::from_analyses`] and, when a contact gives a friction coefficient, the
    /// friction-cone margin of [`SweepPlot::with_friction`]. [`sweep`] evaluates its samples
    /// and calls this.
    ///
    /// ```
    /// use graspstab_core::{analyse, draw::SweepPlot, examples::yamada_example};
    /// let grasp = yamada_example(2, 0.5).unwrap();
    /// let samples = vec![
    ///     analyse(&grasp, &Default::default()).map_err(|e| e.to_string()),
    ///     Err("finger 'finger-1': the finger Jacobian is singular".to_string()),
    /// ];
    /// let plot = SweepPlot::from_samples("t", "m_o", "kg", vec![0.5, 0.6], &grasp, samples).unwrap();
    /// assert_eq!(plot.stable, vec![Some(true), None]);
    /// assert!(plot.failures[1].as_deref().unwrap().contains("singular"));
    /// ```
    pub fn from_samples(
        title: impl Into<String>,
        parameter: impl Into<String>,
        unit: impl Into<String>,
        values: Vec<f64>,
        grasp: &Grasp,
        samples: Vec<std::result::Result<GraspAnalysis, String>>,
    ) -> Result<SweepPlot> {
        let (analyses, failures): (Vec<_>, Vec<_>) = samples
            .into_iter()
            .map(|s| match s {
                Ok(a) => (Some(a), None),
                Err(reason) => (None, Some(reason)),
            })
            .unzip();
        let names: Vec<&str> = grasp.fingers.iter().map(|f| f.name.as_str()).collect();
        let plot = SweepPlot::from_analyses(title, parameter, unit, values, &names, &analyses)?
            .with_joint_units(grasp)
            .with_friction(grasp, &analyses);
        Ok(plot.with_failures(failures))
    }

    /// Adds the panel of the friction-cone margin μ·(−f_x) − |f_y| (N) of every contact
    /// of `grasp` that gives a friction coefficient μ (one curve per such finger, from
    /// `analyses`, one per value): positive inside the cone, so that where friction
    /// decides the verdict (the contact slips: reason `outside_friction_cone`) its zero
    /// crossing is marked as a stability boundary. No panel when no contact gives μ.
    ///
    /// ```
    /// use graspstab_core::{analyse, draw::SweepPlot, examples::yamada_example};
    /// let mut grasp = yamada_example(1, 0.5).unwrap();
    /// grasp.fingers[0].contact.friction = Some(0.3);
    /// let a = vec![analyse(&grasp, &Default::default()).ok()];
    /// let plot = SweepPlot::new("t", "m_o", "kg", vec![0.5]).with_friction(&grasp, &a);
    /// assert_eq!(plot.panels[0].series.len(), 1);
    /// let f = a[0].as_ref().unwrap().fingers[0].force;
    /// assert!((plot.panels[0].series[0].values[0] - (0.3 * -f[0] - f[1].abs())).abs() < 1e-12);
    /// ```
    pub fn with_friction(mut self, grasp: &Grasp, analyses: &[Option<GraspAnalysis>]) -> Self {
        let series: Vec<SweepSeries> = grasp
            .fingers
            .iter()
            .enumerate()
            .filter_map(|(k, finger)| {
                let mu = finger.contact.friction?;
                let values = analyses
                    .iter()
                    .map(|a| {
                        a.as_ref()
                            .and_then(|a| a.fingers.get(k))
                            .map_or(f64::NAN, |f| mu * -f.force[0] - f.force[1].abs())
                    })
                    .collect();
                Some(SweepSeries {
                    name: format!("{} (μ = {})", finger.name, super::fmt_num(mu)),
                    values,
                })
            })
            .collect();
        if !series.is_empty() {
            self.panels.push(SweepPanel {
                title: "friction-cone margin μ·(−f_x) − |f_y| (> 0: sticks)".into(),
                unit: "N".into(),
                series,
                stability: true,
            });
        }
        self
    }
}
