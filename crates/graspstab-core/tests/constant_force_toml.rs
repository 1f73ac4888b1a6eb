//! The constant-force TOML input (`docs/constant-force.md`): the example files, the JSON
//! report, and every class of input error, each naming the file, key and reason.
#![cfg(feature = "toml")]

use std::path::PathBuf;

use graspstab_core::constant_force::{analyse_toml, ConstantForceFileError, Role};

fn example(name: &str) -> (String, String) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (text, format!("examples/{name}"))
}

const SQUEEZE: &str = "format = 1
mass = 0.1
gravity = [0.0, -9.8]

[[contact]]
point = [0.02, 0.0]
force = [-10.0, 0.49]

[[contact]]
point = [-0.02, 0.0]
force = [10.0, 0.49]
";

fn error(text: &str) -> ConstantForceFileError {
    analyse_toml(text, "case.toml").expect_err("an invalid file")
}

/// The error names the file, the key and a reason containing `reason`, at `line` if given.
fn expect(text: &str, key: &str, reason: &str, line: Option<usize>) {
    let e = error(text);
    assert_eq!(e.file, "case.toml");
    assert_eq!(e.key, key, "{e}");
    assert!(
        e.reason.contains(reason),
        "reason of {e:?} lacks {reason:?}"
    );
    if line.is_some() {
        assert_eq!(e.line, line, "{e}");
    }
    let shown = e.to_string();
    assert!(shown.starts_with("case.toml") && shown.contains(key) && shown.contains(&e.reason));
}

#[test]
fn the_planar_squeeze_example() {
    let (text, origin) = example("constant-force-planar-squeeze.toml");
    let r = analyse_toml(&text, &origin).unwrap();
    let a = &r.analysis;
    assert_eq!((r.given, a.dim, a.n), ("forces", 2, 2));
    assert!((a.stiffness[(0, 0)] + 0.4).abs() < 1e-15);
    assert!((a.alpha[0] + 0.8).abs() < 1e-15 && a.k_gravity[(0, 0)].abs() < 1e-15);
    assert!(!a.verdict.stable);
    let json = serde_json::to_value(&r).unwrap();
    for key in [
        "K",
        "eigenvalues",
        "eigenvectors",
        "f_G",
        "f_I",
        "alpha",
        "K_G",
        "K_I",
        "gamma",
        "verdict",
    ] {
        assert!(json.get(key).is_some(), "report lacks {key}");
    }
    assert_eq!(json["name"], "yamada-example-1-constant-forces");
    assert_eq!(json["file"], origin.as_str());
    assert_eq!(json["eigenvectors"][0][0], 1.0);
    assert_eq!(
        json["verdict"]["internal_linear"]["role"],
        "necessary_and_sufficient"
    );
}

#[test]
fn the_planar_springs_example_is_stable() {
    let (text, origin) = example("constant-force-planar-springs.toml");
    let r = analyse_toml(&text, &origin).unwrap();
    let a = &r.analysis;
    assert_eq!(r.given, "alpha");
    assert!(
        (a.k_internal[(0, 0)] - 0.25).abs() < 1e-12,
        "K_I = (1/3) Σ α"
    );
    assert!(
        (a.k_gravity[(0, 0)] - 0.01 * 0.2 * 9.81).abs() < 1e-12,
        "K_G = ρ_cᵀ f_c"
    );
    assert!((&a.alpha - nalgebra::DVector::from_vec(vec![0.3, 0.2, 0.25])).amax() < 1e-12);
    assert!(a.verdict.stable && a.verdict.equilibrium);
}

#[test]
fn the_spatial_tripod_example_keeps_the_paper_order() {
    let (text, origin) = example("constant-force-spatial-tripod.toml");
    let r = analyse_toml(&text, &origin).unwrap();
    let a = &r.analysis;
    assert_eq!(a.pairs, vec![(2, 3), (3, 1), (1, 2)]);
    assert!((&a.alpha - nalgebra::DVector::from_vec(vec![0.5, 0.5, -0.3])).amax() < 1e-12);
    assert!(a.coplanar && a.verdict.equilibrium);
    assert_eq!(a.verdict.gravity.role, Role::NecessaryAndSufficient);
    let q = a.verdict.internal_quadric.as_ref().unwrap();
    assert_eq!(q.role, Role::NecessaryAndSufficient);
    let gamma = a.gamma.unwrap();
    assert!((gamma - 0.5 * a.gamma_form.unwrap()).abs() < 1e-12);
    let eq30 = a.eq30_eigenvalues.as_ref().unwrap();
    assert!((eq30 - &a.k_internal_eigenvalues).amax() < 1e-12);
    // The verdict follows the eigenvalues of K.
    assert_eq!(a.verdict.stable, a.eigenvalues.min() > 0.0);
    eprintln!(
        "tripod: K eigenvalues {:?}, K_I eigenvalues {:?}, λ₁ {}, γ {gamma}, stable {}",
        a.eigenvalues.as_slice(),
        a.k_internal_eigenvalues.as_slice(),
        a.lambda1,
        a.verdict.stable
    );
}

#[test]
fn the_spatial_forces_example_is_the_n4_vector() {
    let (text, origin) = example("constant-force-spatial-forces.toml");
    let a = analyse_toml(&text, &origin).unwrap().analysis;
    let want = [
        -0.5517156745473468,
        -0.49267796906506833,
        0.23710166795545357,
    ];
    for (got, want) in a.eigenvalues.iter().zip(want) {
        assert!((got - want).abs() < 1e-9 * 0.56, "{got} vs {want}");
    }
    assert!(!a.coplanar && !a.verdict.stable);
    assert_eq!(
        a.verdict.internal_quadric.as_ref().unwrap().role,
        Role::NotApplicable
    );
}

#[test]
fn syntax_and_structure_errors() {
    let e = error("format = 1\nmass = = 2\n");
    assert_eq!((e.line, e.key.as_str()), (Some(2), ""), "{e}");
    expect(
        "mass = 0.0\n[[contact]]\npoint = [0.0, 0.0]\n",
        "format",
        "missing",
        None,
    );
    expect(
        &SQUEEZE.replace("format = 1", "format = 2"),
        "format",
        "unsupported format 2",
        Some(1),
    );
    expect(
        &SQUEEZE.replace("format = 1", "format = 1\nkind = \"grasp\""),
        "kind",
        "constant-force",
        Some(2),
    );
    expect(
        &SQUEEZE.replace("mass = 0.1", "mas = 0.1"),
        "mas",
        "did you mean `mass`",
        Some(2),
    );
    expect(
        &SQUEEZE.replacen("force =", "forse =", 1),
        "contact[1].forse",
        "did you mean `force`",
        Some(7),
    );
    expect("format = 1\n[[finger]]\n", "finger", "grasp file", None);
    expect("format = 1\n", "contact", "missing", None);
    expect(
        "format = 1\ncontact = 3\n",
        "contact",
        "array of tables",
        Some(2),
    );
    expect(
        &SQUEEZE.replace("mass = 0.1", "mass = \"heavy\""),
        "mass",
        "must be a number, got string",
        Some(2),
    );
    expect(
        &SQUEEZE.replace("[0.02, 0.0]", "[0.02, nan]"),
        "contact[1].point[1]",
        "finite",
        Some(6),
    );
    expect(
        &SQUEEZE.replace("[-0.02, 0.0]", "[-0.02, 0.0, 1.0]"),
        "contact[2].point",
        "expected 2",
        Some(10),
    );
    expect(
        &SQUEEZE.replace("gravity = [0.0, -9.8]", ""),
        "gravity",
        "required when mass",
        None,
    );
    expect(
        &SQUEEZE.replace("mass = 0.1", "mass = 0.1\ndim = 4"),
        "dim",
        "2 or 3",
        Some(3),
    );
    expect(
        &SQUEEZE
            .replace("name", "x")
            .replace("format = 1", "format = 1\nname = 3"),
        "name",
        "string",
        Some(2),
    );
}

#[test]
fn load_errors() {
    let no_forces = SQUEEZE
        .replace("force = [-10.0, 0.49]\n", "")
        .replace("force = [10.0, 0.49]\n", "");
    expect(&no_forces, "internal", "load is missing", None);
    let partial = SQUEEZE.replace("force = [10.0, 0.49]\n", "");
    expect(&partial, "contact[2]", "has no `force`", Some(9));
    let both = format!("{SQUEEZE}\n[internal]\nalpha = [-0.8]\n");
    expect(&both, "internal", "not both", Some(13));
    let springs = format!("{no_forces}\n[internal]\nalfa = [-0.8]\n");
    expect(&springs, "internal.alfa", "did you mean `alpha`", None);
    let springs = format!("{no_forces}\n[internal]\nalpha = [-0.8, 0.1]\n");
    expect(&springs, "internal.alpha", "2 values for 1 pairs", None);
    let springs = format!("{no_forces}\n[internal]\nalpha = [-0.8]\npairs = [[1, 1]]\n");
    expect(&springs, "internal.pairs[0]", "itself", None);
    let springs = format!("{no_forces}\n[internal]\nalpha = [-0.8]\npairs = [[1, 2], [2, 1]]\n");
    expect(&springs, "internal.pairs", "2 pairs for 1 values", None);
    let springs = format!("{no_forces}\n[internal]\nalpha = [-0.8]\npairs = [[0, 2]]\n");
    expect(&springs, "internal.pairs[0]", "i, j ≥ 1", None);
    // Four planar contacts: six α, five internal forces; α_12 alone is not realisable.
    let four = "format = 1\n[[contact]]\npoint = [0.02, 0.0]\n[[contact]]\npoint = [0.0, 0.03]\n\
        [[contact]]\npoint = [-0.02, 0.0]\n[[contact]]\npoint = [0.01, -0.02]\n\
        [internal]\nalpha = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n";
    expect(four, "internal.alpha", "no forces have these α", None);
}

#[test]
fn physical_errors_point_at_their_key() {
    let coincident = SQUEEZE.replace("[-0.02, 0.0]", "[0.02, 0.0]");
    expect(
        &coincident,
        "contact[2].point",
        "coincides with contact[1]",
        Some(10),
    );
    let one = "format = 1\n[[contact]]\npoint = [0.02, 0.0]\nforce = [0.0, 0.0]\n";
    expect(one, "contacts", "at least 2", Some(2));
    expect(
        &SQUEEZE.replace("mass = 0.1", "mass = -0.1"),
        "mass",
        "≥ 0",
        Some(2),
    );
    // Two spatial contacts whose line misses the plane of gravity and the centre of mass.
    let two = "format = 1\nmass = 0.1\ngravity = [0.0, 0.0, -9.8]\n\
        [[contact]]\npoint = [0.02, 0.01, 0.0]\nforce = [0.0, 0.0, 0.49]\n\
        [[contact]]\npoint = [-0.02, 0.01, 0.0]\nforce = [0.0, 0.0, 0.49]\n";
    expect(two, "gravity", "cannot hold the weight", Some(3));
    // On the line through the centre of mass the weight has no moment about it: the two
    // contacts are analysed (K = 0: the forces pass through the centre of mass).
    let two = two.replace("0.01, 0.0]", "0.0, 0.0]");
    let report = analyse_toml(&two, "case.toml").unwrap();
    assert_eq!((report.analysis.dim, report.analysis.n), (3, 2));
    assert!(report.analysis.stiffness.amax() == 0.0 && !report.analysis.verdict.stable);
}
