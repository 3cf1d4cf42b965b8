//! The receiver's pixel domain with its word-error counter: three character
//! syncs, channel sync, three TMDS decoders and the output registers. The board
//! instantiates this block (it has the `errors` port); `decoder.rs` wraps it with
//! exactly SPEC §10's ports for the stand-alone export.
//!
//! Outputs are registered and gated by lock: while `locked` is low, `de`, the syncs
//! and the pixel are 0 (black, never garbage). `de` needs all three lanes to carry
//! data; `hsync`/`vsync` are c0/c1 of lane 0's last control token (held through the
//! active line, as the raster only changes them in blanking; tracked before lock); `red/green/blue` are
//! lanes 2/1/0 while `de`, else 0. `errors` counts (saturating, 16 bits) the clocks
//! in which a synced lane received a symbol no DVI encoder emits.

use super::chan_sync::ChanSync;
use super::char_sync::CharSync;
use super::tmds_decode::TmdsDecode;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct DviRxCore {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub raw0: Signal<In, Bits<10>>,
    pub raw1: Signal<In, Bits<10>>,
    pub raw2: Signal<In, Bits<10>>,
    pub locked: Signal<Out, Bit>,
    pub de: Signal<Out, Bit>,
    pub hsync: Signal<Out, Bit>,
    pub vsync: Signal<Out, Bit>,
    pub red: Signal<Out, Bits<8>>,
    pub green: Signal<Out, Bits<8>>,
    pub blue: Signal<Out, Bits<8>>,
    pub errors: Signal<Out, Bits<16>>,
    pub cs0: CharSync,
    pub cs1: CharSync,
    pub cs2: CharSync,
    pub chan: ChanSync,
    dec0: TmdsDecode,
    dec1: TmdsDecode,
    dec2: TmdsDecode,
    lanes_ok: Signal<Local, Bit>,
    lock_now: Signal<Local, Bit>,
    de_now: Signal<Local, Bit>,
    lock_r: DFF<Bit>,
    de_r: DFF<Bit>,
    hs_r: DFF<Bit>,
    vs_r: DFF<Bit>,
    hs_t: DFF<Bit>,
    vs_t: DFF<Bit>,
    r_r: DFF<Bits<8>>,
    g_r: DFF<Bits<8>>,
    b_r: DFF<Bits<8>>,
    err_r: DFF<Bits<16>>,
    k0: Constant<Bits<8>>,
    ke0: Constant<Bits<16>>,
    ke1: Constant<Bits<16>>,
    kemax: Constant<Bits<16>>,
}

impl Default for DviRxCore {
    fn default() -> Self {
        Self {
            clock: Default::default(),
            reset: Default::default(),
            raw0: Default::default(),
            raw1: Default::default(),
            raw2: Default::default(),
            locked: Default::default(),
            de: Default::default(),
            hsync: Default::default(),
            vsync: Default::default(),
            red: Default::default(),
            green: Default::default(),
            blue: Default::default(),
            errors: Default::default(),
            cs0: Default::default(),
            cs1: Default::default(),
            cs2: Default::default(),
            chan: Default::default(),
            dec0: Default::default(),
            dec1: Default::default(),
            dec2: Default::default(),
            lanes_ok: Default::default(),
            lock_now: Default::default(),
            de_now: Default::default(),
            lock_r: Default::default(),
            de_r: Default::default(),
            hs_r: Default::default(),
            vs_r: Default::default(),
            hs_t: Default::default(),
            vs_t: Default::default(),
            r_r: Default::default(),
            g_r: Default::default(),
            b_r: Default::default(),
            err_r: Default::default(),
            k0: Constant::new(0u64.into()),
            ke0: Constant::new(0u64.into()),
            ke1: Constant::new(1u64.into()),
            kemax: Constant::new(0xffffu64.into()),
        }
    }
}

impl Logic for DviRxCore {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, lock_r, de_r, hs_r, vs_r, hs_t, vs_t, r_r, g_r, b_r, err_r);
        self.cs0.clock.next = self.clock.val();
        self.cs1.clock.next = self.clock.val();
        self.cs2.clock.next = self.clock.val();
        self.chan.clock.next = self.clock.val();
        self.cs0.reset.next = self.reset.val();
        self.cs1.reset.next = self.reset.val();
        self.cs2.reset.next = self.reset.val();
        self.chan.reset.next = self.reset.val();
        self.cs0.raw.next = self.raw0.val();
        self.cs1.raw.next = self.raw1.val();
        self.cs2.raw.next = self.raw2.val();
        self.lanes_ok.next = self.cs0.synced.val() & self.cs1.synced.val() & self.cs2.synced.val();
        self.chan.sym0.next = self.cs0.sym.val();
        self.chan.sym1.next = self.cs1.sym.val();
        self.chan.sym2.next = self.cs2.sym.val();
        self.chan.ctl0.next = self.cs0.ctl.val();
        self.chan.ctl1.next = self.cs1.ctl.val();
        self.chan.ctl2.next = self.cs2.ctl.val();
        self.chan.lanes_ok.next = self.lanes_ok.val();
        self.chan.relock.next =
            self.cs0.relock.val() | self.cs1.relock.val() | self.cs2.relock.val();
        self.dec0.sym.next = self.chan.out0.val();
        self.dec1.sym.next = self.chan.out1.val();
        self.dec2.sym.next = self.chan.out2.val();
        // ---- output registers, gated by lock ----
        self.lock_now.next = self.lanes_ok.val() & self.chan.aligned.val();
        self.de_now.next = self.lock_now.val()
            & !self.dec0.ctl.val()
            & !self.dec1.ctl.val()
            & !self.dec2.ctl.val();
        self.lock_r.d.next = self.lock_now.val();
        self.de_r.d.next = self.de_now.val();
        // the syncs of lane 0's last token, tracked even before lock so that a
        // lock rising at a line end shows the right levels at once
        if self.dec0.ctl.val() {
            self.hs_t.d.next = self.dec0.c.val().get_bit(0);
            self.vs_t.d.next = self.dec0.c.val().get_bit(1);
            self.hs_r.d.next = self.dec0.c.val().get_bit(0);
            self.vs_r.d.next = self.dec0.c.val().get_bit(1);
        } else {
            self.hs_r.d.next = self.hs_t.q.val();
            self.vs_r.d.next = self.vs_t.q.val();
        }
        self.b_r.d.next = self.k0.val();
        self.g_r.d.next = self.k0.val();
        self.r_r.d.next = self.k0.val();
        if self.de_now.val() {
            self.b_r.d.next = self.dec0.data.val();
            self.g_r.d.next = self.dec1.data.val();
            self.r_r.d.next = self.dec2.data.val();
        }
        if (self.cs0.err.val() | self.cs1.err.val() | self.cs2.err.val())
            & (self.err_r.q.val() != self.kemax.val())
        {
            self.err_r.d.next = self.err_r.q.val() + self.ke1.val();
        }
        if !self.lock_now.val() | self.reset.val() {
            self.hs_r.d.next = false;
            self.vs_r.d.next = false;
        }
        if self.reset.val() {
            self.hs_t.d.next = false;
            self.vs_t.d.next = false;
        }
        if self.reset.val() {
            self.lock_r.d.next = false;
            self.de_r.d.next = false;
            self.err_r.d.next = self.ke0.val();
            self.r_r.d.next = self.k0.val();
            self.g_r.d.next = self.k0.val();
            self.b_r.d.next = self.k0.val();
        }
        self.locked.next = self.lock_r.q.val();
        self.de.next = self.de_r.q.val();
        self.hsync.next = self.hs_r.q.val();
        self.vsync.next = self.vs_r.q.val();
        self.red.next = self.r_r.q.val();
        self.green.next = self.g_r.q.val();
        self.blue.next = self.b_r.q.val();
        self.errors.next = self.err_r.q.val();
    }
}
