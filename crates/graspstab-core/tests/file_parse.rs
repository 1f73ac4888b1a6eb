//! The grasp-file parser on small variations of Example 1: what each key accepts, and the
//! key, line and reason of each mistake.

mod file_support;

use file_support::*;
use graspstab_core::file::{parse_str, FileError, ForcesMode};
use graspstab_core::model::{ContactModel, Fingertip, JointKind};

fn example_1() -> String {
    std::fs::read_to_string(example("yamada-example-1.toml")).unwrap()
}

/// Example 1 with `old` replaced by `new` (exactly once).
fn variant(old: &str, new: &str) -> String {
    let text = example_1();
    assert_eq!(
        text.matches(old).count(),
        1,
        "`{old}` must occur once in Example 1"
    );
    text.replacen(old, new, 1)
}

fn error_of(text: &str) -> FileError {
    match parse_str(text, "variant.toml") {
        Err(e) => e,
        Ok(_) => panic!("the variant parsed without an error:\n{text}"),
    }
}

/// The error's key and reason, and that its line holds `on_line`.
fn assert_error(text: &str, key: &str, reason: &str, on_line: &str) {
    let err = error_of(text);
    assert_eq!(err.key, key, "{err}");
    assert!(
        err.reason.contains(reason),
        "{err}\n(expected the reason to contain `{reason}`)"
    );
    assert_eq!(err.file, "variant.toml");
    let line = err.line.unwrap_or_else(|| panic!("no line: {err}"));
    let column = err.column.unwrap_or_else(|| panic!("no column: {err}"));
    let source = text.lines().nth(line - 1).unwrap();
    assert!(
        source.contains(on_line),
        "{err}: line {line} is `{source}`, expected it to hold `{on_line}`"
    );
    assert!(
        column <= source.chars().count() + 1,
        "{err}: column {column} beyond `{source}`"
    );
}

const F1_TIP: &str = "  contact_angle_deg = 45.0";
const FORCES: &str = "mode = \"balance\"                # Section 4.1: Lf1 f = [-f, m_o g/2], Lf2 f = [-f, -m_o g/2] hold the object\ngrip = 10.0";

#[test]
fn angles_in_radians_or_degrees_give_the_same_grasp() {
    let rad = variant(F1_TIP, "  contact_angle = 0.7853981633974483");
    let a = parse_str(&rad, "rad.toml").unwrap();
    let b = parse_str(&example_1(), "deg.toml").unwrap();
    let (
        Fingertip::Round {
            contact_angle: ta, ..
        },
        Fingertip::Round {
            contact_angle: tb, ..
        },
    ) = (a.grasp.fingers[0].tip, b.grasp.fingers[0].tip)
    else {
        panic!("round tips")
    };
    assert!((ta - tb).abs() < 1e-15);
    let posed = variant(
        "base = { x = 0.025, y = 0.0 }",
        "base = { x = 0.025, y = 0.0, angle_deg = 90.0 }",
    );
    let p = parse_str(&posed, "posed.toml").unwrap();
    assert!((p.grasp.fingers[0].base.angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
}

#[test]
fn both_forms_of_an_angle_are_an_error() {
    let text = variant(
        "base = { x = 0.025, y = 0.0 }",
        "base = { x = 0.025, angle = 0.1, angle_deg = 5.0 }",
    );
    assert_error(
        &text,
        "finger[1].base.angle_deg",
        "not both",
        "angle_deg = 5.0",
    );
    let text = variant(
        "  position_deg = 135.0",
        "  position_deg = 135.0\n  position = 2.35",
    );
    assert_error(
        &text,
        "finger[2].joint[1].position_deg",
        "not both",
        "position_deg = 135.0",
    );
}

#[test]
fn prismatic_joints_take_metres_only() {
    let text = variant(
        "  type = \"revolute\"               # Section 4.1: three revolute joints (omega = 1, v = 0)\n  offset = { x = 0.0 }            # Table 2: k0A_k1 = A_r(q_k1)\n  position_deg = 135.0",
        "  type = \"prismatic\"\n  offset = { x = 0.0 }\n  position_deg = 5.0",
    );
    assert_error(
        &text,
        "finger[2].joint[1].position_deg",
        "length in m",
        "position_deg = 5.0",
    );
    let text = variant(
        "  type = \"revolute\"               # Section 4.1: three revolute joints (omega = 1, v = 0)\n  offset = { x = 0.0 }            # Table 2: k0A_k1 = A_r(q_k1)\n  position_deg = 135.0",
        "  type = \"prismatic\"\n  offset = { x = 0.0, angle_deg = 135.0 }\n  position = 0.0",
    );
    let file = parse_str(&text, "p.toml").unwrap();
    assert_eq!(file.grasp.fingers[1].joints[0].kind, JointKind::Prismatic);
}

#[test]
fn object_pose_defaults_to_the_contact_centroid() {
    let file = parse_str(&example_1(), "e1.toml").unwrap();
    assert!(file.pose_defaulted);
    let c = (file.grasp.fingers[0].contact_frame().translation()
        + file.grasp.fingers[1].contact_frame().translation())
        / 2.0;
    let p = file.grasp.object.pose;
    assert!((p.translation() - c).norm() < 1e-15 && p.angle() == 0.0);
    assert!(
        (c.y - (0.045 * 2f64.sqrt() + 0.0087867965644036)).abs() < 1e-3,
        "about 0.0724 m up"
    );
    let given = variant(
        "com = [0.0, 0.0] ",
        "pose = { y = 0.07 }\ncom = [0.0, 0.0] ",
    );
    let file = parse_str(&given, "given.toml").unwrap();
    assert!(!file.pose_defaulted);
    assert_eq!(file.grasp.object.pose.translation().y, 0.07);
}

#[test]
fn full_stiffness_matrix_overrides_the_joint_values() {
    let text = variant(
        "base = { x = -0.025, y = 0.0 }",
        "base = { x = -0.025, y = 0.0 }\nstiffness = [[2.0, 0.5, 0.0], [0.5, 2.0, 0.0], [0.0, 0.0, 1.5]]",
    );
    let file = parse_str(&text, "full.toml").unwrap();
    let s = &file.grasp.fingers[1].stiffness;
    assert_eq!((s[(0, 0)], s[(0, 1)], s[(2, 2)]), (2.0, 0.5, 1.5));
    let text = variant(
        "base = { x = -0.025, y = 0.0 }",
        "base = { x = -0.025, y = 0.0 }\nstiffness = [[2.0, 0.5], [0.5, 2.0]]",
    );
    assert_error(
        &text,
        "finger[2].stiffness",
        "must be 3×3",
        "stiffness = [[2.0, 0.5]",
    );
    let text = variant("  stiffness = 1.0                 # Table 2: S_k = diag[1, 1, 1] N m/rad\n  mass = 0.04                     # Table 2: m_kl = 0.04 kg\n  com = [0.015, 0.0]              # Table 2: klA_gkl = A_t((l_kl / 2) u1)\n\n  [[finger.joint]]\n  type = \"revolute\"               # Section 4.1: three revolute joints (omega = 1, v = 0)\n  offset = { x = 0.03 }           # Table 2: k1A_k2 = A_t(l_k1 u1) A_r(q_k2), l_kl = 0.03 m\n  position_deg = -45.0", "  stiffness = -1.0\n  mass = 0.04\n  com = [0.015, 0.0]\n\n  [[finger.joint]]\n  type = \"revolute\"\n  offset = { x = 0.03 }\n  position_deg = -45.0");
    assert_error(
        &text,
        "finger[2].joint[1].stiffness",
        "must be > 0 (got -1)",
        "stiffness = -1.0",
    );
}

#[test]
fn explicit_tips_and_flat_or_concave_curvatures() {
    let text = variant(
        "  offset = { x = 0.03 }           # l_k3 = 0.03 m\n  contact_angle_deg = 45.0",
        "  frame = { x = 0.0335355339059327, y = 0.0035355339059327, angle_deg = 45.0 }\n  curvature = 0.0\n  # contact_angle_deg = 45.0",
    );
    let text = text.replacen(
        "  radius = 0.005                  # Table 2: kappa_fk = 200 1/m\n",
        "",
        1,
    );
    let file = parse_str(&text, "flat.toml").unwrap();
    assert!(
        matches!(file.grasp.fingers[0].tip, Fingertip::Frame { curvature, .. } if curvature == 0.0)
    );
    let mixed = variant(F1_TIP, "  contact_angle_deg = 45.0\n  curvature = 0.0");
    assert_error(
        &mixed,
        "finger[1].tip.curvature",
        "either round",
        "curvature = 0.0",
    );
}

#[test]
fn forces_modes() {
    let curvature = "  object_curvature = 100.0        # Table 2: kappa_ok = 100 1/m";
    let mut parts = variant(FORCES, "mode = \"explicit\"")
        .split(curvature)
        .map(str::to_owned)
        .collect::<Vec<_>>();
    assert_eq!(parts.len(), 3, "two fingers");
    parts[1].insert_str(0, "\n  force = [-10.0, 2.45]");
    parts[2].insert_str(0, "\n  force = [-10.0, -2.45]");
    let explicit = parts.join(curvature);
    let file = parse_str(&explicit, "explicit.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(file.forces, ForcesMode::Explicit);
    assert_eq!(
        file.grasp
            .fingers
            .iter()
            .filter(|f| f.contact.force.y.abs() == 2.45)
            .count(),
        2
    );

    let no_forces = variant(FORCES, "mode = \"explicit\"");
    assert_error(
        &no_forces,
        "finger[1].contact.force",
        "missing key `force`",
        "[finger.contact]",
    );
    let grip_explicit = variant(FORCES, "mode = \"explicit\"\ngrip = 10.0");
    assert_error(
        &grip_explicit,
        "forces.grip",
        "only used with forces.mode = \"balance\"",
        "grip = 10.0",
    );
    let force_in_balance = variant("  model = \"rolling\"               # Section 4.1: the sliding version cannot hold the weight\n  object_curvature = 100.0        # Table 2: kappa_ok = 100 1/m\n\n[[finger]]", "  model = \"rolling\"\n  object_curvature = 100.0\n  force = [-10.0, 2.45]\n\n[[finger]]");
    assert_error(
        &force_in_balance,
        "finger[1].contact.force",
        "not used with forces.mode = \"balance\"",
        "force = [-10.0, 2.45]",
    );
    let no_grip = variant(FORCES, "mode = \"balance\"");
    assert_error(&no_grip, "forces.grip", "missing key `grip`", "[forces]");
    let negative = variant(FORCES, "mode = \"balance\"\ngrip = -1.0");
    assert_error(&negative, "forces.grip", ">= 0 N", "grip = -1.0");
    let unknown = variant(FORCES, "mode = \"balanced\"\ngrip = 1.0");
    assert_error(
        &unknown,
        "forces.mode",
        "expected \"explicit\" or \"balance\"",
        "mode = \"balanced\"",
    );
}

#[test]
fn sliding_contacts_with_tangential_force_are_rejected() {
    let text = variant(FORCES, "mode = \"explicit\"")
        .replace("  model = \"rolling\"               # Section 4.1: the sliding version cannot hold the weight\n  object_curvature = 100.0        # Table 2: kappa_ok = 100 1/m", "  model = \"sliding\"\n  object_curvature = 100.0\n  force = [-10.0, 2.45]");
    assert_error(
        &text,
        "finger[1].contact.force[1]",
        "cannot carry the tangential force",
        "force = [-10.0, 2.45]",
    );
}

#[test]
fn type_and_structure_mistakes() {
    let array = variant("[object]", "[[object]]");
    assert_error(
        &array,
        "object",
        "expected a table, found an array",
        "[[object]]",
    );
    let table = "format = 1\ngravity = [0.0, -9.8]\n[object]\nmass = 0.1\n[finger]\nbase = {}\n";
    assert_error(
        table,
        "finger",
        "expected an array of tables `[[finger]]`, found a table",
        "[finger]",
    );
    let text = variant("mass = 0.5 ", "mass = \"heavy\" ");
    assert_error(
        &text,
        "object.mass",
        "expected a number, found a string",
        "mass = \"heavy\"",
    );
    let text = variant("gravity = [0.0, -9.8]", "gravity = [0.0, -9.8, 0.0]");
    assert_error(
        &text,
        "gravity",
        "expected 2 numbers",
        "gravity = [0.0, -9.8, 0.0]",
    );
    let text = variant("gravity = [0.0, -9.8]", "gravity = [0.0, inf]");
    assert_error(
        &text,
        "gravity[1]",
        "not a finite number (inf)",
        "gravity = [0.0, inf]",
    );
    let text = variant("  type = \"revolute\"               # Section 4.1: three revolute joints (omega = 1, v = 0)\n  offset = { x = 0.0 }            # Table 2: k0A_k1 = A_r(q_k1)\n  position_deg = 135.0", "  type = \"spherical\"\n  position_deg = 135.0");
    assert_error(
        &text,
        "finger[2].joint[1].type",
        "expected \"revolute\" or \"prismatic\"",
        "spherical",
    );
    let text = variant("name = \"finger-2\"", "name = \"finger-1\"");
    assert_error(
        &text,
        "finger[2].name",
        "already used by finger[1]",
        "name = \"finger-1\"",
    );
    let text = variant("format = 1", "format = 1.0");
    assert_error(&text, "format", "must be the integer 1", "format = 1.0");
    let text = variant("format = 1\n", "");
    let err = error_of(&text);
    assert_eq!(
        (err.key.as_str(), err.line, err.column),
        ("format", Some(1), Some(1)),
        "{err}"
    );
    let text = variant("[object]", "[object\n");
    let err = error_of(&text);
    assert!(
        err.reason.starts_with("invalid TOML") && err.line.is_some(),
        "{err}"
    );
}

#[test]
fn unknown_keys_get_a_plausible_suggestion_and_the_list() {
    let text = variant("mass = 0.5 ", "mas = 0.5 ");
    assert_error(&text, "object.mas", "did you mean `mass`?", "mas = 0.5");
    let text = variant("[forces]", "[force]");
    assert_error(&text, "force", "did you mean `forces`?", "[force]");
    let text = variant("mass = 0.5 ", "mass = 0.5\ncolour = 1 ");
    let err = error_of(&text);
    assert!(
        !err.reason.contains("did you mean")
            && err.reason.contains("known keys here: mass, com, pose"),
        "{err}"
    );
    let text = variant(
        "base = { x = 0.025, y = 0.0 }",
        "base = { x = 0.025, z = 0.0 }",
    );
    assert_error(
        &text,
        "finger[1].base.z",
        "known keys here: x, y, angle, angle_deg",
        "z = 0.0",
    );
}

#[test]
fn any_joint_count_with_enough_freedom_is_accepted() {
    for path in [
        example("two-joint-fingers.toml"),
        example("four-joint-redundant.toml"),
    ] {
        must_load(&path);
    }
    // One joint suffices for a sliding contact (1 + 2 = 3) ...
    let text = std::fs::read_to_string(errors_dir().join("too-few-joints.toml")).unwrap();
    let sliding = text
        .replace("model = \"rolling\"", "model = \"sliding\"")
        .replace("mode = \"balance\"\ngrip = 10.0", "mode = \"explicit\"")
        .replace(
            "  object_curvature = 100.0\n",
            "  object_curvature = 100.0\n  force = [-10.0, 0.0]\n",
        );
    let file = parse_str(&sliding, "sliding.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(file.grasp.fingers[1].joints.len(), 1);
    assert!(file
        .grasp
        .fingers
        .iter()
        .all(|f| f.contact.model == ContactModel::Sliding));
    // ... but not for a rolling one (tests/data/errors/too-few-joints.toml).
    assert!(parse_str(&text, "rolling.toml").is_err());
}
