//! Hostile values through the spatial Rust API (issue #27: "no panic, no NaN, on any
//! input"): every numeric field of the shipped spatial grasps set to NaN, ±inf, ±1e300,
//! 0 or 1e-300 (and unit vectors and quaternions replaced by unchecked non-unit ones), then
//! analysed by `spatial::analyse`, a reused `SpatialEvaluator`, `why`, the report and the
//! exact-energy verifier. Each either returns an error or finite numbers; none panics; the
//! reused evaluator gives what a fresh analysis gives.

mod support {
    pub mod spatial;
}

use std::panic::{catch_unwind, AssertUnwindSafe};

use graspstab_core::analysis::Options;
use graspstab_core::spatial::model::{ObjectCurvature, SolidShape};
use graspstab_core::spatial::report::SpatialReport;
use graspstab_core::spatial::verify::{exact, VerifyOptions};
use graspstab_core::spatial::{analyse, why::why, SpatialAnalysis, SpatialEvaluator, SpatialGrasp};
use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};
use support::spatial::spatial_example_files;

const VALUES: [f64; 8] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e300,
    -1e300,
    0.0,
    1e-300,
    -2.5,
];

type Edit = (&'static str, fn(&mut SpatialGrasp, f64));

/// One edit per numeric field (finger 0, its joint 0), applied with each value.
fn edits() -> Vec<Edit> {
    vec![
        ("gravity.x", |g, v| g.gravity.x = v),
        ("length", |g, v| g.length = Some(v)),
        ("object.mass", |g, v| g.object.mass = v),
        ("object.com.y", |g, v| g.object.com.y = v),
        ("object.pose.x", |g, v| g.object.pose.translation.x = v),
        ("object.pose.quat.w", |g, v| {
            let q = g.object.pose.rotation.into_inner();
            g.object.pose.rotation =
                UnitQuaternion::new_unchecked(Quaternion::new(v, q.i, q.j, q.k));
        }),
        ("object.shape.size", |g, v| {
            g.object.shape = Some(match g.object.shape.take() {
                Some(SolidShape::Ellipsoid { mut semi_axes }) => {
                    semi_axes.y = v;
                    SolidShape::Ellipsoid { semi_axes }
                }
                Some(SolidShape::Cylinder { length, .. }) => {
                    SolidShape::Cylinder { radius: v, length }
                }
                _ => SolidShape::Sphere { radius: v },
            })
        }),
        ("finger.base.z", |g, v| g.fingers[0].base.translation.z = v),
        ("finger.base.quat.i", |g, v| {
            let q = g.fingers[0].base.rotation.into_inner();
            g.fingers[0].base.rotation =
                UnitQuaternion::new_unchecked(Quaternion::new(q.w, v, q.j, q.k));
        }),
        ("joint.offset.x", |g, v| {
            g.fingers[0].joints[0].offset.translation.x = v
        }),
        ("joint.axis.x", |g, v| {
            let a = g.fingers[0].joints[0].axis.into_inner();
            g.fingers[0].joints[0].axis = Unit::new_unchecked(Vector3::new(v, a.y, a.z));
        }),
        ("joint.position", |g, v| g.fingers[0].joints[0].position = v),
        ("joint.mass", |g, v| g.fingers[0].joints[0].mass = v),
        ("joint.com.z", |g, v| g.fingers[0].joints[0].com.z = v),
        ("joint.torque_limit", |g, v| {
            g.fingers[0].joints[0].torque_limit = Some(v)
        }),
        ("finger.stiffness[0][0]", |g, v| {
            g.fingers[0].stiffness[(0, 0)] = v
        }),
        ("finger.stiffness[0][last]", |g, v| {
            let n = g.fingers[0].stiffness.ncols() - 1;
            g.fingers[0].stiffness[(0, n)] = v;
        }),
        ("tip.center.y", |g, v| g.fingers[0].tip.center.y = v),
        ("tip.radius", |g, v| g.fingers[0].tip.radius = v),
        ("tip.contact_direction.x", |g, v| {
            let d = g.fingers[0].tip.contact_direction.into_inner();
            g.fingers[0].tip.contact_direction = Unit::new_unchecked(Vector3::new(v, d.y, d.z));
        }),
        ("contact.force.x", |g, v| g.fingers[0].contact.force.x = v),
        ("contact.force.z", |g, v| g.fingers[0].contact.force.z = v),
        ("contact.friction", |g, v| {
            g.fingers[0].contact.friction = Some(v)
        }),
        ("contact.object_curvature", |g, v| {
            g.fingers[0].contact.object_curvature =
                Some(match g.fingers[0].contact.object_curvature {
                    Some(ObjectCurvature::Principal { k2, direction, .. }) => {
                        ObjectCurvature::Principal {
                            k1: v,
                            k2,
                            direction,
                        }
                    }
                    _ => ObjectCurvature::Umbilic(v),
                })
        }),
    ]
}

fn examples() -> Vec<(String, SpatialGrasp)> {
    spatial_example_files()
        .into_iter()
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, graspstab_core::file::spatial::load(&p).unwrap().grasp)
        })
        .collect()
}

/// Every number the analysis hands out.
fn all_finite(a: &SpatialAnalysis) -> bool {
    let vectors = a
        .eigenvectors
        .iter()
        .chain(&a.scaled_eigenvectors)
        .flat_map(|v| v.iter());
    a.stiffness.iter().all(|v| v.is_finite())
        && a.wrench.iter().all(|v| v.is_finite())
        && a.eigenvalues
            .iter()
            .chain(&a.scaled_eigenvalues)
            .all(|v| v.is_finite())
        && vectors.clone().all(|v| v.is_finite())
        && a.length.is_finite()
}

/// What went wrong with one edited grasp, if anything.
fn check(g: &SpatialGrasp, evaluator: &mut SpatialEvaluator, verify: bool) -> Option<String> {
    let options = Options::default();
    let fresh = analyse(g, &options);
    let reused = evaluator.evaluate(g).cloned();
    match (&fresh, &reused) {
        (Ok(a), Ok(b)) => {
            if !all_finite(a) {
                return Some("analyse: Ok with a non-finite number".into());
            }
            let report = |x| serde_json::to_string(&SpatialReport::new(g, x)).unwrap();
            if report(a) != report(b) {
                return Some("the reused evaluator differs from analyse".into());
            }
        }
        (Err(_), Err(_)) => {}
        _ => return Some(format!("analyse {fresh:?} but the evaluator {reused:?}")),
    }
    if let Ok(w) = why(g, &options) {
        let parts = w.fingers.iter().flat_map(|f| {
            [
                f.joint_springs,
                f.link_gravity,
                f.contact_force_finger,
                f.contact_force_object,
                f.contact_curvature,
                f.rolling,
            ]
        });
        if !(w.margin.is_finite()
            && w.total().is_finite()
            && w.object_gravity.is_finite()
            && parts.clone().all(f64::is_finite))
        {
            return Some("why: Ok with a non-finite part".into());
        }
    }
    if let Ok((_, report)) = SpatialReport::analyse(g, &options) {
        let numbers = graspstab_core::report::non_finite(&report, "report").unwrap();
        if !numbers.is_empty() {
            return Some(format!("report: non-finite numbers at {:?}", numbers[0]));
        }
        // Nor in the words (a tolerance or a norm that overflowed, printed).
        let text = serde_json::to_string(&report).unwrap();
        let word = |at: usize, len: usize| {
            let letter = |c: Option<char>| c.is_some_and(|c| c.is_ascii_alphanumeric());
            !letter(text[..at].chars().next_back()) && !letter(text[at + len..].chars().next())
        };
        for bad in ["NaN", "inf", "null"] {
            if let Some((at, _)) = text.match_indices(bad).find(|&(at, _)| word(at, bad.len())) {
                let context = text.get(at.saturating_sub(80)..(at + 40).min(text.len()));
                return Some(format!("report says {bad}: ...{context:?}..."));
            }
        }
    }
    if verify {
        let opts = VerifyOptions {
            step_retries: 0,
            ..VerifyOptions::default()
        };
        if let Ok(e) = exact(g, &opts) {
            if !(e
                .stiffness
                .iter()
                .chain(e.wrench.iter())
                .all(|v| v.is_finite()))
            {
                return Some("exact: Ok with a non-finite number".into());
            }
        }
    }
    None
}

#[test]
fn hostile_values_give_errors_or_finite_numbers_never_a_panic() {
    let mut evaluator = SpatialEvaluator::new(Options::default());
    let mut failures = Vec::new();
    let mut cases = 0;
    let mut errors = 0;
    for (name, grasp) in examples() {
        // The verifier takes ~0.1 s a grasp: on the two smallest examples only.
        let verify = name.starts_with("sphere-pinch.") || name.starts_with("cylinder");
        for (field, edit) in edits() {
            for v in VALUES {
                let mut g = grasp.clone();
                edit(&mut g, v);
                cases += 1;
                if analyse(&g, &Options::default()).is_err() {
                    errors += 1;
                }
                let started = std::time::Instant::now();
                let outcome = catch_unwind(AssertUnwindSafe(|| check(&g, &mut evaluator, verify)));
                if std::env::var("HOSTILE_TRACE").is_ok() {
                    eprintln!(
                        "{name} {field} = {v:e}: {:.3} s",
                        started.elapsed().as_secs_f64()
                    );
                }
                match outcome {
                    Ok(None) => {}
                    Ok(Some(what)) => failures.push(format!("{name} {field} = {v:e}: {what}")),
                    Err(_) => failures.push(format!("{name} {field} = {v:e}: panicked")),
                }
            }
        }
    }
    eprintln!("{cases} edited grasps, {errors} refused by the analysis");
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
    // Most edits are refused (NaN, inf, a zero radius, ...), not all (a finite mass).
    assert!(errors > cases / 3 && errors < cases, "{errors} of {cases}");
}
