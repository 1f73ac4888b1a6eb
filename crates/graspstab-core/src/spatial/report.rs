//! The JSON report of `graspstab eval` for a format 2 (spatial) grasp (docs/grasp-files.md,
//! "Format 2", "Output"): format 1's keys with 6-vectors and 6×6 matrices, plus `format`,
//! `chart`, `free_dimension`, `feasible_basis`, `blocked_directions` and
//! `neutral_directions`; and [`describe_direction`], a displacement direction in words
//! (what `graspstab check` prints).
//!
//! Matrices are lists of rows; `eigenvectors[i]` belongs to `eigenvalues[i]`.

use nalgebra::{Matrix6, Vector3, Vector6};
use serde::Serialize;

use super::advice::{advise, Advice};
use super::model::SpatialGrasp;
use super::result::{SpatialAnalysis, SpatialReason};
use super::why::{SpatialFingerParts, SpatialWhy};
use crate::error::Shown;

/// The chart of the displacement ε, as the report states it.
pub const CHART: &str =
    "translation in the initial object frame, then rotation vector about the object origin";

/// Rows of a 6×6 matrix.
pub type Rows6 = [[f64; 6]; 6];

fn rows6(m: &Matrix6<f64>) -> Rows6 {
    std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]))
}

fn vec6(v: &Vector6<f64>) -> [f64; 6] {
    std::array::from_fn(|i| v[i])
}

/// One reason why the spatial grasp is not stable.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpatialReasonReport {
    /// Machine-readable tag ([`SpatialReason::code`]).
    pub code: &'static str,
    /// A sentence naming the finger or the direction.
    pub message: String,
}

/// A neutral direction of the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NeutralDirectionReport {
    /// Unit 6-vector, D-scaled (x, y, z, Lθ_x, Lθ_y, Lθ_z), sign arbitrary.
    pub direction: [f64; 6],
    /// Its scaled eigenvalue (N/m).
    pub scaled_eigenvalue: f64,
    /// A name where a rule applies, else [`describe_direction`] of the direction.
    pub name: String,
}

/// Per-finger results of the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpatialFingerReport {
    /// The finger's name.
    pub name: String,
    /// `"rolling"` or `"sliding"`.
    pub contact: &'static str,
    /// Number of joints n.
    pub n_joints: usize,
    /// The force of the object on the finger in Σ_Lfk (N), 3.
    pub force: [f64; 3],
    /// The joint spring torques (n).
    pub joint_torques: Vec<f64>,
    /// The stability condition (m×m, m the finger's free motions at a fixed object).
    pub stability_condition: Vec<Vec<f64>>,
    /// Its eigenvalues, ascending.
    pub stability_condition_eigenvalues: Vec<f64>,
    /// f_x < 0.
    pub presses: bool,
    /// The condition is positive definite.
    pub stable: bool,
    /// G_k (6).
    pub wrench: [f64; 6],
    /// H_k (6×6).
    pub stiffness: Rows6,
    /// √(f_y² + f_z²)/(−f_x); absent when the finger does not press.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction_ratio: Option<f64>,
    /// The contact's friction coefficient, when the file gives one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
}

/// The report of a spatial analysis: what `graspstab eval` prints for a format 2 file.
///
/// ```
/// use graspstab_core::spatial::report::{describe_direction, CHART};
/// assert!(CHART.starts_with("translation"));
/// let d = nalgebra::Vector6::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0);
/// assert_eq!(describe_direction(&d, 0.05), "rotation about the x axis through the object origin");
/// ```
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpatialReport {
    /// The grasp file format: 2.
    pub format: u32,
    /// The grasp's name.
    pub name: String,
    /// The chart of ε ([`CHART`]).
    pub chart: &'static str,
    /// G (6).
    pub wrench: [f64; 6],
    /// G = 0 within the tolerance.
    pub equilibrium: bool,
    /// H on F, extended by zero on the blocked directions (6×6).
    pub stiffness: Rows6,
    /// Eigenvalues of H's form on F, ascending (`free_dimension` of them).
    pub eigenvalues: Vec<f64>,
    /// Their unit eigenvectors in ε coordinates.
    pub eigenvectors: Vec<[f64; 6]>,
    /// L (m) of D = diag(1, 1, 1, 1/L, 1/L, 1/L).
    pub length: f64,
    /// Eigenvalues of D H D's form on F, ascending (N/m).
    pub scaled_eigenvalues: Vec<f64>,
    /// Dimension of the feasible subspace F.
    pub free_dimension: usize,
    /// An orthonormal basis of F, D-scaled.
    pub feasible_basis: Vec<[f64; 6]>,
    /// An orthonormal basis of F's D-orthogonal complement, D-scaled.
    pub blocked_directions: Vec<[f64; 6]>,
    /// Scaled eigenvalues zero within the tolerance, with their directions.
    pub neutral_directions: Vec<NeutralDirectionReport>,
    /// The verdict.
    pub stable: bool,
    /// Why not stable.
    pub reasons: Vec<SpatialReasonReport>,
    /// Per finger.
    pub fingers: Vec<SpatialFingerReport>,
    /// The plausibility warnings ([`crate::spatial::advice`]): `{code, key, message}`.
    pub warnings: Vec<Advice>,
    /// The margin split into its parts ([`SpatialReport::with_why`]); absent when the
    /// object is held rigidly (no margin to split).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub why: Option<SpatialWhyReport>,
}

/// One finger's parts of the margin in the report (N/m, [`SpatialFingerParts`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpatialFingerWhyReport {
    /// The finger's name.
    pub name: String,
    /// The joint springs.
    pub joint_springs: f64,
    /// The links' weight.
    pub link_gravity: f64,
    /// The contact force through the finger kinematics.
    pub contact_force_finger: f64,
    /// The contact force through the object motion.
    pub contact_force_object: f64,
    /// The contact curvature.
    pub contact_curvature: f64,
    /// The rolling (no-slip) term.
    pub rolling: f64,
    /// Their sum, ξᵀ H_k ξ.
    pub total: f64,
}

/// The margin's breakdown in the report ([`SpatialWhy`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpatialWhyReport {
    /// The smallest scaled eigenvalue on F (N/m).
    pub margin: f64,
    /// Its unit direction, D-scaled (x, y, z, Lθ_x, Lθ_y, Lθ_z).
    pub direction: [f64; 6],
    /// The displacement ξ = D u the parts are taken along (m, rad).
    pub displacement: [f64; 6],
    /// ξᵀ H_go ξ: the object's weight.
    pub object_gravity: f64,
    /// Per finger.
    pub fingers: Vec<SpatialFingerWhyReport>,
    /// The sum of every part (equal to `margin` up to round-off).
    pub total: f64,
}

impl SpatialWhyReport {
    /// The report of `why` for `grasp` (its finger names).
    pub fn new(grasp: &SpatialGrasp, why: &SpatialWhy) -> Self {
        let finger =
            |(f, p): (&super::model::SpatialFinger, &SpatialFingerParts)| SpatialFingerWhyReport {
                name: f.name.clone(),
                joint_springs: p.joint_springs,
                link_gravity: p.link_gravity,
                contact_force_finger: p.contact_force_finger,
                contact_force_object: p.contact_force_object,
                contact_curvature: p.contact_curvature,
                rolling: p.rolling,
                total: p.total(),
            };
        SpatialWhyReport {
            margin: why.margin,
            direction: vec6(&why.direction),
            displacement: vec6(&why.displacement),
            object_gravity: why.object_gravity,
            fingers: grasp.fingers.iter().zip(&why.fingers).map(finger).collect(),
            total: why.total(),
        }
    }
}

impl SpatialReport {
    /// Analyses `grasp` ([`crate::spatial::analyse`]) and reports it with the margin's
    /// breakdown ([`crate::spatial::why::why`]; absent when the object is held rigidly):
    /// what `graspstab eval` prints for a format 2 file, and Python's
    /// `SpatialGrasp.evaluate()`.
    ///
    /// ```
    /// # #[cfg(feature = "toml")] {
    /// use graspstab_core::{analysis::Options, spatial::report::SpatialReport};
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/spatial/sphere-pinch.toml");
    /// let file = graspstab_core::file::spatial::load(std::path::Path::new(path)).unwrap();
    /// let (analysis, report) = SpatialReport::analyse(&file.grasp, &Options::default()).unwrap();
    /// let why = report.why.unwrap();
    /// assert_eq!(why.margin, analysis.margin());
    /// assert!((why.total - why.margin).abs() <= 1e-9 * why.margin.abs());
    /// # }
    /// ```
    pub fn analyse(
        grasp: &SpatialGrasp,
        options: &crate::analysis::Options,
    ) -> crate::error::Result<(SpatialAnalysis, SpatialReport)> {
        let analysis = super::analyse(grasp, options)?;
        let mut report = SpatialReport::new(grasp, &analysis);
        if analysis.free_dimension > 0 {
            report = report.with_why(grasp, &super::why::why(grasp, options)?);
        }
        Ok((analysis, report))
    }

    /// The report with the margin's breakdown `why` ([`crate::spatial::why::why`]).
    pub fn with_why(mut self, grasp: &SpatialGrasp, why: &SpatialWhy) -> Self {
        self.why = Some(SpatialWhyReport::new(grasp, why));
        self
    }

    /// The report of `analysis` of `grasp`.
    pub fn new(grasp: &SpatialGrasp, analysis: &SpatialAnalysis) -> SpatialReport {
        let l = analysis.length;
        let fingers = grasp
            .fingers
            .iter()
            .zip(&analysis.fingers)
            .map(|(f, a)| SpatialFingerReport {
                name: f.name.clone(),
                contact: a.contact.as_str(),
                n_joints: f.joint_count(),
                force: [a.force.x, a.force.y, a.force.z],
                joint_torques: a.joint_torques.iter().copied().collect(),
                stability_condition: (0..a.stability_condition.nrows())
                    .map(|r| a.stability_condition.row(r).iter().copied().collect())
                    .collect(),
                stability_condition_eigenvalues: a.condition_eigenvalues.clone(),
                presses: a.force.x < 0.0,
                stable: a.stable,
                wrench: vec6(&a.wrench),
                stiffness: rows6(&a.stiffness),
                friction_ratio: (a.force.x < 0.0).then_some(a.friction_ratio),
                friction: f.contact.friction,
            })
            .collect();
        SpatialReport {
            format: 2,
            name: grasp.name.clone(),
            chart: CHART,
            wrench: vec6(&analysis.wrench),
            equilibrium: analysis.equilibrium,
            stiffness: rows6(&analysis.stiffness),
            eigenvalues: analysis.eigenvalues.clone(),
            eigenvectors: analysis.eigenvectors.iter().map(vec6).collect(),
            length: l,
            scaled_eigenvalues: analysis.scaled_eigenvalues.clone(),
            free_dimension: analysis.free_dimension,
            feasible_basis: analysis.feasible_basis.iter().map(vec6).collect(),
            blocked_directions: analysis.blocked_directions.iter().map(vec6).collect(),
            neutral_directions: analysis
                .neutral_directions
                .iter()
                .map(|n| NeutralDirectionReport {
                    direction: vec6(&n.direction),
                    scaled_eigenvalue: n.scaled_eigenvalue,
                    name: n
                        .name
                        .clone()
                        .unwrap_or_else(|| describe_direction(&n.direction, l)),
                })
                .collect(),
            stable: analysis.stable(),
            reasons: analysis
                .reasons
                .iter()
                .map(|r| SpatialReasonReport {
                    code: r.code(),
                    message: reason_message(r, grasp, l),
                })
                .collect(),
            fingers,
            warnings: advise(grasp, analysis),
            why: None,
        }
    }
}

/// The sentence of a reason, naming the finger or the direction in words.
pub fn reason_message(reason: &SpatialReason, grasp: &SpatialGrasp, length: f64) -> String {
    let name = |k: usize| {
        grasp.fingers.get(k).map_or_else(
            || format!("finger {}", k + 1),
            |f| format!("finger '{}'", f.name),
        )
    };
    match reason {
        SpatialReason::NotInEquilibrium { residual } => format!(
            "the forces do not hold the object: G = [{}] (N, N·m)",
            residual
                .iter()
                .map(|v| format!("{}", Shown(*v)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        SpatialReason::NonPositiveEigenvalue {
            value, direction, ..
        } => format!(
            "the stiffness is negative along {}: scaled eigenvalue {} N/m",
            describe_direction(direction, length),
            Shown(*value)
        ),
        SpatialReason::NeutralDirection {
            value,
            threshold,
            direction,
            name,
            ..
        } => format!(
            "the grasp does not resist {}: scaled eigenvalue {} N/m, zero within {} N/m",
            name.clone()
                .unwrap_or_else(|| describe_direction(direction, length)),
            Shown(*value),
            Shown(*threshold)
        ),
        SpatialReason::FingerConditionFails {
            finger,
            min_eigenvalue,
        } => format!(
            "the stability condition of {} is not positive definite (smallest eigenvalue {})",
            name(*finger),
            Shown(*min_eigenvalue)
        ),
        SpatialReason::FingerPulls {
            finger,
            normal_force,
        } => format!(
            "{} pulls on the object (f_x = {} N > 0)",
            name(*finger),
            Shown(*normal_force)
        ),
        SpatialReason::NoNormalForce {
            finger,
            normal_force,
            threshold,
        } => format!(
            "{} does not press the object (|f_x| = {} N, within {} N of zero)",
            name(*finger),
            Shown(normal_force.abs()),
            Shown(*threshold)
        ),
        SpatialReason::OutsideFrictionCone {
            finger,
            ratio,
            friction,
        } => format!(
            "{} needs friction {} (√(f_y² + f_z²)/(−f_x)) but its coefficient is {}",
            name(*finger),
            Shown(*ratio),
            Shown(*friction)
        ),
        #[allow(unreachable_patterns)]
        other => format!("{other:?}"),
    }
}

fn axis_words(v: &Vector3<f64>) -> String {
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        if v[i].abs() >= 1.0 - 1e-9 {
            return format!("the {axis} axis");
        }
    }
    // Four decimals, without a "-0.0000" for a component that rounds to zero.
    let c = |x: f64| {
        let r = (x * 1e4).round() / 1e4;
        format!("{:.4}", if r == 0.0 { 0.0 } else { r })
    };
    format!("the axis [{}, {}, {}]", c(v.x), c(v.y), c(v.z))
}

/// A D-scaled displacement direction (x, y, z, Lθ_x, Lθ_y, Lθ_z) in words: a
/// translation along an axis, a rotation about an axis through a point (object frame), or
/// a screw (rotation about an axis with a pitch, m/rad). Components below 1e-9 of the
/// largest are treated as zero.
///
/// ```
/// use graspstab_core::spatial::report::describe_direction;
/// use nalgebra::Vector6;
/// assert_eq!(describe_direction(&Vector6::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0), 0.05), "translation along the y axis");
/// // Rotating about z through (0.05, 0, 0): the origin moves along −y.
/// let d = Vector6::new(0.0, -0.05, 0.0, 0.0, 0.0, 0.05).normalize();
/// assert_eq!(describe_direction(&d, 0.05), "rotation about the z axis through [0.05, 0, 0] m");
/// ```
pub fn describe_direction(d: &Vector6<f64>, length: f64) -> String {
    let v = Vector3::new(d[0], d[1], d[2]);
    let w = Vector3::new(d[3], d[4], d[5]) / length;
    let scale = v.norm().max(w.norm() * length);
    if !(scale > 0.0) {
        return "no displacement".into();
    }
    if !(w.norm() * length > 1e-9 * scale) {
        return format!("translation along {}", axis_words(&v.normalize()));
    }
    let axis = w.normalize();
    // The velocity of object point p is v + w × p: the axis passes through w × v / |w|²,
    // with pitch w·v/|w|² (m/rad).
    let point = w.cross(&v) / w.norm_squared();
    let pitch = w.dot(&v) / w.norm_squared();
    let through = if point.norm() <= 1e-9 * length {
        "through the object origin".to_owned()
    } else {
        let c = |x: f64| {
            let r = (x * 1e6).round() / 1e6;
            format!("{}", if r == 0.0 { 0.0 } else { r })
        };
        format!("through [{}, {}, {}] m", c(point.x), c(point.y), c(point.z))
    };
    let rotation = format!("rotation about {} {through}", axis_words(&axis));
    if pitch.abs() <= 1e-9 * length {
        rotation
    } else {
        format!(
            "screw: {rotation}, advancing {} m/rad along it",
            Shown(pitch)
        )
    }
}
