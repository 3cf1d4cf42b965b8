//! Generated files: Verilog export, testbenches, constraints, ISE build scripts.
