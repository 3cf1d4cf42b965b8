//! The software reference every core is checked against, bit for bit.

pub mod anchor;
pub mod bound;
pub mod clock_plan;
pub mod depth_colour;
pub mod depth_legend;
pub mod distance;
pub mod dvi_rx;
pub mod ecp5_pll;
pub mod edid;
pub mod focus;
pub mod frame;
pub mod interp;
pub mod limits;
pub mod linear;
pub mod linear_rows;
pub mod lut;
pub mod model;
pub mod optics;
pub mod refocus;
pub mod shift;
pub mod stack;
pub mod test_source;
pub mod tmds;
pub mod video_pipe;
pub mod video_timing;
pub mod views;

pub use anchor::Anchor;
pub use bound::{exact_error_bound, linear_lut_error_bound, lut_error_bound};
pub use frame::Frame;
pub use interp::Interp;
pub use linear::{
    linear_lut_table, linear_taps, refocus_interp, refocus_linear, refocus_linear_float,
};
pub use model::{Model, ModelKind};
pub use refocus::{check_geometry, check_model, hstage_lut, refocus, refocus_float, refocus_sums};
