// Behavioural simulation model of the Xilinx UNISIM primitive BUFPLL (Spartan-6 I/O
// clock buffer driven by a PLL), hand-written for refocus-hdl's testbenches (not the
// vendor model). Ports and parameters as Yosys's +/xilinx/cells_xtra.v declares them.
//
// Model (UG381, BUFPLL): IOCLK = PLLIN. With ENABLE_SYNC "TRUE" the SERDESSTROBE is
// synchronised to GCLK (= PLLIN / DIVIDE, from the same PLL with aligned rising
// edges): it is high for one IOCLK period in DIVIDE, so that the SERDES loads (or
// unloads) its parallel word on the first IOCLK rising edge after each GCLK rising
// edge. GCLK is sampled at IOCLK falling edges (race-free, as the rising edges
// coincide); a GCLK whose period is not DIVIDE IOCLK periods stops the simulation.
// LOCK = LOCKED once the strobe has been synchronised for two GCLK periods.
// Simplified: no propagation delays; the silicon's exact strobe phase inside the
// GCLK period is not documented bit-for-bit, the model's choice is one fixed phase.
// Only DIVIDE 5 (the 5:1 SERDES the designs use) and ENABLE_SYNC "TRUE" are modelled.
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
module BUFPLL (IOCLK, LOCK, SERDESSTROBE, GCLK, LOCKED, PLLIN);
  parameter integer DIVIDE = 1;
  parameter ENABLE_SYNC = "TRUE";
  output wire IOCLK;
  output wire LOCK;
  output reg SERDESSTROBE = 1'b0;
  input wire GCLK;
  input wire LOCKED;
  input wire PLLIN;

  initial if (DIVIDE != 5 || ENABLE_SYNC != "TRUE") begin
    $display("ERROR BUFPLL %m: only DIVIDE 5, ENABLE_SYNC TRUE modelled (DIVIDE %0d)", DIVIDE);
    `PRIM_FATAL;
  end

  assign IOCLK = PLLIN;

  reg gclk_prev = 1'b0;
  integer count = 0;      // IOCLK falling edges since the last GCLK rising edge
  integer synced = 0;     // GCLK periods seen with the right length
  always @(negedge PLLIN or negedge LOCKED) begin
    if (!LOCKED) begin
      synced = 0;
      count = 0;
      SERDESSTROBE = 1'b0;
      gclk_prev = 1'b0;
    end else begin
      if (GCLK && !gclk_prev) begin
        if (synced > 0 && count != DIVIDE) begin
          $display("ERROR BUFPLL %m: GCLK period is %0d IOCLK periods, DIVIDE is %0d", count, DIVIDE);
          `PRIM_FATAL;
        end
        if (synced < 2) synced = synced + 1;
        count = 0;
      end
      count = count + 1;
      SERDESSTROBE = (synced > 0) && (count == 1);
      gclk_prev = GCLK;
    end
  end

  assign LOCK = LOCKED && synced >= 2;
endmodule
`default_nettype wire
