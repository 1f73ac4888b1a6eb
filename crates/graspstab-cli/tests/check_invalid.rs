//! `graspstab check` of a file whose grasp cannot be analysed: the geometry (contact
//! points and normals in both frames, the forces where they could be solved) on stdout,
//! then the error on stderr, exit 1.

mod common;

use common::{graspstab, repo_root};

fn run_check(name: &str) -> (String, String, Option<i32>) {
    let path = repo_root().join("tests/data/errors").join(name);
    let out = graspstab()
        .args(["check", &path.to_string_lossy()])
        .output()
        .unwrap();
    (
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
        out.status.code(),
    )
}

#[test]
fn a_singular_finger_shows_the_geometry_then_the_error() {
    let (stdout, stderr, code) = run_check("singular-finger.toml");
    assert_eq!(code, Some(1));
    assert!(
        stderr.contains("finger[1]: finger 'right': the finger Jacobian (eq 14) is singular"),
        "{stderr}"
    );
    // Finger 1 stands straight up from x = 0.025: three links of 0.03 m, a tip offset of
    // 0.03 m and a 5 mm tip touching at its top: the contact is at (0.025, 0.095), its
    // normal at 90 degrees.
    assert!(stdout.contains("finger[1] 'right': 3 joints"), "{stdout}");
    assert!(
        stdout.contains("base frame [0.025, 0.095] m, finger normal at 90 deg"),
        "{stdout}"
    );
    assert!(stdout.contains("finger[2] 'left': 3 joints"), "{stdout}");
    assert_eq!(stdout.matches("object frame [").count(), 2, "{stdout}");
    assert_eq!(
        stdout.matches("[-10, 0] N (given; presses)").count(),
        2,
        "{stdout}"
    );
    assert!(
        stdout.contains("object pose used: x = 0.0025 m"),
        "{stdout}"
    );
    assert!(stdout
        .trim_end()
        .ends_with("the grasp cannot be analysed (the error follows on stderr)"));
}

#[test]
fn forces_that_cannot_be_solved_are_said_so_with_the_geometry() {
    let (stdout, stderr, code) = run_check("infeasible-balance.toml");
    assert_eq!(code, Some(1));
    assert!(
        stderr.contains("forces.mode: no contact forces balance the object"),
        "{stderr}"
    );
    assert_eq!(
        stdout.matches("contact force Lf f    not solved").count(),
        2,
        "{stdout}"
    );
    // Both fingertips at the object's height 0.0724264 m, 2 cm either side of it.
    assert!(
        stdout.contains("base frame [0.02, 0.0724264] m, finger normal at 180 deg"),
        "{stdout}"
    );
    assert!(
        stdout.contains("base frame [-0.02, 0.0724264] m, finger normal at 0 deg"),
        "{stdout}"
    );
}

#[test]
fn a_file_whose_keys_are_wrong_shows_nothing() {
    let (stdout, stderr, code) = run_check("unknown-key.toml");
    assert_eq!(code, Some(1));
    assert!(stdout.is_empty(), "{stdout}");
    assert!(stderr.contains("unknown key"), "{stderr}");
}
