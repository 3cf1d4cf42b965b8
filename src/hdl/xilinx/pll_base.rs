//! `PLL_BASE` with internal feedback, configured from a [`ClockPlan`]:
//! CLKOUT0 = VCO / O (serial, to BUFPLL), CLKOUT1 = VCO / 5O (2× pixel),
//! CLKOUT2 = VCO / 10O (pixel).
//!
//! Model: RustHDL cannot synthesise new frequencies inside a block, so the clock
//! outputs follow `clkin` (frequencies are the plan's business and are checked in
//! `reference::clock_plan`); `locked` rises after 16 rising edges of `clkin` out
//! of reset and falls with `rst`.

use crate::reference::clock_plan::ClockPlan;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct PllBase {
    pub clkin: Signal<In, Clock>,
    pub rst: Signal<In, Bit>,
    pub clkout0: Signal<Out, Clock>,
    pub clkout1: Signal<Out, Clock>,
    pub clkout2: Signal<Out, Clock>,
    pub locked: Signal<Out, Bit>,
    _plan: ClockPlan,
    _edges: u32,
}

impl PllBase {
    pub fn new(plan: &ClockPlan) -> Self {
        Self {
            clkin: Default::default(),
            rst: Default::default(),
            clkout0: Default::default(),
            clkout1: Default::default(),
            clkout2: Default::default(),
            locked: Default::default(),
            _plan: *plan,
            _edges: 0,
        }
    }
}

impl Logic for PllBase {
    fn update(&mut self) {
        self.clkout0.next = self.clkin.val();
        self.clkout1.next = self.clkin.val();
        self.clkout2.next = self.clkin.val();
        if self.clkin.pos_edge() && self._edges < 16 {
            self._edges += 1;
        }
        if self.rst.val() {
            self._edges = 0;
        }
        self.locked.next = self._edges >= 16;
    }
    fn connect(&mut self) {
        self.clkout0.connect();
        self.clkout1.connect();
        self.clkout2.connect();
        self.locked.connect();
    }
    fn hdl(&self) -> Verilog {
        let p = &self._plan;
        let desc = format!(
            "VCO {:.4} MHz, serial {:.4} MHz, 2x {:.4} MHz, pixel {:.4} MHz ({:+.3} ppm)",
            p.vco_mhz(),
            p.serial_mhz(),
            p.pixel2x_mhz(),
            p.pixel_mhz(),
            p.ppm()
        );
        Verilog::Wrapper(Wrapper {
            code: format!(
                r#"wire clkfb;
// {desc}
PLL_BASE #(
    .BANDWIDTH("OPTIMIZED"), .CLK_FEEDBACK("CLKFBOUT"), .COMPENSATION("INTERNAL"),
    .CLKIN_PERIOD({period:.3}), .DIVCLK_DIVIDE({divclk}), .CLKFBOUT_MULT({mult}),
    .CLKOUT0_DIVIDE({o0}), .CLKOUT1_DIVIDE({o1}), .CLKOUT2_DIVIDE({o2}),
    .CLKOUT0_PHASE(0.0), .CLKOUT1_PHASE(0.0), .CLKOUT2_PHASE(0.0),
    .CLKOUT0_DUTY_CYCLE(0.5), .CLKOUT1_DUTY_CYCLE(0.5), .CLKOUT2_DUTY_CYCLE(0.5),
    .REF_JITTER(0.100)
) pll_inst (
    .CLKIN(clkin), .RST(rst), .CLKFBIN(clkfb), .CLKFBOUT(clkfb),
    .CLKOUT0(clkout0), .CLKOUT1(clkout1), .CLKOUT2(clkout2),
    .CLKOUT3(), .CLKOUT4(), .CLKOUT5(), .LOCKED(locked));"#,
                period = 1000.0 / p.pll_in_mhz(),
                divclk = p.divclk,
                mult = p.mult,
                o0 = p.out_div,
                o1 = 5 * p.out_div,
                o2 = 10 * p.out_div,
            ),
            cores: String::new(),
        })
    }
}
