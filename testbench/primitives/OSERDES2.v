// Behavioural simulation model of the Xilinx UNISIM primitive OSERDES2 (Spartan-6
// output serialiser), hand-written for refocus-hdl's testbenches (not the vendor
// model). Ports and parameters as Yosys's +/xilinx/cells_xtra.v declares them.
//
// Modelled (UG381, OSERDES2, SDR, the master/slave cascade of XAPP495's
// serdes_n_to_1 used by the HDMI transmitter): D1..D4 are captured at each CLKDIV
// rising edge (BYPASS_GCLK_FF "FALSE"); at the CLK0 rising edge where IOCE (the
// BUFPLL strobe) is high they are loaded into the 4-bit shift register of each
// half; every other CLK0 rising edge shifts. In the cascade the slave holds the
// first four bits (its D1 is sent first) and the master the rest: the master's
// register shifts into the slave's tail through master SHIFTOUT1 -> slave SHIFTIN1,
// the slave's head returns through slave SHIFTOUT3 -> master SHIFTIN3 into the
// master's output flip-flop, which drives OQ. With DATA_WIDTH 5 a word is slave
// D1, D2, D3, D4, master D1, one bit per CLK0 period, LSB first.
// Simplified: OQ changes one CLK0 after the shift register (one output flop, the
// silicon's internal latency is not modelled cycle-exactly); the 3-state path is
// not modelled (TQ, SHIFTOUT2/4 = 0; TRAIN must be 0); RST is asynchronous and
// clears all registers. Only DATA_WIDTH 5, DATA_RATE_OQ/OT "SDR", SERDES_MODE
// "MASTER"/"SLAVE", OUTPUT_MODE "SINGLE_ENDED", BYPASS_GCLK_FF "FALSE",
// TRAIN_PATTERN 0 are modelled, and OCE must be 1 and CLK1 0; anything else stops
// the simulation.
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
module OSERDES2 (OQ, SHIFTOUT1, SHIFTOUT2, SHIFTOUT3, SHIFTOUT4, TQ, CLK0, CLK1, CLKDIV,
                 D1, D2, D3, D4, IOCE, OCE, RST, SHIFTIN1, SHIFTIN2, SHIFTIN3, SHIFTIN4,
                 T1, T2, T3, T4, TCE, TRAIN);
  parameter BYPASS_GCLK_FF = "FALSE";
  parameter DATA_RATE_OQ = "DDR";
  parameter DATA_RATE_OT = "DDR";
  parameter integer DATA_WIDTH = 2;
  parameter OUTPUT_MODE = "SINGLE_ENDED";
  parameter SERDES_MODE = "NONE";
  parameter integer TRAIN_PATTERN = 0;
  output reg OQ = 1'b0;
  output wire SHIFTOUT1;
  output wire SHIFTOUT2;
  output wire SHIFTOUT3;
  output wire SHIFTOUT4;
  output wire TQ;
  input wire CLK0;
  input wire CLK1;
  input wire CLKDIV;
  input wire D1;
  input wire D2;
  input wire D3;
  input wire D4;
  input wire IOCE;
  input wire OCE;
  input wire RST;
  input wire SHIFTIN1;
  input wire SHIFTIN2;
  input wire SHIFTIN3;
  input wire SHIFTIN4;
  input wire T1;
  input wire T2;
  input wire T3;
  input wire T4;
  input wire TCE;
  input wire TRAIN;

  localparam MASTER = SERDES_MODE == "MASTER";
  initial begin
    if (DATA_WIDTH != 5 || DATA_RATE_OQ != "SDR" || DATA_RATE_OT != "SDR"
        || OUTPUT_MODE != "SINGLE_ENDED" || BYPASS_GCLK_FF != "FALSE" || TRAIN_PATTERN != 0
        || (SERDES_MODE != "MASTER" && SERDES_MODE != "SLAVE")) begin
      $display("ERROR OSERDES2 %m: configuration not modelled (DATA_WIDTH %0d, SERDES_MODE %0s)",
               DATA_WIDTH, SERDES_MODE);
      `PRIM_FATAL;
    end
  end

  reg [4:1] dreg = 4'd0;   // CLKDIV-domain capture of D4..D1
  reg [4:1] sr = 4'd0;     // CLK0-domain shift register, sr[1] is the next bit out

  always @(posedge CLKDIV or posedge RST)
    if (RST) dreg <= 4'd0;
    else dreg <= {D4, D3, D2, D1};

  always @(posedge CLK0 or posedge RST) begin
    if (RST) begin
      sr <= 4'd0;
      OQ <= 1'b0;
    end else begin
      if (OCE !== 1'b1 || CLK1 !== 1'b0 || TRAIN !== 1'b0) begin
        $display("ERROR OSERDES2 %m: OCE must be 1, CLK1 0, TRAIN 0 (OCE %b CLK1 %b TRAIN %b)",
                 OCE, CLK1, TRAIN);
        `PRIM_FATAL;
      end
      if (IOCE) sr <= dreg;
      else if (MASTER) sr <= {1'b0, sr[4:2]};
      else sr <= {SHIFTIN1, sr[4:2]};
      if (MASTER) OQ <= SHIFTIN3;
    end
  end

  assign SHIFTOUT1 = MASTER ? sr[1] : 1'b0;
  assign SHIFTOUT3 = MASTER ? 1'b0 : sr[1];
  assign SHIFTOUT2 = 1'b0;
  assign SHIFTOUT4 = 1'b0;
  assign TQ = 1'b0;
endmodule
`default_nettype wire
