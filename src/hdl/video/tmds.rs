//! DVI 1.0 TMDS encoder (SPEC §5) as a RustHDL block, exported as module `tmds_encoder`.
//!
//! Ports: `clock`, `de`, `ctrl[1:0]` (bit 1 = c1, bit 0 = c0), `data[7:0]`,
//! `tmds[9:0]` (bit 0 is sent first). Three register stages (one popcount each,
//! so no path is two popcounts deep at 74.25 MHz): stage 0 registers the data
//! and its popcount, stage 1 the transition-minimised word q_m and its popcount,
//! stage 2 applies the DC balance with the running disparity and registers `tmds`.
//! The inputs sampled at rising edge k appear on `tmds` after rising edge k + 2, i.e.
//! [`TMDS_LATENCY`] = 3 clock cycles from input to output.
//!
//! All disparity arithmetic is modulo 32 in 5 bits: the DVI running disparity stays
//! within ±8 (checked exhaustively in `reference::tmds`), so 5-bit two's complement
//! is exact. Numeric constants are `Constant` fields so the Verilog is width-clean.

use rust_hdl::prelude::*;

/// Clock cycles from the inputs to the `tmds` word they produce.
pub const TMDS_LATENCY: usize = 3;

/// Header comment line required by SPEC §5 on the exported module.
pub fn tmds_header() -> String {
    format!("// latency: {TMDS_LATENCY}")
}

#[derive(LogicBlock)]
pub struct TmdsEncoder {
    pub clock: Signal<In, Clock>,
    pub de: Signal<In, Bit>,
    pub ctrl: Signal<In, Bits<2>>,
    pub data: Signal<In, Bits<8>>,
    pub tmds: Signal<Out, Bits<10>>,
    // stage 0
    d0: DFF<Bits<8>>,
    n1r: DFF<Bits<4>>,
    de0: DFF<Bit>,
    ctrl0: DFF<Bits<2>>,
    // stage 1
    qm: DFF<Bits<9>>,
    n1q: DFF<Bits<5>>,
    de1: DFF<Bit>,
    ctrl1: DFF<Bits<2>>,
    // stage 2
    out: DFF<Bits<10>>,
    cnt: DFF<Bits<5>>,
    // combinational
    n1d: Signal<Local, Bits<4>>,
    px: Signal<Local, Bits<8>>,
    qmc: Signal<Local, Bits<9>>,
    pc: Signal<Local, Bits<5>>,
    diff: Signal<Local, Bits<5>>,
    ndiff: Signal<Local, Bits<5>>,
    word: Signal<Local, Bits<10>>,
    k4: Constant<Bits<4>>,
    k0i: Constant<Bits<4>>,
    /// Popcount ROMs: one LUT level each (a chain of 8 increments was 8 carry
    /// chains deep).
    pop_d: ROM<Bits<4>, 8>,
    pop_q: ROM<Bits<5>, 8>,
    k4w: Constant<Bits<5>>,
    k8w: Constant<Bits<5>>,
    k2w: Constant<Bits<5>>,
    k0w: Constant<Bits<5>>,
    kaa: Constant<Bits<8>>,
    /// XOR mask: invert q_m[7:0] and set bit 9
    kinv: Constant<Bits<10>>,
    tok0: Constant<Bits<10>>,
    tok1: Constant<Bits<10>>,
    tok2: Constant<Bits<10>>,
    tok3: Constant<Bits<10>>,
}

impl Default for TmdsEncoder {
    fn default() -> Self {
        use crate::reference::tmds::CTRL_TOKENS;
        Self {
            clock: Default::default(),
            de: Default::default(),
            ctrl: Default::default(),
            data: Default::default(),
            tmds: Default::default(),
            d0: Default::default(),
            n1r: Default::default(),
            de0: Default::default(),
            ctrl0: Default::default(),
            qm: Default::default(),
            n1q: Default::default(),
            de1: Default::default(),
            ctrl1: Default::default(),
            out: Default::default(),
            cnt: Default::default(),
            n1d: Default::default(),
            px: Default::default(),
            qmc: Default::default(),
            pc: Default::default(),
            diff: Default::default(),
            ndiff: Default::default(),
            word: Default::default(),
            k4: Constant::new(4.into()),
            k0i: Constant::new(0.into()),
            pop_d: ROM::new(
                (0..256u64)
                    .map(|x| (x.into(), (x.count_ones() as u64).into()))
                    .collect(),
            ),
            pop_q: ROM::new(
                (0..256u64)
                    .map(|x| (x.into(), (x.count_ones() as u64).into()))
                    .collect(),
            ),
            k4w: Constant::new(4.into()),
            k8w: Constant::new(8.into()),
            k2w: Constant::new(2.into()),
            k0w: Constant::new(0.into()),
            kaa: Constant::new(0xaa.into()),
            kinv: Constant::new(0x2ff.into()),
            tok0: Constant::new((CTRL_TOKENS[0] as u64).into()),
            tok1: Constant::new((CTRL_TOKENS[1] as u64).into()),
            tok2: Constant::new((CTRL_TOKENS[2] as u64).into()),
            tok3: Constant::new((CTRL_TOKENS[3] as u64).into()),
        }
    }
}

impl Logic for TmdsEncoder {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, d0, n1r, de0, ctrl0, qm, n1q, de1, ctrl1, out, cnt);
        // ---- stage 0: popcount of the data ----
        self.pop_d.address.next = self.data.val();
        self.n1d.next = self.pop_d.data.val();
        self.d0.d.next = self.data.val();
        self.n1r.d.next = self.n1d.val();
        self.de0.d.next = self.de.val();
        self.ctrl0.d.next = self.ctrl.val();
        // ---- stage 1: transition minimising ----
        // prefix XOR: px[i] = d[0] ^ ... ^ d[i]
        self.px.next = self.d0.q.val();
        for i in 1..8 {
            self.px.next = self
                .px
                .val()
                .replace_bit(i, self.px.val().get_bit(i - 1) ^ self.d0.q.val().get_bit(i));
        }
        // XNOR chain = prefix XOR with the odd bits inverted; q_m[8] = 0
        if (self.n1r.q.val() > self.k4.val())
            | ((self.n1r.q.val() == self.k4.val()) & !self.d0.q.val().get_bit(0))
        {
            self.qmc.next = bit_cast::<9, 8>(self.px.val() ^ self.kaa.val());
        } else {
            self.qmc.next = bit_cast::<9, 8>(self.px.val());
            self.qmc.next = self.qmc.val().replace_bit(8, true);
        }
        self.pop_q.address.next = self.qmc.val().get_bits::<8>(self.k0i.val().index());
        self.pc.next = self.pop_q.data.val();
        self.qm.d.next = self.qmc.val();
        self.n1q.d.next = self.pc.val();
        self.de1.d.next = self.de0.q.val();
        self.ctrl1.d.next = self.ctrl0.q.val();
        // ---- stage 2: DC balance ----
        // diff = n1 - n0 = 2 n1 - 8, ndiff = n0 - n1 (mod 32)
        self.diff.next = self.n1q.q.val() + self.n1q.q.val() - self.k8w.val();
        self.ndiff.next = self.k8w.val() - self.n1q.q.val() - self.n1q.q.val();
        self.word.next = bit_cast::<10, 8>(self.qm.q.val().get_bits::<8>(0));
        self.word.next = self.word.val().replace_bit(8, self.qm.q.val().get_bit(8));
        if !self.de1.q.val() {
            self.cnt.d.next = self.k0w.val();
            if self.ctrl1.q.val().get_bit(1) {
                if self.ctrl1.q.val().get_bit(0) {
                    self.out.d.next = self.tok3.val();
                } else {
                    self.out.d.next = self.tok2.val();
                }
            } else if self.ctrl1.q.val().get_bit(0) {
                self.out.d.next = self.tok1.val();
            } else {
                self.out.d.next = self.tok0.val();
            }
        } else if (self.cnt.q.val() == self.k0w.val()) | (self.n1q.q.val() == self.k4w.val()) {
            if self.qm.q.val().get_bit(8) {
                self.out.d.next = self.word.val();
                self.cnt.d.next = self.cnt.q.val() + self.diff.val();
            } else {
                self.out.d.next = self.word.val() ^ self.kinv.val();
                self.cnt.d.next = self.cnt.q.val() + self.ndiff.val();
            }
        } else if (!self.cnt.q.val().get_bit(4) & (self.n1q.q.val() > self.k4w.val()))
            | (self.cnt.q.val().get_bit(4) & (self.n1q.q.val() < self.k4w.val()))
        {
            self.out.d.next = self.word.val() ^ self.kinv.val();
            if self.qm.q.val().get_bit(8) {
                self.cnt.d.next = self.cnt.q.val() + self.ndiff.val() + self.k2w.val();
            } else {
                self.cnt.d.next = self.cnt.q.val() + self.ndiff.val();
            }
        } else {
            self.out.d.next = self.word.val();
            if self.qm.q.val().get_bit(8) {
                self.cnt.d.next = self.cnt.q.val() + self.diff.val();
            } else {
                self.cnt.d.next = self.cnt.q.val() + self.diff.val() - self.k2w.val();
            }
        }
        self.tmds.next = self.out.q.val();
    }
}
