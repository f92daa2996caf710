//! One module per subcommand.

pub mod bench;
pub mod linearize;
pub mod modes;
pub mod signals;
pub mod trim;
