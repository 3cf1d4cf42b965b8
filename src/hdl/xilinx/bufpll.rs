//! `BUFPLL`: drives the I/O clock network from a PLL output (`pllin`, the serial
//! clock) and makes the `serdesstrobe` that loads the OSERDES2s once every `divide`
//! I/O clocks, aligned to `gclk` (the 2× pixel clock on a BUFG).
//!
//! Model: `ioclk` follows `pllin`; at each rising edge of `pllin` a phase counter
//! restarts when `gclk` has just risen and otherwise counts modulo `divide`; the
//! strobe is high while the counter is 0 (one I/O clock in `divide`, at a fixed
//! phase to `gclk`); `lock` follows `locked`. DS162: BUFPLL at most 1080 MHz
//! for the −3 speed grade.

use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct BufPll {
    pub pllin: Signal<In, Clock>,
    pub gclk: Signal<In, Clock>,
    pub locked: Signal<In, Bit>,
    pub ioclk: Signal<Out, Clock>,
    pub serdesstrobe: Signal<Out, Bit>,
    pub lock: Signal<Out, Bit>,
    _divide: u32,
    _count: u32,
    _gclk_prev: bool,
}

impl BufPll {
    pub fn new(divide: u32) -> Self {
        Self {
            pllin: Default::default(),
            gclk: Default::default(),
            locked: Default::default(),
            ioclk: Default::default(),
            serdesstrobe: Default::default(),
            lock: Default::default(),
            _divide: divide,
            _count: 0,
            _gclk_prev: false,
        }
    }
}

impl Logic for BufPll {
    fn update(&mut self) {
        self.ioclk.next = self.pllin.val();
        self.lock.next = self.locked.val();
        if self.pllin.pos_edge() {
            let g = self.gclk.val().clk;
            if g && !self._gclk_prev {
                self._count = 0;
            } else {
                self._count = (self._count + 1) % self._divide;
            }
            self._gclk_prev = g;
            self.serdesstrobe.next = self._count == 0;
        }
    }
    fn connect(&mut self) {
        self.ioclk.connect();
        self.serdesstrobe.connect();
        self.lock.connect();
    }
    fn hdl(&self) -> Verilog {
        Verilog::Wrapper(Wrapper {
            code: format!(
                r#"BUFPLL #(.DIVIDE({d}), .ENABLE_SYNC("TRUE")) bufpll_inst (
    .PLLIN(pllin), .GCLK(gclk), .LOCKED(locked),
    .IOCLK(ioclk), .SERDESSTROBE(serdesstrobe), .LOCK(lock));"#,
                d = self._divide
            ),
            cores: String::new(),
        })
    }
}
