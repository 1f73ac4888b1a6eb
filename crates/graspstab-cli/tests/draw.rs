//! `graspstab draw` and `graspstab sweep --plot`: SVG files with the expected elements.

mod common;

use std::path::PathBuf;

use common::{example, graspstab, repo_root, stdout_of};
use predicates::prelude::*;

fn ex1() -> String {
    example("yamada-example-1.toml")
        .to_string_lossy()
        .into_owned()
}

/// A fresh path in the temporary directory for this test.
fn temp_svg(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("graspstab-cli-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let _ = std::fs::remove_file(&path);
    path
}

fn count(svg: &str, class: &str) -> usize {
    svg.matches(&format!("class=\"{class}\"")).count()
}

#[test]
fn draws_one_polyline_per_link_and_one_arrow_per_contact() {
    let out = temp_svg("ex1.svg");
    graspstab()
        .args(["draw", &ex1(), "-o", out.to_str().unwrap()])
        .assert()
        .success()
        .stdout("");
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(count(&svg, "link"), 6);
    assert_eq!(count(&svg, "force-arrow"), 2);
    assert_eq!(count(&svg, "stiffness-ellipse"), 0);
    // Example 1 at 0.5 kg is unstable: the title says so.
    assert!(svg.contains("unstable"));
}

#[test]
fn stiffness_adds_the_ellipse_and_dash_o_writes_stdout() {
    let svg = stdout_of(&[
        "draw",
        &ex1(),
        "-o",
        "-",
        "--stiffness",
        "--width",
        "1200",
        "--no-labels",
    ]);
    assert!(svg.contains("width=\"1200\""));
    assert_eq!(count(&svg, "stiffness-ellipse"), 1);
    assert!(count(&svg, "unstable-direction") + count(&svg, "unstable-rotation") >= 1);
    assert_eq!(count(&svg, "label"), 0);
    let three = example("three-finger-prismatic.toml");
    let svg = stdout_of(&["draw", three.to_str().unwrap(), "-o", "-"]);
    assert_eq!(count(&svg, "link"), 9);
    assert_eq!(count(&svg, "force-arrow"), 3);
}

#[test]
fn a_grasp_that_cannot_be_analysed_is_drawn_with_a_warning() {
    let singular = repo_root().join("tests/data/errors/singular-finger.toml");
    let singular = singular.to_str().unwrap();
    graspstab()
        .args(["draw", singular, "-o", "-"])
        .assert()
        .success()
        .stdout(predicate::str::starts_with("<svg"))
        .stderr(predicate::str::contains(": finger[1]: "))
        .stderr(predicate::str::contains("drawn without the analysis"));
    graspstab()
        .args(["draw", singular, "-o", "-", "--stiffness"])
        .assert()
        .code(1)
        .stdout("");
}

#[test]
fn draw_usage_and_output_errors() {
    graspstab()
        .args(["draw", &ex1()])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--output <OUT.svg|png|pdf>")); // no -o
    graspstab()
        .args(["draw", &ex1(), "-o", "-", "--width", "100"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("100 is not in 530..=20000"));
    // `--force-scale=-1`: with a space clap reads `-1` as an unknown flag and never
    // reaches the value check this is about.
    for bad in ["--force-scale=-1", "--force-scale=0"] {
        graspstab()
            .args(["draw", &ex1(), "-o", "-", bad])
            .assert()
            .code(2)
            .stdout("")
            .stderr(predicate::str::contains("is not a positive number"));
    }
    graspstab()
        .args(["draw", &ex1(), "-o", "/nonexistent-dir/x.svg"])
        .assert()
        .code(1)
        .stderr(predicate::str::starts_with(
            "/nonexistent-dir/x.svg: cannot write the file",
        ));
}

#[test]
fn sweep_plot_draws_the_panels_of_figure_3() {
    let out = temp_svg("mass.svg");
    let csv = stdout_of(&[
        "sweep",
        &ex1(),
        "--vary",
        "object.mass=0:1:21",
        "--plot",
        out.to_str().unwrap(),
    ]);
    assert_eq!(csv.lines().count(), 22); // the rows are still printed
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.starts_with("<svg"));
    // Per finger: force, torques, condition; then three eigenvalues.
    assert_eq!(count(&svg, "panel-title"), 2 * 3 + 3);
    assert!(count(&svg, "series") >= 2 * (2 + 3 + 1) + 3);
    assert!(svg.contains("object.mass (kg)"));
    // The rotation becomes unstable just above m_o = 0.
    assert!(count(&svg, "stability-boundary") >= 1);
    graspstab()
        .args([
            "sweep",
            &ex1(),
            "--vary",
            "object.mass=0:1:3",
            "--vary",
            "forces.grip=1:2:2",
            "--plot",
            "x.svg",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("exactly one --vary"));
}

#[test]
fn draw_writes_png_and_pdf_by_the_extension() {
    let png = temp_svg("grasp.png");
    let pdf = temp_svg("grasp.pdf");
    for out in [&png, &pdf] {
        graspstab()
            .args(["draw", &ex1(), "--stiffness", "-o", out.to_str().unwrap()])
            .assert()
            .success();
    }
    let png = std::fs::read(&png).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // IHDR: twice the 1000 × 680 picture, for print.
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    assert_eq!((be(&png[16..20]), be(&png[20..24])), (2000, 1360));
    let pdf = std::fs::read(&pdf).unwrap();
    assert!(pdf.starts_with(b"%PDF-"), "{:?}", &pdf[..8]);
    // The labels are text in an embedded font, not outlines only.
    assert!(
        pdf.windows(9).any(|w| w == b"/FontFile"),
        "no embedded font"
    );
    graspstab()
        .args(["draw", &ex1(), "-o", "grasp.jpg"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(".svg, .png or .pdf"));
}

#[test]
fn draw_font_size_sets_the_label_size() {
    let svg = |size: &str| stdout_of(&["draw", &ex1(), "-o", "-", "--font-size", size]);
    let (small, large) = (svg("12"), svg("24"));
    // Labels are 2 px smaller than --font-size, drawn at twice the display size (the
    // picture is supersampled) and written by plotters as size / 1.24.
    assert!(small.contains("font-size=\"16.129"), "labels of 12 - 2 px");
    assert!(large.contains("font-size=\"35.48"), "labels of 24 - 2 px");
    assert!(!small.contains("font-size=\"35.48"));
    graspstab()
        .args(["draw", &ex1(), "-o", "-", "--font-size", "3"])
        .assert()
        .code(2);
}

#[test]
fn sweep_plot_needs_two_points_and_writes_png() {
    graspstab()
        .args([
            "sweep",
            &ex1(),
            "--vary",
            "object.mass=0.5:0.5:1",
            "--plot",
            "one.svg",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("at least 2 steps"));
    let out = temp_svg("curvature.png");
    graspstab()
        .args([
            "sweep",
            &ex1(),
            "--vary",
            "finger[1].contact.object_curvature=-300:100:9",
            "--plot",
            out.to_str().unwrap(),
        ])
        .assert()
        .success();
    assert!(std::fs::read(&out).unwrap().starts_with(b"\x89PNG"));
}

#[test]
fn sweep_plot_hatches_the_points_that_could_not_be_evaluated_and_says_why() {
    // kappa_o + kappa_f > 0 fails for kappa_o <= -200 (the fingertip's kappa_f = 200).
    let out = temp_svg("invalid.svg");
    graspstab()
        .args([
            "sweep",
            &ex1(),
            "--vary",
            "finger[1].contact.object_curvature=-300:100:9",
            "--plot",
            out.to_str().unwrap(),
        ])
        .assert()
        .success();
    let svg = std::fs::read_to_string(&out).unwrap();
    // -300, -250, -200 fail: one hatched range in each of the 9 panels.
    assert_eq!(count(&svg, "invalid-range"), 9);
    assert!(count(&svg, "invalid-hatch") > 9);
    assert!(
        svg.contains("not evaluated at 3 of 9 points"),
        "the legend counts them"
    );
    assert!(
        svg.contains("must be &gt; 0"),
        "the legend gives the reason"
    );
}
