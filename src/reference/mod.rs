//! The software reference every core is checked against, bit for bit.

pub mod frame;
pub mod lut;
pub mod model;
pub mod refocus;
pub mod shift;

pub use frame::Frame;
pub use model::{Model, ModelKind};
pub use refocus::{refocus, refocus_float, refocus_sums};
pub mod clock_plan;
pub mod test_source;
pub mod tmds;
pub mod video_timing;
