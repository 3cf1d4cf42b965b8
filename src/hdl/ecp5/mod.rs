//! Lattice ECP5 primitives as RustHDL blocks, as `hdl::xilinx` for Spartan-6:
//! each emits the primitive through `Verilog::Wrapper` (no `cores`: Yosys's
//! `+/ecp5/cells_bb.v`, or our simulation models in `testbench/primitives/`,
//! supply the module) and carries a behavioural model in `update()`. Port and
//! parameter names are checked against Yosys's ECP5 declarations in
//! `tests/ecp5_primitives.rs`.
//!
//! No `ODDRX2F`/`ECLKSYNCB`/`CLKDIVF`: the ECP5's x2 output gearing exists only
//! on the left and right I/O banks, and the ULX3S's GPDI pins are on the top
//! bank (nextpnr-ecp5: "IOLOGIC 'gpdi_dp[3]$tr_io$IOL' is set to mode 'ODDRXN',
//! but this is only supported for left and right IO"), so the serialiser uses
//! `ODDRX1F` with a two-bit-wide last stage (`boards::ulx3s::gpdi_phy`).

pub mod ehxplll;
pub mod oddrx1f;

pub use ehxplll::Ehxplll;
pub use oddrx1f::Oddrx1f;
