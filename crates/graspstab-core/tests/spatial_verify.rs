//! The exact-energy verifier of the spatial analysis (issue #27, `spatial::verify`): it
//! agrees with the analysis on seeded random spatial grasps and on the spatial examples,
//! and it sees the rolling term sym(Σλ∂A) of (1.7): the analysis without it fails.
//!
//! `GRASPSTAB_RANDOM_CASES=N` runs N random grasps (default 12).
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod support {
    pub mod random;
    pub mod spatial;
}

use std::path::PathBuf;

use graspstab_core::analysis::Options;
use graspstab_core::examples::yamada_example;
use graspstab_core::spatial::forces::balance;
use graspstab_core::spatial::model::*;
use graspstab_core::spatial::verify::{comparison_of, exact, verify, ExactSpatial, VerifyOptions};
use graspstab_core::spatial::{analyse, SpatialEvaluator, SpatialGrasp};
use graspstab_core::{ContactModel, JointKind};
use nalgebra::{DMatrix, Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use support::random::Rng;
use support::spatial::{ellipsoid_grasp, embed, rotation_from, spatial_example_files, OddJoint};

fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn cases(default: usize) -> usize {
    std::env::var("GRASPSTAB_RANDOM_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn unit_vector(rng: &mut Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        let n = v.norm();
        if n > 0.2 && n < 1.0 {
            return v / n;
        }
    }
}

fn random_rotation(rng: &mut Rng) -> UnitQuaternion<f64> {
    UnitQuaternion::from_rotation_matrix(&rotation_from([rng.unit(), rng.unit(), rng.unit()]))
}

/// What a random grasp was drawn with (for the coverage counts).
#[derive(Default, Debug)]
struct Drawn {
    shapes: [usize; 3],
    rolling: usize,
    sliding: usize,
    joints: [usize; 6],
    prismatic: usize,
}

/// A random spatial grasp: a sphere, ellipsoid or cylinder of random pose and centre of
/// mass under gravity in a random direction, 2-4 fingers of 1-5 revolute or prismatic
/// joints with random axes, offsets, link masses and a full SPD stiffness (rolling fingers
/// 3-5 joints: fewer cannot follow a general object motion), sphere tips of radius 0-1 cm,
/// each finger built back from its contact point on the surface; forces from
/// `spatial::forces::balance` with a grip of 2-20 N. `None` when the draw is not a
/// well-posed grasp (balance or analysis refuse it).
fn random_grasp(seed: u64, drawn: &mut Drawn) -> Option<SpatialGrasp> {
    let mut rng = Rng::new(seed);
    let kind = rng.int(0, 2);
    let size = rng.range(0.015, 0.04);
    let shape = match kind {
        0 => SolidShape::Sphere { radius: size },
        1 => SolidShape::Ellipsoid {
            semi_axes: Vector3::new(size, rng.range(0.5, 1.0) * size, rng.range(0.4, 1.0) * size),
        },
        _ => SolidShape::Cylinder {
            radius: size,
            length: None,
        },
    };
    let w = match &shape {
        SolidShape::Sphere { radius } => Vector3::repeat(1.0 / (radius * radius)),
        SolidShape::Ellipsoid { semi_axes } => semi_axes.map(|a| 1.0 / (a * a)),
        SolidShape::Cylinder { radius, .. } => Vector3::new(1.0, 1.0, 0.0) / (radius * radius),
    };
    let pose = Isometry3::from_parts(
        Translation3::new(
            rng.range(-0.05, 0.05),
            rng.range(-0.05, 0.05),
            rng.range(0.0, 0.1),
        ),
        random_rotation(&mut rng),
    );
    let mut object = SpatialObject::new(rng.range(0.02, 0.3), pose).with_shape(shape.clone());
    object.com = unit_vector(&mut rng) * rng.range(0.0, 0.3 * size);
    let gravity = if rng.chance(0.1) {
        Vector3::zeros()
    } else {
        unit_vector(&mut rng) * 9.81
    };
    let count = rng.int(2, 4);
    let mut fingers = Vec::new();
    let mut local = Drawn::default();
    local.shapes[kind] += 1;
    for k in 0..count {
        // The contact: spread around the object, on its surface.
        let mut u = unit_vector(&mut rng);
        if kind == 2 {
            u.z *= 0.3;
        }
        let p = match kind {
            2 => {
                let r = Vector3::new(u.x, u.y, 0.0);
                r / r.norm() * size + Vector3::new(0.0, 0.0, u.z * size)
            }
            _ => u / u.dot(&w.component_mul(&u)).sqrt(),
        };
        let n = w.component_mul(&p).normalize();
        let rolling = rng.chance(0.55);
        let joints_n = if rolling {
            rng.int(3, 5)
        } else {
            rng.int(1, 5)
        };
        let radius = if rng.chance(0.1) {
            0.0
        } else {
            rng.range(0.002, 0.01)
        };
        let mut joints = Vec::new();
        for i in 0..joints_n {
            let prismatic = rng.chance(0.2);
            let kind = if prismatic {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            };
            let offset = if i == 0 {
                Isometry3::identity()
            } else {
                Isometry3::from_parts(
                    Translation3::from(unit_vector(&mut rng) * rng.range(0.02, 0.04)),
                    UnitQuaternion::from_euler_angles(
                        rng.range(-0.6, 0.6),
                        rng.range(-0.6, 0.6),
                        rng.range(-0.6, 0.6),
                    ),
                )
            };
            let mut j = SpatialJoint::new(
                kind,
                offset,
                Unit::new_normalize(unit_vector(&mut rng)),
                rng.range(-0.5, 0.5) * if prismatic { 0.02 } else { 1.0 },
            );
            if rng.chance(0.5) {
                j.mass = rng.range(0.005, 0.03);
                j.com = unit_vector(&mut rng) * rng.range(0.0, 0.02);
            }
            local.prismatic += usize::from(prismatic);
            joints.push(j);
        }
        // A random SPD stiffness D^½ C D^½ (revolute ~1 N·m/rad, prismatic ~500 N/m).
        let d: Vec<f64> = joints
            .iter()
            .map(|j| match j.kind {
                JointKind::Revolute => rng.range(0.3, 3.0),
                JointKind::Prismatic => rng.range(200.0, 2000.0),
            })
            .collect();
        let a = DMatrix::from_fn(joints_n, joints_n, |_, _| rng.range(-0.5, 0.5));
        let c = &a * a.transpose() + DMatrix::identity(joints_n, joints_n);
        let cd = c.diagonal();
        let stiffness = DMatrix::from_fn(joints_n, joints_n, |r, s| {
            c[(r, s)] / (cd[r] * cd[s]).sqrt() * (d[r] * d[s]).sqrt()
        });
        // The tip centre in the last link frame, then the base so that the chain ends at
        // the contact's tip centre.
        let tip_local = Vector3::new(rng.range(0.01, 0.03), rng.range(-0.01, 0.01), 0.0);
        let model = if rolling {
            ContactModel::Rolling
        } else {
            ContactModel::Sliding
        };
        let proto = SpatialFinger::new(
            format!("f{}", k + 1),
            Isometry3::identity(),
            joints,
            SphereTip::new(tip_local, radius, Vector3::x_axis()),
            SpatialContact::new(model, [-1.0, 0.0, 0.0]),
        );
        let last = proto.last_link_frame();
        let centre_world = (pose * Point3::from(p + n * radius)).coords;
        let base_rotation = random_rotation(&mut rng);
        let chain_tip = last * Point3::from(tip_local);
        let base = Isometry3::from_parts(
            Translation3::from(centre_world - base_rotation * chain_tip.coords),
            base_rotation,
        );
        let mut finger = proto;
        finger.base = base;
        finger.stiffness = stiffness;
        let last_world = finger.last_link_frame();
        let dir_world = -(pose.rotation * n);
        finger.tip.contact_direction =
            Unit::new_normalize(last_world.rotation.inverse() * dir_world);
        if rolling {
            local.rolling += 1;
        } else {
            local.sliding += 1;
        }
        local.joints[joints_n] += 1;
        fingers.push(finger);
    }
    let mut grasp = SpatialGrasp::new([gravity.x, gravity.y, gravity.z], object, fingers);
    grasp.name = format!("spatial-random-{seed}");
    balance(&mut grasp, rng.range(2.0, 20.0)).ok()?;
    let a = analyse(&grasp, &Options::default()).ok()?;
    if !a.equilibrium {
        return None;
    }
    for (i, v) in local.shapes.iter().enumerate() {
        drawn.shapes[i] += v;
    }
    drawn.rolling += local.rolling;
    drawn.sliding += local.sliding;
    drawn.prismatic += local.prismatic;
    for (i, v) in local.joints.iter().enumerate() {
        drawn.joints[i] += v;
    }
    Some(grasp)
}

/// max |Fᵀ D (H_a − H_v) D F| / max |Fᵀ D H_v D F|: the total stiffness alone.
fn total_stiffness_difference(
    a: &graspstab_core::spatial::SpatialAnalysis,
    e: &ExactSpatial,
) -> f64 {
    let mut shifted = e.clone();
    shifted.stiffness = a.stiffness;
    (shifted.scaled_stiffness() - e.scaled_stiffness()).amax() / e.scaled_stiffness().amax()
}

#[test]
fn random_spatial_grasps_verify() {
    let n = cases(12);
    let options = VerifyOptions::default();
    let mut drawn = Drawn::default();
    let (mut verified, mut draws, mut seed) = (0, 0, 0u64);
    let mut refused = Vec::new();
    let mut worst: (f64, String) = (0.0, String::new());
    let mut without_min = f64::INFINITY;
    while verified + refused.len() < n {
        draws += 1;
        seed += 1;
        assert!(
            draws < 50 * n + 100,
            "the generator keeps failing: {draws} draws"
        );
        let Some(g) = random_grasp(seed, &mut drawn) else {
            continue;
        };
        match verify(&g, &options) {
            Ok(v) => {
                let c = &v.comparison;
                assert!(
                    v.agrees,
                    "seed {seed}: {} differs by {:e}\n{c}",
                    c.largest_relative_diff_entry, c.largest_relative_diff
                );
                if !(c.largest_relative_diff <= worst.0) {
                    worst = (
                        c.largest_relative_diff,
                        format!("seed {seed}, {}", c.largest_relative_diff_entry),
                    );
                }
                if g.fingers
                    .iter()
                    .any(|f| f.contact.model == ContactModel::Rolling)
                {
                    let mut ev = SpatialEvaluator::new(Options::default());
                    ev.rolling_term = false;
                    let off = ev.evaluate(&g).unwrap();
                    without_min = without_min.min(total_stiffness_difference(off, &v.exact));
                }
                verified += 1;
            }
            Err(e) => {
                // The verifier may refuse a grasp (a finger near a kinematic singularity
                // along a ray), with a message; it never returns a wrong number.
                let text = e.to_string();
                assert!(text.contains("spatial verifier"), "seed {seed}: {text}");
                refused.push((seed, text));
            }
        }
    }
    eprintln!(
        "{verified} verified, {} refused, {draws} draws; worst {:.2e} ({}); rolling term \
         worth at least {without_min:.2e} of max|DHD|; drawn {drawn:?}",
        refused.len(),
        worst.0,
        worst.1
    );
    for (seed, why) in &refused {
        eprintln!("refused seed {seed}: {why}");
    }
    assert!(refused.len() * 8 <= n, "too many refusals: {refused:?}");
    assert!(worst.0 <= 1e-5);
    // Coverage of the draws that were kept.
    assert!(drawn.shapes.iter().all(|&c| c > 0), "{drawn:?}");
    assert!(
        drawn.rolling >= n / 2 && drawn.sliding >= n / 2,
        "{drawn:?}"
    );
    assert!(drawn.joints[1..].iter().all(|&c| c > 0), "{drawn:?}");
    assert!(drawn.prismatic > 0, "{drawn:?}");
}

#[test]
fn the_spatial_examples_verify() {
    let files = spatial_example_files();
    assert_eq!(files.len(), 5, "{files:?}");
    for path in files {
        let file = graspstab_core::file::spatial::load(&path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let v = verify(&file.grasp, &VerifyOptions::default());
        let v = v.unwrap_or_else(|e| panic!("{name}: {e}"));
        eprintln!(
            "{name}: {:.2e} at {} (estimate {:.1e})",
            v.comparison.largest_relative_diff,
            v.comparison.largest_relative_diff_entry,
            v.exact.stiffness_error_estimate
        );
        assert!(v.agrees, "{name}: {}", v.comparison);
        assert!(v.comparison.largest_relative_diff < 1e-7, "{name}");
    }
}

fn example1_with_odd_joints() -> SpatialGrasp {
    let odd = OddJoint {
        axis: [1.0, 0.0, 0.0],
        stiffness: 1.0,
    };
    embed(&yamada_example(1, 0.5).unwrap(), None, Some(odd)).unwrap()
}

/// The verifier agrees with the analysis, and the analysis without the rolling term
/// disagrees with both, by `without` of max|DHD| (the total stiffness alone).
fn rolling_term_case(g: &SpatialGrasp) -> (f64, f64) {
    let v = verify(g, &VerifyOptions::default()).unwrap();
    assert!(v.agrees, "{}", v.comparison);
    let mut ev = SpatialEvaluator::new(Options::default());
    ev.rolling_term = false;
    let off = ev.evaluate(g).unwrap().clone();
    let c = comparison_of(g, &off, &v.exact).unwrap();
    assert!(
        !c.agrees(VerifyOptions::default().tolerance),
        "without the rolling term: {}",
        c.largest_relative_diff
    );
    (
        v.comparison.largest_relative_diff,
        total_stiffness_difference(&off, &v.exact),
    )
}

#[test]
fn without_the_rolling_term_the_analysis_fails_the_comparison() {
    // Example 1 embedded, as `graspstab embed` writes it (planar fingers: z and θ_y
    // blocked) and with an odd joint per finger (nothing blocked): the term moves H_xx
    // from 434.5 to 365.5 N/m; the verifier finds 365.5 in both.
    let plain = embed(&yamada_example(1, 0.5).unwrap(), None, None).unwrap();
    for (name, g) in [
        ("", plain),
        (" with odd joints", example1_with_odd_joints()),
    ] {
        let e = exact(&g, &VerifyOptions::default()).unwrap();
        assert!(
            (e.stiffness[(0, 0)] - 365.52247).abs() < 1e-3,
            "{name}: {}",
            e.stiffness[(0, 0)]
        );
        let (with, without) = rolling_term_case(&g);
        eprintln!(
            "Example 1 embedded{name}: with {with:.2e}, without the rolling term {without:.2e}"
        );
        assert!(with < 1e-8 && without > 1e-2, "{with} {without}");
    }
    // A three-finger grasp of an ellipsoid by rolling fingers with skewed axes.
    let (with, without) = rolling_term_case(&ellipsoid_grasp(ContactModel::Rolling));
    eprintln!("ellipsoid, three fingers: with {with:.2e}, without {without:.2e}");
    assert!(with < 1e-8 && without > 1e-3, "{with} {without}");
}

#[test]
fn a_near_singular_finger_is_refused_not_answered() {
    // The sliding variant of the ellipsoid grasp: finger 1 can hardly move its tip along
    // the contact normal (its base lies on the normal line), so its stationary point runs
    // away within micrometres of object motion.
    let e = exact(
        &ellipsoid_grasp(ContactModel::Sliding),
        &VerifyOptions::default(),
    )
    .unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("finger 'f1'") && text.contains("did not converge"),
        "{text}"
    );
}

#[test]
fn planar_fingers_in_space_verify_along_bent_rays() {
    // Example 1 embedded: planar rolling fingers block z and θ_y, and their free in-plane
    // rolling combined with the spin θ_x about the contact line leaves the rolling
    // constraints at second order, so the verifier bends those rays within the blocked
    // directions. With gravity tilted out of the plane, the fingers carry the weight's z
    // part by tangential forces across the plane (G_k ≠ 0 along the bend), which the
    // energy samples must be corrected for.
    let path = repo_root().join("examples/spatial/yamada-example-1.toml");
    let plane = graspstab_core::file::spatial::load(&path).unwrap().grasp;
    let mut tilted = plane.clone();
    tilted.gravity = Vector3::new(0.0, -9.8, -3.0);
    balance(&mut tilted, 10.0).unwrap();
    let fz = tilted.fingers[0].contact.force.z;
    assert!(fz.abs() > 0.5, "{:?}", tilted.fingers[0].contact.force);
    eprintln!("tilted gravity: f_z = {fz:.4} N per finger");
    for (name, g) in [("in plane", &plane), ("tilted gravity", &tilted)] {
        let v = verify(g, &VerifyOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        eprintln!(
            "{name}: {:.2e} at {} (estimate {:.1e}), feasible {} of 6",
            v.comparison.largest_relative_diff,
            v.comparison.largest_relative_diff_entry,
            v.exact.stiffness_error_estimate,
            v.exact.feasible_basis.ncols()
        );
        assert_eq!(v.exact.feasible_basis.ncols(), 4, "{name}");
        assert!(v.agrees, "{name}: {}", v.comparison);
        assert!(v.comparison.largest_relative_diff < 1e-7, "{name}");
    }
}
