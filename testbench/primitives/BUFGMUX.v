// Behavioural simulation model of the Xilinx UNISIM primitive BUFGMUX (global clock
// multiplexer), hand-written for refocus-hdl's testbenches (not the vendor model).
// Ports and parameter as Yosys's +/xilinx/cells_xtra.v declares them.
// Model: CLK_SEL_TYPE "ASYNC" only (what hdl/xilinx/bufgmux.rs emits): O follows I1
// while S, else I0, switching at once (a runt pulse at a switch is possible, as in
// the silicon's asynchronous mode; the design's resets absorb it). No delay.
`timescale 1ps / 1fs
`ifndef PRIM_FATAL
`ifdef VERILATOR
`define PRIM_FATAL $stop
`else
`define PRIM_FATAL $fatal(1)
`endif
`endif
`default_nettype none
module BUFGMUX (O, I0, I1, S);
  parameter CLK_SEL_TYPE = "SYNC";
  output wire O;
  input wire I0;
  input wire I1;
  input wire S;
  initial if (CLK_SEL_TYPE != "ASYNC") begin
    $display("ERROR BUFGMUX %m: CLK_SEL_TYPE %0s not modelled (only ASYNC)", CLK_SEL_TYPE);
    `PRIM_FATAL;
  end
  assign O = S ? I1 : I0;
endmodule
`default_nettype wire
