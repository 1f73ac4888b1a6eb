//! The analytic sensitivities (eqs 28, 36, Appendices E, F, and the n-joint envelope
//! form) against central differences (extrapolated) of the exact-energy verifier, on
//! random grasps that are not the paper's symmetric examples: ∂H_k/∂κ_o, ∂H_k/∂κ_f (contact frame and
//! forces fixed), ∂H/∂m_kl for all links together (forces fixed) and ∂H/∂m_o with the
//! forces following the gravity-balancing part of `forces::balance`; ∂H_k/∂m_kl of each
//! link alone, and ∂f/∂m_o (the forces' change that keeps G zero under the exact energy).

mod support {
    pub mod random;
}

use graspstab_core::analysis::sensitivity::sensitivity;
use graspstab_core::analysis::{analyse, Options};
use graspstab_core::forces::balance_parts;
use graspstab_core::model::{Fingertip, Grasp};
use graspstab_core::verify::{exact_derivatives, max_abs, nan_max, VerifyOptions};
use graspstab_core::GraspError;
use nalgebra::Matrix3;
use support::random::{campaign_cases, seeded, Spec};

const GRASPS: u64 = 6;

/// `d/dp H` of the exact energy, `change(grasp, p)` moving the parameter by p: central
/// differences at δ and δ/2, extrapolated once. `part` picks H (None) or one H_k.
/// Returns the slope and its noise: the verifier's largest error estimate E of the four
/// Hessians it differences, propagated (3E/δ), times 3. `None` when the verifier finds no
/// constrained stationary point for a perturbed grasp (a finger within micrometres of a
/// fold, where no derivative check is meaningful).
fn exact_slope(
    grasp: &Grasp,
    delta: f64,
    part: Option<usize>,
    change: impl Fn(&mut Grasp, f64),
) -> Option<(Matrix3<f64>, f64)> {
    let h = |p: f64| {
        let mut g = grasp.clone();
        change(&mut g, p);
        match exact_derivatives(&g, &VerifyOptions::default()) {
            Ok(e) => Some(match part {
                Some(k) => (
                    e.fingers[k].stiffness,
                    e.fingers[k].error_estimate.stiffness,
                ),
                None => (e.stiffness, e.error_estimate.stiffness),
            }),
            Err(GraspError::NoConvergence { .. }) => None,
            Err(e) => panic!("{e}"),
        }
    };
    let slope = |d: f64| {
        let ((plus, e1), (minus, e2)) = (h(d)?, h(-d)?);
        Some(((plus - minus) / (2.0 * d), nan_max(e1, e2)))
    };
    let ((half, e1), (full, e2)) = (slope(0.5 * delta)?, slope(delta)?);
    Some(((4.0 * half - full) / 3.0, 9.0 * nan_max(e1, e2) / delta))
}

/// Asserts agreement to 1e-6 plus the noise of the differences (the larger of `noise`
/// and the verifier's); false (and a note) when the exact slope could not be computed.
fn check(
    what: &str,
    exact: Option<(Matrix3<f64>, f64)>,
    analytic: &Matrix3<f64>,
    noise: f64,
) -> bool {
    let Some((exact, verifier_noise)) = exact else {
        eprintln!("{what}: skipped, the verifier found no stationary point nearby");
        return false;
    };
    let err = max_abs(&(exact - analytic));
    assert!(
        err <= 1e-6 * max_abs(analytic) + nan_max(noise, verifier_noise),
        "{what}: exact {exact}analytic {analytic}difference {err:.3e} (noise {:.3e})",
        noise.max(verifier_noise)
    );
    true
}

/// ∂H_1/∂κ_o and ∂H_1/∂κ_f of the first finger (contact frame and forces fixed: a round
/// tip becomes the same frame with an explicit curvature).
fn check_curvature(label: &str, grasp: &Grasp) -> bool {
    let a = analyse(grasp, &Options::default()).unwrap();
    let s = sensitivity(grasp, &a).unwrap();
    let mut framed = grasp.clone();
    let tip = &mut framed.fingers[0];
    let tip_frame = tip.tip.contact_frame();
    tip.tip = Fingertip::Frame {
        frame: tip_frame,
        curvature: tip.tip_curvature(),
    };
    let ko = framed.fingers[0].contact.object_curvature;
    let kf = framed.fingers[0].tip_curvature();
    let dk = 1e-3 * (ko.abs() + kf.abs());
    let noise = 1e-11 * max_abs(&a.fingers[0].stiffness) / dk;
    let exact = exact_slope(&framed, dk, Some(0), |g, p| {
        g.fingers[0].contact.object_curvature = ko + p;
    });
    let analytic = s.fingers[0].d_stiffness_d_object_curvature;
    let checked = check(&format!("{label}: dH_1/dκ_o"), exact, &analytic, noise);
    let exact = exact_slope(&framed, dk, Some(0), |g, p| {
        if let Fingertip::Frame { curvature, .. } = &mut g.fingers[0].tip {
            *curvature = kf + p;
        }
    });
    let analytic = s.fingers[0].d_stiffness_d_finger_curvature;
    check(&format!("{label}: dH_1/dκ_f"), exact, &analytic, noise) && checked
}

/// ∂H/∂m_kl with every link of every finger heavier together, forces fixed (F4, F7).
fn check_link_mass(label: &str, grasp: &Grasp) -> bool {
    let a = analyse(grasp, &Options::default()).unwrap();
    let s = sensitivity(grasp, &a).unwrap();
    let dm = 1e-3;
    let exact = exact_slope(grasp, dm, None, |g, p| {
        for f in &mut g.fingers {
            for j in &mut f.joints {
                j.mass += p;
            }
        }
    });
    let noise = 1e-11 * max_abs(&a.stiffness) / dm;
    check(
        &format!("{label}: dH/dm_kl"),
        exact,
        &s.d_stiffness_d_link_mass,
        noise,
    )
}

/// ∂H/∂m_o with the forces following the gravity-balancing part (E1-E9).
fn check_object_mass(label: &str, grasp: &Grasp) -> bool {
    let a = analyse(grasp, &Options::default()).unwrap();
    let s = sensitivity(grasp, &a).unwrap();
    let per_kg = balance_parts(grasp).unwrap().per_unit_mass;
    let dm = 1e-3;
    let exact = exact_slope(grasp, dm, None, |g, p| {
        g.object.mass += p;
        for (f, d) in g.fingers.iter_mut().zip(&per_kg) {
            f.contact.force += p * d;
        }
    });
    let analytic = s.d_stiffness_d_object_mass.expect("balanced grasp");
    let noise = 1e-11 * max_abs(&a.stiffness) / dm;
    check(&format!("{label}: dH/dm_o"), exact, &analytic, noise)
}

/// ∂H_k/∂m_kl of each link alone (forces fixed) against the exact energy with only that
/// link heavier: a link-index mix-up (which the sum over links hides) fails here.
fn check_each_link_mass(label: &str, grasp: &Grasp) -> usize {
    let a = analyse(grasp, &Options::default()).unwrap();
    let s = sensitivity(grasp, &a).unwrap();
    let dm = 1e-3;
    let noise = 1e-11 * max_abs(&a.stiffness) / dm;
    let mut checked = 0;
    for (k, f) in grasp.fingers.iter().enumerate() {
        let each = &s.fingers[k].d_stiffness_d_each_link_mass;
        assert_eq!(
            each.len(),
            f.joints.len(),
            "{label}: finger {k}: one per link"
        );
        for (l, analytic) in each.iter().enumerate() {
            let exact = exact_slope(grasp, dm, Some(k), |g, p| g.fingers[k].joints[l].mass += p);
            let what = format!("{label}: dH_{k}/dm_{k}{l}");
            checked += usize::from(check(&what, exact, analytic, noise));
        }
    }
    checked
}

/// ∂(Lfk f)/∂m_o reported by the sensitivity: with the object δ heavier and every force
/// moved by δ · ∂f/∂m_o the exact energy's gradient G stays zero (G is linear in the
/// forces and the mass, so this holds for any δ), while a wrong or swapped force
/// derivative leaves G ≈ δ · |W ∂f/∂m_o| unbalanced.
fn check_force_derivative(label: &str, grasp: &Grasp) {
    let a = analyse(grasp, &Options::default()).unwrap();
    let s = sensitivity(grasp, &a).unwrap();
    let df = s.d_force_d_object_mass.expect("balanced grasp");
    let delta = 0.2;
    let mut g = grasp.clone();
    g.object.mass += delta;
    for (f, d) in g.fingers.iter_mut().zip(&df) {
        f.contact.force += delta * d;
    }
    let exact = exact_derivatives(&g, &VerifyOptions::default()).unwrap();
    let scale = max_abs(exact.fingers.iter().flat_map(|f| f.wrench.iter()));
    let residual = max_abs(&exact.wrench);
    assert!(
        residual <= 1e-10 * scale,
        "{label}: G = {} after m_o + {delta} with the forces following ∂f/∂m_o = {df:?} \
         ({residual:.3e} vs finger wrenches {scale:.3e})",
        exact.wrench
    );
    // The unperturbed forces were balanced; the change alone must balance δ m_o g.
    let unbalanced = delta * max_abs(df.iter().flat_map(|d| d.iter()));
    assert!(
        unbalanced > 1e3 * residual,
        "{label}: the check is not sensitive"
    );
}

fn spec(joints: (usize, usize)) -> Spec {
    Spec {
        joints,
        ..Spec::default()
    }
}

#[test]
fn three_joint_sensitivities_match_differences_of_the_exact_energy() {
    for seed in 500..500 + campaign_cases(GRASPS) {
        let grasp = seeded(seed, &spec((3, 3)));
        let label = format!("seed {seed}");
        assert!(check_curvature(&label, &grasp));
        assert!(check_link_mass(&label, &grasp));
        assert!(check_object_mass(&label, &grasp));
    }
}

#[test]
fn each_link_mass_sensitivity_matches_the_exact_energy() {
    let mut checked = 0;
    let mut links = 0;
    for (seed, joints) in [(510, (3, 3)), (610, (2, 4))] {
        let grasp = seeded(seed, &spec(joints));
        links += grasp.fingers.iter().map(|f| f.joints.len()).sum::<usize>();
        checked += check_each_link_mass(&format!("seed {seed}"), &grasp);
    }
    assert!(
        checked + 1 >= links,
        "only {checked} of {links} links checked"
    );
}

#[test]
fn object_mass_force_derivative_keeps_the_exact_energy_balanced() {
    for seed in 500..500 + campaign_cases(GRASPS) {
        check_force_derivative(&format!("seed {seed}"), &seeded(seed, &spec((3, 3))));
    }
}

#[test]
fn n_joint_curvature_and_link_mass_sensitivities_match_the_exact_energy() {
    let mut checked = 0;
    let grasps = campaign_cases(GRASPS);
    for seed in 600..600 + grasps {
        let grasp = seeded(seed, &spec((2, 4)));
        let label = format!("seed {seed}");
        checked += usize::from(check_curvature(&label, &grasp));
        checked += usize::from(check_link_mass(&label, &grasp));
    }
    assert!(
        checked as u64 >= 2 * grasps - 2,
        "only {checked} checks ran"
    );
}

/// The object-mass derivative for fingers with n ≠ 3 joints (bordered path) against
/// central differences of the exact energy. This caught a real bug: the load change
/// `df_x [[κ_o, κ_o], [κ_o, −κ_f]]` of U_αα (eq 20) was dropped, invisible on the paper's
/// examples where df_x = 0.
#[test]
fn n_joint_object_mass_sensitivity_matches_the_exact_energy() {
    let mut checked = 0;
    let grasps = campaign_cases(GRASPS);
    for seed in 600..600 + grasps {
        let grasp = seeded(seed, &spec((2, 4)));
        checked += usize::from(check_object_mass(&format!("seed {seed}"), &grasp));
    }
    assert!(checked as u64 >= grasps - 1, "only {checked} checks ran");
}
