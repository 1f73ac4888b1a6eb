//! `[finger.place]` in grasp files: the paper's Examples 1 and 2 written as a stadium with
//! placed fingers give Table 2's postures and the analyses of the existing example files;
//! the other elbow branch from the default guesses; the shape-aware keys (`set`/sweep of
//! `place.at.angle` re-places from the file's guesses and keeps everything else, a placed
//! finger's joint positions are refused); the write-back (faithful and explicit); and every
//! bad input an error naming its key.

mod file_support;

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use file_support::*;
use graspstab_core::file::{parse_str, FileError, GraspFile};
use graspstab_core::placement::outline::OutlineAt;
use graspstab_core::{GraspAnalysis, Options};

fn text(name: &str) -> String {
    std::fs::read_to_string(example(name)).unwrap()
}

fn parse(text: &str) -> GraspFile {
    parse_str(text, "test.toml").unwrap_or_else(|e| panic!("{e}"))
}

fn error_of(text: &str) -> FileError {
    parse_str(text, "bad.toml").expect_err("the file must be refused")
}

fn analyse(file: &GraspFile) -> GraspAnalysis {
    file.analyse(&Options::default())
        .unwrap_or_else(|e| panic!("{e}"))
}

fn positions(file: &GraspFile, k: usize) -> Vec<f64> {
    file.grasp.fingers[k]
        .joints
        .iter()
        .map(|j| j.position)
        .collect()
}

/// `got` equals `want` within `1e-12` of the largest |entry| of `want` (or of `floor`,
/// when larger: for quantities that vanish by construction, like G at equilibrium).
fn assert_close(got: &[f64], want: &[f64], floor: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}");
    let scale = want.iter().fold(floor, |m, x| m.max(x.abs()));
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= 1e-12 * scale,
            "{what}[{i}]: {g:e} vs {w:e} (scale {scale:e})"
        );
    }
}

/// The analyses of the placed file and of the explicit one agree quantity by quantity.
fn assert_same_analysis(placed: &GraspFile, explicit: &GraspFile) {
    let (a, b) = (analyse(placed), analyse(explicit));
    let grip = 10.0;
    assert_close(a.stiffness.as_slice(), b.stiffness.as_slice(), 0.0, "H");
    assert_close(a.wrench.as_slice(), b.wrench.as_slice(), grip, "G");
    assert_close(
        a.eigenvalues.as_slice(),
        b.eigenvalues.as_slice(),
        0.0,
        "eigenvalues",
    );
    assert_close(
        a.scaled_eigenvalues.as_slice(),
        b.scaled_eigenvalues.as_slice(),
        0.0,
        "scaled eigenvalues",
    );
    assert_eq!(a.stable(), b.stable());
    for (k, (fa, fb)) in a.fingers.iter().zip(&b.fingers).enumerate() {
        assert_close(
            fa.joint_torques.as_slice(),
            fb.joint_torques.as_slice(),
            0.0,
            &format!("finger {k} torques"),
        );
        assert_close(
            fa.force.as_slice(),
            fb.force.as_slice(),
            0.0,
            &format!("finger {k} force"),
        );
        assert_close(
            fa.stiffness.as_slice(),
            fb.stiffness.as_slice(),
            0.0,
            &format!("finger {k} H_k"),
        );
        assert_close(
            &fa.condition.eigenvalues(),
            &fb.condition.eigenvalues(),
            0.0,
            &format!("finger {k} stability condition"),
        );
    }
    let (pa, pb) = (placed.grasp.object.pose, explicit.grasp.object.pose);
    assert_close(
        pa.to_vector().as_slice(),
        pb.to_vector().as_slice(),
        0.0,
        "object pose",
    );
}

const TABLE_2: [[f64; 3]; 2] = [
    [FRAC_PI_4, FRAC_PI_4, FRAC_PI_4],
    [3.0 * FRAC_PI_4, -FRAC_PI_4, -FRAC_PI_4],
];

#[test]
fn examples_1_and_2_from_their_stadium_are_table_2_and_the_paper_analyses() {
    for n in [1, 2] {
        for mass in [0.0, 0.5] {
            let mut placed = must_load(&example(&format!("yamada-example-{n}-stadium.toml")));
            let mut explicit = must_load(&example(&format!("yamada-example-{n}.toml")));
            placed.set("object.mass", mass).unwrap();
            explicit.set("object.mass", mass).unwrap();
            for (k, table) in TABLE_2.iter().enumerate() {
                let what = format!("example {n}, m_o = {mass}, finger {k}");
                let q = positions(&placed, k);
                for (got, want) in q.iter().zip(table) {
                    assert!((got - want).abs() <= 1e-12, "{what}: {q:?}");
                }
                let record = placed.placements()[k].as_ref().unwrap();
                assert_eq!(record.joint_positions, q, "{what}");
                assert!(record.residual <= 1e-12, "{what}: {}", record.residual);
                assert!((record.object_curvature - 100.0).abs() <= 1e-9, "{what}");
                assert_eq!(
                    placed.grasp.fingers[k].contact.object_curvature,
                    record.object_curvature
                );
            }
            assert_same_analysis(&placed, &explicit);
        }
    }
}

#[test]
fn from_the_default_guesses_finger_2_takes_the_other_elbow_branch() {
    let t = text("yamada-example-1-stadium.toml");
    let mut zero = String::new();
    for line in t.lines() {
        if line.trim_start().starts_with("position_deg") {
            zero.push_str("  # position: default 0\n");
        } else {
            zero.push_str(line);
            zero.push('\n');
        }
    }
    assert!(!zero.contains("position_deg ="));
    let file = parse(&zero);
    let q = positions(&file, 1);
    let want = [FRAC_PI_2, FRAC_PI_4, -FRAC_PI_2]; // (90°, 45°, −90°)
    for (got, want) in q.iter().zip(want) {
        assert!((got - want).abs() <= 1e-12, "{q:?}");
    }
    // Independently: its contact frame is Example 1's (the same point, normal opposed).
    let table = must_load(&example("yamada-example-1.toml"));
    let (a, b) = (
        file.grasp.fingers[1].contact_frame(),
        table.grasp.fingers[1].contact_frame(),
    );
    assert!((a.translation() - b.translation()).norm() < 1e-14);
    assert!((a.angle() - b.angle()).abs() < 1e-12);
    // Also a valid grasp.
    analyse(&file);
}

#[test]
fn the_placement_is_made_when_the_file_is_read_for_every_consumer() {
    let file = must_load(&example("yamada-example-1-stadium.toml"));
    // The grasp itself is placed (what eval, draw, sweep, export, optimize and Python see).
    assert!((positions(&file, 0)[1] - FRAC_PI_4).abs() <= 1e-12);
    let places = file.places();
    assert_eq!(places[0].unwrap().at, OutlineAt::Angle(0.0));
    assert!(file.is_placed(0) && file.is_placed(1));
    let record = file.placements()[1].as_ref().unwrap();
    assert!((record.contact_point - nalgebra::Vector2::new(-0.02, 0.0)).norm() < 1e-15);
    assert!((record.s - 0.5).abs() < 1e-12, "{}", record.s);
    assert_eq!(record.tip_angle, Some(-FRAC_PI_4));
    // The files without placements have no records.
    let plain = must_load(&example("yamada-example-1.toml"));
    assert!(plain.placements().iter().all(Option::is_none));
    assert_eq!(plain.placements().len(), 2);
}

#[test]
fn sweeping_place_at_angle_keeps_the_rest_and_equals_placing_each_value_alone() {
    let base = must_load(&example("yamada-example-1-stadium.toml"));
    let text = text("yamada-example-1-stadium.toml");
    // (Above about +3° the right finger cannot reach: its last joint would have to be
    // farther than its two first links reach.)
    for deg in [-30.0, -20.0, -7.5, -2.5, 0.0, 2.0] {
        let mut swept = base.clone();
        swept.set("finger[1].place.at.angle_deg", deg).unwrap();
        // The other finger and the object do not move (in balance mode its force does).
        assert_eq!(
            swept.grasp.fingers[1].joints, base.grasp.fingers[1].joints,
            "{deg}"
        );
        assert_eq!(
            swept.grasp.fingers[1].tip, base.grasp.fingers[1].tip,
            "{deg}"
        );
        assert_eq!(swept.placements()[1], base.placements()[1], "{deg}");
        assert_eq!(swept.grasp.object, base.grasp.object, "{deg}");
        // The placed finger touches the outline at the ray angle.
        let record = swept.placements()[0].as_ref().unwrap();
        let p = record.contact_point;
        assert!(
            (p.y.atan2(p.x) - f64::to_radians(deg)).abs() < 1e-12,
            "{deg}"
        );
        assert!(record.residual <= 1e-12);
        // Placing the value alone: the file with that value.
        let alone = parse(&text.replacen(
            "at = { angle_deg = 0.0 }",
            &format!("at = {{ angle_deg = {deg:?} }}"),
            1,
        ));
        assert_eq!(swept.grasp, alone.grasp, "{deg}");
        assert_eq!(swept.placements(), alone.placements(), "{deg}");
        let (a, b) = (analyse(&swept), analyse(&alone));
        assert_eq!(a.stiffness, b.stiffness, "{deg}");
        assert_eq!(a.eigenvalues, b.eigenvalues, "{deg}");
        // And `get` reads the position back in both forms.
        let read = swept.get("finger[1].place.at.angle_deg").unwrap()[0];
        assert!((read - deg).abs() < 1e-12, "{read} vs {deg}");
        assert_eq!(swept.get("finger[1].place.at.s").unwrap(), vec![record.s]);
    }
    // Moving back to the file's value gives the file's grasp again, bit for bit.
    let mut again = base.clone();
    again.set("finger[1].place.at.angle_deg", -20.0).unwrap();
    again.set("finger[1].place.at.angle_deg", 0.0).unwrap();
    assert_eq!(again.grasp, base.grasp);
}

#[test]
fn place_keys_tip_angle_s_and_the_object_pose_re_place_the_fingers() {
    let base = must_load(&example("yamada-example-1-stadium.toml"));
    // θ_1 = 50° instead of 45°: the joints change, the contact point does not.
    let mut tip = base.clone();
    tip.set("finger[1].place.tip_angle_deg", 50.0).unwrap();
    let r = tip.placements()[0].as_ref().unwrap();
    assert_eq!(r.tip_angle, Some(50f64.to_radians()));
    assert!(
        (r.contact_point - base.placements()[0].as_ref().unwrap().contact_point).norm() < 1e-15
    );
    assert_ne!(positions(&tip, 0), positions(&base, 0));
    // s = 0.8 of the stadium's perimeter (2π r + 2 l, counter-clockwise from the right
    // end): on the flat bottom face, pushed from below; κ_o = 0 there.
    let mut below = base.clone();
    below.set("finger[1].place.at.s", 0.8).unwrap();
    let r = below.placements()[0].as_ref().unwrap();
    assert_eq!(r.s, 0.8);
    let perimeter = 2.0 * PI * 0.01 + 2.0 * 0.02;
    let along = 0.8 * perimeter - (1.5 * PI * 0.01 + 0.02); // from the face's left end
    assert!((r.contact_point - nalgebra::Vector2::new(-0.01 + along, -0.01)).norm() < 1e-15);
    assert_eq!(r.object_curvature, 0.0);
    assert_eq!(below.grasp.fingers[0].contact.object_curvature, 0.0);
    // The object 2 mm higher: both fingers follow it.
    let mut up = base.clone();
    up.set("object.pose.y", 0.07442640687119285).unwrap();
    for k in 0..2 {
        let c = up.grasp.fingers[k].contact_frame().translation();
        assert!((c.y - 0.07442640687119285).abs() < 1e-14, "{k}: {c}");
        assert_ne!(positions(&up, k), positions(&base, k));
    }
    // `[*]` addresses the placed fingers.
    assert_eq!(
        base.get("finger[*].place.tip_angle").unwrap(),
        vec![FRAC_PI_4, -FRAC_PI_4]
    );
}

#[test]
fn a_placed_fingers_joint_positions_are_results_not_inputs() {
    let mut file = must_load(&example("yamada-example-1-stadium.toml"));
    for key in [
        "finger[1].joint[2].position",
        "finger[2].joint[1].position_deg",
        "finger[*].joint[*].position",
        "finger[1].tip.contact_angle",
    ] {
        let e = file.set(key, 0.1).unwrap_err();
        assert_eq!(e.key, key);
        assert!(e.reason.contains("results of the placement"), "{e}");
        assert!(e.reason.contains(".place.at.angle"), "{e}");
        assert!(e.reason.contains(".place.tip_angle"), "{e}");
        assert!(e.reason.contains("object.pose"), "{e}");
        assert_eq!(file.settable(key).unwrap_err(), e);
        // Reading them is fine: they are the solved positions.
        assert!(file.get(key).is_ok());
    }
    assert!(file.settable("finger[1].place.at.s").is_ok());
    assert!(file.settable("finger[1].joint[1].mass").is_ok());
    // The boundary search refuses the key before it starts.
    let e = graspstab_core::boundary::stability_boundaries(
        &file,
        "finger[1].joint[1].position",
        0.0,
        1.0,
        &Default::default(),
    )
    .unwrap_err();
    assert!(e.reason.contains("results of the placement"), "{e}");
    // The keys of the file list the place keys instead.
    let keys = file.keys();
    assert!(keys.contains(&"finger[1].place.at.angle".to_owned()));
    assert!(keys.contains(&"finger[2].place.tip_angle".to_owned()));
    assert!(!keys.iter().any(|k| k.ends_with(".position")), "{keys:?}");
    // A failed set changes nothing.
    let before = file.clone();
    assert!(file.set("finger[1].place.at.s", 1.5).is_err());
    assert_eq!(file, before);
    // A finger without placement has no place keys.
    let mut plain = must_load(&example("yamada-example-1.toml"));
    let e = plain.set("finger[1].place.at.angle", 0.1).unwrap_err();
    assert!(e.reason.contains("not placed"), "{e}");
}

#[test]
fn written_files_read_back_to_the_same_grasp_and_placements() {
    for name in [
        "yamada-example-1-stadium.toml",
        "yamada-example-2-stadium.toml",
        "three-finger-ellipse.toml",
        "shape-rounded-polygon.toml",
        "shape-concave-spline.toml",
    ] {
        let file = must_load(&example(name));
        // Faithful: the placements and the guesses are written; placed again on reading.
        let again = parse(&file.to_toml());
        assert_eq!(again.grasp, file.grasp, "{name}");
        assert_eq!(again.places(), file.places(), "{name}");
        assert_eq!(again.placements(), file.placements(), "{name}");
        // A sweep of the copy is the sweep of the file: the last finger moved a little
        // along the outline (downwards: s decreases, wrapping at 0).
        let (mut a, mut b) = (file.clone(), again.clone());
        let last = file.grasp.fingers.len();
        let key = format!("finger[{last}].place.at.s");
        let s = (file.get(&key).unwrap()[0] - 0.005).rem_euclid(1.0);
        a.set(&key, s).unwrap();
        b.set(&key, s).unwrap();
        assert_eq!(a.grasp, b.grasp, "{name}");
        assert_ne!(a.grasp, file.grasp, "{name}");
        // Explicit: no placement left, the same numbers, with or without the shape.
        let explicit_text = file.to_explicit_toml();
        assert!(!explicit_text.contains("[finger.place]"), "{name}");
        let explicit = parse(&explicit_text);
        assert!(explicit.placements().iter().all(Option::is_none));
        assert_eq!(explicit.grasp.fingers, file.grasp.fingers, "{name}");
        assert_eq!(analyse(&explicit), analyse(&file), "{name}");
        let shapeless = parse(&without_shape(&explicit_text));
        assert!(shapeless.grasp.object.shape.is_none());
        assert_eq!(
            analyse(&shapeless),
            analyse(&file),
            "{name}: without the shape"
        );
    }
}

/// The text without its `[object.shape]` table (up to the next blank line).
fn without_shape(text: &str) -> String {
    let start = text.find("  [object.shape]").expect("a shape table");
    let end = start + text[start..].find("\n\n").expect("the end of the table");
    format!("{}{}", &text[..start], &text[end + 2..])
}

/// Example 1's stadium file with `from` replaced by `to` (which must be there).
fn stadium_with(from: &str, to: &str) -> String {
    let t = text("yamada-example-1-stadium.toml");
    assert!(t.contains(from), "{from}");
    t.replacen(from, to, 1)
}

#[test]
fn bad_placements_are_errors_naming_the_key() {
    let shape = "  type = \"stadium\"              # Table 2: kappa_ok = 100 1/m, contacts l_o = 0.02 m from the origin
  length = 0.02                 # distance between the two semicircle centres (along x)
  radius = 0.01                 # the semicircles' radius";
    let tip = "tip_angle_deg = 45.0";
    let at0 = "at = { angle_deg = 0.0 }";
    let contact = "  [finger.contact]\n";
    let cases: Vec<(String, &str, &str)> = vec![
        // The shape's own errors, in a file with placed fingers.
        (stadium_with("type = \"stadium\"", "type = \"blob\""), "object.shape.type", "unknown shape type \"blob\""),
        (
            stadium_with(shape, "  type = \"polygon\"\n  points = [[0.0, 0.0], [1.0, 0.0]]"),
            "object.shape.points",
            "at least 3 points",
        ),
        (
            stadium_with(shape, "  type = \"polygon\"\n  points = [[-0.02, -0.02], [0.02, 0.02], [0.02, -0.02], [-0.02, 0.02]]"),
            "object.shape.points",
            "self-intersecting",
        ),
        (
            stadium_with(shape, "  type = \"rectangle\"\n  size = [0.04, 0.02]\n  corner_radius = 0.011"),
            "object.shape.corner_radius",
            "too large",
        ),
        (
            stadium_with("pose = { x = 0.0, y = 0.07242640687119285 }", ""),
            "object.pose",
            "missing key `pose`",
        ),
        // `at` on a sharp corner of a square (its corner at 45°).
        (
            stadium_with(shape, "  type = \"rectangle\"\n  size = [0.04, 0.04]")
                .replacen(at0, "at = { angle_deg = 45.0 }", 1),
            "finger[1].place.at.angle_deg",
            "sharp corner",
        ),
        // A ray that crosses the outline three times: a slot cut from the top of a box
        // across the object's x axis.
        (
            stadium_with(
                shape,
                "  type = \"polygon\"\n  points = [[-0.02, -0.02], [0.03, -0.02], [0.03, 0.02], [0.012, 0.02], [0.012, -0.01], [0.008, -0.01], [0.008, 0.02], [-0.02, 0.02]]",
            ),
            "finger[1].place.at.angle_deg",
            "crosses the outline more than once",
        ),
        (
            stadium_with(contact, "  [finger.contact]\n  object_curvature = 100.0\n"),
            "finger[1].contact.object_curvature",
            "comes from the outline",
        ),
        (
            stadium_with("  radius = 0.005", "  radius = 0.005\n  contact_angle_deg = 45.0"),
            "finger[1].tip.contact_angle_deg",
            "place.tip_angle",
        ),
        (
            stadium_with(at0, "at = { s = 1.0 }"),
            "finger[1].place.at.s",
            "[0, 1)",
        ),
        (
            stadium_with(at0, "at = { s = 0.5, angle = 0.0 }"),
            "finger[1].place.at.s",
            "not both",
        ),
        (stadium_with(at0, "at = { }"), "finger[1].place.at", "`angle`"),
        (stadium_with(at0, "where = 1"), "finger[1].place.where", "unknown key"),
        (stadium_with(at0, ""), "finger[1].place.at", "missing key `at`"),
        (stadium_with(tip, "tip_angle = 0.1\ntip_angle_deg = 45.0"), "finger[1].place.tip_angle_deg", "not both"),
        // Out of reach: the object 10 cm higher.
        (
            stadium_with("y = 0.07242640687119285", "y = 0.17242640687119285"),
            "finger[1].place",
            "cannot reach its placement",
        ),
    ];
    for (text, key, reason) in &cases {
        let e = error_of(text);
        assert_eq!(&e.key, key, "{e}");
        assert!(e.reason.contains(reason), "{e}");
        assert!(e.line.is_some(), "{e}");
    }
    // The distance left is in the message of an unreachable placement.
    let far = error_of(&cases.last().unwrap().0);
    assert!(
        far.reason.contains("'finger-1'") && far.reason.contains(" m"),
        "{far}"
    );
}

#[test]
fn a_placement_needs_a_shape_and_a_round_tip_for_its_tip_angle() {
    let plain = text("yamada-example-1.toml");
    let placed = plain.replacen(
        "  [finger.contact]",
        "  [finger.place]\n  at = { angle = 0.0 }\n\n  [finger.contact]",
        1,
    );
    let e = error_of(&placed);
    assert_eq!(e.key, "finger[1].place", "{e}");
    assert!(e.reason.contains("[object.shape]"), "{e}");

    // A frame + curvature tip is placed with its frame; it has no tip angle.
    let frame_tip = stadium_with(
        "offset = { x = 0.03 }         # l_k3",
        "frame = { x = 0.03 } # l_k3",
    )
    .replacen("radius = 0.005 ", "curvature = 200.0 ", 1);
    let e = error_of(&frame_tip);
    assert_eq!(e.key, "finger[1].place.tip_angle_deg", "{e}");
    assert!(e.reason.contains("round tip"), "{e}");
}
