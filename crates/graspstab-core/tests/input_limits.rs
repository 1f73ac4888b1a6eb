//! The limits on input (`file::MAX_FILE_BYTES`, `MAX_FINGERS`, `MAX_JOINTS`): an endless
//! stream, an oversized file, a text too long, too many fingers, joints or constant-force
//! contacts are each refused with an error naming the limit, without reading past it.

#![cfg(feature = "toml")]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use graspstab_core::constant_force::parse_toml;
use graspstab_core::file::{
    load, parse_str, read_file_capped, MAX_FILE_BYTES, MAX_FINGERS, MAX_JOINTS,
};

/// A file of junk keys just over the cap, written in the test's own temporary directory.
fn junk_file(name: &str, bytes: usize) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("graspstab-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let mut out = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    out.write_all(b"format = 1\n").unwrap();
    let mut written = 11;
    let mut i = 0;
    while written < bytes {
        let line = format!("junk_key_{i} = {i}\n");
        out.write_all(line.as_bytes()).unwrap();
        written += line.len();
        i += 1;
    }
    out.flush().unwrap();
    path
}

const HEADER: &str = "format = 1\ngravity = [0.0, -9.8]\n[object]\nmass = 0.1\n";

#[test]
fn dev_zero_is_refused_after_reading_the_cap_only() {
    let zero = Path::new("/dev/zero");
    if !zero.exists() {
        return; // not a Unix-like system
    }
    let start = Instant::now();
    let err = load(zero).unwrap_err();
    assert!(err.reason.contains("larger than 16 MiB"), "{err}");
    assert_eq!(err.file, "/dev/zero");
    // Reading 16 MiB of zeros takes milliseconds; an unbounded read never ends.
    assert!(start.elapsed() < Duration::from_secs(30));
}

#[test]
fn a_file_over_the_cap_is_refused_before_it_is_parsed() {
    let path = junk_file("junk.toml", MAX_FILE_BYTES + 4096);
    let err = load(&path).unwrap_err();
    // Not an "unknown key `junk_key_0`" error: the text is never parsed.
    assert!(err.reason.contains("larger than 16 MiB"), "{err}");
    assert_eq!((err.line, err.key.as_str()), (None, ""));
    let err = read_file_capped(&path).unwrap_err();
    assert!(err.reason.contains("16 MiB"));
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn a_file_at_the_cap_is_read() {
    let path = junk_file("at-cap.toml", MAX_FILE_BYTES - 64);
    let text = read_file_capped(&path).unwrap();
    assert!(text.len() <= MAX_FILE_BYTES && text.len() > MAX_FILE_BYTES - 64);
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn a_text_over_the_cap_is_refused_by_parse_str_and_parse_toml() {
    let text = format!("{HEADER}#{}\n", "x".repeat(MAX_FILE_BYTES));
    let err = parse_str(&text, "big.toml").unwrap_err();
    assert!(err.reason.contains("larger than 16 MiB"), "{err}");
    let err = parse_toml(&text, "big.toml").unwrap_err();
    assert!(err.reason.contains("larger than 16 MiB"), "{err}");
}

#[test]
fn too_many_fingers_are_refused_at_the_first_one_too_many() {
    let text = format!("{HEADER}{}", "[[finger]]\n".repeat(MAX_FINGERS + 1));
    let err = parse_str(&text, "many.toml").unwrap_err();
    assert_eq!(err.key, format!("finger[{}]", MAX_FINGERS + 1));
    assert_eq!(err.line, Some(5 + MAX_FINGERS));
    assert!(err.reason.contains("at most 64"), "{err}");
}

#[test]
fn too_many_joints_are_refused_at_the_first_one_too_many() {
    let joints = "  [[finger.joint]]\n  type = \"revolute\"\n".repeat(MAX_JOINTS + 1);
    let text = format!("{HEADER}[[finger]]\nbase = {{ x = 0.0 }}\n{joints}");
    let err = parse_str(&text, "long.toml").unwrap_err();
    assert_eq!(err.key, format!("finger[1].joint[{}]", MAX_JOINTS + 1));
    assert_eq!(err.line, Some(7 + 2 * MAX_JOINTS));
    assert!(err.reason.contains("at most 64"), "{err}");
}

#[test]
fn the_largest_counts_are_accepted() {
    // MAX_FINGERS fingers pass the count check: the first error is about finger 1's keys.
    let text = format!("{HEADER}{}", "[[finger]]\n".repeat(MAX_FINGERS));
    let err = parse_str(&text, "many.toml").unwrap_err();
    assert!(err.key.starts_with("finger[1]"), "{err}");
}

#[test]
fn too_many_constant_force_contacts_are_refused() {
    let contacts = "[[contact]]\npoint = [0.0, 0.0]\n".repeat(MAX_FINGERS + 1);
    let err = parse_toml(&format!("format = 1\n{contacts}"), "cf.toml").unwrap_err();
    assert_eq!(err.key, format!("contact[{}]", MAX_FINGERS + 1));
    assert!(err.reason.contains("at most 64"), "{err}");
}
