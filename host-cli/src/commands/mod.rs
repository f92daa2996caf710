//! One module per subcommand.

pub mod bench;
pub mod linearize;
pub mod merge;
pub mod modes;
pub mod run;
pub mod signals;
pub mod trim;
