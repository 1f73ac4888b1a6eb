//! The JSON report of `graspstab eval` (the output contract of the grasp-file format):
//! the same content for the command line and for Python's `Analysis.to_dict()`.
//!
//! Matrices are lists of rows; `eigenvectors[i]` is the unit eigenvector of
//! `eigenvalues[i]` (a row, unlike [`GraspAnalysis::eigenvectors`], whose columns are).
//!
//! ```
//! use graspstab_core::{analyse, examples::yamada_example, report::GraspReport, Options};
//! let g = yamada_example(1, 0.0).unwrap();
//! let a = analyse(&g, &Options::default()).unwrap();
//! let json = serde_json::to_value(GraspReport::new(&g, &a, None)).unwrap();
//! assert_eq!(json["stable"], true);
//! assert_eq!(json["fingers"][0]["contact"], "rolling");
//! ```

use nalgebra::{DMatrix, Matrix3, Vector3};
use serde::Serialize;

use crate::analysis::advice::{advise, required_friction, Advice};
use crate::analysis::sensitivity::{FingerSensitivity, Sensitivity};
use crate::analysis::why::Why;
use crate::analysis::{FingerAnalysis, GraspAnalysis, Reason, StabilityCondition};
use crate::constant_force::ConstantForceSummary;
use crate::model::{ContactModel, Grasp};
use crate::placement::grasp::PlacementRecord;
use crate::placement::snap::SnapRecord;
use crate::se2::Pose;

/// Rows of a 3×3 matrix.
pub type Rows3 = [[f64; 3]; 3];

fn rows3(m: &Matrix3<f64>) -> Rows3 {
    std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]))
}

fn rows_dyn(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|r| m.row(r).iter().copied().collect())
        .collect()
}

fn vec3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn pose3(p: &Pose) -> [f64; 3] {
    vec3(&p.to_vector())
}

fn condition_rows(c: &StabilityCondition) -> Vec<Vec<f64>> {
    c.as_rows()
}

/// One reason why the grasp is not stable.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReasonReport {
    /// Machine-readable tag, e.g. `non_positive_eigenvalue` (a [`Reason::code`]; the
    /// stability boundaries also use `invalid`).
    pub code: &'static str,
    /// A sentence naming the finger or direction.
    pub message: String,
}

impl ReasonReport {
    /// The reasons of `analysis` (of `grasp`, whose finger names they use).
    ///
    /// ```
    /// use graspstab_core::analysis::{analyse, Options};
    /// use graspstab_core::report::ReasonReport;
    /// let g = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
    /// let reasons = ReasonReport::all(&g, &analyse(&g, &Options::default()).unwrap());
    /// assert_eq!(reasons[0].code, "non_positive_eigenvalue");
    /// ```
    pub fn all(grasp: &Grasp, analysis: &GraspAnalysis) -> Vec<ReasonReport> {
        let names: Vec<&str> = grasp.fingers.iter().map(|f| f.name.as_str()).collect();
        analysis
            .reasons
            .iter()
            .map(|r: &Reason| ReasonReport {
                code: r.code(),
                message: r.describe(&names),
            })
            .collect()
    }
}

/// The object's own terms G_go, H_go (eq 39).
#[derive(Clone, Debug, Serialize)]
pub struct ObjectReport {
    /// Object mass (kg).
    pub mass: f64,
    /// Σ_bo in the base frame as [x, y, angle].
    pub pose: [f64; 3],
    /// G_go.
    pub wrench: [f64; 3],
    /// H_go.
    pub stiffness: Rows3,
}

/// The friction-cone check of a contact that gives a friction coefficient.
#[derive(Clone, Debug, Serialize)]
pub struct FrictionReport {
    /// The Coulomb coefficient μ of the file.
    pub coefficient: f64,
    /// |f_y| / (−f_x) (`f64::MAX` when the finger does not press and f_y ≠ 0, and when
    /// the quotient overflows: a normal force below |f_y| / f64::MAX, far inside the
    /// verdict's `no_normal_force` tolerance).
    pub ratio: f64,
    /// The verdict's test: |f_y| ≤ μ·(−f_x) + τ_f·F (no `outside_friction_cone` reason
    /// for this finger).
    pub inside_cone: bool,
}

impl FrictionReport {
    /// The friction-cone check of finger `k` of `analysis` (of `grasp`), `None` when its
    /// contact gives no friction coefficient or slides (a sliding contact is frictionless;
    /// its `friction` draws a `friction_ignored` warning instead).
    pub fn of(grasp: &Grasp, analysis: &GraspAnalysis, k: usize) -> Option<FrictionReport> {
        let contact = &grasp.fingers.get(k)?.contact;
        if contact.model == ContactModel::Sliding {
            // Frictionless in the model: a ratio against μ would mean nothing.
            return None;
        }
        let mu = contact.friction?;
        let f = analysis.fingers.get(k)?.force;
        let ratio = required_friction([f.x, f.y]).unwrap_or(f64::MAX);
        Some(FrictionReport {
            coefficient: mu,
            ratio,
            inside_cone: !analysis
                .reasons
                .iter()
                .any(|r| matches!(r, Reason::OutsideFrictionCone { finger, .. } if *finger == k)),
        })
    }
}

/// Fingertip and object curvature at the contact.
#[derive(Clone, Debug, Serialize)]
pub struct Curvatures {
    /// κ_o.
    pub kappa_o: f64,
    /// κ_f.
    pub kappa_f: f64,
}

/// One finger's results.
#[derive(Clone, Debug, Serialize)]
pub struct FingerReport {
    /// Finger name.
    pub name: String,
    /// `rolling` or `sliding`.
    pub contact: &'static str,
    /// Number of joints.
    pub n_joints: usize,
    /// Lfk f (N).
    pub force: [f64; 2],
    /// τ_sk (eq 41).
    pub joint_torques: Vec<f64>,
    /// U^r_αα as 1×1 (rolling) or U_αα as 2×2 (sliding) for three joints; for n ≠ 3
    /// the tangent-space Hessian, diagonal in its own eigenbasis (see
    /// `stability_condition_kind`).
    pub stability_condition: Vec<Vec<f64>>,
    /// `alpha_parametrised` (three joints, eqs 21, 30) or `orthonormal_tangent_eigenbasis`
    /// (n ≠ 3: the finger energy's Hessian on its closure manifold).
    pub stability_condition_kind: &'static str,
    /// Its eigenvalues, ascending.
    pub stability_condition_eigenvalues: Vec<f64>,
    /// f_x < 0.
    pub presses: bool,
    /// Presses and the condition is positive definite.
    pub stable: bool,
    /// G_k.
    pub wrench: [f64; 3],
    /// H_k.
    pub stiffness: Rows3,
    /// Lfk J (eq 14), rows.
    pub jacobian: Vec<Vec<f64>>,
    /// τ_gk (A2).
    pub gravity_torque: Vec<f64>,
    /// S_gk (A4).
    pub gravity_stiffness: Vec<Vec<f64>>,
    /// q_ck = S_k⁻¹ τ_sk.
    pub spring_preload: Vec<f64>,
    /// Σ_Lfk in the base frame, [x, y, angle].
    pub contact_frame_base: [f64; 3],
    /// Σ_Lok in the object frame, [x, y, angle].
    pub object_contact_frame: [f64; 3],
    /// Q_k = ∂α/∂ε (3×1 rolling, 3×2 sliding), rows.
    pub dalpha_deps: Vec<Vec<f64>>,
    /// κ_o, κ_f.
    pub curvatures: Curvatures,
    /// Rolling contacts: |f_y| / (−f_x), the least μ that keeps the force in its cone
    /// (whether or not the file gives `friction`); `null` for a sliding contact and for
    /// a finger that does not press.
    pub required_friction: Option<f64>,
    /// Present when a rolling contact gives a friction coefficient.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction: Option<FrictionReport>,
    /// Present for a placed finger (`[finger.place]`; [`GraspReport::with_placements`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub placement: Option<PlacementReport>,
    /// Present for a finger with `snap = true` ([`GraspReport::with_snaps`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub snap: Option<SnapReport>,
}

/// What snapping a finger's measured posture onto the outline changed
/// ([`crate::placement::snap::SnapRecord`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SnapReport {
    /// Δq per joint (rad or m): the snapped positions minus the given ones.
    pub delta: Vec<f64>,
    /// How far the given contact point was from the outline (m).
    pub distance: f64,
    /// The given angle between Σ_Lfk's x axis and minus the outward normal (rad).
    pub angle: f64,
}

/// The outputs of a finger's placement on the object's outline
/// ([`PlacementRecord`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlacementReport {
    /// The solved joint positions from the base outwards (rad or m).
    pub joint_positions: Vec<f64>,
    /// θ_k of a round tip (given or solved; rad); `null` for a frame + curvature tip.
    pub tip_angle: Option<f64>,
    /// The contact point on the outline, in the object frame (m).
    pub contact_point: [f64; 2],
    /// Its perimeter fraction s in [0, 1) from the outline's start point.
    pub s: f64,
    /// κ_o of the outline there (1/m).
    pub object_curvature: f64,
    /// `max(|p − p*|, R·|normal angle error|)` (m).
    pub residual: f64,
}

impl From<&PlacementRecord> for PlacementReport {
    fn from(r: &PlacementRecord) -> Self {
        PlacementReport {
            joint_positions: r.joint_positions.clone(),
            tip_angle: r.tip_angle,
            contact_point: [r.contact_point.x, r.contact_point.y],
            s: r.s,
            object_curvature: r.object_curvature,
            residual: r.residual,
        }
    }
}

impl FingerReport {
    fn new(grasp: &Grasp, analysis: &GraspAnalysis, k: usize, f: &FingerAnalysis) -> Self {
        let finger = &grasp.fingers[k];
        let q_cols = match f.model {
            ContactModel::Rolling => 1,
            ContactModel::Sliding => 2,
        };
        FingerReport {
            name: finger.name.clone(),
            contact: f.model.as_str(),
            n_joints: finger.joints.len(),
            force: [f.force.x, f.force.y],
            joint_torques: f.joint_torques.iter().copied().collect(),
            stability_condition: condition_rows(&f.condition),
            stability_condition_kind: match f.condition {
                StabilityCondition::Tangent(_) => "orthonormal_tangent_eigenbasis",
                _ => "alpha_parametrised",
            },
            stability_condition_eigenvalues: f.condition.eigenvalues(),
            presses: f.presses,
            stable: f.is_stable(),
            wrench: vec3(&f.wrench),
            stiffness: rows3(&f.stiffness),
            jacobian: rows_dyn(&f.jacobian),
            gravity_torque: f.gravity_torque.iter().copied().collect(),
            gravity_stiffness: rows_dyn(&f.gravity_stiffness),
            spring_preload: f.spring_preload.iter().copied().collect(),
            contact_frame_base: pose3(&f.contact_frame),
            object_contact_frame: pose3(&f.object_contact_frame),
            dalpha_deps: (0..3)
                .map(|r| (0..q_cols).map(|c| f.dalpha_deps[(r, c)]).collect())
                .collect(),
            curvatures: Curvatures {
                kappa_o: f.object_curvature,
                kappa_f: f.finger_curvature,
            },
            required_friction: match f.model {
                ContactModel::Rolling => required_friction([f.force.x, f.force.y]),
                ContactModel::Sliding => None,
            },
            friction: FrictionReport::of(grasp, analysis, k),
            placement: None,
            snap: None,
        }
    }
}

/// One finger's sensitivities, named as in the reference vectors.
#[derive(Clone, Debug, Serialize)]
pub struct FingerSensitivityReport {
    /// ∂H_k/∂κ_o.
    pub d_stiffness_d_kappa_o: Rows3,
    /// ∂H_k/∂κ_f.
    pub d_stiffness_d_kappa_f: Rows3,
    /// ∂(condition)/∂κ_o.
    pub d_stability_condition_d_kappa_o: Vec<Vec<f64>>,
    /// ∂(condition)/∂κ_f.
    pub d_stability_condition_d_kappa_f: Vec<Vec<f64>>,
    /// H_k,rolling − H_k,sliding (eq 37), null unless f_y = 0.
    pub contact_condition_difference: Option<Rows3>,
    /// ∂τ_sk/∂m_o.
    pub d_joint_torques_d_object_mass: Option<Vec<f64>>,
    /// ∂(condition)/∂m_o.
    pub d_stability_condition_d_object_mass: Option<Vec<Vec<f64>>>,
    /// ∂H_k/∂m_o.
    pub d_stiffness_d_object_mass: Option<Rows3>,
    /// ∂τ_sk/∂m (all links).
    pub d_joint_torques_d_link_mass: Vec<f64>,
    /// ∂(condition)/∂m (all links).
    pub d_stability_condition_d_link_mass: Vec<Vec<f64>>,
    /// ∂H_k/∂m (all links of this finger).
    pub d_stiffness_d_link_mass: Rows3,
    /// ∂H_k/∂m_kl, per link.
    pub d_stiffness_d_each_link_mass: Vec<Rows3>,
}

impl From<&FingerSensitivity> for FingerSensitivityReport {
    fn from(s: &FingerSensitivity) -> Self {
        FingerSensitivityReport {
            d_stiffness_d_kappa_o: rows3(&s.d_stiffness_d_object_curvature),
            d_stiffness_d_kappa_f: rows3(&s.d_stiffness_d_finger_curvature),
            d_stability_condition_d_kappa_o: condition_rows(&s.d_condition_d_object_curvature),
            d_stability_condition_d_kappa_f: condition_rows(&s.d_condition_d_finger_curvature),
            contact_condition_difference: s.contact_condition_difference.as_ref().map(rows3),
            d_joint_torques_d_object_mass: s
                .d_joint_torques_d_object_mass
                .as_ref()
                .map(|v| v.as_slice().to_vec()),
            d_stability_condition_d_object_mass: s
                .d_condition_d_object_mass
                .as_ref()
                .map(condition_rows),
            d_stiffness_d_object_mass: s.d_stiffness_d_object_mass.as_ref().map(rows3),
            d_joint_torques_d_link_mass: s.d_joint_torques_d_link_mass.as_slice().to_vec(),
            d_stability_condition_d_link_mass: condition_rows(&s.d_condition_d_link_mass),
            d_stiffness_d_link_mass: rows3(&s.d_stiffness_d_link_mass),
            d_stiffness_d_each_link_mass: s
                .d_stiffness_d_each_link_mass
                .iter()
                .map(rows3)
                .collect(),
        }
    }
}

/// The grasp's sensitivities.
#[derive(Clone, Debug, Serialize)]
pub struct SensitivityReport {
    /// Per finger.
    pub fingers: Vec<FingerSensitivityReport>,
    /// ∂H/∂m_o (forces follow the gravity-balancing part); null when unavailable.
    pub d_stiffness_d_object_mass: Option<Rows3>,
    /// ∂Lfk f/∂m_o used (N/kg).
    pub d_force_d_object_mass: Option<Vec<[f64; 2]>>,
    /// Why the object-mass derivatives are null.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub object_mass_unavailable: Option<String>,
    /// ∂H/∂m_kl, all links of all fingers together.
    pub d_stiffness_d_link_mass: Rows3,
    /// How the mass derivatives are defined.
    pub conventions: &'static str,
}

impl From<&Sensitivity> for SensitivityReport {
    fn from(s: &Sensitivity) -> Self {
        SensitivityReport {
            fingers: s.fingers.iter().map(FingerSensitivityReport::from).collect(),
            d_stiffness_d_object_mass: s.d_stiffness_d_object_mass.as_ref().map(rows3),
            d_force_d_object_mass: s
                .d_force_d_object_mass
                .as_ref()
                .map(|v| v.iter().map(|f| [f.x, f.y]).collect()),
            object_mass_unavailable: s.object_mass_unavailable.clone(),
            d_stiffness_d_link_mass: rows3(&s.d_stiffness_d_link_mass),
            conventions: "curvature: contact law only, forces and frames fixed; object mass: forces follow the gravity-balancing part (per kg) at fixed internal force; link mass: all links of all fingers together, contact forces fixed",
        }
    }
}

/// The value of [`GraspReport::report_format`]: raised when a key changes meaning or
/// goes away (new keys are additions and keep it).
pub const REPORT_FORMAT: u32 = 1;

/// The units of the report's numbers ([`GraspReport::units`]), by key.
#[derive(Clone, Debug, Serialize)]
pub struct Units {
    /// G and every finger `wrench`: (x, y, moment).
    pub wrench: &'static str,
    /// H and every finger `stiffness`, by entry (row, column).
    pub stiffness: &'static str,
    /// `eigenvalues`: of H, each in the unit its eigenvector mixes.
    pub eigenvalues: &'static str,
    /// `eigenvectors`: components (x_o, y_o, ζ_o) of a unit vector.
    pub eigenvectors: &'static str,
    /// `length`.
    pub length: &'static str,
    /// `scaled_eigenvalues`.
    pub scaled_eigenvalues: &'static str,
    /// Per finger `force` (Lfk f).
    pub force: &'static str,
    /// Per finger `joint_torques` and `gravity_torque`.
    pub joint_torques: &'static str,
    /// Per finger `spring_preload`.
    pub spring_preload: &'static str,
    /// Poses `[x, y, angle]` (`object.pose`, contact frames).
    pub pose: &'static str,
    /// Curvatures κ_o, κ_f.
    pub curvature: &'static str,
    /// The why-breakdown's parts (`why`).
    pub why: &'static str,
}

/// The units of [`GraspReport`].
pub const UNITS: Units = Units {
    wrench: "[N, N, N m]",
    stiffness: "[[N/m, N/m, N], [N/m, N/m, N], [N, N, N m/rad]]",
    eigenvalues: "N/m for a translation, N m/rad for a rotation (mixed when the eigenvector mixes them: compare scaled_eigenvalues instead)",
    eigenvectors: "unit vector in (x [m], y [m], zeta [rad])",
    length: "m",
    scaled_eigenvalues: "N/m (eigenvalues of D H D, D = diag(1, 1, 1/length))",
    force: "N",
    joint_torques: "N m (revolute), N (prismatic)",
    spring_preload: "rad (revolute), m (prismatic)",
    pose: "[m, m, rad]",
    curvature: "1/m",
    why: "N/m (parts of the smallest scaled eigenvalue)",
};

/// The whole report of one grasp.
#[derive(Clone, Debug, Serialize)]
pub struct GraspReport {
    /// The report's format version, [`REPORT_FORMAT`].
    pub report_format: u32,
    /// The grasp's name.
    pub name: String,
    /// `full` or `structural` (set by the caller; `full` by default).
    pub terms: &'static str,
    /// G (eq 40) in Σ_bo.
    pub wrench: [f64; 3],
    /// G = 0 within tolerance.
    pub equilibrium: bool,
    /// H (eq 40) in Σ_bo.
    pub stiffness: Rows3,
    /// Eigenvalues of H, ascending.
    pub eigenvalues: [f64; 3],
    /// `eigenvectors[i]` belongs to `eigenvalues[i]`.
    pub eigenvectors: Rows3,
    /// The length L (m) of the scaled eigenvalues.
    pub length: f64,
    /// Eigenvalues of D H D, D = diag(1, 1, 1/L), ascending (N/m); the first is the
    /// stability margin, and the verdict's positivity test is on these.
    pub scaled_eigenvalues: [f64; 3],
    /// The verdict.
    pub stable: bool,
    /// Why not stable (empty when stable).
    pub reasons: Vec<ReasonReport>,
    /// The object's own terms.
    pub object: ObjectReport,
    /// Per finger.
    pub fingers: Vec<FingerReport>,
    /// Present with `--sensitivity`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensitivity: Option<SensitivityReport>,
    /// The rotational stiffness of the contact forces alone, fingers as ideal force
    /// sources (Svinin eqs 6, 22, 27); absent when it is undefined (fewer than 2 contacts,
    /// coincident contact points).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub constant_force: Option<ConstantForceSummary>,
    /// The why-breakdown of the margin (`graspstab eval`, `check`; absent unless asked
    /// for with [`GraspReport::with_why`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub why: Option<WhyReport>,
    /// The plausibility warnings ([`crate::analysis::advice`]): `{code, key, message}`,
    /// empty when nothing looks like a unit slip or an implausible friction.
    pub warnings: Vec<Advice>,
    /// The units of the numbers, by key.
    pub units: &'static Units,
}

/// One finger's parts of the margin ([`crate::analysis::why::FingerParts`]), N/m.
#[derive(Clone, Debug, Serialize)]
pub struct FingerWhyReport {
    /// Finger name.
    pub name: String,
    /// q_dᵀ S_k q_d.
    pub joint_springs: f64,
    /// q_dᵀ S_gk q_d.
    pub link_gravity: f64,
    /// q_dᵀ S_Lfk q_d.
    pub contact_force: f64,
    /// The S_κk term (curvatures, rolling or sliding, object turn).
    pub contact_curvature: f64,
    /// The finger's sum.
    pub total: f64,
}

/// The why-breakdown of the margin ([`Why`]): along the direction of the smallest
/// scaled eigenvalue, each finger's and each kind of term's part of it (N/m).
#[derive(Clone, Debug, Serialize)]
pub struct WhyReport {
    /// The smallest scaled eigenvalue (N/m).
    pub margin: f64,
    /// Its unit eigenvector in (x, y, L·ζ).
    pub direction: [f64; 3],
    /// The object displacement ε = (x, y, ζ) the parts are taken along (m, m, rad).
    pub displacement: [f64; 3],
    /// εᵀ H_go ε: the object's weight (eq 39).
    pub object_gravity: f64,
    /// Per finger.
    pub fingers: Vec<FingerWhyReport>,
    /// The sum of every part (equal to `margin` up to round-off).
    pub total: f64,
}

impl WhyReport {
    /// The report of `why` for `grasp` (its finger names).
    pub fn new(grasp: &Grasp, why: &Why) -> Self {
        WhyReport {
            margin: why.margin,
            direction: vec3(&why.direction),
            displacement: vec3(&why.parts.displacement),
            object_gravity: why.parts.object_gravity,
            fingers: why
                .parts
                .fingers
                .iter()
                .zip(&grasp.fingers)
                .map(|(p, f)| FingerWhyReport {
                    name: f.name.clone(),
                    joint_springs: p.joint_springs,
                    link_gravity: p.link_gravity,
                    contact_force: p.contact_force,
                    contact_curvature: p.contact_curvature,
                    total: p.total(),
                })
                .collect(),
            total: why.total(),
        }
    }
}

impl GraspReport {
    /// The report of `analysis` (of `grasp`), with sensitivities when given.
    pub fn new(grasp: &Grasp, analysis: &GraspAnalysis, sensitivity: Option<&Sensitivity>) -> Self {
        let vectors = analysis.eigenvectors.transpose();
        GraspReport {
            report_format: REPORT_FORMAT,
            name: grasp.name.clone(),
            terms: "full",
            wrench: vec3(&analysis.wrench),
            equilibrium: analysis.equilibrium,
            stiffness: rows3(&analysis.stiffness),
            eigenvalues: vec3(&analysis.eigenvalues),
            eigenvectors: rows3(&vectors),
            length: analysis.length,
            scaled_eigenvalues: vec3(&analysis.scaled_eigenvalues),
            stable: analysis.stable(),
            reasons: ReasonReport::all(grasp, analysis),
            object: ObjectReport {
                mass: grasp.object.mass,
                pose: pose3(&grasp.object.pose),
                wrench: vec3(&analysis.object_wrench),
                stiffness: rows3(&analysis.object_stiffness),
            },
            fingers: analysis
                .fingers
                .iter()
                .enumerate()
                .map(|(k, f)| FingerReport::new(grasp, analysis, k, f))
                .collect(),
            sensitivity: sensitivity.map(SensitivityReport::from),
            constant_force: ConstantForceSummary::of_grasp(grasp, analysis).ok(),
            why: None,
            warnings: advise(grasp, analysis),
            units: &UNITS,
        }
    }

    /// The report with each placed finger's `placement` key: `records[k]` of finger k
    /// (what `file::GraspFile::placements` gives; `None` for a finger not placed).
    ///
    /// ```
    /// use graspstab_core::placement::grasp::PlacementRecord;
    /// use graspstab_core::{analyse, examples::yamada_example, report::GraspReport, Options};
    /// let g = yamada_example(1, 0.0).unwrap();
    /// let a = analyse(&g, &Options::default()).unwrap();
    /// let record = PlacementRecord {
    ///     joint_positions: vec![std::f64::consts::FRAC_PI_4; 3],
    ///     tip_angle: Some(std::f64::consts::FRAC_PI_4),
    ///     contact_point: nalgebra::Vector2::new(0.02, 0.0),
    ///     s: 0.0,
    ///     object_curvature: 100.0,
    ///     residual: 4e-16,
    /// };
    /// let report = GraspReport::new(&g, &a, None).with_placements(&[Some(record), None]);
    /// let json = serde_json::to_value(&report).unwrap();
    /// assert_eq!(json["fingers"][0]["placement"]["contact_point"][0], 0.02);
    /// assert!(json["fingers"][1].get("placement").is_none());
    /// ```
    pub fn with_placements(mut self, records: &[Option<PlacementRecord>]) -> Self {
        for (finger, record) in self.fingers.iter_mut().zip(records) {
            finger.placement = record.as_ref().map(PlacementReport::from);
        }
        self
    }

    /// The report with each snapped finger's `snap` key: `records[k]` of finger k (what
    /// `file::GraspFile::snaps` gives; `None` for a finger without `snap = true`).
    pub fn with_snaps(mut self, records: &[Option<SnapRecord>]) -> Self {
        for (finger, record) in self.fingers.iter_mut().zip(records) {
            finger.snap = record.as_ref().map(|r| SnapReport {
                delta: r.delta.clone(),
                distance: r.distance,
                angle: r.angle,
            });
        }
        self
    }

    /// The report with its `why` key: the breakdown `why` of this analysis's margin.
    pub fn with_why(mut self, grasp: &Grasp, why: &Why) -> Self {
        self.why = Some(WhyReport::new(grasp, why));
        self
    }
}

/// A NaN or an infinity found by [`non_finite`]: where it is, and which it is.
#[cfg(feature = "toml")]
#[derive(Clone, Debug)]
pub struct NonFinite {
    /// Its path in the serialised value: keys joined by `.`, sequence elements as `[i]`
    /// (0-based), after the `root` given to [`non_finite`] (`report.fingers[0].force[1]`).
    pub path: String,
    /// The number itself: NaN, `inf` or `-inf`.
    pub value: f64,
}

#[cfg(feature = "toml")]
impl std::fmt::Display for NonFinite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {}", self.path, self.value)
    }
}

/// Every NaN or infinity in `value` once serialised, with its path (sequences from
/// element 0, a table's keys in the order of TOML's map type). JSON cannot hold them
/// (serde_json writes `null` in their place, silently), so output that must be finite
/// is checked with this before it is written. Paths start with `root` (`""` for none).
///
/// The value is serialised to a TOML value tree, which keeps non-finite floats as
/// numbers; `Err` says why it could not be serialised (TOML has no `null`: a `None`
/// inside a sequence, say).
///
/// ```
/// use graspstab_core::{analyse, examples::yamada_example, report::{non_finite, GraspReport}, Options};
/// let g = yamada_example(1, 0.0).unwrap();
/// let a = analyse(&g, &Options::default()).unwrap();
/// assert!(non_finite(&GraspReport::new(&g, &a, None), "report").unwrap().is_empty());
///
/// #[derive(serde::Serialize)]
/// struct Out { gain: Vec<f64>, name: &'static str }
/// let found = non_finite(&Out { gain: vec![1.0, f64::NAN], name: "x" }, "").unwrap();
/// assert_eq!(found[0].path, "gain[1]");
/// assert_eq!(found[0].to_string(), "gain[1] = NaN");
/// ```
#[cfg(feature = "toml")]
pub fn non_finite<T: Serialize + ?Sized>(value: &T, root: &str) -> Result<Vec<NonFinite>, String> {
    let tree = toml::Value::try_from(value).map_err(|e| e.to_string())?;
    let mut found = Vec::new();
    collect_non_finite(&tree, root.to_string(), &mut found);
    Ok(found)
}

#[cfg(feature = "toml")]
fn collect_non_finite(value: &toml::Value, path: String, found: &mut Vec<NonFinite>) {
    match value {
        toml::Value::Float(x) if !x.is_finite() => found.push(NonFinite { path, value: *x }),
        toml::Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                collect_non_finite(item, format!("{path}[{i}]"), found);
            }
        }
        toml::Value::Table(table) => {
            for (key, item) in table {
                let child = if path.is_empty() {
                    key.clone()
                } else {
                    format!("{path}.{key}")
                };
                collect_non_finite(item, child, found);
            }
        }
        _ => {}
    }
}

#[cfg(all(test, feature = "toml"))]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Inner {
        values: Vec<f64>,
        missing: Option<f64>,
    }

    #[derive(Serialize)]
    struct Outer {
        name: String,
        fingers: Vec<Inner>,
        matrix: [[f64; 2]; 2],
    }

    fn paths(found: &[NonFinite]) -> Vec<String> {
        found.iter().map(|n| n.to_string()).collect()
    }

    #[test]
    fn non_finite_names_every_nan_and_infinity_by_path() {
        let v = Outer {
            name: "x".into(),
            fingers: vec![
                Inner {
                    values: vec![1.0, f64::NAN],
                    missing: None,
                },
                Inner {
                    values: vec![],
                    missing: Some(f64::INFINITY),
                },
            ],
            matrix: [[0.0, 1.0], [f64::NEG_INFINITY, 2.0]],
        };
        assert_eq!(
            paths(&non_finite(&v, "").unwrap()),
            [
                "fingers[0].values[1] = NaN",
                "fingers[1].missing = inf",
                "matrix[1][0] = -inf"
            ]
        );
        // A root prefixes every path; a bare sequence or number is found at the root.
        assert_eq!(
            paths(&non_finite(&v, "out").unwrap())[0],
            "out.fingers[0].values[1] = NaN"
        );
        assert_eq!(
            paths(&non_finite(&[1.0, f64::NAN], "r").unwrap()),
            ["r[1] = NaN"]
        );
        assert_eq!(paths(&non_finite(&f64::NAN, "x").unwrap()), ["x = NaN"]);
    }

    #[test]
    fn non_finite_passes_finite_values_and_reports_unserialisable_ones() {
        let v = Inner {
            values: vec![1.0, -2.5e300, f64::MIN_POSITIVE / 2.0],
            missing: None,
        };
        assert!(non_finite(&v, "").unwrap().is_empty());
        // TOML has no null: a None inside a sequence cannot be checked.
        assert!(non_finite(&[Some(1.0), None], "").is_err());
    }
}
