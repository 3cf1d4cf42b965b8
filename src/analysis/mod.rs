//! Measurements over the whole chain: scenes run end to end through every
//! engine (`simulate`), and what each arithmetic choice costs (`tradeoff`).
//!
//! - [`depth_score`]: a scene's focal-stack depth against its ground truth.
//! - [`metrics`]: error statistics (max / mean absolute error, PSNR).
//! - [`hdmi_stage`]: a video-timing + TMDS stage for any frame size, its
//!   software twin and lane decoding.
//! - [`hdmi_in_stage`]: the scene's frame sent as TMDS and received by the DVI
//!   receiver's pixel domain, in every engine.
//! - [`simulate`]: `refocus-hdl simulate SCENE.toml` (the order of the work and
//!   the refusals); its stages [`refocus_stage`], [`stack_stage`] (the focal
//!   stack core with `all_in_focus = true`), [`hdmi_out_stage`];
//!   [`simulate_report`] what it found and prints; [`inject_fault`] the
//!   test-only fault.
//! - [`tradeoff`]: `refocus-hdl tradeoff` (measurements; [`tradeoff_sw`] the
//!   accuracy, reference time and focus sweep, [`tradeoff_hw`] the hardware,
//!   [`tradeoff_method`] how each column was measured, [`tradeoff_report`] the
//!   table and files; [`cpu_time`] the CPU-time stopwatch of its timings).
//! - [`plot`]: the trade-off figure (plotters, bitmap backend).
//! - [`progress`]: a progress bar or step lines for long measurements.
//! - [`focus_sweep`]: sharpness (gradient energy) of a frame refocused at many shifts.

pub mod cpu_time;
pub mod depth_score;
pub mod focus_sweep;
pub mod hdmi_in_link;
pub mod hdmi_in_stage;
pub mod hdmi_out_stage;
pub mod hdmi_stage;
pub mod hdmi_stage_check;
pub mod inject_fault;
pub mod metrics;
pub mod plot;
pub mod progress;
pub mod refocus_stage;
pub mod simulate;
pub mod simulate_report;
pub mod stack_stage;
pub mod tradeoff;
pub mod tradeoff_hw;
pub mod tradeoff_method;
pub mod tradeoff_report;
pub mod tradeoff_sw;
