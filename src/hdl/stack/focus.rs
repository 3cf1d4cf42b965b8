//! The focus measure of every slice, streaming (SPEC §11, `reference::focus`):
//! `Y`, `g = |ΔxY| + |ΔyY|` (0 past the last column / row), and the window sum
//! of `g` over `(2r+1)²` clipped to the frame, plus the slice pixel delayed to
//! meet its measure.
//!
//! The slices are in lockstep, so one control block (`FCtl`, `focus_ctl.rs`) counts rows
//! `ρ` and steps `s` for all of them. Row `ρ` runs `W + r` steps (the last `r`
//! are the horizontal window's tail); after the frame's last slice row, `r + 1`
//! flush rows at the measured line period finish the bottom of the window.
//! During row `ρ`, step `s`, a [`FocusSlice`] works in a fixed pipeline:
//!
//! | stage | what |
//! |---|---|
//! | 0 | pixel `(s, ρ)` in; `Y` RAM read `Y(s, ρ−1)` |
//! | 1 | `Y(s, ρ)` written; `gv = |Y(s, ρ) − Y(s, ρ−1)|` (bottom: 0) |
//! | 2 | `g(s, ρ−1) = gv + |Y(s+1, ρ−1) − Y(s, ρ−1)|`; ring and column-sum reads |
//! | 3 | column sum of rows `ρ−1−2r ..= ρ−1` (ring: the row leaving) written |
//! | 4 | horizontal running sum over `s−2r ..= s` |
//! | 5 | `F(s − r, ρ − 1 − r)` |
//!
//! The pixel of column `s` is written to a ring of `r + 1` rows at stage
//! `r + 4` and the same address read back (read-first: row `ρ − r − 1`), so
//! at stage `r + 5` it meets `F` of the same pixel.

use crate::hdl::core::lut_rom::WORD;
use crate::hdl::core::row_ram::RowRam;
use rust_hdl::prelude::*;

/// One slice's focus measure and pixel delay.
#[derive(LogicBlock)]
pub struct FocusSlice {
    pub clock: Signal<In, Clock>,
    /// The slice pixel (channels packed as the bus, R in the top byte).
    pub data_in: Signal<In, Bits<WORD>>,
    pub y_raddr: Signal<In, Bits<16>>,
    pub fl1: Signal<In, Bits<16>>,
    pub fl2: Signal<In, Bits<16>>,
    pub fl3: Signal<In, Bits<16>>,
    pub fl4: Signal<In, Bits<16>>,
    pub flp: Signal<In, Bits<16>>,
    pub y_waddr: Signal<In, Bits<16>>,
    pub c_raddr: Signal<In, Bits<16>>,
    pub c_waddr: Signal<In, Bits<16>>,
    pub g_raddr: Signal<In, Bits<16>>,
    pub g_waddr: Signal<In, Bits<16>>,
    pub p_addr: Signal<In, Bits<16>>,
    /// Stage 5: the measure; the pixel it belongs to.
    pub f: Signal<Out, Bits<WORD>>,
    pub pix: Signal<Out, Bits<WORD>>,
    yram: RowRam,
    gram: RowRam,
    cram: RowRam,
    pram: RowRam,
    luma: Signal<Local, Bits<WORD>>,
    yn: DFF<Bits<WORD>>,
    ycur: Signal<Local, Bits<WORD>>,
    gv: DFF<Bits<WORD>>,
    yo: DFF<Bits<WORD>>,
    gh: Signal<Local, Bits<WORD>>,
    g: DFF<Bits<WORD>>,
    col: Signal<Local, Bits<WORD>>,
    cr: DFF<Bits<WORD>>,
    boxd: Vec<DFF<Bits<WORD>>>,
    leave: Signal<Local, Bits<WORD>>,
    sum: DFF<Bits<WORD>>,
    pdel: Vec<DFF<Bits<WORD>>>,
    c_rgb: Constant<Bit>,
    c_ff: Constant<Bits<WORD>>,
    c_zero: Constant<Bits<WORD>>,
    c_s8: Constant<Bits<5>>,
    c_s16: Constant<Bits<5>>,
    c_sh: Vec<Constant<Bits<5>>>,
    _span: usize,
    _rp4: usize,
}

impl FocusSlice {
    pub fn new(width: usize, radius: usize, channels: usize) -> Self {
        let span = 2 * radius + 1;
        let regs = |n: usize| (0..n).map(|_| DFF::default()).collect::<Vec<_>>();
        FocusSlice {
            clock: Default::default(),
            data_in: Default::default(),
            y_raddr: Default::default(),
            fl1: Default::default(),
            fl2: Default::default(),
            fl3: Default::default(),
            fl4: Default::default(),
            flp: Default::default(),
            y_waddr: Default::default(),
            c_raddr: Default::default(),
            c_waddr: Default::default(),
            g_raddr: Default::default(),
            g_waddr: Default::default(),
            p_addr: Default::default(),
            f: Default::default(),
            pix: Default::default(),
            yram: RowRam::new(width, 8),
            gram: RowRam::new(span * width, 9),
            cram: RowRam::new(width, super::col_bits(radius)),
            pram: RowRam::new((radius + 1) * width, 8 * channels),
            luma: Default::default(),
            yn: Default::default(),
            ycur: Default::default(),
            gv: Default::default(),
            yo: Default::default(),
            gh: Default::default(),
            g: Default::default(),
            col: Default::default(),
            cr: Default::default(),
            boxd: regs(span),
            leave: Default::default(),
            sum: Default::default(),
            pdel: regs(radius + 4),
            c_rgb: Constant::new(channels == 3),
            c_ff: Constant::new(0xFF.into()),
            c_zero: Constant::new(0.into()),
            c_s8: Constant::new(8.into()),
            c_s16: Constant::new(16.into()),
            // Shifts making 77 = 64+8+4+1, 150 = 128+16+4+2, 29 = 16+8+4+1.
            c_sh: [6u64, 3, 2, 0, 7, 4, 2, 1, 4, 3, 2, 0]
                .iter()
                .map(|&v| Constant::new(v.into()))
                .collect(),
            _span: span,
            _rp4: radius + 4,
        }
    }
}

impl Logic for FocusSlice {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, yn, gv, yo, g, cr, sum);
        for i in 0..self._span {
            self.boxd[i].clock.next = self.clock.val();
            self.boxd[i].d.next = self.boxd[i].q.val();
        }
        for i in 0..self._rp4 {
            self.pdel[i].clock.next = self.clock.val();
        }
        self.yram.clock.next = self.clock.val();
        self.gram.clock.next = self.clock.val();
        self.cram.clock.next = self.clock.val();
        self.pram.clock.next = self.clock.val();
        // Stage 0: luma (integer BT.601-style weights as shifted sums).
        self.luma.next = self.data_in.val() & self.c_ff.val();
        if self.c_rgb.val() {
            self.luma.next = ((((self.data_in.val() >> self.c_s16.val()) & self.c_ff.val())
                << self.c_sh[0].val())
                + (((self.data_in.val() >> self.c_s16.val()) & self.c_ff.val())
                    << self.c_sh[1].val())
                + (((self.data_in.val() >> self.c_s16.val()) & self.c_ff.val())
                    << self.c_sh[2].val())
                + (((self.data_in.val() >> self.c_s16.val()) & self.c_ff.val())
                    << self.c_sh[3].val())
                + ((((self.data_in.val() >> self.c_s8.val()) & self.c_ff.val())
                    << self.c_sh[4].val())
                    + (((self.data_in.val() >> self.c_s8.val()) & self.c_ff.val())
                        << self.c_sh[5].val())
                    + (((self.data_in.val() >> self.c_s8.val()) & self.c_ff.val())
                        << self.c_sh[6].val())
                    + (((self.data_in.val() >> self.c_s8.val()) & self.c_ff.val())
                        << self.c_sh[7].val()))
                + (((self.data_in.val() & self.c_ff.val()) << self.c_sh[8].val())
                    + ((self.data_in.val() & self.c_ff.val()) << self.c_sh[9].val())
                    + ((self.data_in.val() & self.c_ff.val()) << self.c_sh[10].val())
                    + ((self.data_in.val() & self.c_ff.val()) << self.c_sh[11].val())))
                >> self.c_s8.val();
        }
        self.yn.d.next = self.luma.val();
        self.yram.read_address.next = self.y_raddr.val();
        // Stage 1.
        self.yram.write_address.next = self.y_waddr.val();
        self.yram.write_data.next = self.yn.q.val();
        self.yram.write_enable.next = self.fl1.val().get_bit(1);
        self.ycur.next = self.yn.q.val();
        if self.fl1.val().get_bit(2) {
            self.ycur.next = self.yram.read_data.val();
        }
        if self.ycur.val() > self.yram.read_data.val() {
            self.gv.d.next = self.ycur.val() - self.yram.read_data.val();
        } else {
            self.gv.d.next = self.yram.read_data.val() - self.ycur.val();
        }
        self.yo.d.next = self.yram.read_data.val();
        // Stage 2: the read data is now Y(s + 1, ρ − 1).
        if self.yram.read_data.val() > self.yo.q.val() {
            self.gh.next = self.yram.read_data.val() - self.yo.q.val();
        } else {
            self.gh.next = self.yo.q.val() - self.yram.read_data.val();
        }
        if self.fl2.val().get_bit(3) {
            self.gh.next = self.c_zero.val();
        }
        self.g.d.next = self.c_zero.val();
        if self.fl2.val().get_bit(4) {
            self.g.d.next = self.gv.q.val() + self.gh.val();
        }
        self.gram.read_address.next = self.g_raddr.val();
        self.cram.read_address.next = self.c_raddr.val();
        // Stage 3: column sum of the window's rows.
        self.col.next = self.cram.read_data.val();
        if self.fl3.val().get_bit(6) {
            self.col.next = self.c_zero.val();
        }
        if self.fl3.val().get_bit(7) {
            self.col.next = self.col.val() - self.gram.read_data.val();
        }
        self.col.next = self.col.val() + self.g.q.val();
        self.gram.write_address.next = self.g_waddr.val();
        self.gram.write_data.next = self.g.q.val();
        self.gram.write_enable.next = self.fl3.val().get_bit(5);
        self.cram.write_address.next = self.c_waddr.val();
        self.cram.write_data.next = self.col.val();
        self.cram.write_enable.next = self.fl3.val().get_bit(5);
        self.cr.d.next = self.c_zero.val();
        if self.fl3.val().get_bit(5) {
            self.cr.d.next = self.col.val();
        }
        // Stage 4: horizontal window (the chain's last element is column s − 2r − 1).
        self.leave.next = self.c_zero.val();
        for i in 0..self._span {
            self.leave.next = self.boxd[i].q.val();
        }
        if !self.fl4.val().get_bit(9) {
            self.leave.next = self.c_zero.val();
        }
        if self.fl4.val().get_bit(0) {
            self.boxd[0].d.next = self.cr.q.val();
            for i in 1..self._span {
                self.boxd[i].d.next = self.boxd[i - 1].q.val();
            }
            if self.fl4.val().get_bit(8) {
                self.sum.d.next = self.cr.q.val();
            } else {
                self.sum.d.next = self.sum.q.val() + self.cr.q.val() - self.leave.val();
            }
        }
        self.f.next = self.sum.q.val();
        // Pixel delay: r + 4 registers, then the ring (read-first).
        self.pdel[0].d.next = self.data_in.val();
        for i in 1..self._rp4 {
            self.pdel[i].d.next = self.pdel[i - 1].q.val();
        }
        self.pram.read_address.next = self.p_addr.val();
        self.pram.write_address.next = self.p_addr.val();
        self.pram.write_enable.next = self.flp.val().get_bit(1);
        self.pram.write_data.next = self.c_zero.val();
        for i in 0..self._rp4 {
            self.pram.write_data.next = self.pdel[i].q.val();
        }
        self.pix.next = self.pram.read_data.val();
    }
}
