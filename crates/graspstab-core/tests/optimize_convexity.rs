//! The convexity claim behind the force optimiser, checked numerically: at a fixed
//! configuration each finger's energy Hessian M_k in (ε_o, ξ) (the U blocks of eq 20 for
//! three joints, the Lagrangian Hessian on the linearised closure for n joints), its
//! wrench and its joint torques are affine in the contact force, and the finger
//! stiffness H_k of the analysis is the Schur complement of M_k over ξ — so "D H D ⪰ t I"
//! is a linear matrix inequality in (f, t).
#![cfg(feature = "optimize")]

#[path = "support/random.rs"]
mod random;

use graspstab_core::analysis::{analyse, Options};
use graspstab_core::model::{ContactModel, Grasp};
use graspstab_core::optimize::pieces::{schur_complement, FingerPieces};
use nalgebra::Vector2;
use random::{seeded, Rng, Spec};

/// For `grasps` seeded grasps of `spec`: at 5 random forces per finger, the analysis'
/// U blocks / M, G_k, τ_sk and H_k against the affine pieces. Returns the number of
/// fingers checked and the worst relative differences (affinity, Schur complement).
fn check(spec: &Spec, seeds: std::ops::Range<u64>) -> (usize, f64, f64) {
    let (mut fingers, mut worst_affine, mut worst_schur) = (0, 0.0_f64, 0.0_f64);
    let mut rng = Rng::new(77);
    for seed in seeds {
        let grasp: Grasp = seeded(seed, spec);
        let pieces: Vec<FingerPieces> = grasp
            .fingers
            .iter()
            .map(|f| FingerPieces::new(&grasp, f).unwrap())
            .collect();
        for _ in 0..5 {
            let mut g = grasp.clone();
            for f in &mut g.fingers {
                let fy = match f.contact.model {
                    ContactModel::Rolling => rng.range(-20.0, 20.0),
                    ContactModel::Sliding => 0.0,
                };
                f.contact.force = Vector2::new(rng.range(-40.0, -0.5), fy);
            }
            // The pieces at this force, re-derived from the analysis at this force alone.
            let a = analyse(&g, &Options::default()).unwrap();
            for (k, finger) in g.fingers.iter().enumerate() {
                let f = finger.contact.force;
                let fa = &a.fingers[k];
                let m = pieces[k].hessian_at(&f);
                let rel = |d: f64, s: f64| d / s.max(1e-12);
                if finger.joints.len() == 3 {
                    // The analysis' own eq-(20) blocks at f against the affine pieces.
                    let e = &fa.energy;
                    let ee = nalgebra::Matrix3::from_fn(|r, c| m[(r, c)]);
                    let mut d = (ee - e.eps_eps).amax();
                    let z = Vector2::new(1.0, -1.0);
                    match finger.contact.model {
                        ContactModel::Rolling => {
                            let u = e.eps_alpha * z;
                            for r in 0..3 {
                                d = d.max((m[(r, 3)] - u[r]).abs());
                            }
                            d = d.max((m[(3, 3)] - z.dot(&(e.alpha_alpha * z))).abs());
                        }
                        ContactModel::Sliding => {
                            for r in 0..3 {
                                for c in 0..2 {
                                    d = d.max((m[(r, 3 + c)] - e.eps_alpha[(r, c)]).abs());
                                }
                            }
                            for r in 0..2 {
                                for c in 0..2 {
                                    d = d.max((m[(3 + r, 3 + c)] - e.alpha_alpha[(r, c)]).abs());
                                }
                            }
                        }
                    }
                    worst_affine = worst_affine.max(rel(d, m.amax()));
                } else {
                    // M_ξξ = Nᵀ W_yy N is the tangent-space condition itself.
                    let k_int = pieces[k].internal;
                    let mut ev: Vec<f64> = if k_int == 0 {
                        Vec::new()
                    } else {
                        m.view((3, 3), (k_int, k_int))
                            .into_owned()
                            .symmetric_eigenvalues()
                            .iter()
                            .copied()
                            .collect()
                    };
                    ev.sort_by(f64::total_cmp);
                    let cond = fa.condition.eigenvalues();
                    assert_eq!(ev.len(), cond.len());
                    let s = cond.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
                    for (x, y) in ev.iter().zip(&cond) {
                        worst_affine = worst_affine.max(rel((x - y).abs(), s));
                    }
                }
                let gk = pieces[k].wrench_at(&f);
                worst_affine = worst_affine.max(rel((gk - fa.wrench).amax(), fa.wrench.amax()));
                let tau = pieces[k].torques_at(&f);
                worst_affine = worst_affine.max(rel(
                    (&tau - &fa.joint_torques).amax(),
                    fa.joint_torques.amax(),
                ));
                // H_k of the analysis against the Schur complement of the affine M.
                let h = schur_complement(&m).unwrap();
                worst_schur = worst_schur.max(rel((h - fa.stiffness).amax(), fa.stiffness.amax()));
                fingers += 1;
            }
        }
    }
    (fingers, worst_affine, worst_schur)
}

#[test]
fn three_joint_u_blocks_are_affine_and_h_is_their_schur_complement() {
    let (n, affine, schur) = check(&Spec::default(), 0..30);
    eprintln!("3 joints: {n} finger evaluations, affinity {affine:.2e}, Schur {schur:.2e}");
    assert!(n >= 300);
    assert!(affine < 1e-9, "affinity {affine:e}");
    assert!(schur < 1e-8, "Schur complement {schur:e}");
}

#[test]
fn n_joint_hessians_are_affine_and_h_is_their_schur_complement() {
    let spec = Spec {
        joints: (1, 6),
        ..Spec::default()
    };
    let (n, affine, schur) = check(&spec, 0..30);
    eprintln!("1-6 joints: {n} finger evaluations, affinity {affine:.2e}, Schur {schur:.2e}");
    assert!(n >= 300);
    assert!(affine < 1e-9, "affinity {affine:e}");
    assert!(schur < 1e-8, "Schur complement {schur:e}");
}
