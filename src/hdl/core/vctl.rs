//! Row and column control of the vertical FIR (`vfir.rs`, `vlin.rs`): a write
//! side for the newest input frame and a read side for the oldest frame's
//! output rows, so a frame's last rows leave while the next frame arrives.

use super::plan::VPlan;
use rust_hdl::prelude::*;

/// Row and column control of the vertical stage, shared by every channel.
///
/// Two processes share the banks: the **write** side follows the newest input
/// frame's rows (`we`, `wkcol`, `vrow`, `row_done`); the **read** side produces
/// the oldest frame's output rows (`step`, `kcol`, `advance`, `phase`, `sel`).
/// Within a frame they step together (row time `ρ` writes input row `ρ` and
/// reads for output row `ρ − dv`). After a frame's last input row its last `dv`
/// output rows are read on their own: paced at the measured line period until
/// the next frame's first row arrives, then one at each of its row starts, so
/// the output stays one row per input row period while the next frame is
/// written (a frame `N` and `N + 1` in flight; `dv < h` makes a third impossible).
/// Frame `N + 1`'s rows go to the slots after frame `N`'s (the write bases never
/// restart), which the plan's slot counts already keep free of rows `N` still reads.
#[derive(LogicBlock)]
pub struct VCtl {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    /// Horizontal stage output.
    pub hv: Signal<In, Bit>,
    pub hsof: Signal<In, Bit>,
    pub hsel: Signal<In, Bits<4>>,
    /// Read side: a step of the output row being produced.
    pub step: Signal<Out, Bit>,
    /// Write side: this cycle writes the input word into its view's bank.
    pub we: Signal<Out, Bit>,
    /// Read column.
    pub kcol: Signal<Out, Bits<16>>,
    /// Write column.
    pub wkcol: Signal<Out, Bits<16>>,
    /// View (`y mod m`) of the row being written.
    pub vrow: Signal<Out, Bits<5>>,
    /// The write ends an input row.
    pub row_done: Signal<Out, Bit>,
    /// This step ends output row `r`: taps advance for row `r + 1`.
    pub advance: Signal<Out, Bit>,
    pub nphase: Signal<Out, Bits<5>>,
    pub nlens: Signal<Out, Bits<12>>,
    /// Phase (`r mod m`) of the output row being produced.
    pub phase: Signal<Out, Bits<5>>,
    /// First write of a frame: the taps note where its rows start.
    pub frame_start: Signal<Out, Bit>,
    /// The taps (re)load their read bases for the read frame's first output row.
    pub rinit: Signal<Out, Bit>,
    pub frame_reset: Signal<Out, Bit>,
    /// Shift index of the read frame.
    pub sel: Signal<Out, Bits<4>>,
    pub out_valid: Signal<Out, Bit>,
    pub out_sof: Signal<Out, Bit>,
    /// The read frame exists (received or being received).
    armed: DFF<Bit>,
    /// A second frame is being written while the read frame flushes.
    pend: DFF<Bit>,
    /// The newest frame still receives input rows.
    wlive: DFF<Bit>,
    fl_active: DFF<Bit>,
    wk: DFF<Bits<16>>,
    rk: DFF<Bits<16>>,
    wrow: DFF<Bits<12>>,
    rho: DFF<Bits<12>>,
    wvrow: DFF<Bits<5>>,
    rphase: DFF<Bits<5>>,
    rlens: DFF<Bits<12>>,
    wcyc: DFF<Bits<16>>,
    rcyc: DFF<Bits<16>>,
    period: DFF<Bits<16>>,
    rsel: DFF<Bits<4>>,
    psel: DFF<Bits<4>>,
    vpipe: Vec<DFF<Bit>>,
    spipe: Vec<DFF<Bit>>,
    start_a: Signal<Local, Bit>,
    start_b: Signal<Local, Bit>,
    b_live: Signal<Local, Bit>,
    wstep: Signal<Local, Bit>,
    wdone: Signal<Local, Bit>,
    coupled: Signal<Local, Bit>,
    flush_go: Signal<Local, Bit>,
    rdone: Signal<Local, Bit>,
    a_end: Signal<Local, Bit>,
    wk_nx: Signal<Local, Bits<16>>,
    wrow_nx: Signal<Local, Bits<12>>,
    c_w1: Constant<Bits<16>>,
    c_h1: Constant<Bits<12>>,
    c_dv: Constant<Bits<12>>,
    c_end: Constant<Bits<12>>,
    c_m1: Constant<Bits<5>>,
    c_zero5: Constant<Bits<5>>,
    c_one5: Constant<Bits<5>>,
    c_zero12: Constant<Bits<12>>,
    c_one12: Constant<Bits<12>>,
    c_zero16: Constant<Bits<16>>,
    c_one16: Constant<Bits<16>>,
    c_max16: Constant<Bits<16>>,
    _pipe: usize,
}

impl VCtl {
    /// `pipe`: cycles from a step to the channels' output (`vfir::V_PIPE` for nearest).
    pub fn new(plan: &VPlan, pipe_len: usize) -> Self {
        let h = plan.m * plan.lenses;
        let pipe = || (0..pipe_len).map(|_| DFF::default()).collect::<Vec<_>>();
        VCtl {
            clock: Default::default(),
            reset: Default::default(),
            hv: Default::default(),
            hsof: Default::default(),
            hsel: Default::default(),
            step: Default::default(),
            we: Default::default(),
            kcol: Default::default(),
            wkcol: Default::default(),
            vrow: Default::default(),
            row_done: Default::default(),
            advance: Default::default(),
            nphase: Default::default(),
            nlens: Default::default(),
            phase: Default::default(),
            frame_start: Default::default(),
            rinit: Default::default(),
            frame_reset: Default::default(),
            sel: Default::default(),
            out_valid: Default::default(),
            out_sof: Default::default(),
            armed: Default::default(),
            pend: Default::default(),
            wlive: Default::default(),
            fl_active: Default::default(),
            wk: Default::default(),
            rk: Default::default(),
            wrow: Default::default(),
            rho: Default::default(),
            wvrow: Default::default(),
            rphase: Default::default(),
            rlens: Default::default(),
            wcyc: Default::default(),
            rcyc: Default::default(),
            period: Default::default(),
            rsel: Default::default(),
            psel: Default::default(),
            vpipe: pipe(),
            spipe: pipe(),
            start_a: Default::default(),
            start_b: Default::default(),
            b_live: Default::default(),
            wstep: Default::default(),
            wdone: Default::default(),
            coupled: Default::default(),
            flush_go: Default::default(),
            rdone: Default::default(),
            a_end: Default::default(),
            wk_nx: Default::default(),
            wrow_nx: Default::default(),
            c_w1: Constant::new(((plan.width - 1) as u64).into()),
            c_h1: Constant::new(((h - 1) as u64).into()),
            c_dv: Constant::new((plan.dv as u64).into()),
            c_end: Constant::new(((h + plan.dv - 1) as u64).into()),
            c_m1: Constant::new(((plan.m - 1) as u64).into()),
            c_zero5: Constant::new(0.into()),
            c_one5: Constant::new(1.into()),
            c_zero12: Constant::new(0.into()),
            c_one12: Constant::new(1.into()),
            c_zero16: Constant::new(0.into()),
            c_one16: Constant::new(1.into()),
            c_max16: Constant::new(0xFFFF.into()),
            _pipe: pipe_len,
        }
    }
}

impl Logic for VCtl {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, armed, pend, wlive, fl_active, wk, rk, wrow, rho, wvrow, rphase, rlens,
            wcyc, rcyc, period, rsel, psel
        );
        for i in 0..self._pipe {
            self.vpipe[i].clock.next = self.clock.val();
            self.spipe[i].clock.next = self.clock.val();
        }
        for i in 1..self._pipe {
            self.vpipe[i].d.next = self.vpipe[i - 1].q.val();
            self.spipe[i].d.next = self.spipe[i - 1].q.val();
        }
        self.vpipe[0].d.next = false;
        self.spipe[0].d.next = false;
        self.frame_reset.next = false;
        // --- write side: the newest frame's input rows ---
        // A frame starts when none is in flight, or (frame N + 1) once the read
        // frame has all its input rows and no second frame is in flight.
        self.start_a.next = self.hv.val() & self.hsof.val() & !self.armed.q.val();
        self.start_b.next = self.hv.val()
            & self.hsof.val()
            & self.armed.q.val()
            & !self.wlive.q.val()
            & !self.pend.q.val();
        self.frame_start.next = self.start_a.val() | self.start_b.val();
        self.b_live.next = self.pend.q.val() | self.start_b.val();
        self.wstep.next = self.hv.val() & (self.wlive.q.val() | self.frame_start.val());
        self.wdone.next = self.wstep.val() & (self.wk.q.val() == self.c_w1.val());
        self.we.next = self.wstep.val();
        self.row_done.next = self.wdone.val();
        self.wkcol.next = self.wk.q.val();
        self.vrow.next = self.wvrow.q.val();
        self.wk_nx.next = self.wk.q.val();
        self.wrow_nx.next = self.wrow.q.val();
        if self.wstep.val() {
            self.wk_nx.next = self.wk.q.val() + self.c_one16.val();
        }
        if self.frame_start.val() {
            self.wrow_nx.next = self.c_zero12.val();
            self.wlive.d.next = true;
            self.wvrow.d.next = self.c_zero5.val();
        }
        if self.wdone.val() {
            self.wk_nx.next = self.c_zero16.val();
            self.wrow_nx.next = self.wrow.q.val() + self.c_one12.val();
            if self.wvrow.q.val() == self.c_m1.val() {
                self.wvrow.d.next = self.c_zero5.val();
            } else {
                self.wvrow.d.next = self.wvrow.q.val() + self.c_one5.val();
            }
            if self.wrow.q.val() == self.c_h1.val() {
                self.wlive.d.next = false;
                self.wrow_nx.next = self.c_zero12.val();
            }
        }
        self.wk.d.next = self.wk_nx.val();
        self.wrow.d.next = self.wrow_nx.val();
        // Input line period, measured between the starts of a frame's rows.
        if self.wcyc.q.val() != self.c_max16.val() {
            self.wcyc.d.next = self.wcyc.q.val() + self.c_one16.val();
        }
        if self.wstep.val() & (self.wk.q.val() == self.c_zero16.val()) {
            self.wcyc.d.next = self.c_one16.val();
            if !self.frame_start.val() {
                self.period.d.next = self.wcyc.q.val();
            }
        }
        // --- read side: the oldest frame's output rows ---
        // Coupled to the writes while the read frame is the one being written.
        self.coupled.next = !self.pend.q.val() & (self.wlive.q.val() | !self.armed.q.val());
        // Otherwise its remaining rows start at the next frame's row starts, or
        // (no next frame yet) one measured line period after the previous row.
        self.flush_go.next = false;
        if self.armed.q.val() & !self.coupled.val() & !self.fl_active.q.val() {
            if self.b_live.val() {
                self.flush_go.next = self.wstep.val() & (self.wk.q.val() == self.c_zero16.val());
            } else {
                self.flush_go.next = self.rcyc.q.val() >= self.period.q.val();
            }
        }
        self.step.next =
            (self.wstep.val() & self.coupled.val()) | self.fl_active.q.val() | self.flush_go.val();
        self.rdone.next = self.step.val() & (self.rk.q.val() == self.c_w1.val());
        self.advance.next = self.rdone.val() & (self.rho.q.val() >= self.c_dv.val());
        self.a_end.next = self.rdone.val() & (self.rho.q.val() == self.c_end.val());
        self.kcol.next = self.rk.q.val();
        self.phase.next = self.rphase.q.val();
        self.sel.next = self.rsel.q.val();
        // Read bases load until the read frame's first output row starts.
        self.rinit.next = self.armed.q.val()
            & !self.pend.q.val()
            & ((self.rho.q.val() < self.c_dv.val())
                | ((self.rho.q.val() == self.c_dv.val())
                    & (self.rk.q.val() == self.c_zero16.val())));
        if self.rphase.q.val() == self.c_m1.val() {
            self.nphase.next = self.c_zero5.val();
            self.nlens.next = self.rlens.q.val() + self.c_one12.val();
        } else {
            self.nphase.next = self.rphase.q.val() + self.c_one5.val();
            self.nlens.next = self.rlens.q.val();
        }
        if self.rcyc.q.val() != self.c_max16.val() {
            self.rcyc.d.next = self.rcyc.q.val() + self.c_one16.val();
        }
        if self.step.val() & (self.rk.q.val() == self.c_zero16.val()) {
            self.rcyc.d.next = self.c_one16.val();
        }
        if self.flush_go.val() {
            self.fl_active.d.next = true;
        }
        if self.step.val() {
            self.rk.d.next = self.rk.q.val() + self.c_one16.val();
            if self.rho.q.val() >= self.c_dv.val() {
                self.vpipe[0].d.next = true;
                self.spipe[0].d.next = (self.rho.q.val() == self.c_dv.val())
                    & (self.rk.q.val() == self.c_zero16.val());
            }
        }
        if self.rdone.val() {
            self.rk.d.next = self.c_zero16.val();
            self.fl_active.d.next = false;
            self.rho.d.next = self.rho.q.val() + self.c_one12.val();
            if self.advance.val() {
                self.rphase.d.next = self.nphase.val();
                self.rlens.d.next = self.nlens.val();
            }
        }
        if self.start_a.val() {
            self.armed.d.next = true;
            self.rsel.d.next = self.hsel.val();
        }
        if self.start_b.val() {
            self.pend.d.next = true;
            self.psel.d.next = self.hsel.val();
        }
        // The read frame's last row: the next frame (if any) takes over the read
        // side where its writes are, coupled from here on.
        if self.a_end.val() {
            self.rphase.d.next = self.c_zero5.val();
            self.rlens.d.next = self.c_zero12.val();
            if self.b_live.val() {
                self.pend.d.next = false;
                self.rho.d.next = self.wrow_nx.val();
                self.rk.d.next = self.wk_nx.val();
                self.rsel.d.next = self.psel.q.val();
                if self.start_b.val() {
                    self.rsel.d.next = self.hsel.val();
                }
            } else {
                self.armed.d.next = false;
                self.rho.d.next = self.c_zero12.val();
            }
        }
        // A new frame while the read frame still receives rows (it was cut
        // short), or while two are in flight: drop all and start clean.
        if self.hv.val() & self.hsof.val() & !self.frame_start.val() {
            self.frame_reset.next = true;
        }
        if self.reset.val() {
            self.frame_reset.next = true;
            for i in 0..self._pipe {
                self.vpipe[i].d.next = false;
                self.spipe[i].d.next = false;
            }
        }
        if self.frame_reset.val() {
            self.armed.d.next = false;
            self.pend.d.next = false;
            self.wlive.d.next = false;
            self.fl_active.d.next = false;
            self.wk.d.next = self.c_zero16.val();
            self.rk.d.next = self.c_zero16.val();
            self.wrow.d.next = self.c_zero12.val();
            self.rho.d.next = self.c_zero12.val();
            self.wvrow.d.next = self.c_zero5.val();
            self.rphase.d.next = self.c_zero5.val();
            self.rlens.d.next = self.c_zero12.val();
        }
        // The last stage of the pipe (the loop leaves its last assignment).
        for i in 0..self._pipe {
            self.out_valid.next = self.vpipe[i].q.val();
            self.out_sof.next = self.spipe[i].q.val();
        }
    }
}
