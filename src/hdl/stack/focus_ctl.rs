//! The row and step control of the focus stage ([`super::focus`]), shared by
//! every slice (they are in lockstep), and the flag bits of its per-step word.

use rust_hdl::prelude::*;

/// Flag bits of [`FCtl`]'s per-step word (delayed along the pipeline).
pub mod flag {
    pub const STEP: usize = 0;
    pub const PIN: usize = 1;
    pub const REPL: usize = 2;
    pub const HZ_ZERO: usize = 3;
    pub const GVALID: usize = 4;
    pub const CVALID: usize = 5;
    pub const COL_FIRST: usize = 6;
    pub const OLD_VALID: usize = 7;
    pub const BOX_FIRST: usize = 8;
    pub const BOX_LEAVE: usize = 9;
    pub const FVALID: usize = 10;
    pub const FSOF: usize = 11;
}

/// Row and step control of the focus stage, shared by every slice.
#[derive(LogicBlock)]
pub struct FCtl {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    /// Slice stream (all slices at once).
    pub sv: Signal<In, Bit>,
    pub ssof: Signal<In, Bit>,
    pub view_in: Signal<In, Bits<4>>,
    /// The view of the frame in the focus stage.
    pub view: Signal<Out, Bits<4>>,
    /// Stage 0: `Y` RAM read address (the step).
    pub y_raddr: Signal<Out, Bits<16>>,
    /// Flags at stages 1..=4 and `r + 4`, and at 5 (the measure's).
    pub fl1: Signal<Out, Bits<16>>,
    pub fl2: Signal<Out, Bits<16>>,
    pub fl3: Signal<Out, Bits<16>>,
    pub fl4: Signal<Out, Bits<16>>,
    pub fl5: Signal<Out, Bits<16>>,
    pub flp: Signal<Out, Bits<16>>,
    /// Stage 1: `Y` write address; stage 2 / 3: column and ring addresses.
    pub y_waddr: Signal<Out, Bits<16>>,
    pub c_raddr: Signal<Out, Bits<16>>,
    pub c_waddr: Signal<Out, Bits<16>>,
    pub g_raddr: Signal<Out, Bits<16>>,
    pub g_waddr: Signal<Out, Bits<16>>,
    /// Stage `r + 4`: pixel ring address.
    pub p_addr: Signal<Out, Bits<16>>,
    rho: DFF<Bits<12>>,
    s: DFF<Bits<12>>,
    in_row: DFF<Bit>,
    armed: DFF<Bit>,
    flushing: DFF<Bit>,
    cyc: DFF<Bits<16>>,
    period: DFF<Bits<16>>,
    gbase: DFF<Bits<16>>,
    pbase: DFF<Bits<16>>,
    rview: DFF<Bits<4>>,
    fchain: Vec<DFF<Bits<16>>>,
    schain: Vec<DFF<Bits<16>>>,
    gchain: Vec<DFF<Bits<16>>>,
    pchain: Vec<DFF<Bits<16>>>,
    start_in: Signal<Local, Bit>,
    flush_go: Signal<Local, Bit>,
    step: Signal<Local, Bit>,
    flags: Signal<Local, Bits<16>>,
    s16: Signal<Local, Bits<16>>,
    c_w: Constant<Bits<12>>,
    c_w16: Constant<Bits<16>>,
    c_w1: Constant<Bits<12>>,
    c_h: Constant<Bits<12>>,
    c_h1: Constant<Bits<12>>,
    c_last_s: Constant<Bits<12>>,
    c_last_rho: Constant<Bits<12>>,
    c_r: Constant<Bits<12>>,
    c_r1: Constant<Bits<12>>,
    c_2r1: Constant<Bits<12>>,
    c_2r2: Constant<Bits<12>>,
    c_gwrap: Constant<Bits<16>>,
    c_pwrap: Constant<Bits<16>>,
    c_bit: Vec<Constant<Bits<16>>>,
    c_zero12: Constant<Bits<12>>,
    c_one12: Constant<Bits<12>>,
    c_zero16: Constant<Bits<16>>,
    c_one16: Constant<Bits<16>>,
    c_max16: Constant<Bits<16>>,
    _len: usize,
    _rp4: usize,
}

impl FCtl {
    pub fn new(width: usize, height: usize, radius: usize) -> Self {
        let len = 5.max(radius + 4);
        let chain = || (0..len).map(|_| DFF::default()).collect::<Vec<_>>();
        let k12 = |v: usize| Constant::new(Bits::<12>::from(v as u64));
        let k16 = |v: usize| Constant::new(Bits::<16>::from(v as u64));
        FCtl {
            clock: Default::default(),
            reset: Default::default(),
            sv: Default::default(),
            ssof: Default::default(),
            view_in: Default::default(),
            view: Default::default(),
            y_raddr: Default::default(),
            fl1: Default::default(),
            fl2: Default::default(),
            fl3: Default::default(),
            fl4: Default::default(),
            fl5: Default::default(),
            flp: Default::default(),
            y_waddr: Default::default(),
            c_raddr: Default::default(),
            c_waddr: Default::default(),
            g_raddr: Default::default(),
            g_waddr: Default::default(),
            p_addr: Default::default(),
            rho: Default::default(),
            s: Default::default(),
            in_row: Default::default(),
            armed: Default::default(),
            flushing: Default::default(),
            cyc: Default::default(),
            period: Default::default(),
            gbase: Default::default(),
            pbase: Default::default(),
            rview: Default::default(),
            fchain: chain(),
            schain: chain(),
            gchain: chain(),
            pchain: chain(),
            start_in: Default::default(),
            flush_go: Default::default(),
            step: Default::default(),
            flags: Default::default(),
            s16: Default::default(),
            c_w: k12(width),
            c_w16: k16(width),
            c_w1: k12(width - 1),
            c_h: k12(height),
            c_h1: k12(height - 1),
            c_last_s: k12(width + radius - 1),
            c_last_rho: k12(height + radius),
            c_r: k12(radius),
            c_r1: k12(radius + 1),
            c_2r1: k12(2 * radius + 1),
            c_2r2: k12(2 * radius + 2),
            c_gwrap: k16(2 * radius * width),
            c_pwrap: k16(radius * width),
            c_bit: (0..16).map(|b| k16(1 << b)).collect(),
            c_zero12: k12(0),
            c_one12: k12(1),
            c_zero16: k16(0),
            c_one16: k16(1),
            c_max16: k16(0xFFFF),
            _len: len,
            _rp4: radius + 4,
        }
    }
}

impl Logic for FCtl {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, rho, s, in_row, armed, flushing, cyc, period, gbase, pbase, rview);
        for i in 0..self._len {
            self.fchain[i].clock.next = self.clock.val();
            self.schain[i].clock.next = self.clock.val();
            self.gchain[i].clock.next = self.clock.val();
            self.pchain[i].clock.next = self.clock.val();
        }
        self.start_in.next =
            self.sv.val() & !self.in_row.q.val() & (self.armed.q.val() | self.ssof.val());
        self.flush_go.next = self.flushing.q.val()
            & !self.in_row.q.val()
            & (self.cyc.q.val() == self.period.q.val());
        self.step.next = self.start_in.val() | self.flush_go.val() | self.in_row.q.val();
        self.s16.next = bit_cast::<16, 12>(self.s.q.val());
        // Flags of this step (see `flag`).
        self.flags.next = self.c_zero16.val();
        if self.step.val() {
            self.flags.next = self.flags.val() | self.c_bit[0].val();
            if (self.s.q.val() < self.c_w.val()) & (self.rho.q.val() < self.c_h.val()) {
                self.flags.next = self.flags.val() | self.c_bit[1].val();
            }
            if self.s.q.val() < self.c_w.val() {
                self.flags.next = self.flags.val() | self.c_bit[5].val();
            }
            if (self.rho.q.val() >= self.c_r1.val()) & (self.s.q.val() >= self.c_r.val()) {
                self.flags.next = self.flags.val() | self.c_bit[10].val();
                if (self.rho.q.val() == self.c_r1.val()) & (self.s.q.val() == self.c_r.val()) {
                    self.flags.next = self.flags.val() | self.c_bit[11].val();
                }
            }
        }
        if self.rho.q.val() == self.c_h.val() {
            self.flags.next = self.flags.val() | self.c_bit[2].val();
        }
        if self.s.q.val() == self.c_w1.val() {
            self.flags.next = self.flags.val() | self.c_bit[3].val();
        }
        if (self.rho.q.val() >= self.c_one12.val()) & (self.rho.q.val() <= self.c_h.val()) {
            self.flags.next = self.flags.val() | self.c_bit[4].val();
        }
        if self.rho.q.val() == self.c_one12.val() {
            self.flags.next = self.flags.val() | self.c_bit[6].val();
        }
        if self.rho.q.val() >= self.c_2r2.val() {
            self.flags.next = self.flags.val() | self.c_bit[7].val();
        }
        if self.s.q.val() == self.c_zero12.val() {
            self.flags.next = self.flags.val() | self.c_bit[8].val();
        }
        if self.s.q.val() >= self.c_2r1.val() {
            self.flags.next = self.flags.val() | self.c_bit[9].val();
        }
        // Delay chains: element i is stage i + 1.
        self.fchain[0].d.next = self.flags.val();
        self.schain[0].d.next = self.s16.val();
        self.gchain[0].d.next = self.gbase.q.val() + self.s16.val();
        self.pchain[0].d.next = self.pbase.q.val() + self.s16.val();
        for i in 1..self._len {
            self.fchain[i].d.next = self.fchain[i - 1].q.val();
            self.schain[i].d.next = self.schain[i - 1].q.val();
            self.gchain[i].d.next = self.gchain[i - 1].q.val();
            self.pchain[i].d.next = self.pchain[i - 1].q.val();
        }
        self.y_raddr.next = self.s16.val();
        self.fl1.next = self.fchain[0].q.val();
        self.fl2.next = self.fchain[1].q.val();
        self.fl3.next = self.fchain[2].q.val();
        self.fl4.next = self.fchain[3].q.val();
        self.fl5.next = self.fchain[4].q.val();
        self.y_waddr.next = self.schain[0].q.val();
        self.c_raddr.next = self.schain[1].q.val();
        self.c_waddr.next = self.schain[2].q.val();
        self.g_raddr.next = self.gchain[1].q.val();
        self.g_waddr.next = self.gchain[2].q.val();
        // Stage r + 4 (the loop leaves its last assignment).
        for i in 0..self._rp4 {
            self.flp.next = self.fchain[i].q.val();
            self.p_addr.next = self.pchain[i].q.val();
        }
        self.view.next = self.rview.q.val();
        // Counters.
        if self.cyc.q.val() != self.c_max16.val() {
            self.cyc.d.next = self.cyc.q.val() + self.c_one16.val();
        }
        if self.start_in.val() | self.flush_go.val() {
            self.cyc.d.next = self.c_one16.val();
        }
        if self.start_in.val() & (self.rho.q.val() != self.c_zero12.val()) {
            self.period.d.next = self.cyc.q.val();
        }
        if self.sv.val() & self.ssof.val() & !self.armed.q.val() {
            self.armed.d.next = true;
            self.rview.d.next = self.view_in.val();
        }
        if self.step.val() {
            self.s.d.next = self.s.q.val() + self.c_one12.val();
            self.in_row.d.next = true;
            if self.s.q.val() == self.c_last_s.val() {
                self.s.d.next = self.c_zero12.val();
                self.in_row.d.next = false;
                self.rho.d.next = self.rho.q.val() + self.c_one12.val();
                if self.gbase.q.val() == self.c_gwrap.val() {
                    self.gbase.d.next = self.c_zero16.val();
                } else {
                    self.gbase.d.next = self.gbase.q.val() + self.c_w16.val();
                }
                if self.pbase.q.val() == self.c_pwrap.val() {
                    self.pbase.d.next = self.c_zero16.val();
                } else {
                    self.pbase.d.next = self.pbase.q.val() + self.c_w16.val();
                }
                if self.rho.q.val() == self.c_h1.val() {
                    self.flushing.d.next = true;
                }
                if self.rho.q.val() == self.c_last_rho.val() {
                    self.armed.d.next = false;
                    self.flushing.d.next = false;
                    self.rho.d.next = self.c_zero12.val();
                    self.gbase.d.next = self.c_gwrap.val();
                    self.pbase.d.next = self.c_zero16.val();
                }
            }
        }
        if self.reset.val() {
            self.armed.d.next = false;
            self.flushing.d.next = false;
            self.in_row.d.next = false;
            self.rho.d.next = self.c_zero12.val();
            self.s.d.next = self.c_zero12.val();
            self.gbase.d.next = self.c_gwrap.val();
            self.pbase.d.next = self.c_zero16.val();
            for i in 0..self._len {
                self.fchain[i].d.next = self.c_zero16.val();
            }
        }
    }
}
