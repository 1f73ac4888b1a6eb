//! Errors name the input to blame and the real cause (issue: a key not in the file, a
//! stability boundary that is an overflow), and the constant-force verdict keeps what
//! fails (`reasons`) apart from what holds (`notes`), naming a part of K by its sign.

#![cfg(feature = "toml")]

use graspstab_core::constant_force::{analyse_planar, analyse_spatial};
use graspstab_core::file::parse_str;
use nalgebra::{Vector2, Vector3};

fn example_1() -> String {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/yamada-example-1.toml"
    );
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn a_mass_whose_weight_overflows_blames_object_mass() {
    let text = example_1().replacen("mass = 0.5", "mass = 1e308", 1);
    assert!(text.contains("mass = 1e308"));
    let err = parse_str(&text, "ex1.toml").unwrap_err();
    // m_o g = 9.8e308 overflows: the key is the mass (line of `mass`), not a force the
    // file does not contain.
    assert_eq!(err.key, "object.mass", "{err}");
    let line = text
        .lines()
        .position(|l| l.starts_with("mass = 1e308"))
        .unwrap()
        + 1;
    assert_eq!(err.line, Some(line));
    assert!(
        err.reason.contains("overflows") && err.reason.contains("object.mass = 1e308"),
        "{err}"
    );
    // The largest mass that does not overflow still reads.
    let text = example_1().replacen("mass = 0.5", "mass = 1e300", 1);
    assert!(parse_str(&text, "ex1.toml").is_ok());
}

#[test]
fn setting_such_a_mass_in_a_sweep_blames_it_too() {
    let mut file = parse_str(&example_1(), "ex1.toml").unwrap();
    let err = file.set("object.mass", 1e308).unwrap_err();
    assert_eq!(err.key, "object.mass", "{err}");
    assert!(err.reason.contains("overflows"), "{err}");
    // The file is left as it was.
    assert_eq!(file.get("object.mass").unwrap(), vec![0.5]);
}

#[test]
fn a_tip_radius_whose_curvature_overflows_says_so() {
    for name in ["yamada-example-1.toml", "yamada-example-1-sliding.toml"] {
        let path = format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(path).unwrap();
        let text = text.replacen("radius = 0.005", "radius = 1e-300", 1);
        let file = parse_str(&text, name).unwrap();
        let err = file.analyse(&Default::default()).unwrap_err();
        assert_eq!(err.key, "finger[1].tip.radius", "{name}: {err}");
        assert!(
            err.reason.contains("κ_f = 1e300")
                || err.reason.contains("κ_f = 9.999999999999999e299"),
            "{err}"
        );
        assert!(err.reason.contains("overflow"), "{err}");
        assert!(!err.reason.contains("stability boundary"), "{name}: {err}");
    }
}

#[test]
fn constant_force_reasons_are_the_failures_and_notes_the_rest() {
    // Yamada Example 1 as constant forces: squeezing, K = K_I = α_12/2 = −0.4 (1×1).
    let pts = [Vector2::new(0.02, 0.0), Vector2::new(-0.02, 0.0)];
    let f = [Vector2::new(-10.0, 0.49), Vector2::new(10.0, 0.49)];
    let v = analyse_planar(&pts, &f, 0.1, Vector2::new(0.0, -9.8))
        .unwrap()
        .verdict;
    assert!(!v.stable);
    // (22) holds (ρ_cᵀ f_c = 0): a note. (27) fails: a reason.
    assert!(
        v.notes.iter().any(|n| n.starts_with("(22)")),
        "{:?}",
        v.notes
    );
    assert!(
        v.reasons.iter().all(|r| !r.starts_with("(22)")),
        "{:?}",
        v.reasons
    );
    assert!(
        v.reasons.iter().any(|r| r.starts_with("(27)")),
        "{:?}",
        v.reasons
    );
    // A negative 1×1 matrix is negative, not indefinite.
    assert!(
        v.reasons
            .iter()
            .any(|r| r == "K_I is negative (eigenvalues [-0.4] N·m/rad)"),
        "{:?}",
        v.reasons
    );
    assert!(v
        .reasons
        .iter()
        .chain(&v.notes)
        .all(|r| !r.contains("indefinite")));

    // Pulling apart: stable, so nothing is a reason.
    let f = [Vector2::new(10.0, 0.49), Vector2::new(-10.0, 0.49)];
    let v = analyse_planar(&pts, &f, 0.1, Vector2::new(0.0, -9.8))
        .unwrap()
        .verdict;
    assert!(v.stable && v.reasons.is_empty(), "{:?}", v.reasons);
    assert!(v
        .notes
        .iter()
        .any(|n| n.starts_with("K is positive definite")));
}

#[test]
fn an_indefinite_part_is_still_called_indefinite() {
    // Four contacts out of one plane squeezing the body along their own radii: K_I has
    // eigenvalues of both signs.
    let pts = [
        Vector3::new(0.03, 0.0, -0.01),
        Vector3::new(-0.03, 0.0, -0.01),
        Vector3::new(0.0, 0.03, 0.01),
        Vector3::new(0.0, -0.03, 0.01),
    ];
    let f = [
        Vector3::new(-10.0, 0.0, 0.0),
        Vector3::new(10.0, 0.0, 0.0),
        Vector3::new(0.0, 10.0, 0.0),
        Vector3::new(0.0, -10.0, 0.0),
    ];
    let a = analyse_spatial(&pts, &f, 0.0, Vector3::zeros()).unwrap();
    let eig = a.k_internal_eigenvalues.as_slice().to_vec();
    let (lo, hi) = eig
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    assert!(lo < 0.0 && hi > 0.0, "{eig:?}");
    let text = a
        .verdict
        .reasons
        .iter()
        .chain(&a.verdict.notes)
        .cloned()
        .collect::<Vec<_>>()
        .join("\n");
    assert!(text.contains("K_I is indefinite"), "{text}");
}
