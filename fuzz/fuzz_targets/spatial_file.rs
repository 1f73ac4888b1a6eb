//! Fuzz target `spatial_file`: see graspstab_fuzz::oracles::spatial_file and docs/fuzzing.md.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    graspstab_fuzz::oracles::verdict(graspstab_fuzz::oracles::spatial_file(data));
});
