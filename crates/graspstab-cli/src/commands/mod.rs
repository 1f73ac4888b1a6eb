//! One module per subcommand.

pub mod boundary;
pub mod check;
pub mod draw;
pub mod embed;
pub mod eval;
pub mod export;
pub mod forces;
pub mod optimize;
pub mod place;
pub mod plan;
pub mod sweep;
pub mod verify;
