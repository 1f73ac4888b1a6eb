//! `graspstab`: the facade crate. Everything lives in [`graspstab_core`]; this crate
//! re-exports it so that the workspace-level tests, benchmarks and examples can use
//! `graspstab::...`.
pub use graspstab_core::*;
