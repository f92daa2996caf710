//! Aircraft as data: definition files (the native TOML format and DAVE-ML), what they say
//! ([`ir`]), and their compilation into the core's programs ([`compile`]).

// `!(x > y)` is the deliberate NaN-catching form of the range checks here (as in the core).
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod build;
pub mod codegen;
pub mod compile;
pub mod data_aircraft;
pub mod daveml;
pub mod export;
pub mod expr;
#[cfg(test)]
pub(crate) mod hostile;
pub mod ir;
pub mod jit;
pub mod native;
pub mod units;
