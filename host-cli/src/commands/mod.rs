//! One module per subcommand.

pub mod aircraft;
pub mod bench;
pub mod fc_sil;
pub mod fit;
pub mod hil;
pub mod linearize;
pub mod mat_out;
pub mod merge;
pub mod modes;
pub mod nesc;
pub mod replay;
pub mod run;
pub mod shard;
pub mod signals;
pub mod trim;
pub mod view;
