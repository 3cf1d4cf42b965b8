// Behavioural simulation model of the Xilinx UNISIM primitive ISERDES2 (Spartan-6
// input deserialiser), hand-written for refocus-hdl's testbenches (not the vendor
// model). Ports and parameters as Yosys's +/xilinx/cells_xtra.v declares them.
//
// Modelled: the 1:5 SDR master/slave cascade of XAPP495's serdes_1_to_5_diff_data
// and LiteX's S6DataCapture (INTERFACE_TYPE "RETIMED", BITSLIP_ENABLE "FALSE",
// master D from the master IODELAY2, slave D from the slave IODELAY2, master
// SHIFTOUT -> slave SHIFTIN, slave SHIFTOUT -> master SHIFTIN):
// - data: each CLK0 rising edge samples the master's D into a chain
//   D -> Q4 -> Q3 -> Q2 -> Q1 (master) -> SHIFTOUT -> Q4 (slave), so after five bits
//   {master Q4, Q3, Q2, Q1, slave Q4} holds them newest first, i.e. slave Q4 is the
//   first bit received (as LiteX and XAPP495 read them: word[0] = slave Q4);
// - at the CLK0 edge where IOCE (the BUFPLL strobe) is high the chain is copied to
//   a parallel register, which the Q outputs show from the next CLKDIV rising edge
//   (RETIMED);
// - phase detector (in the master): the slave samples the same data half a bit
//   later (its IODELAY2 is half a bit shorter) and returns that sample on its
//   SHIFTOUT. For every transition between two consecutive master bits the slave's
//   sample between them votes: equal to the later bit = the edge came early, the
//   master samples late in its bit: increment the delay; equal to the earlier bit:
//   decrement. Votes are summed over one parallel word; at the word's IOCE the sum
//   sets INCDEC (1 = increment) and VALID (sum not 0), shown from the next CLKDIV.
// Simplified: the silicon's internal pipeline latencies are not cycle-exact; the
// feedback outputs CFB0/CFB1/DFB and FABRICOUT are 0; RST (asynchronous) clears
// all registers. Only DATA_WIDTH 5, DATA_RATE "SDR", INTERFACE_TYPE "RETIMED",
// BITSLIP_ENABLE "FALSE", SERDES_MODE "MASTER"/"SLAVE", CE0 = 1, CLK1 = 0,
// BITSLIP = 0 are accepted.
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
module ISERDES2 (CFB0, CFB1, DFB, FABRICOUT, INCDEC, Q1, Q2, Q3, Q4, SHIFTOUT, VALID,
                 BITSLIP, CE0, CLK0, CLK1, CLKDIV, D, IOCE, RST, SHIFTIN);
  parameter BITSLIP_ENABLE = "FALSE";
  parameter DATA_RATE = "SDR";
  parameter integer DATA_WIDTH = 1;
  parameter INTERFACE_TYPE = "NETWORKING";
  parameter SERDES_MODE = "NONE";
  output wire CFB0;
  output wire CFB1;
  output wire DFB;
  output wire FABRICOUT;
  output reg INCDEC = 1'b0;
  output reg Q1 = 1'b0;
  output reg Q2 = 1'b0;
  output reg Q3 = 1'b0;
  output reg Q4 = 1'b0;
  output wire SHIFTOUT;
  output reg VALID = 1'b0;
  input wire BITSLIP;
  input wire CE0;
  input wire CLK0;
  input wire CLK1;
  input wire CLKDIV;
  input wire D;
  input wire IOCE;
  input wire RST;
  input wire SHIFTIN;

  localparam MASTER = SERDES_MODE == "MASTER";
  initial begin
    if (DATA_WIDTH != 5 || DATA_RATE != "SDR" || INTERFACE_TYPE != "RETIMED"
        || BITSLIP_ENABLE != "FALSE" || (SERDES_MODE != "MASTER" && SERDES_MODE != "SLAVE")) begin
      $display("ERROR ISERDES2 %m: configuration not modelled (DATA_WIDTH %0d, SERDES_MODE %0s)",
               DATA_WIDTH, SERDES_MODE);
      `PRIM_FATAL;
    end
  end

  reg [4:1] sh = 4'd0;      // master: Q4..Q1 chain; slave: sh[4] is its Q4
  reg edge_s = 1'b0;        // slave: its own sample of D (the edge sample)
  reg [4:1] par = 4'd0;     // parallel register (IOCE)
  reg m_prev = 1'b0;        // master: the previous bit, for the phase detector
  integer votes = 0;        // master: phase-detector sum over the current word
  reg v_par = 1'b0, id_par = 1'b0;

  always @(posedge CLK0 or posedge RST) begin
    if (RST) begin
      sh <= 4'd0;
      edge_s <= 1'b0;
      par <= 4'd0;
      m_prev <= 1'b0;
      votes = 0;
      v_par <= 1'b0;
      id_par <= 1'b0;
    end else begin
      if (CE0 !== 1'b1 || CLK1 !== 1'b0 || BITSLIP !== 1'b0) begin
        $display("ERROR ISERDES2 %m: CE0 must be 1, CLK1 0, BITSLIP 0");
        `PRIM_FATAL;
      end
      if (IOCE) begin
        par <= sh;
        if (MASTER) begin
          v_par <= votes != 0;
          id_par <= votes > 0;
        end
        votes = 0;
      end
      if (MASTER) begin
        sh <= {D, sh[4:2]};
        m_prev <= D;
        // SHIFTIN is the slave's sample taken at the previous edge, half a bit
        // after the master's previous bit (m_prev) and before this one (D)
        if (m_prev !== D && D !== 1'bx && m_prev !== 1'bx && SHIFTIN !== 1'bx)
          votes = votes + ((SHIFTIN == D) ? 1 : -1);
      end else begin
        sh <= {SHIFTIN, 3'd0};
        edge_s <= D;
      end
    end
  end

  always @(posedge CLKDIV or posedge RST) begin
    if (RST) begin
      {Q4, Q3, Q2, Q1} <= 4'd0;
      VALID <= 1'b0;
      INCDEC <= 1'b0;
    end else begin
      {Q4, Q3, Q2, Q1} <= par;
      VALID <= v_par;
      INCDEC <= id_par;
    end
  end

  assign SHIFTOUT = MASTER ? sh[1] : edge_s;
  assign CFB0 = 1'b0;
  assign CFB1 = 1'b0;
  assign DFB = 1'b0;
  assign FABRICOUT = 1'b0;
endmodule
`default_nettype wire
