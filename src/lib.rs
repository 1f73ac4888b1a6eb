//! `graspstab`: the facade crate. Everything lives in [`graspstab_core`]; this crate
//! re-exports it so that the workspace-level tests, benchmarks and examples can use
//! `graspstab::...`.
pub use graspstab_core::*;

/// The README's Rust examples run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
