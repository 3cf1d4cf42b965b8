//! Measurements over the whole chain: scenes run end to end through every
//! engine (`simulate`), and what each arithmetic choice costs (`tradeoff`).
//!
//! - [`depth_score`]: a scene's focal-stack depth against its ground truth.
//! - [`metrics`]: error statistics (max / mean absolute error, PSNR).
//! - [`hdmi_stage`]: a video-timing + TMDS stage for any frame size, its
//!   software twin and lane decoding.
//! - [`simulate`]: `refocus-hdl simulate SCENE.toml`.
//! - [`tradeoff`]: `refocus-hdl tradeoff` (measurements; [`tradeoff_hw`] runs the
//!   hardware, [`tradeoff_report`] writes the table and files).
//! - [`plot`]: the trade-off figure (plotters, bitmap backend).
//! - [`progress`]: a progress bar or step lines for long measurements.
//! - [`focus_sweep`]: sharpness (gradient energy) of a frame refocused at many shifts.

pub mod depth_score;
pub mod focus_sweep;
pub mod hdmi_stage;
pub mod metrics;
pub mod plot;
pub mod progress;
pub mod simulate;
pub mod tradeoff;
pub mod tradeoff_hw;
pub mod tradeoff_report;
