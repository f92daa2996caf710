//! `dasmat view`: one self-contained HTML page that replays a flight (a results CSV, a `.hil`
//! recording, or a batch of runs): a 3-D view of the aircraft along its trajectory, a
//! primary-flight-display set of instruments, time-synchronised plots, play, pause, speed and a
//! time slider.
//!
//! - [`input`]: the runs, read from their files (every sample kept);
//! - [`crate::plot::decimate`]: which samples are drawn (plots and trajectory lines), never
//!   which are kept;
//! - [`encode`]: the samples as base64 of little-endian f64 (exact, compact);
//! - [`page`]: the page, from the template in `page/` and the JavaScript libraries that
//!   `host-cli/build.rs` embeds from `host-cli/view/node_modules/` (`npm ci` there).

pub mod encode;
pub mod input;
pub mod libs;
pub mod page;
