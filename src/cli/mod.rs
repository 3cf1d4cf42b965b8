//! The `refocus-hdl` command line: one file per subcommand.

pub mod args;
pub mod build;
pub mod calibrate;
pub mod clocks;
pub mod distance;
pub mod focal_stack;
pub mod generate;
pub mod image_out;
pub mod prepare;
pub mod refocus;
pub mod render;
pub mod simulate;
pub mod stack_list;
pub mod tradeoff;
pub mod views;

use clap::{Parser, Subcommand};

/// FPGA hardware generator for real-time refocusing of plenoptic video.
#[derive(Parser, Debug)]
#[command(name = "refocus-hdl", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Refocus a raw micro-image PNG/TIFF with the software reference.
    Refocus(refocus::Args),
    /// Render a TOML scene into a raw micro-image frame (and its ground truth).
    Render(render::Args),
    /// Generate Verilog, testbenches, constraints and ISE scripts.
    Generate(generate::Args),
    /// Print a board's clock plan (Atlys: Spartan-6, ULX3S: ECP5) for a pixel clock.
    Clocks(clocks::Args),
    /// Measure what accuracy costs in time and logic.
    Tradeoff(tradeoff::Args),
    /// Run a scene end to end through the engines it lists.
    Simulate(simulate::Args),
    /// Find the lenslet grid in a white image (SPEC §8) and write CAL.toml.
    Calibrate(calibrate::Args),
    /// Align a raw with its calibration into m × m micro images (SPEC §8).
    Prepare(prepare::Args),
    /// At what distance is slice a' sharp, and how deep (SPEC §13).
    Distance(distance::Args),
    /// Write the m × m sub-aperture views, their mosaic and epipolar images (SPEC §1).
    Views(views::Args),
    /// Place, route, time and pack a design on the open ECP5 flow.
    Build(build::Args),
}

pub fn run(cli: Cli) -> crate::Result<()> {
    match cli.command {
        Command::Refocus(a) => refocus::run(a),
        Command::Render(a) => render::run(a),
        Command::Generate(a) => generate::run(a),
        Command::Clocks(a) => clocks::run(a),
        Command::Tradeoff(a) => tradeoff::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Calibrate(a) => calibrate::run(a),
        Command::Prepare(a) => prepare::run(a),
        Command::Distance(a) => distance::run(a),
        Command::Views(a) => views::run(a),
        Command::Build(a) => build::run(a),
    }
}
