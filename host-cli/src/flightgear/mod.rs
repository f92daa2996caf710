//! FlightGear as the 3-D view of any run: the native FDM packet and the stream that sends it.

pub mod net_fdm;
pub mod sink;
