//! Fuzz target `cli_specs`: see graspstab_fuzz::specs::cli_specs and docs/fuzzing.md.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    graspstab_fuzz::oracles::verdict(graspstab_fuzz::specs::cli_specs(data));
});
