//! 5 → 10 gearbox: two consecutive 5-bit words of the ISERDES2 pair (2× pixel
//! clock) make one 10-bit word per pixel clock, the older half in bits 0–4 (bit 0
//! = first bit received). Both clocks come from the receiver's PLL with aligned
//! rising edges, so the pixel-clock register samples a stable pair. Which two
//! halves pair up, and where a TMDS word starts inside them, is arbitrary: the
//! decoder's word alignment takes care of it.

use crate::hdl::video::resize::Resize;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct Gearbox5to10 {
    pub gclk: Signal<In, Clock>,
    pub pclk: Signal<In, Clock>,
    pub d5: Signal<In, Bits<5>>,
    pub word: Signal<Out, Bits<10>>,
    newer: DFF<Bits<5>>,
    older: DFF<Bits<5>>,
    ext_new: Resize<5, 10>,
    ext_old: Resize<5, 10>,
    word_r: DFF<Bits<10>>,
    five: Constant<Bits<4>>,
}

impl Default for Gearbox5to10 {
    fn default() -> Self {
        Self {
            gclk: Default::default(),
            pclk: Default::default(),
            d5: Default::default(),
            word: Default::default(),
            newer: Default::default(),
            older: Default::default(),
            ext_new: Default::default(),
            ext_old: Default::default(),
            word_r: Default::default(),
            five: Constant::new(5.into()),
        }
    }
}

impl Logic for Gearbox5to10 {
    #[hdl_gen]
    fn update(&mut self) {
        self.newer.clock.next = self.gclk.val();
        self.older.clock.next = self.gclk.val();
        self.word_r.clock.next = self.pclk.val();
        self.newer.d.next = self.d5.val();
        self.older.d.next = self.newer.q.val();
        self.ext_new.din.next = self.newer.q.val();
        self.ext_old.din.next = self.older.q.val();
        self.word_r.d.next = self.ext_old.dout.val() | (self.ext_new.dout.val() << self.five.val());
        self.word.next = self.word_r.q.val();
    }
}
