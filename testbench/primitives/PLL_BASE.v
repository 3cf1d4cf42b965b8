// Behavioural simulation model of the Xilinx UNISIM primitive PLL_BASE (Spartan-6
// PLL), hand-written for refocus-hdl's testbenches (not the vendor model). Ports and
// parameters as Yosys's +/xilinx/cells_xtra.v declares them.
//
// Model: the CLKIN period is measured at its rising edges; after three equal
// periods the VCO runs at f_in * CLKFBOUT_MULT / DIVCLK_DIVIDE (period checked
// against DS162's 400..1080 MHz, and the measured CLKIN against CLKIN_PERIOD within
// 1 %). Every output is counted from the same VCO half-period ticks, so
// CLKOUTn = VCO / CLKOUTn_DIVIDE and CLKFBOUT = VCO / CLKFBOUT_MULT have 50 % duty
// cycles (also for odd divides) and rising edges aligned to each other at start-up
// (phase 0). LOCKED rises after 32 CLKFBIN rising edges, so it only rises when the
// feedback loop is wired (CLK_FEEDBACK "CLKFBOUT": CLKFBIN driven by CLKFBOUT).
// RST (asynchronous) stops the outputs and drops LOCKED; so does a stopped CLKIN
// (no edge for 4 periods), after which the next clock is measured afresh.
// Once running, the VCO follows the input's frequency when its stable period moves
// by more than 0.2 %.
// Simplified: open loop (outputs are not phase-aligned to CLKIN, no jitter, no
// lock-acquisition transient: outputs are clean from the first edge); only phase 0,
// duty 0.5, CLK_FEEDBACK "CLKFBOUT" and COMPENSATION "INTERNAL" are modelled, any
// other value stops the simulation.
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
module PLL_BASE (CLKFBOUT, CLKOUT0, CLKOUT1, CLKOUT2, CLKOUT3, CLKOUT4, CLKOUT5, LOCKED,
                 CLKFBIN, CLKIN, RST);
  parameter BANDWIDTH = "OPTIMIZED";
  parameter integer CLKFBOUT_MULT = 1;
  parameter real CLKFBOUT_PHASE = 0.0;
  parameter real CLKIN_PERIOD = 0.000;
  parameter integer CLKOUT0_DIVIDE = 1;
  parameter real CLKOUT0_DUTY_CYCLE = 0.5;
  parameter real CLKOUT0_PHASE = 0.0;
  parameter integer CLKOUT1_DIVIDE = 1;
  parameter real CLKOUT1_DUTY_CYCLE = 0.5;
  parameter real CLKOUT1_PHASE = 0.0;
  parameter integer CLKOUT2_DIVIDE = 1;
  parameter real CLKOUT2_DUTY_CYCLE = 0.5;
  parameter real CLKOUT2_PHASE = 0.0;
  parameter integer CLKOUT3_DIVIDE = 1;
  parameter real CLKOUT3_DUTY_CYCLE = 0.5;
  parameter real CLKOUT3_PHASE = 0.0;
  parameter integer CLKOUT4_DIVIDE = 1;
  parameter real CLKOUT4_DUTY_CYCLE = 0.5;
  parameter real CLKOUT4_PHASE = 0.0;
  parameter integer CLKOUT5_DIVIDE = 1;
  parameter real CLKOUT5_DUTY_CYCLE = 0.5;
  parameter real CLKOUT5_PHASE = 0.0;
  parameter CLK_FEEDBACK = "CLKFBOUT";
  parameter COMPENSATION = "SYSTEM_SYNCHRONOUS";
  parameter integer DIVCLK_DIVIDE = 1;
  parameter real REF_JITTER = 0.100;
  parameter RESET_ON_LOSS_OF_LOCK = "FALSE";
  output reg CLKFBOUT = 1'b0;
  output reg CLKOUT0 = 1'b0;
  output reg CLKOUT1 = 1'b0;
  output reg CLKOUT2 = 1'b0;
  output reg CLKOUT3 = 1'b0;
  output reg CLKOUT4 = 1'b0;
  output reg CLKOUT5 = 1'b0;
  output wire LOCKED;
  input wire CLKFBIN;
  input wire CLKIN;
  input wire RST;

  initial begin
    if (CLKOUT0_PHASE != 0.0 || CLKOUT1_PHASE != 0.0 || CLKOUT2_PHASE != 0.0
        || CLKOUT3_PHASE != 0.0 || CLKOUT4_PHASE != 0.0 || CLKOUT5_PHASE != 0.0
        || CLKFBOUT_PHASE != 0.0) begin
      $display("ERROR PLL_BASE %m: only phase 0 is modelled");
      `PRIM_FATAL;
    end
    if (CLKOUT0_DUTY_CYCLE != 0.5 || CLKOUT1_DUTY_CYCLE != 0.5 || CLKOUT2_DUTY_CYCLE != 0.5
        || CLKOUT3_DUTY_CYCLE != 0.5 || CLKOUT4_DUTY_CYCLE != 0.5 || CLKOUT5_DUTY_CYCLE != 0.5) begin
      $display("ERROR PLL_BASE %m: only duty cycle 0.5 is modelled");
      `PRIM_FATAL;
    end
    if (CLK_FEEDBACK != "CLKFBOUT" || COMPENSATION != "INTERNAL") begin
      $display("ERROR PLL_BASE %m: only CLK_FEEDBACK CLKFBOUT, COMPENSATION INTERNAL modelled");
      `PRIM_FATAL;
    end
    if (CLKFBOUT_MULT < 1 || CLKFBOUT_MULT > 64 || DIVCLK_DIVIDE < 1 || DIVCLK_DIVIDE > 52
        || CLKOUT0_DIVIDE < 1 || CLKOUT0_DIVIDE > 128 || CLKOUT1_DIVIDE < 1 || CLKOUT1_DIVIDE > 128
        || CLKOUT2_DIVIDE < 1 || CLKOUT2_DIVIDE > 128 || CLKOUT3_DIVIDE < 1 || CLKOUT3_DIVIDE > 128
        || CLKOUT4_DIVIDE < 1 || CLKOUT4_DIVIDE > 128 || CLKOUT5_DIVIDE < 1 || CLKOUT5_DIVIDE > 128) begin
      $display("ERROR PLL_BASE %m: a multiplier or divider is out of range");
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

  always @(posedge CLKIN or posedge RST) begin
    if (RST) begin
      stable = 0;
      t_last = -1.0;
      run = 1'b0;
    end else begin
      if (t_last >= 0.0) begin
        if (t_in > 0.0 && ($realtime - t_last - t_in) < 0.001 * t_in
            && (t_in - ($realtime - t_last)) < 0.001 * t_in)
          stable = stable + 1;
        else
          stable = 0;
        t_in = $realtime - t_last;
      end
      t_last = $realtime;
      // a locked PLL follows its input's frequency (a clock mux switching to a
      // source 0.5 % off): the VCO period is re-derived when the input's stable
      // period moves by more than 0.2 % (edge jitter stays below that)
      if (stable >= 3 && run
          && ((t_in * DIVCLK_DIVIDE / CLKFBOUT_MULT / 2.0 - half) > 0.002 * half
              || (half - t_in * DIVCLK_DIVIDE / CLKFBOUT_MULT / 2.0) > 0.002 * half))
        half = t_in * DIVCLK_DIVIDE / CLKFBOUT_MULT / 2.0;
      if (stable == 3 && !run) begin
        if ((t_in - CLKIN_PERIOD * 1000.0) > 0.01 * t_in
            || (CLKIN_PERIOD * 1000.0 - t_in) > 0.01 * t_in) begin
          $display("ERROR PLL_BASE %m: CLKIN period %f ps, CLKIN_PERIOD says %f ns",
                   t_in, CLKIN_PERIOD);
          `PRIM_FATAL;
        end
        half = t_in * DIVCLK_DIVIDE / CLKFBOUT_MULT / 2.0;
        if (2.0 * half < 1.0e6 / 1080.0 || 2.0 * half > 1.0e6 / 400.0) begin
          $display("ERROR PLL_BASE %m: VCO period %f ps outside 400..1080 MHz", 2.0 * half);
          `PRIM_FATAL;
        end
        run = 1'b1;
      end
    end
  end

  // output n is high during the first CLKOUTn_DIVIDE half-periods of the VCO of
  // each of its periods
  task set_outputs;
    begin
      CLKOUT0 = ((h / CLKOUT0_DIVIDE) % 2) == 0;
      CLKOUT1 = ((h / CLKOUT1_DIVIDE) % 2) == 0;
      CLKOUT2 = ((h / CLKOUT2_DIVIDE) % 2) == 0;
      CLKOUT3 = ((h / CLKOUT3_DIVIDE) % 2) == 0;
      CLKOUT4 = ((h / CLKOUT4_DIVIDE) % 2) == 0;
      CLKOUT5 = ((h / CLKOUT5_DIVIDE) % 2) == 0;
      CLKFBOUT = ((h / CLKFBOUT_MULT) % 2) == 0;
    end
  endtask

  always begin
    if (run) begin
      set_outputs;
      #(half) h = h + 64'd1;
      // loss of the input clock (no CLKIN edge for 4 periods): LOCKED drops, the
      // outputs stop and the next clock is measured afresh (a cable pulled and
      // a source at another frequency plugged in)
      if (run && t_last >= 0.0 && $realtime - t_last > 4.0 * t_in) begin
        run = 1'b0;
        stable = 0;
        t_last = -1.0;
      end
      if (!run) h = 64'd0;
    end else begin
      {CLKOUT0, CLKOUT1, CLKOUT2, CLKOUT3, CLKOUT4, CLKOUT5, CLKFBOUT} = 7'd0;
      h = 64'd0;
      @(posedge run);
    end
  end

  always @(posedge CLKFBIN or negedge run) begin
    if (!run) fb_edges = 0;
    else if (fb_edges < 32) fb_edges = fb_edges + 1;
  end

  assign LOCKED = run && fb_edges >= 32;
endmodule
`default_nettype wire
