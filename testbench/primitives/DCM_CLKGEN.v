// Behavioural simulation model of the Xilinx UNISIM primitive DCM_CLKGEN (Spartan-6
// frequency synthesiser), hand-written for refocus-hdl's testbenches (not the vendor
// model). Ports and parameters as Yosys's +/xilinx/cells_xtra.v declares them.
//
// Model: the CLKIN period is measured at its rising edges; after three equal
// periods CLKFX runs at CLKIN * CLKFX_MULTIPLY / CLKFX_DIVIDE with a 50 % duty
// cycle (an open-loop generator: CLKFX is not phase-aligned to CLKIN), CLKFX180 is
// its inverse, and LOCKED rises after 16 CLKFX periods. RST (asynchronous) stops
// CLKFX and drops LOCKED. Not modelled: dynamic reprogramming (PROG*, PROGEN must
// stay 0), CLKFXDV (driven X), FREEZEDCM, spread spectrum, jitter. The measured
// CLKIN period must agree with CLKIN_PERIOD within 1 %, and the parameters must be
// in DS162's range (M 2..256, D 1..256, CLKFX 5..375 MHz), else the simulation stops.
`timescale 1ps / 1fs
`ifndef PRIM_FATAL
// $fatal is SystemVerilog; the exported designs are Verilog-2005 (an instance is
// named `clocking`, an SV keyword), and Verilator knows no $fatal there.
`ifdef VERILATOR
`define PRIM_FATAL $stop
`else
`define PRIM_FATAL $fatal(1)
`endif
`endif
`default_nettype none
module DCM_CLKGEN (CLKFX180, CLKFX, CLKFXDV, LOCKED, PROGDONE, STATUS, CLKIN, FREEZEDCM,
                   PROGCLK, PROGDATA, PROGEN, RST);
  parameter SPREAD_SPECTRUM = "NONE";
  parameter STARTUP_WAIT = "FALSE";
  parameter integer CLKFXDV_DIVIDE = 2;
  parameter integer CLKFX_DIVIDE = 1;
  parameter integer CLKFX_MULTIPLY = 4;
  parameter real CLKFX_MD_MAX = 0.0;
  parameter real CLKIN_PERIOD = 0.0;
  output wire CLKFX180;
  output wire CLKFX;
  output wire CLKFXDV;
  output wire LOCKED;
  output wire PROGDONE;
  output wire [2:1] STATUS;
  input wire CLKIN;
  input wire FREEZEDCM;
  input wire PROGCLK;
  input wire PROGDATA;
  input wire PROGEN;
  input wire RST;

  initial begin
    if (SPREAD_SPECTRUM != "NONE" || STARTUP_WAIT != "FALSE") begin
      $display("ERROR DCM_CLKGEN %m: only SPREAD_SPECTRUM NONE, STARTUP_WAIT FALSE modelled");
      `PRIM_FATAL;
    end
    if (CLKFX_MULTIPLY < 2 || CLKFX_MULTIPLY > 256 || CLKFX_DIVIDE < 1 || CLKFX_DIVIDE > 256) begin
      $display("ERROR DCM_CLKGEN %m: M = %0d, D = %0d out of range", CLKFX_MULTIPLY, CLKFX_DIVIDE);
      `PRIM_FATAL;
    end
    if (CLKFX_MD_MAX + 1.0e-9 < 1.0 * CLKFX_MULTIPLY / CLKFX_DIVIDE) begin
      $display("ERROR DCM_CLKGEN %m: CLKFX_MD_MAX %f below M/D", CLKFX_MD_MAX);
      `PRIM_FATAL;
    end
  end

  real t_last = -1.0;
  real t_in = 0.0;
  real half = 0.0;
  integer stable = 0;
  integer fx_edges = 0;
  reg run = 1'b0;
  reg fx = 1'b0;

  always @(posedge CLKIN or posedge RST) begin
    if (RST) begin
      stable = 0;
      t_last = -1.0;
      run = 1'b0;
    end else begin
      if (PROGEN === 1'b1) begin
        $display("ERROR DCM_CLKGEN %m: dynamic reprogramming (PROGEN) not modelled");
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
        if ((t_in - CLKIN_PERIOD * 1000.0) > 0.01 * t_in
            || (CLKIN_PERIOD * 1000.0 - t_in) > 0.01 * t_in) begin
          $display("ERROR DCM_CLKGEN %m: CLKIN period %f ps, CLKIN_PERIOD says %f ns",
                   t_in, CLKIN_PERIOD);
          `PRIM_FATAL;
        end
        half = t_in * CLKFX_DIVIDE / CLKFX_MULTIPLY / 2.0;
        if (2.0 * half < 1.0e6 / 375.0 || 2.0 * half > 1.0e6 / 5.0) begin
          $display("ERROR DCM_CLKGEN %m: CLKFX period %f ps outside 5..375 MHz", 2.0 * half);
          `PRIM_FATAL;
        end
        run = 1'b1;
      end
    end
  end

  // CLKFX generator
  always begin
    if (run) begin
      #(half) fx = ~fx;
      if (fx && fx_edges < 16) fx_edges = fx_edges + 1;
      if (!run) begin
        fx = 1'b0;
        fx_edges = 0;
      end
    end else begin
      fx = 1'b0;
      fx_edges = 0;
      @(posedge run);
    end
  end

  assign CLKFX = fx;
  assign CLKFX180 = run ? ~fx : 1'b0;
  assign CLKFXDV = 1'bx;
  assign LOCKED = run && fx_edges >= 16;
  assign PROGDONE = 1'b0;
  assign STATUS = 2'b00;
endmodule
`default_nettype wire
