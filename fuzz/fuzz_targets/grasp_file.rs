//! Fuzz target `grasp_file`: see graspstab_fuzz::oracles::grasp_file and docs/fuzzing.md.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    graspstab_fuzz::oracles::verdict(graspstab_fuzz::oracles::grasp_file(data));
});
