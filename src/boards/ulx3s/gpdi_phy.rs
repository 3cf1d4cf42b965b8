//! The ULX3S's TMDS serialiser on GPDI (SPEC §12). The ECP5's x2 gearing
//! (`ODDRX2F`) exists only on the left and right banks and GPDI is on the top
//! one, so each lane ends in an `ODDRX1F` clocked at half the bit rate (`fast`,
//! 370 MHz for 720p); everything else runs at a quarter of it (`half`) or at
//! the pixel clock, and the fast domain is one LUT deep with a fan-out of 8.
//!
//! Pixel → half (10:4): in the pixel domain each pair of words is registered as
//! one 20-bit word (older word in the low half: bit 0 of each word goes first,
//! SPEC §5), and a toggle flips with each pair. The half domain samples the
//! toggle through two flip-flops; at the first change after reset it loads the
//! pair (stable for 5 half cycles, loaded 2–3 cycles after it changed) and from
//! then on loads every 5th cycle — the clocks come from one VCO, two pixel
//! periods are exactly five half periods — and shifts out 4 bits a cycle.
//!
//! Half → fast (4:2): the half domain flips a toggle every cycle; the fast
//! domain (rising edges aligned with the half clock's, both from the VCO)
//! registers it and `sel` = "it changed at this edge", which is 0 in the first
//! and 1 in the second fast cycle of each half cycle; at each fast edge the
//! two-bit register takes bits 1:0 of the half domain's word when `sel` was 0,
//! bits 3:2 when 1, and the `ODDRX1F` sends bit 0, then bit 1. The clock lane
//! is a constant pair of [`CLOCK_LANE_WORD`]s through the same gearbox, so it
//! stays aligned with the data lanes.

use crate::hdl::ecp5::Oddrx1f;
use crate::hdl::video::serializer::CLOCK_LANE_WORD;
use rust_hdl::prelude::*;

/// Half-clock cycles between loads of a 20-bit pair (4 bits a cycle).
pub const SCLK_PER_PAIR: u64 = 5;

#[derive(LogicBlock)]
pub struct GpdiPhy {
    pub pclk: Signal<In, Clock>,
    pub half: Signal<In, Clock>,
    pub fast: Signal<In, Clock>,
    /// Resets of the pixel, half and fast domains (synchronous, active high).
    pub rst_pclk: Signal<In, Bit>,
    pub rst_half: Signal<In, Bit>,
    pub rst_fast: Signal<In, Bit>,
    pub tmds0: Signal<In, Bits<10>>,
    pub tmds1: Signal<In, Bits<10>>,
    pub tmds2: Signal<In, Bits<10>>,
    /// Lanes 0..2 (blue, green, red) and 3 (clock), positive legs.
    pub dp: Signal<Out, Bits<4>>,
    // pixel domain
    prev0: DFF<Bits<10>>,
    prev1: DFF<Bits<10>>,
    prev2: DFF<Bits<10>>,
    pair0: DFF<Bits<20>>,
    pair1: DFF<Bits<20>>,
    pair2: DFF<Bits<20>>,
    ph: DFF<Bit>,
    ptog: DFF<Bit>,
    // half domain
    t1: DFF<Bit>,
    t2: DFF<Bit>,
    t3: DFF<Bit>,
    run: DFF<Bit>,
    k: DFF<Bits<3>>,
    sh0: DFF<Bits<20>>,
    sh1: DFF<Bits<20>>,
    sh2: DFF<Bits<20>>,
    sh3: DFF<Bits<20>>,
    q0: DFF<Bits<4>>,
    q1: DFF<Bits<4>>,
    q2: DFF<Bits<4>>,
    q3: DFF<Bits<4>>,
    th: DFF<Bit>,
    // fast domain
    sreg: DFF<Bit>,
    sel: DFF<Bit>,
    o0: DFF<Bits<2>>,
    o1: DFF<Bits<2>>,
    o2: DFF<Bits<2>>,
    o3: DFF<Bits<2>>,
    clock_pair: Constant<Bits<20>>,
    last_k: Constant<Bits<3>>,
    zero4: Constant<Bits<4>>,
    zero2: Constant<Bits<2>>,
    oddr0: Oddrx1f,
    oddr1: Oddrx1f,
    oddr2: Oddrx1f,
    oddr3: Oddrx1f,
}

impl Default for GpdiPhy {
    fn default() -> Self {
        let w = CLOCK_LANE_WORD as u64;
        Self {
            pclk: Default::default(),
            half: Default::default(),
            fast: Default::default(),
            rst_pclk: Default::default(),
            rst_half: Default::default(),
            rst_fast: Default::default(),
            tmds0: Default::default(),
            tmds1: Default::default(),
            tmds2: Default::default(),
            dp: Default::default(),
            prev0: Default::default(),
            prev1: Default::default(),
            prev2: Default::default(),
            pair0: Default::default(),
            pair1: Default::default(),
            pair2: Default::default(),
            ph: Default::default(),
            ptog: Default::default(),
            t1: Default::default(),
            t2: Default::default(),
            t3: Default::default(),
            run: Default::default(),
            k: Default::default(),
            sh0: Default::default(),
            sh1: Default::default(),
            sh2: Default::default(),
            sh3: Default::default(),
            q0: Default::default(),
            q1: Default::default(),
            q2: Default::default(),
            q3: Default::default(),
            th: Default::default(),
            sreg: Default::default(),
            sel: Default::default(),
            o0: Default::default(),
            o1: Default::default(),
            o2: Default::default(),
            o3: Default::default(),
            clock_pair: Constant::new((w | (w << 10)).into()),
            last_k: Constant::new((SCLK_PER_PAIR - 1).into()),
            zero4: Constant::new(0.into()),
            zero2: Constant::new(0.into()),
            oddr0: Default::default(),
            oddr1: Default::default(),
            oddr2: Default::default(),
            oddr3: Default::default(),
        }
    }
}

impl Logic for GpdiPhy {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, pclk, prev0, prev1, prev2, pair0, pair1, pair2, ph, ptog);
        dff_setup!(self, half, t1, t2, t3, run, k, sh0, sh1, sh2, sh3, q0, q1, q2, q3, th);
        dff_setup!(self, fast, sreg, sel, o0, o1, o2, o3);
        // pixel domain: pairs of words, a toggle per pair
        self.prev0.d.next = self.tmds0.val();
        self.prev1.d.next = self.tmds1.val();
        self.prev2.d.next = self.tmds2.val();
        self.ph.d.next = !self.ph.q.val();
        if self.ph.q.val() {
            self.pair0.d.next = (bit_cast::<20, 10>(self.tmds0.val()) << 10)
                | bit_cast::<20, 10>(self.prev0.q.val());
            self.pair1.d.next = (bit_cast::<20, 10>(self.tmds1.val()) << 10)
                | bit_cast::<20, 10>(self.prev1.q.val());
            self.pair2.d.next = (bit_cast::<20, 10>(self.tmds2.val()) << 10)
                | bit_cast::<20, 10>(self.prev2.q.val());
            self.ptog.d.next = !self.ptog.q.val();
        }
        if self.rst_pclk.val() {
            self.ph.d.next = false;
            self.ptog.d.next = false;
        }
        // half domain: find the first pair, then load every 5th cycle
        self.t1.d.next = self.ptog.q.val();
        self.t2.d.next = self.t1.q.val();
        self.t3.d.next = self.t2.q.val();
        self.sh0.d.next = self.sh0.q.val() >> 4;
        self.sh1.d.next = self.sh1.q.val() >> 4;
        self.sh2.d.next = self.sh2.q.val() >> 4;
        self.sh3.d.next = self.sh3.q.val() >> 4;
        self.k.d.next = self.k.q.val() + 1;
        if (self.run.q.val() & (self.k.q.val() == self.last_k.val()))
            | (!self.run.q.val() & (self.t2.q.val() != self.t3.q.val()))
        {
            self.run.d.next = true;
            self.k.d.next = 0.into();
            self.sh0.d.next = self.pair0.q.val();
            self.sh1.d.next = self.pair1.q.val();
            self.sh2.d.next = self.pair2.q.val();
            self.sh3.d.next = self.clock_pair.val();
        }
        self.q0.d.next = self.sh0.q.val().get_bits::<4>(0);
        self.q1.d.next = self.sh1.q.val().get_bits::<4>(0);
        self.q2.d.next = self.sh2.q.val().get_bits::<4>(0);
        self.q3.d.next = self.sh3.q.val().get_bits::<4>(0);
        self.th.d.next = !self.th.q.val();
        if self.rst_half.val() {
            self.run.d.next = false;
            self.k.d.next = 0.into();
            self.q0.d.next = self.zero4.val();
            self.q1.d.next = self.zero4.val();
            self.q2.d.next = self.zero4.val();
            self.q3.d.next = self.zero4.val();
        }
        // fast domain: bits 1:0 in the first fast cycle of each half cycle, 3:2 in the second
        self.sreg.d.next = self.th.q.val();
        self.sel.d.next = self.th.q.val() != self.sreg.q.val();
        if self.sel.q.val() {
            self.o0.d.next = self.q0.q.val().get_bits::<2>(2);
            self.o1.d.next = self.q1.q.val().get_bits::<2>(2);
            self.o2.d.next = self.q2.q.val().get_bits::<2>(2);
            self.o3.d.next = self.q3.q.val().get_bits::<2>(2);
        } else {
            self.o0.d.next = self.q0.q.val().get_bits::<2>(0);
            self.o1.d.next = self.q1.q.val().get_bits::<2>(0);
            self.o2.d.next = self.q2.q.val().get_bits::<2>(0);
            self.o3.d.next = self.q3.q.val().get_bits::<2>(0);
        }
        if self.rst_fast.val() {
            self.o0.d.next = self.zero2.val();
            self.o1.d.next = self.zero2.val();
            self.o2.d.next = self.zero2.val();
            self.o3.d.next = self.zero2.val();
        }
        // one ODDRX1F a lane
        self.oddr0.sclk.next = self.fast.val();
        self.oddr1.sclk.next = self.fast.val();
        self.oddr2.sclk.next = self.fast.val();
        self.oddr3.sclk.next = self.fast.val();
        self.oddr0.rst.next = self.rst_fast.val();
        self.oddr1.rst.next = self.rst_fast.val();
        self.oddr2.rst.next = self.rst_fast.val();
        self.oddr3.rst.next = self.rst_fast.val();
        self.oddr0.d.next = self.o0.q.val();
        self.oddr1.d.next = self.o1.q.val();
        self.oddr2.d.next = self.o2.q.val();
        self.oddr3.d.next = self.o3.q.val();
        self.dp.next = self
            .zero4
            .val()
            .replace_bit(0, self.oddr0.q.val())
            .replace_bit(1, self.oddr1.q.val())
            .replace_bit(2, self.oddr2.q.val())
            .replace_bit(3, self.oddr3.q.val());
    }
}
