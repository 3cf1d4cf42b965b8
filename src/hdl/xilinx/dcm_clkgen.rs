//! `DCM_CLKGEN` frequency synthesiser: CLKFX = CLKIN · M / D.
//!
//! Model: `clkfx` follows `clkin` (no frequency synthesis in RustHDL simulation);
//! `locked` rises after 16 rising edges of `clkin` out of reset.

use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct DcmClkgen {
    pub clkin: Signal<In, Clock>,
    pub rst: Signal<In, Bit>,
    pub clkfx: Signal<Out, Clock>,
    pub locked: Signal<Out, Bit>,
    _m: u32,
    _d: u32,
    _clkin_period_ns: f64,
    _edges: u32,
}

impl DcmClkgen {
    /// `m` = CLKFX_MULTIPLY (2..=256), `d` = CLKFX_DIVIDE (1..=256).
    pub fn new(m: u32, d: u32, clkin_mhz: f64) -> Self {
        Self {
            clkin: Default::default(),
            rst: Default::default(),
            clkfx: Default::default(),
            locked: Default::default(),
            _m: m,
            _d: d,
            _clkin_period_ns: 1000.0 / clkin_mhz,
            _edges: 0,
        }
    }
}

impl Logic for DcmClkgen {
    fn update(&mut self) {
        self.clkfx.next = self.clkin.val();
        if self.clkin.pos_edge() && self._edges < 16 {
            self._edges += 1;
        }
        if self.rst.val() {
            self._edges = 0;
        }
        self.locked.next = self._edges >= 16;
    }
    fn connect(&mut self) {
        self.clkfx.connect();
        self.locked.connect();
    }
    fn hdl(&self) -> Verilog {
        Verilog::Wrapper(Wrapper {
            code: format!(
                r#"DCM_CLKGEN #(
    .CLKFX_MULTIPLY({m}), .CLKFX_DIVIDE({d}), .CLKFX_MD_MAX({md:.3}),
    .CLKIN_PERIOD({p:.3}), .SPREAD_SPECTRUM("NONE"), .STARTUP_WAIT("FALSE")
) dcm_inst (
    .CLKIN(clkin), .RST(rst), .CLKFX(clkfx), .LOCKED(locked),
    .FREEZEDCM(1'b0), .PROGCLK(1'b0), .PROGDATA(1'b0), .PROGEN(1'b0),
    .CLKFX180(), .CLKFXDV(), .PROGDONE(), .STATUS());"#,
                m = self._m,
                d = self._d,
                md = self._m as f64 / self._d as f64,
                p = self._clkin_period_ns
            ),
            cores: String::new(),
        })
    }
}
