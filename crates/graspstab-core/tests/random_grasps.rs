//! The closed forms against the exact-energy verifier on 200 seeded random grasps
//! (2-4 fingers, mixed revolute/prismatic joints, full SPD stiffness, centres of mass
//! off the frames, gravity in any direction, convex/flat/concave surfaces, rolling and
//! sliding contacts, balancing forces with a grip of 1-50 N): every entry of
//! `verify::compare` (G, H, eigenvalues, G_k, H_k, τ_s, q_c, τ_g, J, the finger
//! conditions) within 1e-9 of its block's scale. `GRASPSTAB_RANDOM_CASES=N` runs seeds
//! 0..N instead (a longer campaign; run it with `--release`). Its generator redraws until
//! a grasp balances, which rarely keeps a sliding contact (7 % of fingers); a second
//! campaign of 3-4 fingers, all sliding except two rolling ones that carry the weight,
//! reaches sliding in about a third of its fingers.

mod support {
    pub mod random;
    pub mod tally;
}

use graspstab_core::analysis::{analyse, Options};
use graspstab_core::model::{ContactModel, Fingertip, JointKind};
use graspstab_core::verify::{compare, VerifyOptions};
use support::random::{campaign_cases, seeded, seeded_counting, Spec};
use support::tally::Tally;

/// Seeds 0..CASES unless `GRASPSTAB_RANDOM_CASES` says otherwise.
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
    let cases = campaign_cases(CASES);
    let mut draws = 0;
    for seed in 0..cases {
        let (grasp, drawn) = seeded_counting(seed, &Spec::default());
        draws += drawn;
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
        "{cases} random grasps ({draws} draws) in {:.2?}: worst relative difference {:.2e} ({})\ncoverage {cover:?}",
        started.elapsed(),
        tally.worst.value,
        tally.worst.name
    );
    tally.assert_ok();
    // The generator must keep covering what the test promises (counts for 200 seeds,
    // scaled for more; a shorter run is too small to judge).
    if cases < CASES {
        return;
    }
    let at_least = |n: usize| n * cases as usize / CASES as usize;
    // Seeds 0..200 take 1 425 draws: the generator keeps one in 7, mostly discarding
    // grasps whose sliding contacts cannot balance. Only 36 of 520 fingers slide here;
    // `closed_forms_match_the_exact_energy_where_contacts_slide` is the sliding campaign.
    assert!(draws <= at_least(1_600), "{draws} draws for {cases} grasps");
    assert!(cover.fingers[2..].iter().all(|&c| c > at_least(10)));
    assert!(cover.sliding >= at_least(33) && cover.rolling > at_least(30));
    assert!(cover.prismatic > at_least(20) && cover.revolute > at_least(20));
    assert!(cover.convex_object > at_least(20) && cover.flat_object > at_least(20));
    assert!(cover.concave_object > at_least(20) && cover.flat_tip > at_least(10));
    assert!(cover.concave_tip > at_least(5) && cover.com_offset > at_least(100));
    assert!(cover.strong_grip > at_least(20));
}

/// Seed 259 (four fingers): the stationary point of its fourth finger ceases to exist
/// (folds away) 8.6 µm of object motion along x and 4.4 µm along x + y from the initial
/// point, so the verifier's first steps (0.3 mm, then 74, 18 and 4.6 µm) all fail; a
/// fourth and fifth retry reach steps inside the fold and verify the closed forms.
#[test]
fn a_finger_that_folds_away_within_micrometres_still_verifies() {
    let grasp = seeded(259, &Spec::default());
    let closed = analyse(&grasp, &Options::default()).unwrap();
    let options = VerifyOptions::default();
    let exact = graspstab_core::verify::exact_derivatives(&grasp, &options).unwrap();
    assert!(
        exact.first_rotation_step < 1e-4,
        "{}",
        exact.first_rotation_step
    );
    let comparison = compare(&grasp, &closed, &options).unwrap();
    assert!(
        comparison.agrees(TOL),
        "{}",
        comparison.largest_relative_diff_entry
    );
    // With the earlier three retries it could not be verified.
    let three = VerifyOptions {
        step_retries: 3,
        ..options
    };
    assert!(matches!(
        graspstab_core::verify::exact_derivatives(&grasp, &three),
        Err(graspstab_core::GraspError::NoConvergence { .. })
    ));
}

/// A sliding finger whose U_αα has eigenvalues 4.8e9 and 331 (large curvatures; found by
/// the rolling − sliding property test at 3 000 cases): H_k through U_αα⁻¹ lost digits
/// to 4.6e-5 of its largest entry (the rounding of det U_αα, scaled up by the large
/// terms that cancel in U_εε − U_εα U_αα⁻¹ U_αε); through U_αα's eigenvectors it
/// matches the exact energy to 4.7e-10.
#[test]
fn a_sliding_finger_with_an_ill_conditioned_contact_block_matches_the_exact_energy() {
    let spec = Spec {
        sliding: 1.0,
        gravity: false,
        ..Spec::default()
    };
    let mut rng = support::random::Rng::new(9269929812323594687);
    let mut grasp = support::random::raw_grasp(&mut rng, &spec);
    for f in &mut grasp.fingers {
        f.contact.force = nalgebra::Vector2::new(-rng.range(1.0, 50.0), 0.0);
    }
    let closed = analyse(&grasp, &Options::default()).unwrap();
    let u = closed.fingers[2].energy.alpha_alpha.symmetric_eigenvalues();
    let cond = u.amax() / u.amin();
    assert!(cond > 1e7, "cond U_αα = {cond:.3e}");
    let exact =
        graspstab_core::verify::exact_derivatives(&grasp, &VerifyOptions::default()).unwrap();
    for (k, (c, e)) in closed.fingers.iter().zip(&exact.fingers).enumerate() {
        let scale = e.stiffness.amax();
        let diff = (c.stiffness - e.stiffness).amax() / scale;
        assert!(
            diff < 1e-9,
            "finger {k}: H_k differs by {diff:.2e} of its largest entry"
        );
    }
}

/// Sliding where it is hard: 3-4 fingers under gravity in any direction, every contact
/// sliding except two rolling ones (which carry the weight and the tangential load a
/// sliding contact cannot), each checked entry by entry against the exact energy as in
/// the main campaign. Seeds 1000..1100 unless `GRASPSTAB_RANDOM_CASES` says otherwise
/// (`SLIDING_CASES / CASES` of it).
#[test]
fn closed_forms_match_the_exact_energy_where_contacts_slide() {
    let started = std::time::Instant::now();
    let spec = Spec {
        fingers: (3, 4),
        sliding: 1.0,
        rolling_at_least: 2,
        ..Spec::default()
    };
    let cases = campaign_cases(CASES) * SLIDING_CASES / CASES;
    let (mut draws, mut sliding, mut fingers) = (0, 0, 0);
    let mut tally = Tally::default();
    for seed in 1000..1000 + cases {
        let (grasp, drawn) = seeded_counting(seed, &spec);
        draws += drawn;
        let s = grasp
            .fingers
            .iter()
            .filter(|f| f.contact.model == ContactModel::Sliding)
            .count();
        sliding += s;
        fingers += grasp.fingers.len();
        let closed = analyse(&grasp, &Options::default()).expect("well-posed by construction");
        let result = compare(&grasp, &closed, &VerifyOptions::default());
        tally.record(&format!("seed {seed}"), result, TOL);
    }
    eprintln!(
        "{cases} sliding-heavy grasps ({draws} draws) in {:.2?}: {sliding} of {fingers} \
         fingers sliding; worst relative difference {:.2e} ({})",
        started.elapsed(),
        tally.worst.value,
        tally.worst.name
    );
    tally.assert_ok();
    if cases < SLIDING_CASES {
        return;
    }
    let scaled = |n: usize| n * cases as usize / SLIDING_CASES as usize;
    // Seeds 1000..1100: 113 of 313 fingers slide; 1 853 draws (the generator keeps one
    // in 18.5: most draws put a sliding contact where it cannot balance).
    assert!(sliding >= scaled(105), "{sliding} sliding fingers");
    assert!(draws <= scaled(2_050), "{draws} draws");
}

/// Grasps of the sliding campaign (seeds 1000..1100).
const SLIDING_CASES: u64 = 100;
