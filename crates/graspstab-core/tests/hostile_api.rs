//! Hostile grasps built directly through the Rust API (what a planner does, no file
//! parser in between): fingers and joints removed or added without resizing the stiffness
//! matrix, matrices of the wrong shape, duplicated fingers, non-finite or negative
//! values in every field kind. One `Evaluator` and one `Sensitivity` are reused across
//! all of them, so buffers sized for one shape meet the next. Nothing may panic; an `Ok`
//! analysis must be finite; the batch must give the same verdict as a single evaluation.

mod support {
    pub mod hostile;
    pub mod random;
}

use graspstab_core::analysis::sensitivity::{sensitivity_into, Sensitivity};
use graspstab_core::batch::{evaluate_batch, BatchInputs};
use graspstab_core::examples::yamada_example;
use graspstab_core::report::GraspReport;
use graspstab_core::verify::{compare, VerifyOptions};
use graspstab_core::{Evaluator, Grasp, Joint, JointKind, Options, Pose};
use nalgebra::DMatrix;
use support::hostile::{finite_report, Findings, Outcome};
use support::random::{campaign_cases, Rng};

/// The values put into single fields.
const HOSTILE: [f64; 10] = [
    0.0,
    -0.0,
    -1.0,
    1e-300,
    1e300,
    -1e300,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    123456789.0,
];

/// A uniform index below `n` (≥ 1).
fn below(rng: &mut Rng, n: usize) -> usize {
    rng.int(0, n - 1)
}

fn hostile(rng: &mut Rng) -> f64 {
    HOSTILE[below(rng, HOSTILE.len())]
}

/// One random structural or numeric change of `g`.
fn mutate(g: &mut Grasp, rng: &mut Rng) -> String {
    let nf = g.fingers.len();
    let k = if nf == 0 { 0 } else { below(rng, nf) };
    match below(rng, 14) {
        0 if nf > 0 => {
            g.fingers.remove(k);
            format!("finger {k} removed")
        }
        1 if nf > 0 && nf < 6 => {
            let copy = g.fingers[k].clone();
            g.fingers.push(copy);
            format!("finger {k} duplicated")
        }
        2 if nf > 0 && !g.fingers[k].joints.is_empty() => {
            let l = below(rng, g.fingers[k].joints.len());
            g.fingers[k].joints.remove(l);
            format!("finger {k} joint {l} removed (stiffness not resized)")
        }
        3 if nf > 0 && g.fingers[k].joints.len() < 7 => {
            let kind = if below(rng, 2) == 0 {
                JointKind::Revolute
            } else {
                JointKind::Prismatic
            };
            g.fingers[k].joints.push(Joint {
                kind,
                offset: Pose::new(0.01, 0.0, 0.0),
                position: 0.1,
                mass: 0.01,
                com: nalgebra::Vector2::new(0.005, 0.0),
                inertia: None,
                torque_limit: None,
                limits: None,
            });
            format!("finger {k}: a {kind:?} joint added (stiffness not resized)")
        }
        4 if nf > 0 => {
            let (r, c) = (below(rng, 5), below(rng, 5));
            g.fingers[k].stiffness = DMatrix::from_element(r, c, 1.0);
            format!("finger {k} stiffness {r}x{c}")
        }
        5 if nf > 0 => {
            let n = g.fingers[k].joints.len();
            g.fingers[k].stiffness = DMatrix::identity(n, n);
            format!("finger {k} stiffness resized to {n}x{n}")
        }
        6 if nf > 0 && !g.fingers[k].joints.is_empty() => {
            let l = below(rng, g.fingers[k].joints.len());
            let v = hostile(rng);
            match below(rng, 3) {
                0 => g.fingers[k].joints[l].position = v,
                1 => g.fingers[k].joints[l].mass = v,
                _ => g.fingers[k].joints[l].com.x = v,
            }
            format!("finger {k} joint {l} value {v}")
        }
        7 if nf > 0 => {
            let v = hostile(rng);
            match below(rng, 3) {
                0 => g.fingers[k].contact.force.x = v,
                1 => g.fingers[k].contact.force.y = v,
                _ => g.fingers[k].contact.object_curvature = v,
            }
            format!("finger {k} contact value {v}")
        }
        8 if nf > 0 => {
            let n = g.fingers[k].stiffness.len();
            if n > 0 {
                let i = below(rng, n);
                g.fingers[k].stiffness[i] = hostile(rng);
            }
            format!("finger {k} stiffness entry")
        }
        9 => {
            g.object.mass = hostile(rng);
            format!("object mass {}", g.object.mass)
        }
        10 => {
            g.gravity.x = hostile(rng);
            format!("gravity x {}", g.gravity.x)
        }
        11 if nf > 0 => {
            g.fingers[k].contact.model = match g.fingers[k].contact.model {
                graspstab_core::ContactModel::Rolling => graspstab_core::ContactModel::Sliding,
                graspstab_core::ContactModel::Sliding => graspstab_core::ContactModel::Rolling,
            };
            format!("finger {k} contact model switched")
        }
        12 if nf > 0 => {
            g.fingers[k].base = Pose::new(hostile(rng), 0.0, hostile(rng));
            format!("finger {k} base pose")
        }
        _ => {
            g.object.pose = Pose::new(0.0, hostile(rng), 0.0);
            "object pose".to_owned()
        }
    }
}

/// Everything a planner calls on one grasp, with reused state; `Err` for a finding.
fn exercise(
    g: &Grasp,
    evaluator: &mut Evaluator,
    sens: &mut Sensitivity,
    slow: bool,
) -> Result<Outcome, String> {
    let analysis = match evaluator.evaluate(g) {
        Ok(a) => a.clone(),
        Err(_) => return Ok("error"),
    };
    // The analysis, and the sensitivities when they exist, as the report shows them.
    let with_sensitivity = sensitivity_into(g, &analysis, sens).is_ok();
    finite_report(&GraspReport::new(
        g,
        &analysis,
        with_sensitivity.then_some(&*sens),
    ))?;
    // The batch of one sample (the template's own values) agrees with the evaluation.
    let mass = [g.object.mass];
    let inputs = BatchInputs {
        object_mass: Some(&mass),
        ..BatchInputs::default()
    };
    let batch = evaluate_batch(g, &inputs, &Options::default())
        .map_err(|e| format!("batch of a valid template failed: {e}"))?;
    if batch.len != 1 || batch.stable[0] != analysis.stable() {
        return Err(format!(
            "batch verdict {:?} differs from evaluate {}",
            batch.stable,
            analysis.stable()
        ));
    }
    if slow {
        let quick = VerifyOptions {
            levels: 2,
            ..VerifyOptions::default()
        };
        let _ = compare(g, &analysis, &quick);
    }
    Ok("analysed")
}

#[test]
fn hostile_grasps_through_the_api_never_panic_and_ok_results_are_finite() {
    let mut evaluator = Evaluator::new(Options::default());
    let mut sens = Sensitivity::default();
    let mut findings = Findings::default();
    // 400 chains by default, `GRASPSTAB_RANDOM_CASES` for a longer campaign.
    let chains = campaign_cases(400);
    for seed in 1..=chains {
        let mut rng = Rng::new(seed);
        let example = 1 + (seed % 6) as u8;
        let mut g = yamada_example(example, 0.1).unwrap();
        let mut history = Vec::new();
        // A chain of changes: each intermediate grasp is evaluated too, so the reused
        // buffers see every shape on the way.
        for step in 0..6 {
            history.push(mutate(&mut g, &mut rng));
            let slow = (seed + step) % 37 == 0;
            let what = format!("seed {seed}: {}", history.join(" > "));
            findings.run(&what, || exercise(&g, &mut evaluator, &mut sens, slow));
        }
    }
    let cases = 6 * chains as usize;
    findings.assert_none("API", cases, &[("analysed", cases / 24)]);
}

#[test]
fn finite_inputs_that_overflow_are_an_error_naming_the_largest_input() {
    use graspstab_core::file::{grasp_to_toml, parse_str, ForcesMode};
    use graspstab_core::GraspError;
    let mut g = yamada_example(1, 0.5).unwrap();
    g.object.pose = Pose::new(0.0, 1e300, 0.0);
    let e = Evaluator::new(Options::default()).evaluate(&g).unwrap_err();
    let GraspError::Overflow {
        quantity,
        largest_key,
        largest_value,
    } = &e
    else {
        panic!("{e}");
    };
    assert_eq!(
        (largest_key.as_str(), *largest_value),
        ("object.pose.y", 1e300)
    );
    assert!(!quantity.is_empty());
    assert!(e.to_string().contains("use other units"), "{e}");
    // From a file, the error stands at that key's line.
    let text = grasp_to_toml(&g, ForcesMode::Explicit);
    let file = parse_str(&text, "big.toml").unwrap();
    let fe = file.analyse(&Options::default()).unwrap_err();
    assert_eq!(fe.key, "object.pose.y");
    assert!(fe.line.is_some(), "{fe}");
    // The batch reports it per row, like any other error of a sample.
    let mass = [0.5];
    let inputs = BatchInputs {
        object_mass: Some(&mass),
        ..BatchInputs::default()
    };
    let batch = evaluate_batch(&g, &inputs, &Options::default()).unwrap();
    assert!(matches!(batch.errors[0], Some(GraspError::Overflow { .. })));
}
