//! Fuzz target `structured`: see graspstab_fuzz::structured and docs/fuzzing.md.
#![no_main]

use graspstab_fuzz::structured::{run, Input};

libfuzzer_sys::fuzz_target!(|input: Input| {
    if let Err(finding) = run(&input) {
        panic!("{finding}");
    }
});
