//! The pipelines and oracles of graspstab's fuzz targets (`fuzz_targets/`), shared with
//! the regression tests that replay the committed findings. See docs/fuzzing.md.

pub mod oracles;
pub mod specs;
pub mod structured;

/// The CLI's `--vary` parser, compiled from the CLI's own source file (the CLI is a
/// binary crate; this is the code `graspstab sweep` and `graspstab boundary` run).
#[path = "../../crates/graspstab-cli/src/commands/sweep/grid.rs"]
#[allow(dead_code)]
pub mod vary;
