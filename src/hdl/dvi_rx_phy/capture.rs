//! One TMDS lane's data capture (XAPP495 `serdes_1_to_5_diff_data`, LiteX
//! `S6DataCapture`): IBUFDS → IODELAY2 master and slave in phase-detector mode →
//! ISERDES2 1:5 master/slave cascade, and the delay controller, all on the 2×
//! pixel clock `gclk` (the ISERDES2 CLKDIV and the IODELAY2 CLK).
//!
//! Controller: after `reset` it waits 32 cycles, calibrates both delays (CAL, wait
//! until not BUSY), resets them to the calibrated position (RST, wait), then
//! tracks: each word with a phase-detector decision (`valid`) moves an
//! accumulator up (`incdec`: sampling late) or down; at ±8 it steps both delays
//! one tap (CE with INC) and starts again, ignoring decisions while the delays are
//! busy and for 4 cycles after a step (they describe the old position). `tap`
//! counts the net steps from the calibrated position (128 = none). XAPP495 also
//! re-calibrates the slave periodically (temperature); that is not done here.

use crate::hdl::xilinx::ibufds::Ibufds;
use crate::hdl::xilinx::iodelay2::Iodelay2;
use crate::hdl::xilinx::iserdes2::Iserdes2x5;
use rust_hdl::prelude::*;

#[derive(Copy, Clone, PartialEq, Eq, Debug, LogicState)]
pub enum CaptureState {
    Wait,
    Cal,
    CalWait,
    Reset,
    ResetWait,
    Track,
}

#[derive(LogicBlock)]
pub struct LaneCapture {
    pub gclk: Signal<In, Clock>,
    pub ioclk: Signal<In, Clock>,
    pub strobe: Signal<In, Bit>,
    /// Synchronous to `gclk`, high while the clocks are not locked.
    pub reset: Signal<In, Bit>,
    pub in_p: Signal<In, Bit>,
    pub in_n: Signal<In, Bit>,
    /// Five bits per `gclk`, bit 0 received first.
    pub q: Signal<Out, Bits<5>>,
    /// The delays are calibrated and the tracking loop runs.
    pub tracking: Signal<Out, Bit>,
    /// Net delay steps from the calibrated position, plus 128.
    pub tap: Signal<Out, Bits<8>>,
    ibuf: Ibufds,
    dly_m: Iodelay2,
    dly_s: Iodelay2,
    serdes: Iserdes2x5,
    state: DFF<CaptureState>,
    count: DFF<Bits<6>>,
    acc: DFF<Bits<5>>,
    tap_r: DFF<Bits<8>>,
    cal: DFF<Bit>,
    rst_d: DFF<Bit>,
    ce: DFF<Bit>,
    inc: DFF<Bit>,
    busy: Signal<Local, Bit>,
    one6: Constant<Bits<6>>,
    wait_end: Constant<Bits<6>>,
    settle: Constant<Bits<6>>,
    zero6: Constant<Bits<6>>,
    one5: Constant<Bits<5>>,
    acc_mid: Constant<Bits<5>>,
    acc_hi: Constant<Bits<5>>,
    acc_lo: Constant<Bits<5>>,
    one8: Constant<Bits<8>>,
    tap_mid: Constant<Bits<8>>,
}

impl Default for LaneCapture {
    fn default() -> Self {
        let c6 = |v: u64| Constant::<Bits<6>>::new(v.into());
        let c5 = |v: u64| Constant::<Bits<5>>::new(v.into());
        Self {
            gclk: Default::default(),
            ioclk: Default::default(),
            strobe: Default::default(),
            reset: Default::default(),
            in_p: Default::default(),
            in_n: Default::default(),
            q: Default::default(),
            tracking: Default::default(),
            tap: Default::default(),
            ibuf: Default::default(),
            dly_m: Iodelay2::new(true),
            dly_s: Iodelay2::new(false),
            serdes: Default::default(),
            state: Default::default(),
            count: Default::default(),
            acc: Default::default(),
            tap_r: Default::default(),
            cal: Default::default(),
            rst_d: Default::default(),
            ce: Default::default(),
            inc: Default::default(),
            busy: Default::default(),
            one6: c6(1),
            wait_end: c6(31),
            settle: c6(4),
            zero6: c6(0),
            one5: c5(1),
            acc_mid: c5(16),
            acc_hi: c5(24),
            acc_lo: c5(8),
            one8: Constant::new(1.into()),
            tap_mid: Constant::new(128.into()),
        }
    }
}

impl Logic for LaneCapture {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, gclk, state, count, acc, tap_r, cal, rst_d, ce, inc);
        self.ibuf.i.next = self.in_p.val();
        self.ibuf.ib.next = self.in_n.val();
        self.dly_m.idatain.next = self.ibuf.o.val();
        self.dly_s.idatain.next = self.ibuf.o.val();
        self.dly_m.ioclk0.next = self.ioclk.val();
        self.dly_s.ioclk0.next = self.ioclk.val();
        self.dly_m.clk.next = self.gclk.val();
        self.dly_s.clk.next = self.gclk.val();
        self.dly_m.cal.next = self.cal.q.val();
        self.dly_s.cal.next = self.cal.q.val();
        self.dly_m.rst.next = self.rst_d.q.val();
        self.dly_s.rst.next = self.rst_d.q.val();
        self.dly_m.ce.next = self.ce.q.val();
        self.dly_s.ce.next = self.ce.q.val();
        self.dly_m.inc.next = self.inc.q.val();
        self.dly_s.inc.next = self.inc.q.val();
        self.serdes.d_m.next = self.dly_m.dataout.val();
        self.serdes.d_s.next = self.dly_s.dataout.val();
        self.serdes.ioclk.next = self.ioclk.val();
        self.serdes.divclk.next = self.gclk.val();
        self.serdes.ioce.next = self.strobe.val();
        self.serdes.rst.next = self.reset.val();
        self.q.next = self.serdes.q.val();
        self.busy.next = self.dly_m.busy.val() | self.dly_s.busy.val();
        // pulses by default
        self.cal.d.next = false;
        self.rst_d.d.next = false;
        self.ce.d.next = false;
        if self.count.q.val() != self.wait_end.val() {
            self.count.d.next = self.count.q.val() + self.one6.val();
        }
        match self.state.q.val() {
            CaptureState::Wait => {
                if self.count.q.val() == self.wait_end.val() {
                    self.state.d.next = CaptureState::Cal;
                }
            }
            CaptureState::Cal => {
                self.cal.d.next = true;
                self.count.d.next = self.zero6.val();
                self.state.d.next = CaptureState::CalWait;
            }
            CaptureState::CalWait => {
                if (self.count.q.val() >= self.settle.val()) & !self.busy.val() {
                    self.state.d.next = CaptureState::Reset;
                }
            }
            CaptureState::Reset => {
                self.rst_d.d.next = true;
                self.count.d.next = self.zero6.val();
                self.state.d.next = CaptureState::ResetWait;
            }
            CaptureState::ResetWait => {
                if (self.count.q.val() >= self.settle.val()) & !self.busy.val() {
                    self.state.d.next = CaptureState::Track;
                    self.acc.d.next = self.acc_mid.val();
                    self.tap_r.d.next = self.tap_mid.val();
                }
            }
            CaptureState::Track => {
                if (self.count.q.val() >= self.settle.val())
                    & !self.busy.val()
                    & self.serdes.valid.val()
                {
                    if self.serdes.incdec.val() {
                        self.acc.d.next = self.acc.q.val() + self.one5.val();
                    } else {
                        self.acc.d.next = self.acc.q.val() - self.one5.val();
                    }
                }
                if self.acc.q.val() == self.acc_hi.val() {
                    self.ce.d.next = true;
                    self.inc.d.next = true;
                    self.acc.d.next = self.acc_mid.val();
                    self.count.d.next = self.zero6.val();
                    self.tap_r.d.next = self.tap_r.q.val() + self.one8.val();
                }
                if self.acc.q.val() == self.acc_lo.val() {
                    self.ce.d.next = true;
                    self.inc.d.next = false;
                    self.acc.d.next = self.acc_mid.val();
                    self.count.d.next = self.zero6.val();
                    self.tap_r.d.next = self.tap_r.q.val() - self.one8.val();
                }
            }
            _ => {
                self.state.d.next = CaptureState::Wait;
            }
        }
        if self.reset.val() {
            self.state.d.next = CaptureState::Wait;
            self.count.d.next = self.zero6.val();
        }
        self.tracking.next = self.state.q.val() == CaptureState::Track;
        self.tap.next = self.tap_r.q.val();
    }
}
