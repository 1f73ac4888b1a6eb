//! The spin about the line through two point contacts (spatial model, "Neutral modes are
//! structural"): it moves no contact point, so along it only the object's weight can change
//! the energy. It is exactly neutral (its column of H is zero and the verdict names it) when
//! the centre of mass lies on the line and no tangential force acts: the weight along the
//! line, or no gravity. With the centre of mass a distance d below a horizontal line its
//! stiffness is the pendulum's m g d. With the weight carried by tangential forces its
//! diagonal entry is zero but it couples with the translation the fingers can follow across
//! the line (the contacts roll off the line against those forces), so it is not neutral.

mod file_support;

use file_support::repo_root;
use graspstab_core::analysis::Options;
use graspstab_core::file::spatial::parse_str;
use graspstab_core::spatial::{self, SpatialAnalysis};
use nalgebra::Vector6;

fn analysis_of(name: &str, edit: impl Fn(String) -> String) -> SpatialAnalysis {
    let path = repo_root().join("examples/spatial").join(name);
    let text = edit(std::fs::read_to_string(&path).unwrap());
    let file = parse_str(&text, name).unwrap();
    spatial::analyse(&file.grasp, &Options::default()).unwrap()
}

/// A unit rotation about the object axis `axis` (the line through the contacts passes
/// through the object origin in both pinch examples), in the chart (x, y, z, θx, θy, θz).
fn spin(axis: usize) -> Vector6<f64> {
    let mut v = Vector6::zeros();
    v[3 + axis] = 1.0;
    v
}

fn assert_named_neutral(a: &SpatialAnalysis, axis: usize, what: &str) {
    let column = a.stiffness * spin(axis);
    let scale = a.stiffness.amax();
    assert!(
        column.amax() <= 1e-12 * scale,
        "{what}: H e = {column:?}, max|H| = {scale:e}"
    );
    assert!(!a.stable(), "{what}");
    assert!(
        a.reasons.iter().any(|r| r.code() == "neutral_direction"),
        "{what}"
    );
    let named = a
        .neutral_directions
        .iter()
        .find(|n| n.name.is_some())
        .unwrap_or_else(|| panic!("{what}: no named neutral direction"));
    assert!(
        named
            .name
            .as_deref()
            .unwrap()
            .starts_with("rotation about the line through the contacts of right and left"),
        "{what}: {:?}",
        named.name
    );
    // The named direction is the spin (up to sign and the D scaling of the chart).
    let d = named.direction;
    let along = d[3 + axis].abs() / d.norm();
    assert!(along > 1.0 - 1e-9, "{what}: {d:?}");
}

#[test]
fn the_spin_is_exactly_neutral_with_the_weight_along_the_contact_line() {
    let a = analysis_of("sphere-pinch-vertical.toml", |t| t);
    // The weight is carried by the normal forces alone.
    for f in &a.fingers {
        let t = (f.force.y.powi(2) + f.force.z.powi(2)).sqrt();
        assert!(t <= 1e-12 * f.force.x.abs(), "{:?}", f.force);
    }
    assert_named_neutral(&a, 2, "vertical pinch");
}

#[test]
fn the_spin_is_exactly_neutral_without_gravity() {
    let a = analysis_of("sphere-pinch.toml", |t| {
        t.replacen("gravity = [0.0, 0.0, -9.8]", "gravity = [0.0, 0.0, 0.0]", 1)
    });
    assert_named_neutral(&a, 0, "horizontal pinch without gravity");
}

#[test]
fn the_spin_has_the_pendulum_stiffness_when_the_centre_of_mass_hangs_below_the_line() {
    let d = 0.003;
    let a = analysis_of("sphere-pinch.toml", |t| {
        t.replacen(
            "mass = 0.05\n",
            &format!("mass = 0.05\ncom = [0.0, 0.0, {}]\n", -d),
            1,
        )
    });
    let expected = 0.05 * 9.8 * d;
    let h = a.stiffness[(3, 3)];
    assert!(
        (h - expected).abs() <= 1e-9 * expected,
        "H_θxθx = {h:e}, m g d = {expected:e}"
    );
    // Above the line it is the inverted pendulum.
    let b = analysis_of("sphere-pinch.toml", |t| {
        t.replacen(
            "mass = 0.05\n",
            &format!("mass = 0.05\ncom = [0.0, 0.0, {d}]\n"),
            1,
        )
    });
    let h = b.stiffness[(3, 3)];
    assert!((h + expected).abs() <= 1e-9 * expected, "H_θxθx = {h:e}");
}

#[test]
fn with_the_weight_on_tangential_forces_the_spin_couples_with_the_sideways_translation() {
    let a = analysis_of("sphere-pinch.toml", |t| t);
    let scale = a.stiffness.amax();
    assert!(
        a.stiffness[(3, 3)].abs() <= 1e-12 * scale,
        "{}",
        a.stiffness[(3, 3)]
    );
    // The coupling with y, the translation across the line that the yaw joints follow,
    // is of the order of the tangential force times the tip radius.
    let coupling = a.stiffness[(1, 3)];
    assert!(coupling.abs() > 1e-3, "H_yθx = {coupling:e}");
    assert!((coupling - a.stiffness[(3, 1)]).abs() <= 1e-12 * scale);
    // So the spin is not a neutral direction: H is indefinite in the (y, θx) plane.
    assert!(
        a.neutral_directions.is_empty(),
        "{:?}",
        a.neutral_directions
    );
    let m = a.stiffness[(1, 1)] * a.stiffness[(3, 3)] - coupling * coupling;
    assert!(m < 0.0);
}
