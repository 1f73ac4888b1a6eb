//! Loads the reference cases of `shared/vectors/{yamada,yamada-sliding}/*.json` into
//! [`Grasp`]s.
//!
//! Shared by the core crate's tests (`mod support { pub mod vectors; }`) and the root
//! package's tests (`#[path = "../crates/graspstab-core/tests/support/vectors.rs"] mod vectors;`).
//! It reads the JSON `input` (the same data as the grasp file, forces explicit) with
//! `serde_json` only, independent of the core's TOML parser.
#![allow(dead_code)]

use std::path::PathBuf;

use graspstab_core::model::{
    Contact, ContactModel, Finger, Fingertip, Grasp, Joint, JointKind, Object,
};
use graspstab_core::se2::Pose;
use nalgebra::{DMatrix, Vector2};
use serde_json::Value;

/// The reference vectors folder (see [`super::locate`]).
pub fn vectors_dir() -> PathBuf {
    super::locate::vectors_root()
}

/// The folders of Yamada-model cases under the vectors root: the paper's examples and
/// their variants (`yamada/`), and sliding mixed with rolling (`yamada-sliding/`).
pub const CASE_FOLDERS: [&str; 2] = ["yamada", "yamada-sliding"];

/// Names (without extension) of every `*.json` case of [`CASE_FOLDERS`], sorted.
pub fn case_names() -> Vec<String> {
    let mut names: Vec<String> = CASE_FOLDERS
        .iter()
        .flat_map(|sub| folder_case_names(sub))
        .collect();
    names.sort();
    names
}

/// Names (without extension) of the `*.json` cases of one folder of the vectors root.
pub fn folder_case_names(sub: &str) -> Vec<String> {
    let dir = vectors_dir().join(sub);
    std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            name.strip_suffix(".json").map(str::to_string)
        })
        .collect()
}

/// The file `NAME.EXT` of case `name`, in whichever of [`CASE_FOLDERS`] holds it.
pub fn case_file(name: &str, ext: &str) -> PathBuf {
    let root = vectors_dir();
    CASE_FOLDERS
        .iter()
        .map(|sub| root.join(sub).join(format!("{name}.{ext}")))
        .find(|p| p.is_file())
        .unwrap_or_else(|| {
            panic!(
                "case {name}.{ext} is in none of {CASE_FOLDERS:?} of {}",
                root.display()
            )
        })
}

/// The grasp of case `name` and the whole JSON document (`input`, `output`, ...).
pub fn load_case(name: &str) -> (Grasp, Value) {
    let path = case_file(name, "json");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let json: Value = serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("{}: invalid JSON: {e}", path.display()));
    let grasp = grasp_from_input(&json["input"], name);
    (grasp, json)
}

fn num(v: &Value, what: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("{what}: expected a number, got {v}"))
}

fn num_or(v: &Value, key: &str, default: f64, what: &str) -> f64 {
    match v.get(key) {
        None | Some(Value::Null) => default,
        Some(x) => num(x, &format!("{what}.{key}")),
    }
}

fn vec2(v: &Value, what: &str) -> Vector2<f64> {
    let a = v
        .as_array()
        .unwrap_or_else(|| panic!("{what}: expected [x, y], got {v}"));
    assert_eq!(a.len(), 2, "{what}: expected two numbers");
    Vector2::new(num(&a[0], what), num(&a[1], what))
}

fn vec2_or_zero(v: &Value, key: &str, what: &str) -> Vector2<f64> {
    match v.get(key) {
        None | Some(Value::Null) => Vector2::zeros(),
        Some(x) => vec2(x, &format!("{what}.{key}")),
    }
}

/// An angle given as `key` (rad) or `key_deg` (degrees).
fn angle(v: &Value, key: &str, what: &str) -> Option<f64> {
    let rad = v.get(key).map(|x| num(x, &format!("{what}.{key}")));
    let deg = v
        .get(format!("{key}_deg"))
        .map(|x| num(x, &format!("{what}.{key}_deg")).to_radians());
    assert!(
        !(rad.is_some() && deg.is_some()),
        "{what}: both {key} and {key}_deg"
    );
    rad.or(deg)
}

/// `{ x, y, angle }` = A_t([x, y]) A_r(angle).
fn pose(v: &Value, what: &str) -> Pose {
    Pose::new(
        num_or(v, "x", 0.0, what),
        num_or(v, "y", 0.0, what),
        angle(v, "angle", what).unwrap_or(0.0),
    )
}

fn pose_or_identity(v: &Value, key: &str, what: &str) -> Pose {
    match v.get(key) {
        None | Some(Value::Null) => Pose::identity(),
        Some(p) => pose(p, &format!("{what}.{key}")),
    }
}

fn joint(v: &Value, what: &str) -> (Joint, Option<f64>) {
    let kind = match v["type"].as_str() {
        Some("revolute") => JointKind::Revolute,
        Some("prismatic") => JointKind::Prismatic,
        other => panic!("{what}.type: expected revolute or prismatic, got {other:?}"),
    };
    let position = match kind {
        JointKind::Revolute => angle(v, "position", what),
        JointKind::Prismatic => v.get("position").map(|x| num(x, what)),
    }
    .unwrap_or_else(|| panic!("{what}.position missing"));
    let mut j = Joint::new(kind, pose_or_identity(v, "offset", what), position);
    j.mass = num_or(v, "mass", 0.0, what);
    j.com = vec2_or_zero(v, "com", what);
    let stiffness = v
        .get("stiffness")
        .map(|x| num(x, &format!("{what}.stiffness")));
    (j, stiffness)
}

fn tip(v: &Value, what: &str) -> Fingertip {
    if let Some(frame) = v.get("frame") {
        Fingertip::Frame {
            frame: pose(frame, &format!("{what}.frame")),
            curvature: num(&v["curvature"], &format!("{what}.curvature")),
        }
    } else {
        Fingertip::Round {
            offset: pose_or_identity(v, "offset", what),
            contact_angle: angle(v, "contact_angle", what)
                .unwrap_or_else(|| panic!("{what}.contact_angle missing")),
            radius: num(&v["radius"], &format!("{what}.radius")),
        }
    }
}

fn contact(v: &Value, what: &str) -> Contact {
    let model = match v["model"].as_str() {
        Some("rolling") => ContactModel::Rolling,
        Some("sliding") => ContactModel::Sliding,
        other => panic!("{what}.model: expected rolling or sliding, got {other:?}"),
    };
    let force = vec2(&v["force"], &format!("{what}.force"));
    let mut c = Contact::new(
        model,
        num(&v["object_curvature"], &format!("{what}.object_curvature")),
        [force.x, force.y],
    );
    c.friction = v.get("friction").and_then(Value::as_f64);
    c
}

fn finger(v: &Value, k: usize) -> Finger {
    let what = format!("finger[{}]", k + 1);
    let joints_json = v["joint"]
        .as_array()
        .unwrap_or_else(|| panic!("{what}.joint: expected an array"));
    let (joints, diag): (Vec<Joint>, Vec<Option<f64>>) = joints_json
        .iter()
        .enumerate()
        .map(|(l, j)| joint(j, &format!("{what}.joint[{}]", l + 1)))
        .unzip();
    let n = joints.len();
    let name = v["name"]
        .as_str()
        .map(str::to_string)
        .unwrap_or_else(|| format!("finger-{}", k + 1));
    let mut f = Finger::new(
        name,
        pose_or_identity(v, "base", &what),
        joints,
        tip(&v["tip"], &format!("{what}.tip")),
        contact(&v["contact"], &format!("{what}.contact")),
    );
    f.stiffness = match v.get("stiffness") {
        Some(Value::Array(rows)) => {
            assert_eq!(rows.len(), n, "{what}.stiffness: {n} rows expected");
            DMatrix::from_fn(n, n, |r, c| num(&rows[r][c], &format!("{what}.stiffness")))
        }
        _ => DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            n,
            diag.iter().enumerate().map(|(l, s)| {
                s.unwrap_or_else(|| panic!("{what}.joint[{}].stiffness missing", l + 1))
            }),
        )),
    };
    f
}

/// Builds the grasp of a case's `input` object (forces explicit).
pub fn grasp_from_input(input: &Value, name: &str) -> Grasp {
    let fingers: Vec<Finger> = input["finger"]
        .as_array()
        .unwrap_or_else(|| panic!("{name}: input.finger: expected an array"))
        .iter()
        .enumerate()
        .map(|(k, f)| finger(f, k))
        .collect();
    let o = &input["object"];
    let pose = match o.get("pose") {
        Some(p) => pose(p, "object.pose"),
        None => {
            let c = fingers
                .iter()
                .map(|f| f.contact_frame().translation())
                .fold(Vector2::zeros(), |a, b| a + b)
                / fingers.len().max(1) as f64;
            Pose::new(c.x, c.y, 0.0)
        }
    };
    let mut object = Object::new(num_or(o, "mass", 0.0, "object"), pose);
    object.com = vec2_or_zero(o, "com", "object");
    let g = vec2(&input["gravity"], "gravity");
    let mut grasp = Grasp::new([g.x, g.y], object, fingers);
    grasp.name = input["name"].as_str().unwrap_or(name).to_string();
    grasp
}

/// A JSON array of numbers as a `Vec<f64>`.
pub fn numbers(v: &Value, what: &str) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("{what}: expected an array, got {v}"))
        .iter()
        .map(|x| num(x, what))
        .collect()
}

/// A JSON matrix (array of rows) as a row-major `Vec<Vec<f64>>`.
pub fn matrix(v: &Value, what: &str) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap_or_else(|| panic!("{what}: expected an array of rows, got {v}"))
        .iter()
        .map(|r| numbers(r, what))
        .collect()
}

/// A 3×3 matrix flattened row by row (the JSON layout).
pub fn rows3(m: &nalgebra::Matrix3<f64>) -> Vec<f64> {
    (0..3)
        .flat_map(|r| (0..3).map(move |c| m[(r, c)]))
        .collect()
}

/// A matrix flattened row by row (the JSON layout).
pub fn rows(m: &DMatrix<f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|r| (0..m.ncols()).map(move |c| m[(r, c)]))
        .collect()
}
