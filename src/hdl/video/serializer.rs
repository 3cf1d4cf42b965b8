//! One TMDS lane on Spartan-6 at 10 × the pixel clock (742.5 Mb/s for 720p60):
//! a 10:5 gearbox from the pixel clock to the 2× pixel clock, a cascaded OSERDES2
//! pair at 5:1 SDR clocked by BUFPLL's I/O clock and strobe, and an OBUFDS
//! (TMDS_33). Bit 0 of each 10-bit word goes out first (SPEC §5), so the low half
//! d[4:0] is sent before the high half d[9:5].
//!
//! Gearbox (all clocks from one PLL, rising edges aligned): `word` is registered on
//! `pclk` together with a toggle bit. The 2× domain samples the toggle; on the 2×
//! edge where it differs from the sampled copy (the edge in the middle of a pixel
//! clock, half a pixel period after the word changed) it outputs the low half and
//! keeps the high half, which it outputs on the next 2× edge. The OSERDES2 pair
//! loads each half at the BUFPLL strobe.

use crate::hdl::xilinx::{Obufds, Oserdes2x5};
use rust_hdl::prelude::*;

/// The clock lane's constant word: five 1s then five 0s, written bit 9 first, i.e.
/// low for the first 5 bit times and high for the last 5 (one pixel-clock period).
pub const CLOCK_LANE_WORD: u16 = 0b11111_00000;

#[derive(LogicBlock)]
pub struct TmdsLane {
    pub pclk: Signal<In, Clock>,
    pub pclk2x: Signal<In, Clock>,
    pub ioclk: Signal<In, Clock>,
    pub strobe: Signal<In, Bit>,
    /// Reset in the 2× domain (synchronous, active high).
    pub rst: Signal<In, Bit>,
    /// 10-bit word in the pixel-clock domain.
    pub word: Signal<In, Bits<10>>,
    pub out_p: Signal<Out, Bit>,
    pub out_n: Signal<Out, Bit>,
    /// The 5-bit half presented to the OSERDES2 pair (for tests).
    pub half: Signal<Out, Bits<5>>,
    word_r: DFF<Bits<10>>,
    tog: DFF<Bit>,
    tog2: DFF<Bit>,
    hold: DFF<Bits<5>>,
    out5: DFF<Bits<5>>,
    zero5: Constant<Bits<5>>,
    serdes: Oserdes2x5,
    obuf: Obufds,
}

impl Default for TmdsLane {
    fn default() -> Self {
        Self {
            pclk: Default::default(),
            pclk2x: Default::default(),
            ioclk: Default::default(),
            strobe: Default::default(),
            rst: Default::default(),
            word: Default::default(),
            out_p: Default::default(),
            out_n: Default::default(),
            half: Default::default(),
            word_r: Default::default(),
            tog: Default::default(),
            tog2: Default::default(),
            hold: Default::default(),
            out5: Default::default(),
            zero5: Constant::new(0.into()),
            serdes: Default::default(),
            obuf: Default::default(),
        }
    }
}

impl Logic for TmdsLane {
    #[hdl_gen]
    fn update(&mut self) {
        // pixel-clock domain
        self.word_r.clock.next = self.pclk.val();
        self.tog.clock.next = self.pclk.val();
        self.word_r.d.next = self.word.val();
        self.tog.d.next = !self.tog.q.val();
        // 2x domain
        self.tog2.clock.next = self.pclk2x.val();
        self.hold.clock.next = self.pclk2x.val();
        self.out5.clock.next = self.pclk2x.val();
        self.tog2.d.next = self.tog.q.val();
        self.hold.d.next = self.hold.q.val();
        if self.tog.q.val() != self.tog2.q.val() {
            self.out5.d.next = self.word_r.q.val().get_bits::<5>(0);
            self.hold.d.next = self.word_r.q.val().get_bits::<5>(5);
        } else {
            self.out5.d.next = self.hold.q.val();
        }
        if self.rst.val() {
            self.out5.d.next = self.zero5.val();
            self.hold.d.next = self.zero5.val();
        }
        self.half.next = self.out5.q.val();
        // serialiser and pad
        self.serdes.ioclk.next = self.ioclk.val();
        self.serdes.divclk.next = self.pclk2x.val();
        self.serdes.ioce.next = self.strobe.val();
        self.serdes.rst.next = self.rst.val();
        self.serdes.d.next = self.out5.q.val();
        self.obuf.i.next = self.serdes.oq.val();
        self.out_p.next = self.obuf.o.val();
        self.out_n.next = self.obuf.ob.val();
    }
}
