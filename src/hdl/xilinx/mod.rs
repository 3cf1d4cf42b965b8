//! Spartan-6 primitives as RustHDL blocks: each emits the primitive through
//! `Verilog::Wrapper` (no `cores`: the vendor library — ISE's unisims, or Yosys's
//! `+/xilinx/cells_xtra.v` with `-lib` — supplies the module) and carries a
//! behavioural model in `update()` for RustHDL simulation. Port and parameter names
//! are checked against Yosys's Spartan-6 declarations in `tests/hdmi.rs`.

pub mod bufg;
pub mod bufgmux;
pub mod bufio2;
pub mod bufpll;
pub mod dcm_clkgen;
pub mod ibufds;
pub mod iobuf;
pub mod iodelay2;
pub mod iserdes2;
pub mod obufds;
pub mod oserdes2;
pub mod pll_base;

pub use bufg::Bufg;
pub use bufgmux::Bufgmux;
pub use bufpll::BufPll;
pub use dcm_clkgen::DcmClkgen;
pub use iobuf::IobufOd;
pub use obufds::Obufds;
pub use oserdes2::Oserdes2x5;
pub use pll_base::PllBase;

/// The Verilog a wrapper block emits (for port-name checks and documentation).
pub fn wrapper_code(v: &rust_hdl::prelude::Verilog) -> Option<String> {
    match v {
        rust_hdl::prelude::Verilog::Wrapper(w) => Some(w.code.clone()),
        _ => None,
    }
}
