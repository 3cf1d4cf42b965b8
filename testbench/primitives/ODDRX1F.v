// Behavioural simulation model of the Lattice ECP5 primitive ODDRX1F (2:1 DDR
// output), hand-written for refocus-hdl's testbenches (not the vendor model). Ports
// and parameters as Yosys's +/ecp5/cells_bb.v declares them.
// Model: D0 and D1 are captured at each rising edge of SCLK; Q is D0 while SCLK is
// high and D1 while it is low, so D0 goes out first. Simplified: no internal latency,
// no GSR; RST (asynchronous) clears the captured pair.
`timescale 1ps / 1fs
`default_nettype none
module ODDRX1F (input wire SCLK, input wire RST, input wire D0, input wire D1,
                output wire Q);
  parameter GSR = "ENABLED";
  reg [1:0] w = 2'd0;
  always @(posedge SCLK or posedge RST) begin
    if (RST) w <= 2'd0;
    else w <= {D1, D0};
  end
  assign Q = SCLK ? w[0] : w[1];
endmodule
`default_nettype wire
