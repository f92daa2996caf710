//! Aircraft definitions: the generic model configured with a particular aircraft's data.

pub mod beaver;
