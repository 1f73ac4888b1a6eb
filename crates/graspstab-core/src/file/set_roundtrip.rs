//! Property: every route that changes a value checks it as the reader does. For every
//! settable key of several files (every key of [`GraspFile::keys`] and its `_deg` and
//! `place.at` twins) and values drawn around, away from and across the current one:
//! whatever [`GraspFile::set`] accepts, [`GraspFile::to_toml`] writes a file that reads back
//! to the same analysis; whatever it refuses, the reader refuses too in a file holding that
//! value (written unchecked, then by `to_toml`).

use proptest::prelude::*;

use super::Target;
use crate::analysis::Options;
use crate::file::{parse_str, GraspFile};

fn example(name: &str) -> GraspFile {
    let path = format!("{}/../../{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    parse_str(&text, name).unwrap()
}

/// Balance and explicit forces, diagonal and full stiffness, 2-4 joints, sliding
/// contacts, frame tips, a shape with placed fingers and one with explicit fingers.
fn files() -> Vec<GraspFile> {
    let stadium = example("examples/yamada-example-1-stadium.toml");
    let on_shape = parse_str(&stadium.to_explicit_toml(), "explicit-on-shape.toml").unwrap();
    vec![
        example("examples/yamada-example-1.toml"),
        example("examples/three-finger-prismatic.toml"),
        example("examples/four-joint-redundant.toml"),
        example("examples/two-joint-fingers.toml"),
        example("examples/yamada-example-1-sliding.toml"),
        example("tests/vectors/yamada-sliding/public_sliding_06_4-2-3_srr.toml"),
        stadium,
        on_shape,
    ]
}

/// Every key `set` takes on `file`: [`GraspFile::keys`] and the twins it does not list.
fn settable_keys(file: &GraspFile) -> Vec<String> {
    let mut keys = Vec::new();
    for key in file.keys() {
        let twins: Vec<String> = if let Some(head) = key.strip_suffix(".at.s") {
            vec![format!("{head}.at.angle"), format!("{head}.at.angle_deg")]
        } else if let Some(head) = key.strip_suffix(".at.angle") {
            vec![format!("{head}.at.angle_deg"), format!("{head}.at.s")]
        } else if key.ends_with(".position") || key.ends_with("angle") {
            vec![format!("{key}_deg")]
        } else {
            Vec::new()
        };
        keys.push(key);
        // A prismatic joint's position has no `_deg` twin: `set` refuses the key itself.
        keys.extend(twins.into_iter().filter(|k| file.settable(k).is_ok()));
    }
    keys
}

/// How a case moves each key's value.
#[derive(Clone, Copy, Debug)]
enum Change {
    Scale(f64),
    Shift(f64),
    To(f64),
    Negate,
}

impl Change {
    fn apply(self, current: f64) -> f64 {
        match self {
            Change::Scale(f) => current * f,
            Change::Shift(d) => current + d * current.abs().max(1e-3),
            Change::To(v) => v,
            Change::Negate => -current,
        }
    }
}

fn change() -> impl Strategy<Value = Change> {
    prop_oneof![
        (-2.0..2.0f64).prop_map(Change::Scale),
        (-0.5..0.5f64).prop_map(Change::Shift),
        prop_oneof![
            Just(0.0),
            Just(-0.0),
            Just(1.0),
            Just(-1.0),
            Just(0.999_999),
            -10.0..10.0f64
        ]
        .prop_map(Change::To),
        Just(Change::Negate),
    ]
}

/// The analysis of a file as comparable text: the analysis, or the reason of its error
/// (positions differ between the files).
fn analysis(file: &GraspFile) -> String {
    match file.analyse(&Options::default()) {
        Ok(a) => format!("{a:?}"),
        Err(e) => e.reason,
    }
}

fn check_key(file: &GraspFile, key: &str, value: f64) -> Result<(), TestCaseError> {
    let mut set = file.clone();
    match set.set(key, value) {
        Ok(_) => {
            let text = set.to_toml();
            let again = parse_str(&text, "copy.toml").map_err(|e| {
                TestCaseError::fail(format!(
                    "{}: set {key} = {value} was accepted but its file is refused: {e}",
                    file.origin
                ))
            })?;
            prop_assert_eq!(
                analysis(&set),
                analysis(&again),
                "{}: {} = {}",
                &file.origin,
                key,
                value
            );
        }
        Err(refused) => {
            prop_assert_eq!(&refused.key, key);
            // The same value written without any check, then read.
            let mut raw = file.clone();
            let targets: Vec<Target> = raw.targets(key).unwrap();
            if raw.placement_output(targets[0]).is_some() {
                return Ok(());
            }
            for t in targets {
                raw.write(t, value).unwrap();
            }
            let text = raw.to_toml();
            prop_assert!(
                parse_str(&text, "raw.toml").is_err(),
                "{}: set {} = {} was refused ({}) but a file with it reads",
                &file.origin,
                key,
                value,
                refused
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    #[test]
    fn what_set_accepts_round_trips_and_what_it_refuses_the_reader_refuses(
        changes in proptest::collection::vec(change(), 8)
    ) {
        for file in files() {
            for (i, key) in settable_keys(&file).iter().enumerate() {
                let current = file.get(key).unwrap()[0];
                let value = changes[i % changes.len()].apply(current);
                check_key(&file, key, value)?;
            }
        }
    }
}

#[test]
fn a_negative_grip_or_stiffness_or_s_is_refused_by_set_as_by_the_reader() {
    let mut file = example("examples/yamada-example-1.toml");
    let e = file.set("forces.grip", -5.0).unwrap_err();
    assert_eq!(e.key, "forces.grip");
    assert_eq!(e.reason, "the grip must be >= 0 N (got -5)");
    let text = std::fs::read_to_string(format!(
        "{}/../../examples/yamada-example-1.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
    .replacen("grip = 10.0", "grip = -5.0", 1);
    assert_eq!(parse_str(&text, "e1.toml").unwrap_err().reason, e.reason);
    let e = file.set("finger[1].joint[2].stiffness", 0.0).unwrap_err();
    assert_eq!(e.reason, "a joint stiffness must be > 0 (got 0)");
    let mut stadium = example("examples/yamada-example-1-stadium.toml");
    let e = stadium.set("finger[1].place.at.s", 1.0).unwrap_err();
    assert!(e.reason.contains("must be in [0, 1)"), "{}", e.reason);
}
