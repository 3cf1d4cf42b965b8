//! Channel sync: per-lane deskew delay lines (XAPP495 `chnlbond`, litevideo
//! `chansync`), set by measuring where each lane's active line ends.
//!
//! Each lane's aligned symbols go through a delay line of [`DEPTH`] words; lane `i`
//! is read at tap `t_i`. At every end of an active line (a lane's symbol turns from
//! data to control) the block counts, for each lane, the clocks from its own edge
//! to the last lane's edge: that count is its tap, so the latest lane reads tap 0 and
//! the total latency does not depend on the skew. Skews up to `DEPTH − 1` = 7
//! symbols are measured (three needed). A measurement is committed only when all
//! three edges came within the window; `aligned` rises when a committed
//! measurement equals the previous one (two agreeing line ends since the lanes
//! synced, so lane 0 has shown a whole blanking at its phase), drops when one
//! differs (the new taps are taken) or when a lane lost or moved its phase. On a
//! clean stream every line end repeats the taps, so `aligned` never drops.

use rust_hdl::prelude::*;

/// Words per lane delay line (taps 0..DEPTH−1).
pub const DEPTH: usize = 8;

#[derive(LogicBlock)]
pub struct ChanSync {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub sym0: Signal<In, Bits<10>>,
    pub sym1: Signal<In, Bits<10>>,
    pub sym2: Signal<In, Bits<10>>,
    pub ctl0: Signal<In, Bit>,
    pub ctl1: Signal<In, Bit>,
    pub ctl2: Signal<In, Bit>,
    /// All three lanes are character-synced.
    pub lanes_ok: Signal<In, Bit>,
    /// Some lane (re)acquired its phase this clock.
    pub relock: Signal<In, Bit>,
    /// The deskewed symbols, one clock after the line registers.
    pub out0: Signal<Out, Bits<10>>,
    pub out1: Signal<Out, Bits<10>>,
    pub out2: Signal<Out, Bits<10>>,
    pub aligned: Signal<Out, Bit>,
    line0: Vec<DFF<Bits<10>>>,
    line1: Vec<DFF<Bits<10>>>,
    line2: Vec<DFF<Bits<10>>>,
    o0: DFF<Bits<10>>,
    o1: DFF<Bits<10>>,
    o2: DFF<Bits<10>>,
    pc0: DFF<Bit>,
    pc1: DFF<Bit>,
    pc2: DFF<Bit>,
    e0: Signal<Local, Bit>,
    e1: Signal<Local, Bit>,
    e2: Signal<Local, Bit>,
    armed: DFF<Bit>,
    seen0: DFF<Bit>,
    seen1: DFF<Bit>,
    seen2: DFF<Bit>,
    w0: DFF<Bits<3>>,
    w1: DFF<Bits<3>>,
    w2: DFF<Bits<3>>,
    win: DFF<Bits<3>>,
    t0: DFF<Bits<3>>,
    t1: DFF<Bits<3>>,
    t2: DFF<Bits<3>>,
    al: DFF<Bit>,
    /// a measurement was committed since the last relock
    meas: DFF<Bit>,
    n0: Signal<Local, Bits<3>>,
    n1: Signal<Local, Bits<3>>,
    n2: Signal<Local, Bits<3>>,
    commit: Signal<Local, Bit>,
    all_seen: Signal<Local, Bit>,
    k: Vec<Constant<Bits<3>>>,
}

impl Default for ChanSync {
    fn default() -> Self {
        let line = || (0..DEPTH).map(|_| DFF::default()).collect::<Vec<_>>();
        Self {
            clock: Default::default(),
            reset: Default::default(),
            sym0: Default::default(),
            sym1: Default::default(),
            sym2: Default::default(),
            ctl0: Default::default(),
            ctl1: Default::default(),
            ctl2: Default::default(),
            lanes_ok: Default::default(),
            relock: Default::default(),
            out0: Default::default(),
            out1: Default::default(),
            out2: Default::default(),
            aligned: Default::default(),
            line0: line(),
            line1: line(),
            line2: line(),
            o0: Default::default(),
            o1: Default::default(),
            o2: Default::default(),
            pc0: Default::default(),
            pc1: Default::default(),
            pc2: Default::default(),
            e0: Default::default(),
            e1: Default::default(),
            e2: Default::default(),
            armed: Default::default(),
            seen0: Default::default(),
            seen1: Default::default(),
            seen2: Default::default(),
            w0: Default::default(),
            w1: Default::default(),
            w2: Default::default(),
            win: Default::default(),
            t0: Default::default(),
            t1: Default::default(),
            t2: Default::default(),
            al: Default::default(),
            meas: Default::default(),
            n0: Default::default(),
            n1: Default::default(),
            n2: Default::default(),
            commit: Default::default(),
            all_seen: Default::default(),
            k: (0..DEPTH as u64).map(|v| Constant::new(v.into())).collect(),
        }
    }
}

impl Logic for ChanSync {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, o0, o1, o2, pc0, pc1, pc2, armed, seen0, seen1, seen2, w0, w1, w2, win,
            t0, t1, t2, al, meas
        );
        // ---- delay lines and tap multiplexers ----
        for i in 0..DEPTH {
            self.line0[i].clock.next = self.clock.val();
            self.line1[i].clock.next = self.clock.val();
            self.line2[i].clock.next = self.clock.val();
        }
        self.line0[0].d.next = self.sym0.val();
        self.line1[0].d.next = self.sym1.val();
        self.line2[0].d.next = self.sym2.val();
        for i in 1..DEPTH {
            self.line0[i].d.next = self.line0[i - 1].q.val();
            self.line1[i].d.next = self.line1[i - 1].q.val();
            self.line2[i].d.next = self.line2[i - 1].q.val();
        }
        self.o0.d.next = self.line0[0].q.val();
        self.o1.d.next = self.line1[0].q.val();
        self.o2.d.next = self.line2[0].q.val();
        for i in 1..DEPTH {
            if self.t0.q.val() == self.k[i].val() {
                self.o0.d.next = self.line0[i].q.val();
            }
            if self.t1.q.val() == self.k[i].val() {
                self.o1.d.next = self.line1[i].q.val();
            }
            if self.t2.q.val() == self.k[i].val() {
                self.o2.d.next = self.line2[i].q.val();
            }
        }
        // ---- skew measurement at the ends of active lines ----
        self.pc0.d.next = self.ctl0.val();
        self.pc1.d.next = self.ctl1.val();
        self.pc2.d.next = self.ctl2.val();
        self.e0.next = self.ctl0.val() & !self.pc0.q.val();
        self.e1.next = self.ctl1.val() & !self.pc1.q.val();
        self.e2.next = self.ctl2.val() & !self.pc2.q.val();
        // taps if the last edge is now: lanes seen before count their wait
        self.n0.next = self.k[0].val();
        self.n1.next = self.k[0].val();
        self.n2.next = self.k[0].val();
        if self.armed.q.val() & self.seen0.q.val() {
            self.n0.next = self.w0.q.val();
        }
        if self.armed.q.val() & self.seen1.q.val() {
            self.n1.next = self.w1.q.val();
        }
        if self.armed.q.val() & self.seen2.q.val() {
            self.n2.next = self.w2.q.val();
        }
        self.all_seen.next = (self.e0.val() | (self.armed.q.val() & self.seen0.q.val()))
            & (self.e1.val() | (self.armed.q.val() & self.seen1.q.val()))
            & (self.e2.val() | (self.armed.q.val() & self.seen2.q.val()));
        self.commit.next = false;
        if self.all_seen.val() {
            self.commit.next = true;
            self.armed.d.next = false;
        } else if self.armed.q.val() {
            if self.seen0.q.val() {
                self.w0.d.next = self.w0.q.val() + self.k[1].val();
            } else if self.e0.val() {
                self.w0.d.next = self.k[1].val();
                self.seen0.d.next = true;
            }
            if self.seen1.q.val() {
                self.w1.d.next = self.w1.q.val() + self.k[1].val();
            } else if self.e1.val() {
                self.w1.d.next = self.k[1].val();
                self.seen1.d.next = true;
            }
            if self.seen2.q.val() {
                self.w2.d.next = self.w2.q.val() + self.k[1].val();
            } else if self.e2.val() {
                self.w2.d.next = self.k[1].val();
                self.seen2.d.next = true;
            }
            self.win.d.next = self.win.q.val() + self.k[1].val();
            if self.win.q.val() == self.k[7].val() {
                // edges further apart than the delay lines: give up on this one
                self.armed.d.next = false;
            }
        } else if self.e0.val() | self.e1.val() | self.e2.val() {
            self.armed.d.next = true;
            self.win.d.next = self.k[1].val();
            self.seen0.d.next = self.e0.val();
            self.seen1.d.next = self.e1.val();
            self.seen2.d.next = self.e2.val();
            self.w0.d.next = self.k[1].val();
            self.w1.d.next = self.k[1].val();
            self.w2.d.next = self.k[1].val();
        }
        if self.commit.val() {
            self.meas.d.next = true;
            if self.meas.q.val()
                & (self.n0.val() == self.t0.q.val())
                & (self.n1.val() == self.t1.q.val())
                & (self.n2.val() == self.t2.q.val())
            {
                self.al.d.next = true;
            } else {
                self.al.d.next = false;
                self.t0.d.next = self.n0.val();
                self.t1.d.next = self.n1.val();
                self.t2.d.next = self.n2.val();
            }
        }
        if self.reset.val() | !self.lanes_ok.val() | self.relock.val() {
            self.armed.d.next = false;
            self.al.d.next = false;
            self.meas.d.next = false;
        }
        if self.reset.val() {
            self.t0.d.next = self.k[0].val();
            self.t1.d.next = self.k[0].val();
            self.t2.d.next = self.k[0].val();
        }
        self.out0.next = self.o0.q.val();
        self.out1.next = self.o1.q.val();
        self.out2.next = self.o2.q.val();
        self.aligned.next = self.al.q.val();
    }
}
