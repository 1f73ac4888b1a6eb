//! Fuzz target `structured`: see graspstab_fuzz::structured and docs/fuzzing.md.
#![no_main]

use graspstab_fuzz::oracles::verdict;
use graspstab_fuzz::structured::{run, Input};

libfuzzer_sys::fuzz_target!(|input: Input| {
    verdict(run(&input));
});
