//! api_aircraft
use rhai::Engine;
use std::sync::Arc;
use super::Context;
pub fn register(_e: &mut Engine, _c: Arc<Context>) {}
