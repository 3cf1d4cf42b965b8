// Behavioural simulation model of the Xilinx UNISIM primitive BUFIO2 (Spartan-6 I/O
// clock buffer), hand-written for refocus-hdl's testbenches (not the vendor model).
// Ports and parameters as Yosys's +/xilinx/cells_xtra.v declares them.
// Model: only the undivided use of XAPP495's receiver (DIVIDE 1, DIVIDE_BYPASS
// "TRUE", I_INVERT "FALSE", USE_DOUBLER "FALSE"): DIVCLK = IOCLK = I, no delay,
// SERDESSTROBE = 0. Any other configuration stops the simulation.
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
module BUFIO2 (DIVCLK, IOCLK, SERDESSTROBE, I);
  parameter DIVIDE_BYPASS = "TRUE";
  parameter integer DIVIDE = 1;
  parameter I_INVERT = "FALSE";
  parameter USE_DOUBLER = "FALSE";
  output wire DIVCLK;
  output wire IOCLK;
  output wire SERDESSTROBE;
  input wire I;
  initial if (DIVIDE != 1 || DIVIDE_BYPASS != "TRUE" || I_INVERT != "FALSE" || USE_DOUBLER != "FALSE") begin
    $display("ERROR BUFIO2 %m: only DIVIDE 1, DIVIDE_BYPASS TRUE, no inversion or doubler modelled");
    `PRIM_FATAL;
  end
  assign DIVCLK = I;
  assign IOCLK = I;
  assign SERDESSTROBE = 1'b0;
endmodule
`default_nettype wire
