//! The closed forms against the exact-energy verifier on 200 seeded random grasps
//! (2-4 fingers, mixed revolute/prismatic joints, full SPD stiffness, centres of mass
//! off the frames, gravity in any direction, convex/flat/concave surfaces, rolling and
//! sliding contacts, balancing forces with a grip of 1-50 N): every entry of
//! `verify::compare` (G, H, eigenvalues, G_k, H_k, τ_s, q_c, τ_g, J, the finger
//! conditions) within 1e-9 of its block's scale.

mod support {
    pub mod random;
    pub mod tally;
}

use graspstab_core::analysis::{analyse, Options};
use graspstab_core::model::{ContactModel, Fingertip, JointKind};
use graspstab_core::verify::{compare, VerifyOptions};
use support::random::{seeded, Spec};
use support::tally::Tally;

const CASES: u64 = 200;
/// The reference vectors' tolerance; the verifier itself is good to ~1e-12.
const TOL: f64 = 1e-9;

/// What the random grasps covered, so the generator cannot silently drift.
#[derive(Default, Debug)]
struct Coverage {
    fingers: [usize; 5],
    sliding: usize,
    rolling: usize,
    prismatic: usize,
    revolute: usize,
    convex_object: usize,
    flat_object: usize,
    concave_object: usize,
    flat_tip: usize,
    concave_tip: usize,
    com_offset: usize,
    strong_grip: usize,
}

#[test]
fn closed_forms_match_the_exact_energy_on_200_random_grasps() {
    let started = std::time::Instant::now();
    let mut cover = Coverage::default();
    let mut tally = Tally::default();
    for seed in 0..CASES {
        let grasp = seeded(seed, &Spec::default());
        cover.fingers[grasp.fingers.len()] += 1;
        for f in &grasp.fingers {
            match f.contact.model {
                ContactModel::Sliding => cover.sliding += 1,
                ContactModel::Rolling => cover.rolling += 1,
            }
            for j in &f.joints {
                match j.kind {
                    JointKind::Prismatic => cover.prismatic += 1,
                    JointKind::Revolute => cover.revolute += 1,
                }
            }
            let ko = f.contact.object_curvature;
            match ko {
                k if k > 0.0 => cover.convex_object += 1,
                k if k < 0.0 => cover.concave_object += 1,
                _ => cover.flat_object += 1,
            }
            if let Fingertip::Frame { curvature, .. } = f.tip {
                if curvature == 0.0 {
                    cover.flat_tip += 1;
                } else if curvature < 0.0 {
                    cover.concave_tip += 1;
                }
            }
            if f.contact.force.norm() > 30.0 {
                cover.strong_grip += 1;
            }
        }
        if grasp.object.com.norm() > 1e-3 {
            cover.com_offset += 1;
        }
        let closed = analyse(&grasp, &Options::default()).expect("well-posed by construction");
        let result = compare(&grasp, &closed, &VerifyOptions::default());
        tally.record(&format!("seed {seed}"), result, TOL);
    }
    eprintln!(
        "{CASES} random grasps in {:.2?}: worst relative difference {:.2e} ({})\ncoverage {cover:?}",
        started.elapsed(),
        tally.worst,
        tally.worst_entry
    );
    tally.assert_ok();
    // The generator must keep covering what the test promises.
    assert!(cover.fingers[2] > 10 && cover.fingers[3] > 10 && cover.fingers[4] > 10);
    assert!(cover.sliding > 30 && cover.rolling > 30);
    assert!(cover.prismatic > 20 && cover.revolute > 20);
    assert!(cover.convex_object > 20 && cover.flat_object > 20 && cover.concave_object > 20);
    assert!(cover.flat_tip > 10 && cover.concave_tip > 5);
    assert!(cover.com_offset > 100 && cover.strong_grip > 20);
}
