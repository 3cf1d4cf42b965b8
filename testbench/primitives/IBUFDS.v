// Behavioural simulation model of the Xilinx UNISIM primitive IBUFDS (differential
// input buffer), hand-written for refocus-hdl's testbenches (not the vendor model).
// Ports and parameters as Yosys's +/xilinx/cells_xtra.v declares them.
// Model: O = I when I and IB differ, X when they do not (no valid differential
// level); no delay. Only IOSTANDARD "TMDS_33" (the Atlys HDMI pins) is modelled.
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
module IBUFDS (O, I, IB);
  parameter CAPACITANCE = "DONT_CARE";
  parameter DIFF_TERM = "FALSE";
  parameter DQS_BIAS = "FALSE";
  parameter IBUF_DELAY_VALUE = "0";
  parameter IBUF_LOW_PWR = "TRUE";
  parameter IFD_DELAY_VALUE = "AUTO";
  parameter IOSTANDARD = "DEFAULT";
  output wire O;
  input wire I;
  input wire IB;
  initial if (IOSTANDARD != "TMDS_33") begin
    $display("ERROR IBUFDS %m: IOSTANDARD %0s not modelled (only TMDS_33)", IOSTANDARD);
    `PRIM_FATAL;
  end
  assign O = (I === 1'b1 && IB === 1'b0) ? 1'b1 : (I === 1'b0 && IB === 1'b1) ? 1'b0 : 1'bx;
endmodule
`default_nettype wire
