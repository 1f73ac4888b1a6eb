//! One module per subcommand.

pub mod check;
pub mod eval;
pub mod forces;
pub mod sweep;
pub mod verify;
