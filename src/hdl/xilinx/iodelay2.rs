//! `IODELAY2` in `DIFF_PHASE_DETECTOR` mode (XAPP495's receiver; one master and one
//! slave per lane, both fed by the lane's IBUFDS).
//!
//! Model (the same as `testbench/primitives/IODELAY2.v`): `dataout` is `idatain`
//! delayed by `taps` tap delays. Control is sampled at `clk` rising edges while
//! `busy` is low: `cal` measures the `ioclk0` period in taps (n) and then acts as
//! `rst`; `rst` puts the slave at n/2 taps and the master at n (the master samples
//! half a bit before the slave, each with half a bit of room either way); `ce`
//! with `inc` adds or removes one tap, saturating at 0 and 255 (STAY_AT_LIMIT).
//! `busy` is high for 16 (`cal`) or 4 (`rst`, `ce`) `clk` periods.
//!
//! RustHDL gives a block no notion of time, so sub-bit delays need a time base: a
//! testbench that wants them advances [`sim_time::set`] by one per tap delay (the
//! unit of its simulation) and makes a time step at every unit. Without it the
//! delay line has no effect (`dataout = idatain`) and only the control and `busy`
//! behaviour is modelled.

use rust_hdl::prelude::*;
use std::collections::VecDeque;

/// The RustHDL-simulation time base of the delay line (one unit = one tap).
pub mod sim_time {
    use std::cell::Cell;
    thread_local!(static NOW: Cell<u64> = const { Cell::new(0) });
    pub fn set(t: u64) {
        NOW.with(|n| n.set(t));
    }
    pub fn now() -> u64 {
        NOW.with(|n| n.get())
    }
}

/// Verilog model's tap delay (`SIM_TAPDELAY_VALUE`, ps); also the Spartan-6 value
/// XAPP495 simulates with.
pub const TAP_PS: u32 = 49;

#[derive(LogicBlock)]
pub struct Iodelay2 {
    pub idatain: Signal<In, Bit>,
    pub ioclk0: Signal<In, Clock>,
    pub clk: Signal<In, Clock>,
    pub cal: Signal<In, Bit>,
    pub rst: Signal<In, Bit>,
    pub ce: Signal<In, Bit>,
    pub inc: Signal<In, Bit>,
    pub dataout: Signal<Out, Bit>,
    pub busy: Signal<Out, Bit>,
    _master: bool,
    _taps: u64,
    _bit_taps: u64,
    _busy: u32,
    _io_last: Option<u64>,
    _io_period: u64,
    _line: VecDeque<(u64, bool)>,
    _last_in: bool,
}

impl Iodelay2 {
    pub fn new(master: bool) -> Self {
        Self {
            idatain: Default::default(),
            ioclk0: Default::default(),
            clk: Default::default(),
            cal: Default::default(),
            rst: Default::default(),
            ce: Default::default(),
            inc: Default::default(),
            dataout: Default::default(),
            busy: Default::default(),
            _master: master,
            _taps: 0,
            _bit_taps: 0,
            _busy: 0,
            _io_last: None,
            _io_period: 0,
            _line: VecDeque::from([(0, false)]),
            _last_in: false,
        }
    }
    fn calibrated(&self) -> u64 {
        if self._master {
            self._bit_taps
        } else {
            self._bit_taps / 2
        }
    }
}

impl Logic for Iodelay2 {
    fn update(&mut self) {
        let now = sim_time::now();
        if self.ioclk0.pos_edge() {
            if let Some(t) = self._io_last {
                if now > t {
                    self._io_period = now - t;
                }
            }
            self._io_last = Some(now);
        }
        if self.clk.pos_edge() {
            if self._busy > 0 {
                self._busy -= 1;
            } else if self.cal.val() {
                self._bit_taps = self._io_period;
                self._taps = self.calibrated();
                self._busy = 16;
            } else if self.rst.val() {
                self._taps = self.calibrated();
                self._busy = 4;
            } else if self.ce.val() {
                self._taps = if self.inc.val() {
                    (self._taps + 1).min(255)
                } else {
                    self._taps.saturating_sub(1)
                };
                self._busy = 4;
            }
        }
        self.busy.next = self._busy > 0;
        // delay line: input changes with their times; the output is the newest
        // change at least `taps` old
        let v = self.idatain.val();
        if v != self._last_in {
            self._line.push_back((now, v));
            self._last_in = v;
        }
        while self._line.len() > 1 && self._line[1].0 + self._taps <= now {
            self._line.pop_front();
        }
        self.dataout.next = self._line[0].1;
    }
    fn connect(&mut self) {
        self.dataout.connect();
        self.busy.connect();
    }
    fn hdl(&self) -> Verilog {
        Verilog::Wrapper(Wrapper {
            code: format!(
                r#"IODELAY2 #(
    .DATA_RATE("SDR"), .IDELAY_TYPE("DIFF_PHASE_DETECTOR"), .DELAY_SRC("IDATAIN"),
    .IDELAY_MODE("NORMAL"), .IDELAY_VALUE(0), .IDELAY2_VALUE(0), .ODELAY_VALUE(0),
    .COUNTER_WRAPAROUND("STAY_AT_LIMIT"), .SERDES_MODE("{mode}"), .SIM_TAPDELAY_VALUE({TAP_PS})
) iodelay_inst (
    .IDATAIN(idatain), .TOUT(), .DOUT(), .T(1'b1), .ODATAIN(1'b0),
    .DATAOUT(dataout), .DATAOUT2(), .IOCLK0(ioclk0), .IOCLK1(1'b0), .CLK(clk),
    .CAL(cal), .INC(inc), .CE(ce), .RST(rst), .BUSY(busy));"#,
                mode = if self._master { "MASTER" } else { "SLAVE" }
            ),
            cores: String::new(),
        })
    }
}
