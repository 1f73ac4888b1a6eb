//! Format 2 (spatial) grasp files on the command line: `eval` prints the spatial report,
//! `check` the summary with the neutral and blocked directions in words, every other
//! command answers with the "not yet for format 2" error, and `embed` then `eval` gives
//! the planar analysis in the (x, y, θ_z) block.

mod common;

use common::{example, graspstab, json_of, max_abs, numbers, repo_root, stdout_of};
use predicates::prelude::*;
use serde_json::Value;

fn spatial(name: &str) -> String {
    example(&format!("spatial/{name}"))
        .to_str()
        .unwrap()
        .to_owned()
}

fn text_of(name: &str) -> String {
    std::fs::read_to_string(spatial(name)).unwrap()
}

/// `graspstab ARGS` with `stdin`, expecting success: stdout.
fn stdout_with_stdin(args: &[&str], stdin: &str) -> String {
    let out = graspstab()
        .args(args)
        .write_stdin(stdin.to_owned())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "graspstab {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn eval_stdin(text: &str) -> Value {
    serde_json::from_str(&stdout_with_stdin(&["eval", "-"], text)).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

/// The names of the report's neutral directions.
fn neutral_names(r: &Value) -> Vec<String> {
    r["neutral_directions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["name"].as_str().unwrap().to_owned())
        .collect()
}

fn reason_codes(r: &Value) -> Vec<String> {
    r["reasons"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["code"].as_str().unwrap().to_owned())
        .collect()
}

/// The shipped format 2 examples (`examples/spatial/`).
const SPATIAL_EXAMPLES: [&str; 5] = [
    "sphere-pinch.toml",
    "sphere-pinch-vertical.toml",
    "ellipsoid-three-finger.toml",
    "cylinder-sliding.toml",
    "yamada-example-1.toml",
];

#[test]
fn every_spatial_example_verifies_against_the_exact_energy() {
    // Example 1 embedded included: its planar fingers block z and θ_y, and the verifier
    // bends the rays they cannot follow straight.
    for name in SPATIAL_EXAMPLES {
        graspstab()
            .args(["verify", &spatial(name)])
            .assert()
            .success()
            .stdout(predicate::str::contains("within 1e-5: agree"))
            .stderr(predicate::str::is_empty());
    }
}

#[test]
fn eval_prints_the_contract_keys_with_their_sizes_for_every_example() {
    for name in SPATIAL_EXAMPLES {
        let r = json_of(&["eval", &spatial(name)]);
        assert_eq!(r["format"], 2, "{name}");
        assert!(r["chart"]
            .as_str()
            .unwrap()
            .starts_with("translation in the initial object frame"));
        assert_eq!(numbers(&r["wrench"]).len(), 6, "{name}");
        assert_eq!(r["stiffness"].as_array().unwrap().len(), 6, "{name}");
        assert_eq!(numbers(&r["stiffness"]).len(), 36, "{name}");
        let m = r["free_dimension"].as_u64().unwrap() as usize;
        assert_eq!(r["feasible_basis"].as_array().unwrap().len(), m, "{name}");
        assert_eq!(r["blocked_directions"].as_array().unwrap().len(), 6 - m);
        assert_eq!(numbers(&r["eigenvalues"]).len(), m, "{name}");
        assert_eq!(numbers(&r["scaled_eigenvalues"]).len(), m, "{name}");
        assert_eq!(r["eigenvectors"].as_array().unwrap().len(), m, "{name}");
        assert_eq!(r["equilibrium"], true, "{name}");
        for finger in r["fingers"].as_array().unwrap() {
            assert_eq!(numbers(&finger["force"]).len(), 3, "{name}");
            assert_eq!(numbers(&finger["wrench"]).len(), 6, "{name}");
            assert_eq!(numbers(&finger["stiffness"]).len(), 36, "{name}");
            let n = finger["n_joints"].as_u64().unwrap() as usize;
            assert_eq!(numbers(&finger["joint_torques"]).len(), n, "{name}");
        }
        // The margin's parts add up to it (spatial::why).
        let why = &r["why"];
        let margin = f(&r["scaled_eigenvalues"][0]);
        assert!(
            (f(&why["margin"]) - margin).abs() <= 1e-9 * margin.abs(),
            "{name}"
        );
        assert!(
            (f(&why["total"]) - margin).abs() <= 1e-6 * margin.abs(),
            "{name}"
        );
        assert!(r["warnings"].as_array().unwrap().is_empty(), "{name}");
    }
}

#[test]
fn the_embedded_example_1_blocks_z_and_the_tilt_and_its_contact_line_spin_is_neutral() {
    let r = json_of(&["eval", &spatial("yamada-example-1.toml")]);
    assert_eq!(r["free_dimension"], 4);
    assert_eq!(r["stable"], false);
    // The planar margin of Example 1 (README, format 1): -67.5816 N/m.
    assert!((f(&r["scaled_eigenvalues"][0]) + 67.5816).abs() < 1e-4);
    assert_eq!(
        neutral_names(&r),
        ["rotation about the line through the contacts of finger-1 and finger-2"]
    );
    assert_eq!(
        reason_codes(&r),
        ["non_positive_eigenvalue", "neutral_direction"]
    );
    let text = stdout_of(&["check", &spatial("yamada-example-1.toml")]);
    for needle in [
        "feasible directions: 4 of 6",
        "blocked directions (held rigidly by the rolling contacts):\n  - translation along the z axis\n  - rotation about the y axis through the object origin\n",
        "margin (smallest scaled eigenvalue): -67.5816 N/m",
        "neutral directions (zero stiffness):\n  - rotation about the line through the contacts of finger-1 and finger-2 (scaled eigenvalue",
        "verdict: NOT stable\n",
        "the grasp does not resist rotation about the line through the contacts of finger-1 and finger-2",
        "contact force Lf f    [-10, 2.45, 0] N (solved; presses)",
        "stability condition   eigenvalues [0.981397] (holds)",
        "friction              needs mu >= 0.245",
        "warnings: none",
    ] {
        assert!(text.contains(needle), "missing `{needle}` in:\n{text}");
    }
}

#[test]
fn the_sphere_pinch_spin_about_its_contact_line_has_no_stiffness_and_is_named_without_gravity() {
    let r = json_of(&["eval", &spatial("sphere-pinch.toml")]);
    assert_eq!(r["free_dimension"], 6);
    assert_eq!(r["stable"], false);
    // It tips about y (the pitch joints cannot hold it): margin -58.03 N/m.
    let margin = f(&r["scaled_eigenvalues"][0]);
    assert!((margin + 58.0275).abs() < 1e-3, "{margin}");
    // The spin about the line through the contacts (the object's x axis through the
    // centre of mass) costs no energy: H[θx][θx] is zero to round-off ...
    let h = numbers(&r["stiffness"]);
    assert!(h[3 * 6 + 3].abs() <= 1e-15 * max_abs(&h), "{}", h[21]);
    // ... but with the weight carried by tangential forces it couples with the sideways
    // translation y (the contacts roll off the line), so it is no eigenvector: not neutral.
    assert!(neutral_names(&r).is_empty());
    assert!(h[6 + 3].abs() > 1e-3, "H[y][θx] = {}", h[9]);
    // Without gravity the spin is exactly neutral, and named.
    let weightless = text_of("sphere-pinch.toml")
        .replace("gravity = [0.0, 0.0, -9.8]", "gravity = [0.0, 0.0, 0.0]");
    let r0 = eval_stdin(&weightless);
    assert_eq!(
        neutral_names(&r0),
        ["rotation about the line through the contacts of right and left"]
    );
    assert!(reason_codes(&r0).contains(&"neutral_direction".to_owned()));
    let text = stdout_with_stdin(&["check", "-"], &weightless);
    assert!(
        text.contains("neutral directions (zero stiffness):\n  - rotation about the line through the contacts of right and left"),
        "{text}"
    );
    let text = stdout_of(&["check", &spatial("sphere-pinch.toml")]);
    for needle in [
        "object: mass 0.05 kg, centre of mass [0, 0, 0] m (object frame), sphere of radius 0.02 m",
        "contact force Lf f    [-5, 0, -0.245] N (solved; presses)",
        "stability condition   none: no free motion at a fixed object (holds)",
        "friction              sqrt(f_y^2 + f_z^2)/|f_x| = 0.049 vs mu = 0.8 (inside the cone)",
        "blocked directions: none",
        "margin (smallest scaled eigenvalue): -58.0275 N/m",
        "the stiffness is negative along rotation about the y axis",
    ] {
        assert!(text.contains(needle), "missing `{needle}` in:\n{text}");
    }
}

#[test]
fn the_ellipsoid_and_the_cylinder_are_unstable_with_their_own_directions() {
    let r = json_of(&["eval", &spatial("ellipsoid-three-finger.toml")]);
    assert_eq!(r["free_dimension"], 6);
    assert_eq!(r["stable"], false);
    assert!(f(&r["scaled_eigenvalues"][0]) < 0.0 && f(&r["scaled_eigenvalues"][1]) > 0.0);
    assert_eq!(reason_codes(&r), ["non_positive_eigenvalue"]);
    // Three-joint rolling fingers have no free motion at a fixed object.
    for finger in r["fingers"].as_array().unwrap() {
        assert!(finger["stability_condition"].as_array().unwrap().is_empty());
        assert!(f(&finger["friction_ratio"]) < 0.08 && f(&finger["friction"]) == 1.0);
    }
    let r = json_of(&["eval", &spatial("cylinder-sliding.toml")]);
    assert_eq!(r["free_dimension"], 6);
    assert_eq!(r["stable"], false);
    let scaled = numbers(&r["scaled_eigenvalues"]);
    assert_eq!(scaled.iter().filter(|v| **v < 0.0).count(), 3, "{scaled:?}");
    // Frictionless contacts on a cylinder's side do not resist the spin about its axis.
    assert_eq!(
        neutral_names(&r),
        ["rotation about the z axis through the object origin"]
    );
    for finger in r["fingers"].as_array().unwrap() {
        assert_eq!(finger["contact"], "sliding");
        assert_eq!(numbers(&finger["stability_condition_eigenvalues"]).len(), 2);
        assert_eq!(finger["stable"], true);
    }
    let text = stdout_of(&["check", &spatial("cylinder-sliding.toml")]);
    assert!(
        text.contains("friction              none: a sliding contact is frictionless"),
        "{text}"
    );
    // An axis in words has no "-0.0000" for a component that rounds to zero.
    assert!(
        text.contains("translation along the axis [0.9880, -0.1543, 0.0000]")
            && !text.contains("-0.0000"),
        "{text}"
    );
    assert!(
        text.contains("cylinder of radius 0.02 m, length 0.12 m"),
        "{text}"
    );
}

#[test]
fn friction_warnings_are_given_as_for_format_1() {
    // A light squeeze without `friction`: each contact needs mu = 0.245 / 0.1 > 1.
    let text = text_of("sphere-pinch.toml")
        .replace("friction = 0.8\n", "")
        .replace("grip = 5.0", "grip = 0.1");
    let r = eval_stdin(&text);
    let warnings = r["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert_eq!(warnings[0]["code"], "required_friction");
    assert_eq!(warnings[0]["key"], "finger[1].contact.friction");
    assert!((f(&r["fingers"][0]["friction_ratio"]) - 2.45).abs() < 1e-9);
    let out = stdout_with_stdin(&["check", "-"], &text);
    assert!(
        out.contains("warnings:\n  - <stdin>:")
            && out.contains("finger[1].contact.friction: finger[1] 'right' needs mu >= 2.4500"),
        "{out}"
    );
    assert!(out.contains("no `friction` given: assumed not to slip (warned above mu = 1)"));
    // A sliding contact's friction is ignored, with a warning.
    let text = text_of("cylinder-sliding.toml").replacen(
        "model = \"sliding\"",
        "model = \"sliding\"\n  friction = 0.5",
        1,
    );
    let r = eval_stdin(&text);
    assert_eq!(r["warnings"][0]["code"], "friction_ignored");
    // A friction cone the force leaves makes the grasp not stable.
    let text =
        text_of("ellipsoid-three-finger.toml").replacen("friction = 1.0", "friction = 0.05", 1);
    let r = eval_stdin(&text);
    assert!(reason_codes(&r).contains(&"outside_friction_cone".to_owned()));
    let out = stdout_with_stdin(&["check", "-"], &text);
    assert!(out.contains("vs mu = 0.05 (OUTSIDE the cone)"), "{out}");
}

#[test]
fn a_bad_format_2_file_gives_file_line_column_key_and_reason_with_exit_code_1() {
    let text = text_of("sphere-pinch.toml").replacen("contact_direction", "contact_directon", 1);
    let line = text
        .lines()
        .position(|l| l.contains("contact_directon"))
        .unwrap()
        + 1;
    for command in ["eval", "check"] {
        graspstab()
            .args([command, "-"])
            .write_stdin(text.clone())
            .assert()
            .code(1)
            .stdout(predicate::str::is_empty())
            .stderr(predicate::str::contains(format!(
                "<stdin>:{line}:3: finger[1].tip.contact_directon: unknown key"
            )))
            .stderr(predicate::str::contains(
                "did you mean `contact_direction`?",
            ));
    }
    // A contact off the sphere: the reason names the distance.
    let dir = std::env::temp_dir().join(format!("graspstab-spatial-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("off.toml");
    std::fs::write(
        &path,
        text_of("sphere-pinch.toml").replacen("radius = 0.02", "radius = 0.021", 1),
    )
    .unwrap();
    graspstab()
        .args(["eval", path.to_str().unwrap()])
        .assert()
        .code(1)
        .stderr(predicate::str::contains(format!("{}:", path.display())))
        .stderr(predicate::str::contains("finger[1]"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn several_files_of_both_formats_give_one_array() {
    let v = json_of(&[
        "eval",
        example("yamada-example-1.toml").to_str().unwrap(),
        &spatial("yamada-example-1.toml"),
    ]);
    let items = v.as_array().unwrap();
    assert_eq!(items[0]["report_format"], 1);
    assert_eq!(items[1]["format"], 2);
    assert!(items[1]["file"]
        .as_str()
        .unwrap()
        .ends_with("spatial/yamada-example-1.toml"));
}

#[test]
fn sensitivity_is_not_yet_for_format_2() {
    graspstab()
        .args(["eval", "--sensitivity", &spatial("sphere-pinch.toml")])
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "sphere-pinch.toml: format: not yet for format 2",
        ));
}

#[test]
fn every_other_command_answers_not_yet_for_format_2_naming_the_file_and_itself() {
    let dir = std::env::temp_dir().join(format!("graspstab-notyet-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = spatial("sphere-pinch.toml");
    let line = text_of("sphere-pinch.toml")
        .lines()
        .position(|l| l.starts_with("format = 2"))
        .unwrap()
        + 1;
    let out = |name: &str| dir.join(name).to_str().unwrap().to_owned();
    let (svg, xml, toml) = (out("p.svg"), out("p.xml"), out("p.toml"));
    let runs: Vec<(&str, Vec<&str>)> = vec![
        ("optimize", vec!["optimize", &file]),
        ("plan", vec!["plan", &file]),
        ("place", vec!["place", &file, "-o", &toml]),
        ("sweep", vec!["sweep", &file, "--vary", "object.mass=0:1:3"]),
        (
            "boundary",
            vec!["boundary", &file, "--vary", "object.mass=0:1:3"],
        ),
        ("draw", vec!["draw", &file, "-o", &svg]),
        ("export", vec!["export", "mjcf", &file, "-o", &xml]),
    ];
    for (command, args) in runs {
        graspstab()
            .args(&args)
            .assert()
            .code(1)
            .stdout(predicate::str::is_empty())
            .stderr(predicate::str::contains(format!(
                "{file}:{line}:10: format: not yet for format 2: `graspstab {command}` reads format 1 (planar) grasp files"
            )))
            .stderr(predicate::str::contains("`graspstab eval`, `graspstab check` and `graspstab verify` analyse it"));
    }
    // `verify` reads format 2 (the spatial exact-energy verifier): no "not yet".
    graspstab()
        .args(["verify", &file])
        .assert()
        .success()
        .stdout(predicate::str::contains("within 1e-5: agree"))
        .stderr(predicate::str::is_empty());
    for written in [&svg, &xml, &toml] {
        assert!(
            !std::path::Path::new(written).exists(),
            "{written} was written"
        );
    }
    // `forces` reads constant-force files, not grasp files of either format: it says so.
    graspstab()
        .args(["forces", &file])
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "this looks like a grasp file: use `graspstab eval`",
        ));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The (x, y, θ_z) entries of a spatial 6-vector, or rows and columns of a 6×6 matrix.
const PLANAR: [usize; 3] = [0, 1, 5];

fn planar_block(m: &[f64]) -> Vec<f64> {
    PLANAR
        .iter()
        .flat_map(|&r| PLANAR.iter().map(move |&c| m[6 * r + c]))
        .collect()
}

fn cross_block(m: &[f64]) -> Vec<f64> {
    PLANAR
        .iter()
        .flat_map(|&r| [2, 3, 4].into_iter().map(move |c| m[6 * r + c]))
        .collect()
}

fn assert_within(ours: &[f64], theirs: &[f64], scale: f64, what: &str) {
    assert_eq!(ours.len(), theirs.len(), "{what}");
    for (a, b) in ours.iter().zip(theirs) {
        assert!(
            (a - b).abs() <= 1e-12 * scale,
            "{what}: {a} vs {b} (scale {scale})\n{ours:?}\n{theirs:?}"
        );
    }
}

#[test]
fn embed_then_eval_gives_the_planar_eval_in_the_planar_block_within_1e_12() {
    let mut n = 0;
    for name in [
        "yamada-example-1.toml",
        "yamada-example-2.toml",
        "yamada-example-3.toml",
        "yamada-example-4.toml",
        "yamada-example-5.toml",
        "yamada-example-6.toml",
        "yamada-example-1-sliding.toml",
        "yamada-example-1-stadium.toml",
        "three-finger-prismatic.toml",
        "two-joint-fingers.toml",
        "four-joint-redundant.toml",
    ] {
        let path = example(name);
        let planar = json_of(&["eval", path.to_str().unwrap()]);
        let embedded = stdout_of(&["embed", path.to_str().unwrap()]);
        let space = eval_stdin(&embedded);
        let h2 = numbers(&planar["stiffness"]);
        let h3 = numbers(&space["stiffness"]);
        let scale = max_abs(&h2);
        assert_within(&planar_block(&h3), &h2, scale, &format!("{name}: H"));
        assert_within(
            &cross_block(&h3),
            &[0.0; 9],
            scale,
            &format!("{name}: H cross"),
        );
        let forces: f64 = planar["fingers"]
            .as_array()
            .unwrap()
            .iter()
            .map(|fi| {
                numbers(&fi["force"])
                    .iter()
                    .map(|x| x * x)
                    .sum::<f64>()
                    .sqrt()
            })
            .sum();
        let g2 = numbers(&planar["wrench"]);
        let g3 = numbers(&space["wrench"]);
        let g3: Vec<f64> = PLANAR.iter().map(|&i| g3[i]).collect();
        assert_within(&g3, &g2, max_abs(&g2) + forces, &format!("{name}: G"));
        for (k, (a, b)) in planar["fingers"]
            .as_array()
            .unwrap()
            .iter()
            .zip(space["fingers"].as_array().unwrap())
            .enumerate()
        {
            let (hk2, hk3) = (numbers(&a["stiffness"]), numbers(&b["stiffness"]));
            assert_within(&planar_block(&hk3), &hk2, scale, &format!("{name}: H_{k}"));
            let f3 = numbers(&b["force"]);
            assert_within(
                &f3[..2],
                &numbers(&a["force"]),
                forces,
                &format!("{name}: f_{k}"),
            );
        }
        n += 1;
    }
    assert_eq!(n, 11);
}

#[test]
fn the_readme_shows_each_spatial_examples_check_output_as_it_is() {
    let readme = std::fs::read_to_string(repo_root().join("README.md")).unwrap();
    for name in SPATIAL_EXAMPLES {
        let marker = format!("`graspstab check examples/spatial/{name}` ends with:");
        let after = readme
            .split_once(&marker)
            .unwrap_or_else(|| panic!("the README shows `{marker}`"))
            .1;
        let block = after
            .split_once("```text\n")
            .and_then(|(_, rest)| rest.split_once("```"))
            .expect("a text block follows")
            .0;
        let text = stdout_of(&["check", &spatial(name)]);
        assert!(
            rounded(text.trim_end()).ends_with(&rounded(block.trim_end())),
            "README block:\n{block}\nreal output:\n{text}"
        );
    }
}

/// `text` with every number rounded to 5 significant digits and those below 1e-10 in
/// magnitude (round-off: residuals, the zero eigenvalue of a neutral direction) as 0, so
/// that the README's outputs do not hinge on the last digits of the arithmetic.
fn rounded(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::new();
    let mut i = 0;
    while i < chars.len() {
        let starts = chars[i].is_ascii_digit()
            || (chars[i] == '-' && chars.get(i + 1).is_some_and(char::is_ascii_digit));
        let after_word = i > 0 && (chars[i - 1].is_alphanumeric() || chars[i - 1] == '_');
        if !starts || after_word {
            out.push(chars[i]);
            i += 1;
            continue;
        }
        let mut j = i + 1;
        while j < chars.len() && (chars[j].is_ascii_digit() || chars[j] == '.') {
            j += 1;
        }
        if j < chars.len() && chars[j] == 'e' {
            let mut k = j + 1;
            if chars.get(k) == Some(&'-') {
                k += 1;
            }
            if chars.get(k).is_some_and(char::is_ascii_digit) {
                j = k;
                while j < chars.len() && chars[j].is_ascii_digit() {
                    j += 1;
                }
            }
        }
        let token: String = chars[i..j].iter().collect();
        match token.trim_end_matches('.').parse::<f64>() {
            Ok(x) if x.abs() < 1e-10 => out.push('0'),
            Ok(x) => out.push_str(&format!("{x:.4e}")),
            Err(_) => out.push_str(&token),
        }
        i = j;
    }
    out
}
