// Behavioural simulation model of the Xilinx UNISIM primitive IODELAY2 (Spartan-6
// input delay), hand-written for refocus-hdl's testbenches (not the vendor model).
// Ports and parameters as Yosys's +/xilinx/cells_xtra.v declares them.
//
// Modelled: the receive path of XAPP495's serdes_1_to_5_diff_data / LiteX's
// S6DataCapture, IDELAY_TYPE "DIFF_PHASE_DETECTOR", DELAY_SRC "IDATAIN", DATA_RATE
// "SDR": DATAOUT = IDATAIN delayed by `taps * SIM_TAPDELAY_VALUE` ps (a transport
// delay). All control is sampled at CLK rising edges while BUSY is low:
// - CAL measures the IOCLK0 period in taps (n = period / SIM_TAPDELAY_VALUE) and
//   then acts as RST; BUSY is high for 16 CLK periods;
// - RST sets the delay to the calibrated position: the SLAVE at n/2 taps and the
//   MASTER at n taps, i.e. the master samples half a bit before the slave (in the
//   data's time), so that one sits in the middle of the eye when the other sits
//   on the edge, with half a bit of room either way; BUSY for 4 CLK periods;
// - CE with INC = 1 (0) adds (removes) one tap; BUSY for 4 CLK periods.
//   COUNTER_WRAPAROUND "STAY_AT_LIMIT" saturates at 0 and 255, "WRAPAROUND" wraps.
// Simplified: the calibrated positions above are this model's choice (UG381 gives
// the behaviour, not tap-exact values); tap delay is exact and temperature-free;
// BUSY lengths are arbitrary but fixed; the output path (ODATAIN, T, DOUT, TOUT)
// and DATAOUT2 are not modelled (driven 0 / X). Only the values above, IOCLK1 = 0,
// IDELAY_MODE "NORMAL", SERDES_MODE "MASTER"/"SLAVE" are accepted.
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
module IODELAY2 (BUSY, DATAOUT2, DATAOUT, DOUT, TOUT, CAL, CE, CLK, IDATAIN, INC, IOCLK0,
                 IOCLK1, ODATAIN, RST, T);
  parameter COUNTER_WRAPAROUND = "WRAPAROUND";
  parameter DATA_RATE = "SDR";
  parameter DELAY_SRC = "IO";
  parameter integer IDELAY2_VALUE = 0;
  parameter IDELAY_MODE = "NORMAL";
  parameter IDELAY_TYPE = "DEFAULT";
  parameter integer IDELAY_VALUE = 0;
  parameter integer ODELAY_VALUE = 0;
  parameter SERDES_MODE = "NONE";
  parameter integer SIM_TAPDELAY_VALUE = 75;
  output wire BUSY;
  output wire DATAOUT2;
  output reg DATAOUT = 1'b0;
  output wire DOUT;
  output wire TOUT;
  input wire CAL;
  input wire CE;
  input wire CLK;
  input wire IDATAIN;
  input wire INC;
  input wire IOCLK0;
  input wire IOCLK1;
  input wire ODATAIN;
  input wire RST;
  input wire T;

  // Kept a module of its own in Verilator: Verilator 5.006 inlines a small
  // module into its parent and then scales the inlined delays by the parent's
  // time unit, not this file's 1 ps — the exported designs are `timescale 1ns`,
  // so the delay line below ran 1000x too long (27 taps = 1.3 us; measured: the
  // receiver's words never aligned in Verilator, and the generated C++ showed
  // 1,000,000 fs per unit). Not inlined, it matches Icarus event for event.
  /*verilator no_inline_module*/
  localparam MASTER = SERDES_MODE == "MASTER";
  localparam WRAP = COUNTER_WRAPAROUND == "WRAPAROUND";
  initial begin
    if (IDELAY_TYPE != "DIFF_PHASE_DETECTOR" || DELAY_SRC != "IDATAIN" || DATA_RATE != "SDR"
        || IDELAY_MODE != "NORMAL" || (SERDES_MODE != "MASTER" && SERDES_MODE != "SLAVE")
        || (COUNTER_WRAPAROUND != "WRAPAROUND" && COUNTER_WRAPAROUND != "STAY_AT_LIMIT")
        || SIM_TAPDELAY_VALUE < 1) begin
      $display("ERROR IODELAY2 %m: configuration not modelled (IDELAY_TYPE %0s, SERDES_MODE %0s)",
               IDELAY_TYPE, SERDES_MODE);
      `PRIM_FATAL;
    end
  end

  // IOCLK0 period, measured continuously
  real t_io_last = -1.0;
  real t_io = 0.0;
  always @(posedge IOCLK0) begin
    if (t_io_last >= 0.0) t_io = $realtime - t_io_last;
    t_io_last = $realtime;
  end

  integer taps = 0;       // current delay
  integer bit_taps = 0;   // calibrated taps per IOCLK0 period
  integer busy = 0;       // CLK periods left with BUSY high
  always @(posedge CLK) begin
    if (IOCLK1 !== 1'b0) begin
      $display("ERROR IODELAY2 %m: IOCLK1 must be 0 (SDR)");
      `PRIM_FATAL;
    end
    if (busy > 0) busy = busy - 1;
    else if (CAL === 1'b1) begin
      if (t_io <= 0.0) begin
        $display("ERROR IODELAY2 %m: CAL before IOCLK0 runs");
        `PRIM_FATAL;
      end
      bit_taps = $rtoi(t_io / SIM_TAPDELAY_VALUE + 0.5);
      taps = MASTER ? bit_taps : bit_taps / 2;
      busy = 16;
    end else if (RST === 1'b1) begin
      taps = MASTER ? bit_taps : bit_taps / 2;
      busy = 4;
    end else if (CE === 1'b1) begin
      if (INC === 1'b1) taps = (taps == 255) ? (WRAP ? 0 : 255) : taps + 1;
      else taps = (taps == 0) ? (WRAP ? 255 : 0) : taps - 1;
      busy = 4;
    end
  end
  assign BUSY = busy > 0;

  always @(IDATAIN) DATAOUT <= #(taps * SIM_TAPDELAY_VALUE) IDATAIN;

  assign DATAOUT2 = 1'bx;
  assign DOUT = 1'b0;
  assign TOUT = 1'b0;
endmodule
`default_nettype wire
