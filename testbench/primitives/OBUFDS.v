// Behavioural simulation model of the Xilinx UNISIM primitive OBUFDS (differential
// output buffer), hand-written for refocus-hdl's testbenches (not the vendor model).
// Ports and parameters as Yosys's +/xilinx/cells_xtra.v declares them.
// Model: O = I, OB = ~I, no delay. Only IOSTANDARD "TMDS_33" (the Atlys HDMI pins)
// is modelled; any other value stops the simulation.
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
module OBUFDS (O, OB, I);
  parameter CAPACITANCE = "DONT_CARE";
  parameter IOSTANDARD = "DEFAULT";
  parameter SLEW = "SLOW";
  output wire O;
  output wire OB;
  input wire I;
  initial if (IOSTANDARD != "TMDS_33") begin
    $display("ERROR OBUFDS %m: IOSTANDARD %0s not modelled (only TMDS_33)", IOSTANDARD);
    `PRIM_FATAL;
  end
  assign O = I;
  assign OB = ~I;
endmodule
`default_nettype wire
