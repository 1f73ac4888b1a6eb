//! `[object.shape]` in grasp files: κ_o from the outline, the touching checks of fingers
//! without placement, the geometry checks (constructed penetrations caught with their
//! depth, tangent contacts passing), the write-back, and every error naming its key.

mod file_support;

use file_support::*;
use graspstab_core::file::{load, parse_str};
use graspstab_core::placement::geometry::check_geometry;
use graspstab_core::shape::Shape;
use graspstab_core::{GraspError, Options};

fn text(name: &str) -> String {
    std::fs::read_to_string(example(name)).unwrap()
}

/// The example `name` with its fingers not placed: each `[finger.place]` table (whose
/// guesses are Table 2's posture, which touches) replaced by its tip angle as the tip's
/// `contact_angle_deg`. For the checks of fingers that must touch the outline by
/// themselves.
fn unplaced(name: &str) -> String {
    let mut out = String::new();
    let mut tip_angle = None;
    let mut lines = text(name)
        .lines()
        .map(str::to_owned)
        .collect::<Vec<_>>()
        .into_iter();
    while let Some(line) = lines.next() {
        if line.trim_start().starts_with("[finger.place]") {
            for inner in lines.by_ref() {
                if inner.trim().is_empty() {
                    break;
                }
                if let Some(v) = inner.trim_start().strip_prefix("tip_angle_deg = ") {
                    tip_angle = v.split_whitespace().next().map(str::to_owned);
                }
            }
            let theta = tip_angle.take().expect("a tip angle");
            // Into the tip table, written just before.
            out.push_str(&format!("  contact_angle_deg = {theta}\n\n"));
            continue;
        }
        out.push_str(&line.replace("at the placement", "at the contact"));
        out.push('\n');
    }
    assert!(!out
        .lines()
        .any(|l| l.trim_start().starts_with("[finger.place]")));
    out
}

/// The largest |entry| difference of two H, relative to the largest entry.
fn relative_difference(a: &nalgebra::Matrix3<f64>, b: &nalgebra::Matrix3<f64>) -> f64 {
    (a - b).abs().max() / a.abs().max()
}

#[test]
fn a_flat_face_gives_kappa_o_zero_and_the_analysis_of_example_1_with_kappa_o_zero() {
    let file = load(&example("shape-rounded-polygon.toml")).unwrap();
    for f in &file.grasp.fingers {
        assert_eq!(f.contact.object_curvature, 0.0, "{}", f.name);
    }
    let a = file.analyse(&Options::default()).unwrap();
    // Independently: Example 1's file with κ_o set to 0 by hand and no shape.
    let mut reference = load(&example("yamada-example-1.toml")).unwrap();
    reference
        .set("finger[*].contact.object_curvature", 0.0)
        .unwrap();
    let b = reference.analyse(&Options::default()).unwrap();
    let d = relative_difference(&a.stiffness, &b.stiffness);
    assert!(d < 1e-12, "H differs by {d:e} of its largest entry");
}

#[test]
fn a_concave_spline_contact_takes_its_negative_curvature_from_the_outline() {
    let file = load(&example("shape-concave-spline.toml")).unwrap();
    let kappa = file.grasp.fingers[0].contact.object_curvature;
    // Independent: the Menger curvature of three outline points around the contact.
    let shape = file.grasp.object.shape.as_ref().unwrap();
    let h = 1e-6;
    let p = |s: f64| shape.at_s(s.rem_euclid(1.0)).unwrap().point;
    let (a, b, c) = (p(-h), p(0.0), p(h));
    let cross = (b - a).x * (c - b).y - (b - a).y * (c - b).x;
    let menger = 2.0 * cross / ((b - a).norm() * (c - b).norm() * (c - a).norm());
    assert!(kappa < -50.0, "{kappa}");
    assert!(
        (kappa - menger).abs() < 1e-4 * kappa.abs(),
        "{kappa} vs {menger}"
    );
    assert!(file.grasp.fingers[1].contact.object_curvature > 0.0);
    assert!(file.analyse(&Options::default()).unwrap().stable());
}

#[test]
fn shape_files_write_back_to_themselves() {
    for name in ["shape-rounded-polygon.toml", "shape-concave-spline.toml"] {
        let file = load(&example(name)).unwrap();
        let again = parse_str(&file.to_toml(), "copy.toml").unwrap();
        assert_eq!(again.grasp, file.grasp, "{name}");
        // Also every other shape type: Example 1's fingertips touch each of these at (±0.02, 0).
        for shape in [
            Shape::circle(0.02).unwrap(),
            Shape::ellipse(0.02, 0.01).unwrap(),
            Shape::stadium(0.02, 0.01).unwrap(),
            Shape::rectangle(0.04, 0.02, 0.003).unwrap(),
        ] {
            let mut g = file.grasp.clone();
            g.object.shape = Some(shape.clone());
            let toml = graspstab_core::file::grasp_to_toml(&g, file.forces);
            assert!(toml.contains("[object.shape]"));
            // κ_o of the new outline is derived when the written (old) value is left out.
            let back = parse_str(
                &toml.replace("object_curvature", "# object_curvature"),
                "x.toml",
            )
            .unwrap();
            assert_eq!(back.grasp.object.shape.as_ref(), Some(&shape));
            let derived = back.grasp.fingers[0].contact.object_curvature;
            let expected = shape.at_s(0.0).unwrap().curvature;
            assert_eq!(derived, expected);
            let again = parse_str(&back.to_toml(), "y.toml").unwrap();
            assert_eq!(again.grasp, back.grasp);
        }
    }
}

/// Example 1's fingers (Table 2) with the object replaced by `shape_table`.
fn with_shape(shape_table: &str) -> String {
    let t = unplaced("shape-rounded-polygon.toml");
    let start = t.find("  [object.shape]").unwrap();
    let end = t.find("[forces]").unwrap();
    format!("{}{shape_table}\n\n{}", &t[..start], &t[end..])
}

#[test]
fn a_link_through_a_corner_is_caught_with_its_depth() {
    // A block reaching around finger-1's fingertip; its lower-left corner (0.036, -0.013)
    // pokes through link 3, which runs along x + y = 0.025 (object frame). The deepest
    // point of the link inside the corner's wedge is where x − 0.036 = y + 0.013:
    // depth (0.025 − 0.036 + 0.013) / 2 = 0.001 m.
    let toml = with_shape(
        "  [object.shape]\n  type = \"polygon\"\n  points = [[-0.02, -0.01], [0.02, -0.01], [0.02, 0.02], [0.036, 0.02], [0.036, -0.013], [0.05, -0.013], [0.05, 0.03], [-0.02, 0.03]]",
    );
    let e = parse_str(&toml, "corner.toml").unwrap_err();
    assert_eq!(e.key, "finger[1]", "{e}");
    assert!(
        e.reason
            .contains("link 3 (joint 3 to the fingertip centre)"),
        "{e}"
    );
    assert!(e.reason.contains("1.000e-3 m deep"), "{e}");
    // The depth itself, through the core check.
    let mut grasp = load(&example("shape-rounded-polygon.toml")).unwrap().grasp;
    grasp.object.shape = Some(
        Shape::polygon(
            &[
                [-0.02, -0.01],
                [0.02, -0.01],
                [0.02, 0.02],
                [0.036, 0.02],
                [0.036, -0.013],
                [0.05, -0.013],
                [0.05, 0.03],
                [-0.02, 0.03],
            ],
            0.0,
        )
        .unwrap(),
    );
    match check_geometry(&grasp) {
        Err(GraspError::Penetration { finger, depth, .. }) => {
            assert_eq!(finger, "finger-1");
            assert!((depth - 0.001).abs() < 1e-12, "depth {depth}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_tip_disc_overlapping_a_face_is_caught_with_its_depth() {
    // An overhang 4 mm above finger-1's tip centre (0.025, 0), radius 5 mm: 1 mm of overlap.
    let pts = [
        [-0.02, -0.01],
        [0.02, -0.01],
        [0.02, 0.004],
        [0.04, 0.004],
        [0.04, 0.02],
        [-0.02, 0.02],
    ];
    let mut grasp = load(&example("shape-rounded-polygon.toml")).unwrap().grasp;
    grasp.object.shape = Some(Shape::polygon(&pts, 0.0).unwrap());
    match check_geometry(&grasp) {
        Err(GraspError::Penetration {
            finger,
            part,
            depth,
            ..
        }) => {
            assert_eq!(
                (finger.as_str(), part.as_str()),
                ("finger-1", "the fingertip disc")
            );
            assert!((depth - 0.001).abs() < 1e-15, "depth {depth}");
        }
        other => panic!("{other:?}"),
    }
    // 5 mm above: tangent to the disc, passes.
    let pts = [
        [-0.02, -0.01],
        [0.02, -0.01],
        [0.02, 0.005],
        [0.04, 0.005],
        [0.04, 0.02],
        [-0.02, 0.02],
    ];
    grasp.object.shape = Some(Shape::polygon(&pts, 0.0).unwrap());
    check_geometry(&grasp).unwrap();
}

#[test]
fn tangent_contacts_pass_the_geometry_checks() {
    for name in ["shape-rounded-polygon.toml", "shape-concave-spline.toml"] {
        let file = load(&example(name)).unwrap();
        check_geometry(&file.grasp).unwrap();
    }
    // Example 1 on its stadium, and a frame tip flat on a flat face (the last link ends on it).
    let mut g = graspstab_core::examples::yamada_example(1, 0.5).unwrap();
    g.object.shape = Some(Shape::stadium(0.02, 0.01).unwrap());
    check_geometry(&g).unwrap();
}

fn error_of(toml: &str) -> graspstab_core::file::FileError {
    parse_str(toml, "bad.toml").unwrap_err()
}

#[test]
fn bad_shapes_are_errors_naming_the_key() {
    let cases: &[(&str, &str, &str)] = &[
        ("  [object.shape]\n  type = \"blob\"", "object.shape.type", "unknown shape type \"blob\""),
        ("  [object.shape]\n  radius = 0.01", "object.shape.type", "missing key `type`"),
        ("  [object.shape]\n  type = \"polygon\"\n  points = [[0.0, 0.0], [1.0, 0.0]]", "object.shape.points", "at least 3 points"),
        ("  [object.shape]\n  type = \"spline\"\n  points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]", "object.shape.points", "at least 4 points"),
        ("  [object.shape]\n  type = \"polygon\"\n  points = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]", "object.shape.points", "self-intersecting"),
        ("  [object.shape]\n  type = \"polygon\"\n  points = [[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]]", "object.shape.points", "counter-clockwise"),
        ("  [object.shape]\n  type = \"rectangle\"\n  size = [0.04, 0.02]\n  corner_radius = 0.011", "object.shape.corner_radius", "too large"),
        ("  [object.shape]\n  type = \"circle\"\n  radius = -0.01", "object.shape.radius", "> 0"),
        ("  [object.shape]\n  type = \"circle\"\n  radius = 0.01\n  length = 0.02", "object.shape.length", "unknown key"),
        ("  [object.shape]\n  type = \"ellipse\"", "object.shape.semi_axes", "missing key `semi_axes`"),
        ("  [object.shape]\n  type = \"polygon\"\n  points = [[0.0, 0.0], [1.0], [0.0, 1.0]]", "object.shape.points[1]", "[x, y]"),
    ];
    for (table, key, reason) in cases {
        let e = error_of(&with_shape(table));
        assert_eq!(&e.key, key, "{e}");
        assert!(e.reason.contains(reason), "{e}");
        assert!(e.line.is_some(), "{e}");
    }
}

#[test]
fn contacts_off_the_outline_and_missing_pose_are_errors() {
    let t = unplaced("shape-rounded-polygon.toml");
    // Missing pose.
    let no_pose = t.replace("pose = { x = 0.0, y = 0.07242640687119285 }", "");
    let e = error_of(&no_pose);
    assert_eq!(e.key, "object.pose", "{e}");
    assert!(
        e.reason.contains("required when the object has a shape"),
        "{e}"
    );
    // The object 1 mm to the right: finger-1's contact is 1 mm inside.
    let right = t.replace("pose = { x = 0.0,", "pose = { x = 0.001,");
    let e = error_of(&right);
    assert_eq!(e.key, "finger[1]", "{e}");
    assert!(e.reason.contains("1.000e-3 m inside"), "{e}");
    // A given κ_o that is not the outline's.
    let given = t.replacen(
        "  # no object_curvature: it comes from the outline at the contact",
        "  object_curvature = 100.0",
        1,
    );
    let e = error_of(&given);
    assert_eq!(e.key, "finger[1].contact.object_curvature", "{e}");
    assert!(
        e.reason.contains("differs from the outline's curvature 0"),
        "{e}"
    );
    // The same value as the outline's is accepted.
    let same = t.replacen(
        "  # no object_curvature: it comes from the outline at the contact",
        "  object_curvature = 0.0",
        1,
    );
    parse_str(&same, "same.toml").unwrap();
}

#[test]
fn set_keeps_the_contacts_on_the_outline() {
    let mut file = parse_str(&unplaced("shape-rounded-polygon.toml"), "unplaced.toml").unwrap();
    // κ_o comes from the shape: setting it is an error.
    let e = file
        .set("finger[1].contact.object_curvature", 5.0)
        .unwrap_err();
    assert!(e.reason.contains("comes from the object's shape"), "{e}");
    // Moving a joint of an unplaced finger takes the contact off the outline.
    let e = file.set("finger[1].joint[1].position", 0.8).unwrap_err();
    assert!(e.reason.contains("outline"), "{e}");
    // The mass is fine, and the geometry still holds.
    file.set("object.mass", 0.1).unwrap();
    assert_eq!(file.grasp.fingers[0].contact.object_curvature, 0.0);
}

#[test]
fn the_margin_length_of_a_shaped_object_is_its_size() {
    let file = load(&example("shape-concave-spline.toml")).unwrap();
    let a = file.analyse(&Options::default()).unwrap();
    let r = file.grasp.object.shape.as_ref().unwrap().size();
    assert_eq!(a.length, r);
    // R: the farthest outline point from the origin, by dense sampling.
    let shape = file.grasp.object.shape.as_ref().unwrap();
    let sampled = (0..100_000)
        .map(|k| shape.at_s(f64::from(k) / 100_000.0).unwrap().point.norm())
        .fold(0.0, f64::max);
    assert!(r >= sampled && r - sampled < 1e-9 * r, "{r} vs {sampled}");
}
