//! External tools: Verilator and Icarus runs of exported Verilog, Yosys synthesis.
