// Behavioural simulation model of the Lattice ECP5 primitive EHXPLLL, hand-written for
// refocus-hdl's testbenches (not the vendor model). Ports and parameters as Yosys's
// +/ecp5/cells_bb.v declares them.
//
// Model: the CLKI period is measured at its rising edges; after three equal periods
// the VCO runs at f_in * CLKFB_DIV * CLKOP_DIV / CLKI_DIV (FEEDBK_PATH "CLKOP", the
// divider model of Project Trellis's ecppll), checked against 400..800 MHz and the
// phase detector (f_in / CLKI_DIV) against >= 3.125 MHz. Every output counts the same
// VCO half-period ticks, so CLKOP = VCO / CLKOP_DIV, CLKOS = VCO / CLKOS_DIV and
// CLKOS2 = VCO / CLKOS2_DIV have 50 % duty cycles and rising edges aligned at start-up. LOCK rises after 32 CLKFB
// rising edges, so only when the feedback loop is wired.
// Simplified: open loop (no phase alignment to CLKI, no jitter, clean from the first
// edge); only phase 0 (CPHASE = DIV - 1, FPHASE 0), FEEDBK_PATH "CLKOP", CLKOS3
// disabled, no dynamic phase, standby or reset (RST, STDBY must stay low); anything
// else stops the simulation. INTLOCK = LOCK, REFCLK = CLKI, CLKINTFB = 0.
`timescale 1ps / 1fs
`ifndef PRIM_FATAL
`ifdef VERILATOR
`define PRIM_FATAL $stop
`else
`define PRIM_FATAL $fatal(1)
`endif
`endif
`default_nettype none
module EHXPLLL (
  input wire CLKI, input wire CLKFB,
  input wire PHASESEL1, input wire PHASESEL0, input wire PHASEDIR, input wire PHASESTEP,
  input wire PHASELOADREG, input wire STDBY, input wire PLLWAKESYNC,
  input wire RST, input wire ENCLKOP, input wire ENCLKOS, input wire ENCLKOS2,
  input wire ENCLKOS3,
  output reg CLKOP = 1'b0, output reg CLKOS = 1'b0, output reg CLKOS2 = 1'b0,
  output wire CLKOS3,
  output wire LOCK, output wire INTLOCK, output wire REFCLK, output wire CLKINTFB
);
  parameter CLKI_DIV = 1;
  parameter CLKFB_DIV = 1;
  parameter CLKOP_DIV = 8;
  parameter CLKOS_DIV = 8;
  parameter CLKOS2_DIV = 8;
  parameter CLKOS3_DIV = 8;
  parameter CLKOP_ENABLE = "ENABLED";
  parameter CLKOS_ENABLE = "DISABLED";
  parameter CLKOS2_ENABLE = "DISABLED";
  parameter CLKOS3_ENABLE = "DISABLED";
  parameter CLKOP_CPHASE = 0;
  parameter CLKOS_CPHASE = 0;
  parameter CLKOS2_CPHASE = 0;
  parameter CLKOS3_CPHASE = 0;
  parameter CLKOP_FPHASE = 0;
  parameter CLKOS_FPHASE = 0;
  parameter CLKOS2_FPHASE = 0;
  parameter CLKOS3_FPHASE = 0;
  parameter FEEDBK_PATH = "CLKOP";
  parameter CLKOP_TRIM_POL = "RISING";
  parameter CLKOP_TRIM_DELAY = 0;
  parameter CLKOS_TRIM_POL = "RISING";
  parameter CLKOS_TRIM_DELAY = 0;
  parameter OUTDIVIDER_MUXA = "DIVA";
  parameter OUTDIVIDER_MUXB = "DIVB";
  parameter OUTDIVIDER_MUXC = "DIVC";
  parameter OUTDIVIDER_MUXD = "DIVD";
  parameter PLL_LOCK_MODE = 0;
  parameter PLL_LOCK_DELAY = 200;
  parameter STDBY_ENABLE = "DISABLED";
  parameter REFIN_RESET = "DISABLED";
  parameter SYNC_ENABLE = "DISABLED";
  parameter INT_LOCK_STICKY = "ENABLED";
  parameter DPHASE_SOURCE = "DISABLED";
  parameter PLLRST_ENA = "DISABLED";
  parameter INTFB_WAKE = "DISABLED";

`ifndef YOSYS
  // (Yosys reads only the interface above: tests/ecp5_primitives.rs)
  initial begin
    if (FEEDBK_PATH != "CLKOP" || CLKOP_ENABLE != "ENABLED"
        || CLKOS3_ENABLE != "DISABLED" || DPHASE_SOURCE != "DISABLED") begin
      $display("ERROR EHXPLLL %m: only FEEDBK_PATH CLKOP, CLKOP/CLKOS/CLKOS2, static phase modelled");
      `PRIM_FATAL;
    end
    if (CLKOP_CPHASE != CLKOP_DIV - 1 || CLKOP_FPHASE != 0
        || (CLKOS_ENABLE == "ENABLED" && (CLKOS_CPHASE != CLKOS_DIV - 1 || CLKOS_FPHASE != 0))
        || (CLKOS2_ENABLE == "ENABLED" && (CLKOS2_CPHASE != CLKOS2_DIV - 1 || CLKOS2_FPHASE != 0)))
    begin
      $display("ERROR EHXPLLL %m: only phase 0 (CPHASE = DIV - 1, FPHASE 0) is modelled");
      `PRIM_FATAL;
    end
    if (CLKI_DIV < 1 || CLKI_DIV > 128 || CLKFB_DIV < 1 || CLKFB_DIV > 128
        || CLKOP_DIV < 1 || CLKOP_DIV > 128 || CLKOS_DIV < 1 || CLKOS_DIV > 128
        || CLKOS2_DIV < 1 || CLKOS2_DIV > 128) begin
      $display("ERROR EHXPLLL %m: a divider is out of range");
      `PRIM_FATAL;
    end
  end

  real t_last = -1.0;
  real t_in = 0.0;
  real half = 0.0;
  integer stable = 0;
  integer fb_edges = 0;
  reg run = 1'b0;
  reg [63:0] h = 64'd0;

  always @(posedge CLKI) begin
    if (RST || STDBY) begin
      $display("ERROR EHXPLLL %m: RST and STDBY are not modelled (tie them low)");
      `PRIM_FATAL;
    end
    if (t_last >= 0.0) begin
      if (t_in > 0.0 && ($realtime - t_last - t_in) < 0.001 * t_in
          && (t_in - ($realtime - t_last)) < 0.001 * t_in)
        stable = stable + 1;
      else
        stable = 0;
      t_in = $realtime - t_last;
    end
    t_last = $realtime;
    if (stable == 3 && !run) begin
      if (t_in * CLKI_DIV > 1.0e6 / 3.125) begin
        $display("ERROR EHXPLLL %m: PFD %f MHz below 3.125 MHz", 1.0e6 / (t_in * CLKI_DIV));
        `PRIM_FATAL;
      end
      half = t_in * CLKI_DIV / (CLKFB_DIV * CLKOP_DIV) / 2.0;
      if (2.0 * half < 1.0e6 / 800.0 || 2.0 * half > 1.0e6 / 400.0) begin
        $display("ERROR EHXPLLL %m: VCO period %f ps outside 400..800 MHz", 2.0 * half);
        `PRIM_FATAL;
      end
      run = 1'b1;
    end
  end

  // an output is high during the first DIV half-periods of the VCO of each period
  always begin
    if (run) begin
      CLKOP = ((h / CLKOP_DIV) % 2) == 0;
      CLKOS = (CLKOS_ENABLE == "ENABLED") && ((h / CLKOS_DIV) % 2) == 0;
      CLKOS2 = (CLKOS2_ENABLE == "ENABLED") && ((h / CLKOS2_DIV) % 2) == 0;
      #(half) h = h + 64'd1;
    end else begin
      CLKOP = 1'b0;
      CLKOS = 1'b0;
      CLKOS2 = 1'b0;
      @(posedge run);
    end
  end

  always @(posedge CLKFB) if (run && fb_edges < 32) fb_edges = fb_edges + 1;

  assign LOCK = run && fb_edges >= 32;
  assign INTLOCK = LOCK;
  assign REFCLK = CLKI;
  assign CLKINTFB = 1'b0;
  assign CLKOS3 = 1'b0;
`endif
endmodule
`default_nettype wire
