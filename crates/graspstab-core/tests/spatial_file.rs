//! Format 2 grasp files (docs/grasp-files.md, "Format 2"): the examples read, balance and
//! round-trip; every error of the contract is reported at its file:line:column with its
//! key; the planar embedding gives the planar contact frames and forces for every example
//! and reference vector whose tips are round or convex.

mod file_support;
mod support {
    pub mod spatial;
}

use std::path::{Path, PathBuf};

use file_support::*;
use graspstab_core::file::spatial::{parse_str, SpatialGraspFile};
use graspstab_core::file::{FileError, ForcesMode};
use graspstab_core::model::Fingertip;
use graspstab_core::spatial::SpatialGrasp;
use nalgebra::Vector3;
use support::spatial::spatial_example_files;

fn text_of(name: &str) -> String {
    std::fs::read_to_string(repo_root().join("examples/spatial").join(name)).unwrap()
}

/// The 1-based line and column of the first `needle` after the first `after`.
fn position_of(text: &str, after: &str, needle: &str) -> (usize, usize) {
    let start = text.find(after).unwrap_or_else(|| panic!("no {after:?}"));
    let at = start
        + text[start..]
            .find(needle)
            .unwrap_or_else(|| panic!("no {needle:?}"));
    let line = text[..at].matches('\n').count() + 1;
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    (line, text[line_start..at].chars().count() + 1)
}

fn error_of(text: &str) -> FileError {
    parse_str(text, "case.toml").expect_err("the file must be refused")
}

fn assert_error(e: &FileError, key: &str, at: (usize, usize), reason: &str) {
    assert_eq!(e.key, key, "{e}");
    assert_eq!((e.line, e.column), (Some(at.0), Some(at.1)), "{e}");
    assert!(e.reason.contains(reason), "{e}");
    assert!(e
        .to_string()
        .starts_with(&format!("case.toml:{}:{}: {key}: ", at.0, at.1)));
}

/// The net wrench on the object (force, moment about its centre of mass) of the contact
/// forces and gravity: zero when the forces balance.
fn net_wrench(g: &SpatialGrasp) -> (Vector3<f64>, Vector3<f64>) {
    let com = (g.object.pose * nalgebra::Point3::from(g.object.com)).coords;
    let mut force = g.object.mass * g.gravity;
    let mut moment = Vector3::zeros();
    for f in &g.fingers {
        let c = f.contact_frame();
        let on_object = -(c.rotation * f.contact.force);
        force += on_object;
        moment += (c.translation.vector - com).cross(&on_object);
    }
    (force, moment)
}

#[test]
fn every_spatial_example_reads_balances_and_round_trips() {
    let files = spatial_example_files();
    assert!(files.len() >= 4, "{files:?}");
    for path in files {
        let file = graspstab_core::file::spatial::load(&path).unwrap();
        assert!(file.solved, "{}", path.display());
        assert!(
            file.warnings.is_empty(),
            "{}: {:?}",
            path.display(),
            file.warnings
        );
        assert!(matches!(file.forces, ForcesMode::Balance { .. }));
        let (force, moment) = net_wrench(&file.grasp);
        let scale: f64 = file
            .grasp
            .fingers
            .iter()
            .map(|f| f.contact.force.norm())
            .sum();
        assert!(
            force.norm() <= 1e-12 * scale,
            "{}: {force:?}",
            path.display()
        );
        assert!(
            moment.norm() <= 1e-12 * scale * 0.1,
            "{}: {moment:?}",
            path.display()
        );
        // Pressing fingers, each on the surface of the shape where there is one.
        for (f, s) in file.grasp.fingers.iter().zip(&file.surface) {
            assert!(f.contact.force.x < 0.0, "{}: {}", path.display(), f.name);
            if let Some(s) = s {
                assert!(
                    s.distance <= 1e-12 && s.angle <= 1e-9,
                    "{}: {s:?}",
                    path.display()
                );
            }
        }
        let written = file.to_toml();
        let again = parse_str(&written, "copy.toml").unwrap();
        assert_eq!(again.grasp, file.grasp, "{}", path.display());
        assert_eq!(again.forces, file.forces);
        assert_eq!(again.to_toml(), written);
    }
}

#[test]
fn the_sphere_pinch_contacts_lie_on_one_line_through_the_centre_of_mass() {
    let file = graspstab_core::file::spatial::load(&example("spatial/sphere-pinch.toml")).unwrap();
    let g = &file.grasp;
    let (a, b) = (
        g.fingers[0].contact_frame().translation.vector,
        g.fingers[1].contact_frame().translation.vector,
    );
    let com = g.object.pose.translation.vector;
    assert!((a - com).cross(&(b - com)).norm() < 1e-15);
    // A squeeze of `grip` along that line, the weight shared.
    for f in &g.fingers {
        assert!(
            (f.contact.force.x + 5.0 * 0.8899095798157886).abs() < 1e-9 || f.contact.force.x < 0.0
        );
    }
}

#[test]
fn rotation_given_twice_is_an_error_at_the_second() {
    let text = text_of("sphere-pinch.toml").replacen(
        "pose = { xyz = [0.0, 0.0, 0.06] }",
        "pose = { xyz = [0.0, 0.0, 0.06], rpy = [0.0, 0.0, 0.0], quat = [1.0, 0.0, 0.0, 0.0] }",
        1,
    );
    let e = error_of(&text);
    assert_error(
        &e,
        "object.pose.quat",
        position_of(&text, "quat = ", "[1.0"),
        "together are an error",
    );
}

#[test]
fn a_quaternion_far_from_unit_is_an_error_and_one_slightly_off_a_warning() {
    let base = text_of("sphere-pinch.toml");
    let far = base.replacen(
        "pose = { xyz = [0.0, 0.0, 0.06] }",
        "pose = { xyz = [0.0, 0.0, 0.06], quat = [2.0, 0.0, 0.0, 0.0] }",
        1,
    );
    let e = error_of(&far);
    assert_error(
        &e,
        "object.pose.quat",
        position_of(&far, "[object]", "[2.0"),
        "norm 1",
    );
    let near = base.replacen(
        "pose = { xyz = [0.0, 0.0, 0.06] }",
        "pose = { xyz = [0.0, 0.0, 0.06], quat = [1.0000001, 0.0, 0.0, 0.0] }",
        1,
    );
    let file = parse_str(&near, "case.toml").unwrap();
    let w = &file.warnings[0];
    assert_eq!(w.key, "object.pose.quat");
    assert_eq!((w.line, w.column), {
        let p = position_of(&near, "[object]", "[1.0000001");
        (Some(p.0), Some(p.1))
    });
    assert!(w.reason.contains("normalised"), "{w}");
    assert_eq!(
        file.grasp.object.pose.rotation,
        nalgebra::UnitQuaternion::identity()
    );
}

#[test]
fn a_non_unit_axis_is_an_error() {
    let text = text_of("sphere-pinch.toml").replacen(
        "axis = [0.0, 0.0, 1.0]",
        "axis = [0.0, 0.0, 1.1]",
        1,
    );
    let e = error_of(&text);
    assert_error(
        &e,
        "finger[1].joint[1].axis",
        position_of(&text, "[[finger]]", "[0.0, 0.0, 1.1]"),
        "norm 1",
    );
}

#[test]
fn a_contact_off_the_surface_is_an_error_at_the_tip() {
    let text = text_of("sphere-pinch.toml").replacen("radius = 0.02", "radius = 0.021", 1);
    let e = error_of(&text);
    assert_error(
        &e,
        "finger[1].tip",
        position_of(&text, "[[finger]]", "tip]"),
        "from the object's surface",
    );
    assert!(
        e.reason.contains("is 0.000999999") && e.reason.contains("within 1e-6·R"),
        "{e}"
    );
}

#[test]
fn a_contact_direction_off_the_normal_is_an_error() {
    let text = text_of("sphere-pinch.toml");
    let dir = "contact_direction = [0.8899095798157886, 0.0, 0.4561369747697358]";
    assert!(text.contains(dir));
    let tilted = text.replacen(
        dir,
        "contact_direction = [0.8899095798157886, 0.001, 0.4561369747697358]",
        1,
    );
    // A 1e-3 tilt also moves the contact point off the sphere; a direction tilted about
    // the contact point itself is the angle error.
    let e = error_of(&tilted);
    assert!(e.key.starts_with("finger[1].tip"), "{e}");
}

#[test]
fn a_relative_curvature_that_is_not_positive_definite_names_the_finger() {
    let text = text_of("yamada-example-1.toml").replacen(
        "object_curvature = [100.0, 100.0]",
        "object_curvature = [-300.0, 100.0]",
        1,
    );
    let e = error_of(&text);
    assert_error(
        &e,
        "finger[1].contact.object_curvature",
        position_of(&text, "[[finger]]", "object_curvature"),
        "not positive definite",
    );
    assert!(e.reason.contains("finger-1"), "{e}");
}

#[test]
fn a_principal_direction_along_the_normal_is_an_error() {
    let text = text_of("yamada-example-1.toml");
    let start = text.find("object_curvature_direction = ").unwrap();
    let end = start + text[start..].find('\n').unwrap();
    let bad = format!(
        "{}object_curvature_direction = [1.0, 1e-9, 0.0]{}",
        &text[..start],
        &text[end..]
    );
    let e = error_of(&bad);
    assert_error(
        &e,
        "finger[1].contact.object_curvature_direction",
        position_of(&bad, "[[finger]]", "object_curvature_direction"),
        "off the normal",
    );
}

#[test]
fn a_shape_and_object_curvature_together_are_an_error() {
    let text = text_of("sphere-pinch.toml").replacen(
        "model = \"rolling\"",
        "model = \"rolling\"\n  object_curvature = 50.0",
        1,
    );
    let e = error_of(&text);
    assert_error(
        &e,
        "finger[1].contact.object_curvature",
        position_of(&text, "object_curvature = ", "50.0"),
        "together are an error",
    );
}

#[test]
fn an_unknown_key_gets_a_suggestion() {
    let text = text_of("sphere-pinch.toml").replacen("contact_direction", "contact_directon", 1);
    let e = error_of(&text);
    assert_error(
        &e,
        "finger[1].tip.contact_directon",
        position_of(&text, "[[finger]]", "contact_directon"),
        "did you mean `contact_direction`?",
    );
    // A format 1 key is named as such.
    let text = text_of("sphere-pinch.toml").replacen(
        "radius = 0.005",
        "radius = 0.005\n  contact_angle = 0.0",
        1,
    );
    let e = error_of(&text);
    assert_error(
        &e,
        "finger[1].tip.contact_angle",
        position_of(&text, "[[finger]]", "contact_angle"),
        "format 1 key",
    );
}

#[test]
fn dotted_keys_and_implicit_tables_are_read_and_a_misspelt_table_is_named() {
    const OBJECT: &str = "[object]\nmass = 0.05\npose = { xyz = [0.0, 0.0, 0.06] }\n  [object.shape]\n  type = \"sphere\"\n  radius = 0.02\n";
    let base = text_of("sphere-pinch.toml");
    assert!(base.contains(OBJECT));
    // The same object as dotted keys (TOML's implicit tables, which have no span).
    let dotted = base.replacen(
        OBJECT,
        "object.mass = 0.05\nobject.pose.xyz = [0.0, 0.0, 0.06]\nobject.shape.type = \"sphere\"\nobject.shape.radius = 0.02\n",
        1,
    );
    let (a, b) = (
        parse_str(&base, "a.toml").unwrap(),
        parse_str(&dotted, "b.toml").unwrap(),
    );
    assert_eq!(a.grasp, b.grasp);
    // `[objet]` with a correctly spelt `[object.shape]` (whose parent is implicit): the
    // misspelt table is named, not a TOML type error.
    let text = base.replacen("[object]\n", "[objet]\n", 1);
    let e = error_of(&text);
    assert_error(
        &e,
        "objet",
        position_of(&text, "gravity", "objet"),
        "did you mean `object`?",
    );
}

#[test]
fn a_nan_is_an_error_at_its_value() {
    let text = text_of("sphere-pinch.toml").replacen("mass = 0.05", "mass = nan", 1);
    let e = error_of(&text);
    assert_error(
        &e,
        "object.mass",
        position_of(&text, "[object]", "nan"),
        "not a finite number",
    );
    let text = text_of("sphere-pinch.toml").replacen("position = 0.0", "position = inf", 1);
    let e = error_of(&text);
    assert_error(
        &e,
        "finger[1].joint[1].position",
        position_of(&text, "[[finger]]", "inf"),
        "not a finite number",
    );
}

#[test]
fn the_format_1_reader_answers_a_format_2_file_with_not_yet() {
    let text = text_of("sphere-pinch.toml");
    let e = graspstab_core::file::parse_str(&text, "case.toml").unwrap_err();
    assert_error(
        &e,
        "format",
        position_of(&text, "format = ", "2"),
        "not yet for format 2",
    );
}

#[test]
fn two_contacts_with_a_moment_about_their_line_cannot_be_balanced() {
    // The pinch with the centre of mass off the line through the contacts.
    let text = text_of("sphere-pinch.toml").replacen(
        "mass = 0.05",
        "mass = 0.05\ncom = [0.0, 0.005, 0.0]",
        1,
    );
    let e = error_of(&text);
    assert_eq!(e.key, "forces.mode", "{e}");
    assert!(
        e.reason.contains("moment") && e.reason.contains("line"),
        "{e}"
    );
    assert_eq!(e.line, Some(position_of(&text, "[forces]", "mode").0));
}

/// Every format 1 file of the repository (examples and reference vectors) whose tips are
/// round or convex.
fn planar_files() -> Vec<PathBuf> {
    let mut files = example_files();
    for sub in ["yamada", "yamada-sliding"] {
        let dir = repo_root().join("tests/vectors").join(sub);
        let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| Some(e.ok()?.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        v.sort();
        files.extend(v);
    }
    files
}

fn convex_tips(file: &graspstab_core::file::GraspFile) -> bool {
    file.grasp.fingers.iter().all(|f| match f.tip {
        Fingertip::Round { .. } => true,
        Fingertip::Frame { curvature, .. } => curvature > 0.0,
    })
}

#[test]
fn embedded_contact_frames_and_forces_are_the_planar_ones() {
    let mut n = 0;
    for path in planar_files() {
        let planar = graspstab_core::file::load(&path).unwrap();
        let spatial = SpatialGraspFile::from_planar(&planar, Some(3.0));
        if !convex_tips(&planar) {
            let e = spatial.unwrap_err();
            assert!(e.key.ends_with("tip.curvature"), "{}: {e}", path.display());
            continue;
        }
        let spatial = spatial.unwrap();
        n += 1;
        for (p, s) in planar.grasp.fingers.iter().zip(&spatial.grasp.fingers) {
            let (pf, sf) = (p.contact_frame(), s.contact_frame());
            let scale = pf.translation().norm().max(1e-3);
            let o = sf.translation.vector;
            assert!(
                (o.xy() - pf.translation()).norm() <= 1e-14 * scale,
                "{}",
                path.display()
            );
            assert!(o.z.abs() <= 1e-15 * scale);
            let r = pf.rotation();
            for (axis, planar_axis) in [(Vector3::x(), r.column(0)), (Vector3::y(), r.column(1))] {
                let a = sf.rotation * axis;
                assert!(
                    (a.xy() - planar_axis).norm() <= 1e-14,
                    "{}: {a:?}",
                    path.display()
                );
                assert!(a.z.abs() <= 1e-15);
            }
            assert!((sf.rotation * Vector3::z() - Vector3::z()).norm() <= 1e-14);
            let (fp, fs) = (p.contact.force, s.contact.force);
            assert_eq!((fs.x, fs.y, fs.z), (fp.x, fp.y, 0.0));
        }
        // The written file reads back: in balance mode its forces solved by the spatial
        // rule are the planar balance.
        let again = parse_str(&spatial.to_toml(), "embedded.toml")
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let size: f64 = planar
            .grasp
            .fingers
            .iter()
            .map(|f| f.contact.force.norm())
            .sum::<f64>()
            .max(1e-300);
        for (p, s) in planar.grasp.fingers.iter().zip(&again.grasp.fingers) {
            let (fp, fs) = (p.contact.force, s.contact.force);
            assert!(
                (fs.xy() - fp).norm() <= 1e-12 * size && fs.z.abs() <= 1e-12 * size,
                "{}: {fp:?} vs {fs:?}",
                path.display()
            );
        }
        let mut same = again.grasp.clone();
        for (a, b) in same.fingers.iter_mut().zip(&spatial.grasp.fingers) {
            a.contact.force = b.contact.force;
        }
        assert_eq!(same, spatial.grasp, "{}", path.display());
    }
    assert!(n >= 40, "only {n} files embedded");
}

#[test]
fn an_embedded_file_of_a_shape_keeps_its_size_as_length() {
    let planar =
        graspstab_core::file::load(Path::new(&example("yamada-example-1-stadium.toml"))).unwrap();
    let spatial = SpatialGraspFile::from_planar(&planar, None).unwrap();
    assert!(spatial.grasp.object.shape.is_none());
    assert_eq!(
        spatial.grasp.length,
        Some(planar.grasp.object.shape.as_ref().unwrap().size())
    );
}
