// Behavioural simulation model of the Xilinx UNISIM primitive IOBUF (bidirectional
// pad buffer), hand-written for refocus-hdl's testbenches (not the vendor model).
// Ports and parameters as Yosys's +/xilinx/cells_sim.v declares them.
// Model: IO driven with I while T is low, released (z) while T is high; O reads
// the pad. The pull-up of an open-drain bus (I²C SDA) is the testbench's (a
// `tri1` net or `pullup`), as on the board. No delay.
`timescale 1ps / 1fs
`default_nettype none
module IOBUF (IO, O, I, T);
  parameter integer DRIVE = 12;
  parameter IBUF_LOW_PWR = "TRUE";
  parameter IOSTANDARD = "DEFAULT";
  parameter SLEW = "SLOW";
  inout wire IO;
  output wire O;
  input wire I;
  input wire T;
  assign IO = T ? 1'bz : I;
  assign O = IO;
endmodule
`default_nettype wire
