//! Aircraft compiled from definition files into constant data (`dasmat aircraft compile FILE
//! --rust OUT.rs`); generated, checked against the files by the tests.

// Generated: kept exactly as `dasmat aircraft compile` writes it (the tests compare).
#[rustfmt::skip]
pub mod f16;

// The twin with its fuel state (engines burning the fuel, the mass following it): the compile
// path for a fueled aircraft; the host tests check its f32 bits against the host's.
#[rustfmt::skip]
pub mod twin;
