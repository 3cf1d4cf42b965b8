//! The DVI transmitter's serial half: four [`TmdsLane`]s (blue, green, red and
//! the clock lane sending [`CLOCK_LANE_WORD`]) driven by the pixel, 2× and
//! BUFPLL I/O clocks, out through OBUFDS pairs. Pixel-domain words come from
//! `hdl::video::dvi_tx::DviTx`.

use crate::hdl::video::serializer::{TmdsLane, CLOCK_LANE_WORD};
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct DviPhy {
    pub pclk: Signal<In, Clock>,
    pub pclk2x: Signal<In, Clock>,
    pub ioclk: Signal<In, Clock>,
    pub strobe: Signal<In, Bit>,
    /// Reset in the 2× domain.
    pub rst: Signal<In, Bit>,
    pub tmds0: Signal<In, Bits<10>>,
    pub tmds1: Signal<In, Bits<10>>,
    pub tmds2: Signal<In, Bits<10>>,
    pub clk_p: Signal<Out, Bit>,
    pub clk_n: Signal<Out, Bit>,
    pub d0_p: Signal<Out, Bit>,
    pub d0_n: Signal<Out, Bit>,
    pub d1_p: Signal<Out, Bit>,
    pub d1_n: Signal<Out, Bit>,
    pub d2_p: Signal<Out, Bit>,
    pub d2_n: Signal<Out, Bit>,
    lane0: TmdsLane,
    lane1: TmdsLane,
    lane2: TmdsLane,
    lane_clk: TmdsLane,
    clk_word: Constant<Bits<10>>,
}

impl Default for DviPhy {
    fn default() -> Self {
        DviPhy {
            pclk: Default::default(),
            pclk2x: Default::default(),
            ioclk: Default::default(),
            strobe: Default::default(),
            rst: Default::default(),
            tmds0: Default::default(),
            tmds1: Default::default(),
            tmds2: Default::default(),
            clk_p: Default::default(),
            clk_n: Default::default(),
            d0_p: Default::default(),
            d0_n: Default::default(),
            d1_p: Default::default(),
            d1_n: Default::default(),
            d2_p: Default::default(),
            d2_n: Default::default(),
            lane0: Default::default(),
            lane1: Default::default(),
            lane2: Default::default(),
            lane_clk: Default::default(),
            clk_word: Constant::new((CLOCK_LANE_WORD as u64).into()),
        }
    }
}

impl Logic for DviPhy {
    #[hdl_gen]
    fn update(&mut self) {
        self.lane0.word.next = self.tmds0.val();
        self.lane1.word.next = self.tmds1.val();
        self.lane2.word.next = self.tmds2.val();
        self.lane_clk.word.next = self.clk_word.val();
        self.lane0.pclk.next = self.pclk.val();
        self.lane1.pclk.next = self.pclk.val();
        self.lane2.pclk.next = self.pclk.val();
        self.lane_clk.pclk.next = self.pclk.val();
        self.lane0.pclk2x.next = self.pclk2x.val();
        self.lane1.pclk2x.next = self.pclk2x.val();
        self.lane2.pclk2x.next = self.pclk2x.val();
        self.lane_clk.pclk2x.next = self.pclk2x.val();
        self.lane0.ioclk.next = self.ioclk.val();
        self.lane1.ioclk.next = self.ioclk.val();
        self.lane2.ioclk.next = self.ioclk.val();
        self.lane_clk.ioclk.next = self.ioclk.val();
        self.lane0.strobe.next = self.strobe.val();
        self.lane1.strobe.next = self.strobe.val();
        self.lane2.strobe.next = self.strobe.val();
        self.lane_clk.strobe.next = self.strobe.val();
        self.lane0.rst.next = self.rst.val();
        self.lane1.rst.next = self.rst.val();
        self.lane2.rst.next = self.rst.val();
        self.lane_clk.rst.next = self.rst.val();
        self.d0_p.next = self.lane0.out_p.val();
        self.d0_n.next = self.lane0.out_n.val();
        self.d1_p.next = self.lane1.out_p.val();
        self.d1_n.next = self.lane1.out_n.val();
        self.d2_p.next = self.lane2.out_p.val();
        self.d2_n.next = self.lane2.out_n.val();
        self.clk_p.next = self.lane_clk.out_p.val();
        self.clk_n.next = self.lane_clk.out_n.val();
    }
}
