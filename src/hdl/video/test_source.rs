//! Built-in plenoptic test source (see `reference::test_source` for the picture):
//! produces the sensor pixels of a two-plane scene on the fly, one per cycle with
//! `valid`, in raster order, so refocusing can be seen without a camera.
//!
//! Cheap by construction: per axis a view counter (u or v), a lens counter (s or t)
//! and, per plane, a 12-bit accumulator holding the biased fine-grid coordinate
//! `X = BIAS + m·s − (m−1−u)·a`. Moving one pixel right adds `a` (next view) or
//! `m − (m−1)·a` (first view of the next lens); no multiplier. The checkerboards are
//! one bit of `X ^ Y`; the front rectangle is four 12-bit comparisons.
//!
//! Interface: `valid` marks the cycles that carry a sensor pixel (exactly `W` per
//! line, `H` lines per frame); `frame_reset` (any cycle before the frame's first
//! pixel) and `reset` restart at pixel (0, 0). The output stream `out` is
//! registered: `valid`, `sof` (pixel (0, 0)) and `data` (RGB, R in the top byte)
//! follow `valid` by [`TEST_SOURCE_LATENCY`] cycle.

use crate::hdl::video::stream::{Latency, PixelOut};
use crate::reference::test_source::{TestSourceConfig, BIAS};
use rust_hdl::prelude::*;

pub const TEST_SOURCE_LATENCY: usize = 1;

/// Width of the lens counters `s`, `t` (up to 4095 lenses a side).
const LENS_BITS: usize = 12;

#[derive(LogicBlock)]
pub struct TestSource {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub frame_reset: Signal<In, Bit>,
    pub valid: Signal<In, Bit>,
    pub out: PixelOut<24>,
    u: DFF<Bits<4>>,
    s: DFF<Bits<LENS_BITS>>,
    v: DFF<Bits<4>>,
    t: DFF<Bits<LENS_BITS>>,
    xb: DFF<Bits<12>>,
    xf: DFF<Bits<12>>,
    yb: DFF<Bits<12>>,
    yf: DFF<Bits<12>>,
    ov: DFF<Bit>,
    osof: DFF<Bit>,
    odata: DFF<Bits<24>>,
    front: Signal<Local, Bit>,
    last_u: Constant<Bits<4>>,
    last_s: Constant<Bits<LENS_BITS>>,
    last_t: Constant<Bits<LENS_BITS>>,
    one4: Constant<Bits<4>>,
    one_l: Constant<Bits<LENS_BITS>>,
    zero4: Constant<Bits<4>>,
    zero_l: Constant<Bits<LENS_BITS>>,
    inc_b: Constant<Bits<12>>,
    inc_f: Constant<Bits<12>>,
    wrap_b: Constant<Bits<12>>,
    wrap_f: Constant<Bits<12>>,
    init_b: Constant<Bits<12>>,
    init_f: Constant<Bits<12>>,
    fx0: Constant<Bits<12>>,
    fx1: Constant<Bits<12>>,
    fy0: Constant<Bits<12>>,
    fy1: Constant<Bits<12>>,
    pb: Constant<Bits<4>>,
    pf: Constant<Bits<4>>,
    col0: Constant<Bits<24>>,
    col1: Constant<Bits<24>>,
    col2: Constant<Bits<24>>,
    col3: Constant<Bits<24>>,
}

fn m12(v: i64) -> Constant<Bits<12>> {
    Constant::new((v.rem_euclid(4096) as u64).into())
}

impl TestSource {
    pub fn new(cfg: &TestSourceConfig) -> crate::Result<Self> {
        cfg.validate()?;
        let m = cfg.m as i64;
        let r = cfg.front_rect;
        Ok(Self {
            clock: Default::default(),
            reset: Default::default(),
            frame_reset: Default::default(),
            valid: Default::default(),
            out: Default::default(),
            u: Default::default(),
            s: Default::default(),
            v: Default::default(),
            t: Default::default(),
            xb: Default::default(),
            xf: Default::default(),
            yb: Default::default(),
            yf: Default::default(),
            ov: Default::default(),
            osof: Default::default(),
            odata: Default::default(),
            front: Default::default(),
            last_u: Constant::new(((cfg.m - 1) as u64).into()),
            last_s: Constant::new(((cfg.n_s - 1) as u64).into()),
            last_t: Constant::new(((cfg.n_t - 1) as u64).into()),
            one4: Constant::new(1.into()),
            one_l: Constant::new(1.into()),
            zero4: Constant::new(0.into()),
            zero_l: Constant::new(0.into()),
            inc_b: m12(cfg.back_shift),
            inc_f: m12(cfg.front_shift),
            wrap_b: m12(m - (m - 1) * cfg.back_shift),
            wrap_f: m12(m - (m - 1) * cfg.front_shift),
            init_b: m12(BIAS - (m - 1) * cfg.back_shift),
            init_f: m12(BIAS - (m - 1) * cfg.front_shift),
            fx0: m12(r[0] + BIAS),
            fy0: m12(r[1] + BIAS),
            fx1: m12(r[2] + BIAS),
            fy1: m12(r[3] + BIAS),
            pb: Constant::new((cfg.back_log2 as u64).into()),
            pf: Constant::new((cfg.front_log2 as u64).into()),
            col0: Constant::new((cfg.colours[0] as u64).into()),
            col1: Constant::new((cfg.colours[1] as u64).into()),
            col2: Constant::new((cfg.colours[2] as u64).into()),
            col3: Constant::new((cfg.colours[3] as u64).into()),
        })
    }
}

impl Logic for TestSource {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, u, s, v, t, xb, xf, yb, yf, ov, osof, odata);
        if self.valid.val() {
            if self.u.q.val() == self.last_u.val() {
                self.u.d.next = self.zero4.val();
                if self.s.q.val() == self.last_s.val() {
                    self.s.d.next = self.zero_l.val();
                    self.xb.d.next = self.init_b.val();
                    self.xf.d.next = self.init_f.val();
                    if self.v.q.val() == self.last_u.val() {
                        self.v.d.next = self.zero4.val();
                        if self.t.q.val() == self.last_t.val() {
                            self.t.d.next = self.zero_l.val();
                            self.yb.d.next = self.init_b.val();
                            self.yf.d.next = self.init_f.val();
                        } else {
                            self.t.d.next = self.t.q.val() + self.one_l.val();
                            self.yb.d.next = self.yb.q.val() + self.wrap_b.val();
                            self.yf.d.next = self.yf.q.val() + self.wrap_f.val();
                        }
                    } else {
                        self.v.d.next = self.v.q.val() + self.one4.val();
                        self.yb.d.next = self.yb.q.val() + self.inc_b.val();
                        self.yf.d.next = self.yf.q.val() + self.inc_f.val();
                    }
                } else {
                    self.s.d.next = self.s.q.val() + self.one_l.val();
                    self.xb.d.next = self.xb.q.val() + self.wrap_b.val();
                    self.xf.d.next = self.xf.q.val() + self.wrap_f.val();
                }
            } else {
                self.u.d.next = self.u.q.val() + self.one4.val();
                self.xb.d.next = self.xb.q.val() + self.inc_b.val();
                self.xf.d.next = self.xf.q.val() + self.inc_f.val();
            }
        }
        if self.reset.val() | self.frame_reset.val() {
            self.u.d.next = self.zero4.val();
            self.s.d.next = self.zero_l.val();
            self.v.d.next = self.zero4.val();
            self.t.d.next = self.zero_l.val();
            self.xb.d.next = self.init_b.val();
            self.xf.d.next = self.init_f.val();
            self.yb.d.next = self.init_b.val();
            self.yf.d.next = self.init_f.val();
        }
        self.front.next = (self.xf.q.val() >= self.fx0.val())
            & (self.xf.q.val() < self.fx1.val())
            & (self.yf.q.val() >= self.fy0.val())
            & (self.yf.q.val() < self.fy1.val());
        if self.front.val() {
            if self.xf.q.val().get_bit(self.pf.val().index())
                ^ self.yf.q.val().get_bit(self.pf.val().index())
            {
                self.odata.d.next = self.col3.val();
            } else {
                self.odata.d.next = self.col2.val();
            }
        } else if self.xb.q.val().get_bit(self.pb.val().index())
            ^ self.yb.q.val().get_bit(self.pb.val().index())
        {
            self.odata.d.next = self.col1.val();
        } else {
            self.odata.d.next = self.col0.val();
        }
        self.ov.d.next = self.valid.val();
        self.osof.d.next = self.valid.val()
            & (self.u.q.val() == self.zero4.val())
            & (self.s.q.val() == self.zero_l.val())
            & (self.v.q.val() == self.zero4.val())
            & (self.t.q.val() == self.zero_l.val());
        self.out.valid.next = self.ov.q.val();
        self.out.sof.next = self.osof.q.val();
        self.out.data.next = self.odata.q.val();
    }
}

impl Latency for TestSource {
    /// From the edge sampling `valid` to the edge after which `out` holds that pixel.
    fn latency_cycles(&self, _line_period: usize) -> usize {
        TEST_SOURCE_LATENCY
    }
}
