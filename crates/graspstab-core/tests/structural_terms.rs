//! The structural terms (`Terms::Structural`: joint springs and kinematics only) against
//! the full model of the same grasp with every force-dependent term switched off at the
//! source: contact forces, link and object masses and gravity all zero. Eqs (19)-(20)
//! then lose S_g, S_Lf, the f_x and p·f terms, and the full model *is* the structural
//! one, so H, the finger stiffnesses and conditions must agree (to round-off: 1e-12 of
//! max|H|). Independently of the closed forms, the exact-energy verifier on the zeroed
//! grasp gives the same H (its energy is the springs alone).

mod support {
    pub mod random;
}

use graspstab_core::analysis::{analyse, GraspAnalysis, Options, Terms};
use graspstab_core::examples::yamada_example;
use graspstab_core::forces::balance_parts;
use graspstab_core::model::Grasp;
use graspstab_core::verify::{exact_derivatives, max_abs, max_abs_diff, nan_max, VerifyOptions};
use support::random::{seeded, Spec};

/// The grasp with no contact forces, no masses and no gravity.
fn zeroed(grasp: &Grasp) -> Grasp {
    let mut g = grasp.clone();
    g.gravity = nalgebra::Vector2::zeros();
    g.object.mass = 0.0;
    for f in &mut g.fingers {
        f.contact.force = nalgebra::Vector2::zeros();
        for j in &mut f.joints {
            j.mass = 0.0;
        }
    }
    g
}

fn structural(grasp: &Grasp) -> GraspAnalysis {
    let options = Options {
        terms: Terms::Structural,
        ..Options::default()
    };
    analyse(grasp, &options).unwrap_or_else(|e| panic!("{}: {e}", grasp.name))
}

fn rows(m: &nalgebra::Matrix3<f64>) -> Vec<f64> {
    m.iter().copied().collect()
}

/// Asserts structural(g) == full(zeroed g) for H, the eigenvalues and every finger's H_k
/// and condition eigenvalues; returns the largest relative difference.
fn assert_structural_is_zeroed_full(grasp: &Grasp) -> f64 {
    let s = structural(grasp);
    let z = zeroed(grasp);
    let full = analyse(&z, &Options::default()).unwrap_or_else(|e| panic!("{}: {e}", z.name));
    let scale = max_abs(&full.stiffness);
    let mut worst = max_abs_diff(&rows(&s.stiffness), &rows(&full.stiffness)) / scale;
    worst = nan_max(
        worst,
        max_abs_diff(s.eigenvalues.as_slice(), full.eigenvalues.as_slice()) / scale,
    );
    for (k, (fs, ff)) in s.fingers.iter().zip(&full.fingers).enumerate() {
        let hk = max_abs_diff(&rows(&fs.stiffness), &rows(&ff.stiffness)) / scale;
        let (cs, cf) = (fs.condition.eigenvalues(), ff.condition.eigenvalues());
        let cond = max_abs_diff(&cs, &cf) / nan_max(max_abs(&cf), f64::MIN_POSITIVE);
        assert!(
            hk <= 1e-12 && cond <= 1e-12,
            "{}: finger {k}: H_k differs by {hk:.2e}, condition by {cond:.2e}",
            grasp.name
        );
    }
    assert!(
        worst <= 1e-12,
        "{}: structural H {} vs zeroed full H {} ({worst:.2e})",
        grasp.name,
        s.stiffness,
        full.stiffness
    );
    // The force terms are really gone: the structural H differs from the full H of the
    // loaded grasp (else this test would compare nothing).
    let loaded = analyse(grasp, &Options::default()).unwrap();
    assert!(
        max_abs_diff(&rows(&loaded.stiffness), &rows(&s.stiffness)) > 1e-6 * scale,
        "{}: structural and full agree on the loaded grasp",
        grasp.name
    );
    worst
}

#[test]
fn structural_terms_are_the_full_model_without_forces_and_gravity() {
    let mut worst = 0.0_f64;
    let mut count = 0;
    for n in 1..=5 {
        worst = nan_max(
            worst,
            assert_structural_is_zeroed_full(&yamada_example(n, 0.5).unwrap()),
        );
        count += 1;
    }
    for (seed, joints) in (700..720)
        .map(|s| (s, (3, 3)))
        .chain((720..730).map(|s| (s, (2, 4))))
    {
        let spec = Spec {
            joints,
            ..Spec::default()
        };
        worst = nan_max(
            worst,
            assert_structural_is_zeroed_full(&seeded(seed, &spec)),
        );
        count += 1;
    }
    eprintln!("{count} grasps: structural vs zeroed full, worst {worst:.2e}");
}

/// An independent value: Example 1's structural H against the exact-energy verifier.
/// The verifier needs forces (it measures stationarity against the energy gradient), so
/// it is run on the weightless grasp held by t times the internal (grip) forces of
/// `forces::balance_parts`, in equilibrium for any t, and H(t) is extrapolated to t = 0:
/// H is smooth in t (the force terms of eqs 19-20 are linear, the elimination of α
/// through U_αα is not), so 3 H(h) − 3 H(2h) + H(3h) = H(0) + O(h³) with h = 0.05 N (the
/// whole change from t = 0 to the paper's 10 N is ~1 % of max|H|). H(0) is the springs
/// only, from the exact energy with no closed form involved. Entry by entry to 1e-9 of
/// max|H| (the verifier is good to ~1e-12, the extrapolation multiplies that by 7).
#[test]
fn structural_stiffness_of_example_1_is_the_exact_spring_energy_hessian() {
    let grasp = yamada_example(1, 0.5).unwrap();
    let s = structural(&grasp);
    let weightless = zeroed(&grasp);
    let grip = balance_parts(&weightless).unwrap().per_unit_grip;
    let exact = |t: f64| {
        let mut g = weightless.clone();
        for (f, per_newton) in g.fingers.iter_mut().zip(&grip) {
            f.contact.force = t * per_newton;
        }
        exact_derivatives(&g, &VerifyOptions::default())
            .unwrap_or_else(|e| panic!("t = {t}: {e}"))
            .stiffness
    };
    let h = 0.05;
    let (h1, h2, h3) = (exact(h), exact(2.0 * h), exact(3.0 * h));
    let springs = 3.0 * h1 - 3.0 * h2 + h3;
    let scale = max_abs(&springs);
    let diff = max_abs_diff(&rows(&s.stiffness), &rows(&springs)) / scale;
    assert!(
        diff <= 1e-9,
        "structural {} vs exact springs-only {} ({diff:.2e})",
        s.stiffness,
        springs
    );
    // The forces do change H (else the extrapolation would test nothing).
    let loaded = exact(10.0);
    assert!(
        max_abs(&(loaded - springs)) > 1e-3 * scale,
        "{loaded} vs {springs}"
    );
    // Without forces nothing destabilises Example 1: all three eigenvalues positive.
    assert!(s.eigenvalues[0] > 0.0, "{}", s.eigenvalues);
    eprintln!("Example 1 structural H vs exact springs-only: {diff:.2e}");
}
