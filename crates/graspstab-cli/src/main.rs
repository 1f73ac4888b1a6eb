//! `graspstab`: the command line of graspstab.
//!
//! Exit codes: 0 success (an unstable grasp is a result, not a failure), 1 invalid input
//! (a grasp file that cannot be read, parsed or analysed), 2 wrong usage of the command
//! line. Errors in a grasp file are printed on stderr as `file:line:column: key: reason`.

// `!(x > tol)` is deliberate, as in the core: it is also true for NaN, which must fail a check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod cli;
mod commands;
mod error;
mod input;
mod output;
mod progress;
mod singularity;
mod spatial;
mod text;

use std::process::ExitCode;

use clap::Parser;

use crate::cli::{Cli, Command};
use crate::error::CliError;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // Prints help/version on stdout (exit 0) or the usage error on stderr (exit 2).
        Err(e) => e.exit(),
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => report(&err),
    }
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Eval(args) => commands::eval::run(&args),
        Command::Check(args) => commands::check::run(&args),
        Command::Sweep(args) => commands::sweep::run(&args),
        Command::Boundary(args) => commands::boundary::run(&args),
        Command::Verify(args) => commands::verify::run(&args),
        Command::Forces(args) => commands::forces::run(&args),
        Command::Draw(args) => commands::draw::run(&args),
        Command::Export(args) => commands::export::run(&args),
        Command::Optimize(args) => commands::optimize::run(&args),
        Command::Place(args) => commands::place::run(&args),
        Command::Plan(args) => commands::plan::run(&args),
        Command::Embed(args) => commands::embed::run(&args),
    }
}

/// Prints an error on stderr and returns its exit code.
fn report(err: &CliError) -> ExitCode {
    if err.is_broken_pipe() {
        // `graspstab ... | head`: the reader has gone; that is not an error.
        return ExitCode::SUCCESS;
    }
    output::warn(&err.to_string());
    ExitCode::from(err.exit_code())
}
