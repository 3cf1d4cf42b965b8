// Behavioural simulation model of the Xilinx UNISIM primitive BUFG (global clock
// buffer), hand-written for refocus-hdl's testbenches (not the vendor model).
// Ports as Yosys's +/xilinx/cells_sim.v declares them. Model: O = I, no delay.
`timescale 1ps / 1fs
`default_nettype none
module BUFG (output wire O, input wire I);
  assign O = I;
endmodule
`default_nettype wire
