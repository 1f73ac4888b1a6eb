//! The planar embedding bar (grasp-file format 2, "The planar embedding"): a planar grasp
//! embedded in space has the planar G, H, H_k, G_k and joint torques in its (x, y, θ_z)
//! block within 1e-12, zero cross blocks, and an even block that does not depend on the
//! odd parameters (joints about in-plane axes, out-of-plane curvature).

mod support {
    pub mod locate;
    pub mod spatial;
    pub mod vectors;
}

use graspstab_core::analysis::{analyse, Options};
use graspstab_core::examples::yamada_example;
use graspstab_core::model::Grasp;
use graspstab_core::spatial::{self, SpatialAnalysis};
use nalgebra::Matrix6;
use support::spatial::{cross_block, embed, even_block, OddJoint, EVEN};

const TOL: f64 = 1e-12;

fn max_abs6(h: &Matrix6<f64>) -> f64 {
    h.amax()
}

/// Compares the embedded analysis with the planar one; returns the worst relative error.
fn compare(planar: &Grasp, s: &SpatialAnalysis, what: &str) -> f64 {
    let p = analyse(planar, &Options::default()).unwrap();
    let scale_h = p.stiffness.amax().max(max_abs6(&s.stiffness));
    let force_scale = planar.object.mass * planar.gravity.norm()
        + planar
            .fingers
            .iter()
            .map(|f| f.contact.force.norm())
            .sum::<f64>();
    let scale_g = p.wrench.amax() + force_scale;
    let mut worst: f64 = 0.0;
    let mut check = |got: f64, want: f64, scale: f64, name: &str| {
        let e = (got - want).abs() / scale;
        assert!(
            e <= TOL,
            "{what}: {name}: got {got:e}, want {want:e} (rel {e:e})"
        );
        worst = worst.max(e);
    };
    let he = even_block(&s.stiffness);
    for r in 0..3 {
        for c in 0..3 {
            check(
                he[(r, c)],
                p.stiffness[(r, c)],
                scale_h,
                &format!("H[{r},{c}]"),
            );
        }
        check(s.wrench[EVEN[r]], p.wrench[r], scale_g, &format!("G[{r}]"));
    }
    check(cross_block(&s.stiffness), 0.0, scale_h, "cross block of H");
    for (k, (sf, pf)) in s.fingers.iter().zip(&p.fingers).enumerate() {
        let hk = even_block(&sf.stiffness);
        for r in 0..3 {
            for c in 0..3 {
                check(
                    hk[(r, c)],
                    pf.stiffness[(r, c)],
                    scale_h,
                    &format!("H_{k}[{r},{c}]"),
                );
            }
            check(
                sf.wrench[EVEN[r]],
                pf.wrench[r],
                scale_g,
                &format!("G_{k}[{r}]"),
            );
        }
        check(
            cross_block(&sf.stiffness),
            0.0,
            scale_h,
            &format!("cross block of H_{k}"),
        );
        let odd = sf.joint_torques.len() - pf.joint_torques.len();
        for i in 0..odd {
            check(
                sf.joint_torques[i],
                0.0,
                scale_g,
                &format!("odd torque {k}.{i}"),
            );
        }
        for i in 0..pf.joint_torques.len() {
            check(
                sf.joint_torques[odd + i],
                pf.joint_torques[i],
                scale_g,
                &format!("τ_{k}[{i}]"),
            );
        }
    }
    worst
}

fn odd() -> OddJoint {
    OddJoint {
        axis: [1.0, 0.0, 0.0],
        stiffness: 1.0,
    }
}

#[test]
fn the_paper_examples_embed_exactly() {
    for example in 1..=6 {
        for mass in [0.0, 0.5] {
            let planar = yamada_example(example, mass).unwrap();
            for (kz, o) in [(None, Some(odd())), (Some(37.0), Some(odd())), (None, None)] {
                let g = embed(&planar, kz, o).unwrap();
                let s = spatial::analyse(&g, &Options::default())
                    .unwrap_or_else(|e| panic!("example {example}: {e}"));
                compare(
                    &planar,
                    &s,
                    &format!("example {example} m_o {mass} kz {kz:?} odd {}", o.is_some()),
                );
            }
        }
    }
}

#[test]
fn the_even_block_does_not_depend_on_odd_parameters() {
    let planar = yamada_example(1, 0.5).unwrap();
    let base = spatial::analyse(
        &embed(&planar, None, Some(odd())).unwrap(),
        &Options::default(),
    )
    .unwrap();
    for (kz, stiff) in [(Some(10.0), 1.0), (None, 7.0), (Some(250.0), 0.3)] {
        let o = OddJoint {
            axis: [0.6, 0.8, 0.0],
            stiffness: stiff,
        };
        let s =
            spatial::analyse(&embed(&planar, kz, Some(o)).unwrap(), &Options::default()).unwrap();
        let d = (even_block(&s.stiffness) - even_block(&base.stiffness)).amax();
        assert!(d <= TOL * base.stiffness.amax(), "{d:e}");
    }
}

#[test]
fn example_1_embedded_has_the_neutral_spin_about_the_contact_line() {
    let planar = yamada_example(1, 0.5).unwrap();
    let g = embed(&planar, None, None).unwrap();
    let s = spatial::analyse(&g, &Options::default()).unwrap();
    // Rolling planar fingers cannot follow z and the tilt θ_y; θ_x (the contact line is
    // the object's x axis in Example 1) stays feasible.
    assert_eq!(s.free_dimension, 4, "{:?}", s.blocked_directions);
    for b in &s.blocked_directions {
        for &e in &EVEN {
            assert!(b[e].abs() < 1e-12, "{b}");
        }
    }
    assert!(!s.stable());
    assert_eq!(s.neutral_directions.len(), 1);
    let n = &s.neutral_directions[0];
    assert!(n
        .name
        .as_deref()
        .unwrap()
        .starts_with("rotation about the line through the contacts of"));
    assert!(s.reasons.iter().any(|r| r.code() == "neutral_direction"));
    println!("{:?}", s.scaled_eigenvalues);
}
