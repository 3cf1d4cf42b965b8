//! The horizontal stage of every slice and channel in one block: one product
//! ROM and one delay line per channel, shared by all `K` slices; each slice's
//! taps are hold registers loading from their own positions of that line.
//!
//! What is shared: the products (they depend on the sample only, so the ROM
//! sits in front of the line and is looked up once per pixel and channel),
//! the delay line, and tap 0's hold register — view 0 of every shift reads the
//! same sample at the same cycle (`i·a' = 0`: same phase, range and
//! positions). Taps `i ≥ 1` of distinct shifts never coincide (their leads
//! `(m − 1 − i) + i·a'` differ), so they stay per slice; the unit test below
//! checks both facts on the plans.
//!
//! rust-hdl 0.46 exports only the first index of a name (`a[j].b[i]` comes out
//! as `a$0$b[i]`), so there are no vectors of blocks with vector ports here:
//! the lines, holds and adder trees are flat vectors of registers indexed
//! `slice·C + channel` etc., the strides entering the exported indices as
//! one-pass loop variables (`for cc in C..C + 1`), which the generator
//! evaluates as it does loop indices.

use super::super::core::adder_tree::TREE;
use super::sigs;
use crate::hdl::core::hfir::stage_rounding;
use crate::hdl::core::lut_rom::{lut_rom, WORD};
use crate::hdl::core::plan::HPlan;
use crate::reference::Model;
use rust_hdl::prelude::*;

/// Holds per slice and channel besides the shared tap 0 (the tree's width − 1).
const HOLDS: usize = TREE - 1;

#[derive(LogicBlock)]
pub struct HShared {
    pub clock: Signal<In, Clock>,
    pub step: Signal<In, Bit>,
    pub first: Signal<In, Bit>,
    pub u: Signal<In, Bits<5>>,
    pub s: Signal<In, Bits<12>>,
    /// The input pixel (all channels, R in the top byte).
    pub data_in: Signal<In, Bits<WORD>>,
    /// `data_out[j·C + c]`: slice `j`, channel `c` (8 bits for `lut`, the
    /// exact sum for `exact`), [`crate::hdl::core::hfir::H_PIPE`] after its step.
    pub data_out: Vec<Signal<Out, Bits<WORD>>>,
    /// Per channel.
    rom: Vec<ROM<Bits<WORD>, 8>>,
    /// `line[c·D + d]`.
    line: Vec<DFF<Bits<WORD>>>,
    /// Tap 0 of every slice, per channel.
    hold0: Vec<DFF<Bits<WORD>>>,
    /// `hold[(j·C + c)·15 + i − 1]`: slice `j`, channel `c`, tap `i ≥ 1`
    /// (taps `≥ m` never load and stay 0).
    hold: Vec<DFF<Bits<WORD>>>,
    /// `lev[j·m + i]`: tap `i` of slice `j` loads at this step's phase event.
    lev: Vec<Signal<Local, Bit>>,
    /// Adder tree levels per `q = j·C + c`: `l1[q·8 + i]`, `l2[q·4 + i]`, …
    l1: Vec<DFF<Bits<WORD>>>,
    l2: Vec<DFF<Bits<WORD>>>,
    l3: Vec<DFF<Bits<WORD>>>,
    l4: Vec<DFF<Bits<WORD>>>,
    rounded: Vec<Signal<Local, Bits<WORD>>>,
    out: Vec<DFF<Bits<WORD>>>,
    /// `[j·m + i]` tap constants of slice `j`.
    c_phase: Vec<Constant<Bits<5>>>,
    c_lo: Vec<Constant<Bits<12>>>,
    c_hi: Vec<Constant<Bits<12>>>,
    c_pe: Vec<Constant<Bits<12>>>,
    c_ps: Vec<Constant<Bits<12>>>,
    /// `c_idx[d] = d`: delay-line positions as width-exact constants.
    c_idx: Vec<Constant<Bits<12>>>,
    /// Bit offset of channel `c` in `data_in`.
    c_off: Vec<Constant<Bits<5>>>,
    c_round: Constant<Bits<WORD>>,
    c_fbits: Constant<Bits<WORD>>,
    c_saturate: Constant<Bit>,
    c_255: Constant<Bits<WORD>>,
    _k: usize,
    _c: usize,
    _c1: usize,
    _m: usize,
    _m1: usize,
    _depth: usize,
    _d1: usize,
    _kc: usize,
    _nline: usize,
    _nhold: usize,
}

/// Whether tap 0 has the same schedule in every slice of `hp` (it always
/// does: `i·a' = 0`), so one hold serves them all.
pub fn tap0_shared(hp: &HPlan) -> bool {
    (0..hp.shifts.len()).all(|j| {
        hp.taps[j][0] == hp.taps[0][0]
            && hp.pos_event[j][0] == hp.pos_event[0][0]
            && hp.pos_start[j][0] == hp.pos_start[0][0]
    })
}

impl HShared {
    /// Every shift of `hp` is a slice, in order; `channels` bytes a pixel.
    pub fn new(hp: &HPlan, channels: usize, model: Model) -> Self {
        assert!(hp.m <= TREE, "m = {} exceeds the {TREE}-input tree", hp.m);
        assert!(tap0_shared(hp), "tap 0 differs between slices");
        let (k, c, m, d) = (hp.shifts.len(), channels, hp.m, hp.depth);
        let (round, fbits, sat) = stage_rounding(model);
        let regs = |n: usize| (0..n).map(|_| DFF::default()).collect::<Vec<_>>();
        let k12 = |v: usize| Constant::new(Bits::<12>::from(v as u64));
        let per_tap = |f: &dyn Fn(usize, usize) -> usize| {
            (0..k * m).map(|t| k12(f(t / m, t % m))).collect::<Vec<_>>()
        };
        HShared {
            clock: Default::default(),
            step: Default::default(),
            first: Default::default(),
            u: Default::default(),
            s: Default::default(),
            data_in: Default::default(),
            data_out: sigs(k * c),
            rom: (0..c).map(|_| lut_rom(m, model)).collect(),
            line: regs(c * d),
            hold0: regs(c),
            hold: regs(k * c * HOLDS),
            lev: sigs(k * m),
            l1: regs(k * c * 8),
            l2: regs(k * c * 4),
            l3: regs(k * c * 2),
            l4: regs(k * c),
            rounded: sigs(k * c),
            out: regs(k * c),
            c_phase: (0..k * m)
                .map(|t| Constant::new((hp.taps[t / m][t % m].phase as u64).into()))
                .collect(),
            c_lo: per_tap(&|j, i| hp.taps[j][i].lo),
            c_hi: per_tap(&|j, i| hp.taps[j][i].hi),
            c_pe: per_tap(&|j, i| hp.pos_event[j][i]),
            c_ps: per_tap(&|j, i| hp.pos_start[j][i]),
            c_idx: (0..d).map(k12).collect(),
            c_off: (0..c)
                .map(|i| Constant::new(((8 * (c - 1 - i)) as u64).into()))
                .collect(),
            c_round: Constant::new(round.into()),
            c_fbits: Constant::new(fbits.into()),
            c_saturate: Constant::new(sat),
            c_255: Constant::new(255.into()),
            _k: k,
            _c: c,
            _c1: c + 1,
            _m: m,
            _m1: m + 1,
            _depth: d,
            _d1: d + 1,
            _kc: k * c,
            _nline: c * d,
            _nhold: k * c * HOLDS,
        }
    }
}

impl Logic for HShared {
    #[hdl_gen]
    fn update(&mut self) {
        // One-pass loops: `cc = C`, `mm = m`, `dd = D` as index strides.
        for cc in self._c..self._c1 {
            for mm in self._m..self._m1 {
                for dd in self._depth..self._d1 {
                    for x in 0..self._nline {
                        self.line[x].clock.next = self.clock.val();
                        self.line[x].d.next = self.line[x].q.val();
                    }
                    for x in 0..self._nhold {
                        self.hold[x].clock.next = self.clock.val();
                        self.hold[x].d.next = self.hold[x].q.val();
                    }
                    for c in 0..self._c {
                        self.rom[c].address.next = self
                            .data_in
                            .val()
                            .get_bits::<8>(self.c_off[c].val().index());
                        self.hold0[c].clock.next = self.clock.val();
                        self.hold0[c].d.next = self.hold0[c].q.val();
                    }
                    for j in 0..self._k {
                        for i in 0..self._m {
                            self.lev[j * mm + i].next = (self.u.val()
                                == self.c_phase[j * mm + i].val())
                                & (self.s.val() >= self.c_lo[j * mm + i].val())
                                & (self.s.val() <= self.c_hi[j * mm + i].val());
                        }
                    }
                    if self.step.val() {
                        for c in 0..self._c {
                            self.line[c * dd].d.next = self.rom[c].data.val();
                            for d in 1..self._depth {
                                self.line[c * dd + d].d.next = self.line[c * dd + d - 1].q.val();
                            }
                            for d in 0..self._depth {
                                if self.lev[0].val() & (self.c_pe[0].val() == self.c_idx[d].val()) {
                                    self.hold0[c].d.next = self.line[c * dd + d].q.val();
                                }
                                if self.first.val() & (self.c_ps[0].val() == self.c_idx[d].val()) {
                                    self.hold0[c].d.next = self.line[c * dd + d].q.val();
                                }
                            }
                            for j in 0..self._k {
                                for i in 1..self._m {
                                    for d in 0..self._depth {
                                        if self.lev[j * mm + i].val()
                                            & (self.c_pe[j * mm + i].val() == self.c_idx[d].val())
                                        {
                                            self.hold[(j * cc + c) * 15 + i - 1].d.next =
                                                self.line[c * dd + d].q.val();
                                        }
                                        if self.first.val()
                                            & (self.c_ps[j * mm + i].val() == self.c_idx[d].val())
                                        {
                                            self.hold[(j * cc + c) * 15 + i - 1].d.next =
                                                self.line[c * dd + d].q.val();
                                        }
                                    }
                                }
                            }
                        }
                    }
                    // Pipelined adder trees (as `AdderTree`): 16 holds, 4 levels.
                    for j in 0..self._k {
                        for c in 0..self._c {
                            self.l1[(j * cc + c) * 8].d.next =
                                self.hold0[c].q.val() + self.hold[(j * cc + c) * 15].q.val();
                            for i in 1..8 {
                                self.l1[(j * cc + c) * 8 + i].d.next =
                                    self.hold[(j * cc + c) * 15 + 2 * i - 1].q.val()
                                        + self.hold[(j * cc + c) * 15 + 2 * i].q.val();
                            }
                        }
                    }
                }
            }
        }
        for q in 0..self._kc {
            for i in 0..8 {
                self.l1[q * 8 + i].clock.next = self.clock.val();
            }
            for i in 0..4 {
                self.l2[q * 4 + i].clock.next = self.clock.val();
                self.l2[q * 4 + i].d.next =
                    self.l1[q * 8 + 2 * i].q.val() + self.l1[q * 8 + 2 * i + 1].q.val();
            }
            for i in 0..2 {
                self.l3[q * 2 + i].clock.next = self.clock.val();
                self.l3[q * 2 + i].d.next =
                    self.l2[q * 4 + 2 * i].q.val() + self.l2[q * 4 + 2 * i + 1].q.val();
            }
            self.l4[q].clock.next = self.clock.val();
            self.l4[q].d.next = self.l3[q * 2].q.val() + self.l3[q * 2 + 1].q.val();
            // LUT stage: min(255, (Σ + 2^(F−1)) >> F); exact: the sum itself.
            self.rounded[q].next = (self.l4[q].q.val() + self.c_round.val()) >> self.c_fbits.val();
            self.out[q].clock.next = self.clock.val();
            self.out[q].d.next = self.rounded[q].val();
            if self.c_saturate.val() & (self.rounded[q].val() > self.c_255.val()) {
                self.out[q].d.next = self.c_255.val();
            }
            self.data_out[q].next = self.out[q].q.val();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hdl::core::hfir::{HCtl, H_PIPE};
    use crate::reference::lut::{lut_stage, lut_table};
    use crate::reference::shift::src_index;

    /// The horizontal control driving the shared stage, as the stack core wires it.
    #[derive(LogicBlock)]
    struct Harness {
        clock: Signal<In, Clock>,
        reset: Signal<In, Bit>,
        in_valid: Signal<In, Bit>,
        in_sof: Signal<In, Bit>,
        data_in: Signal<In, Bits<WORD>>,
        ctl: HCtl,
        hs: HShared,
        c_zero4: Constant<Bits<4>>,
    }

    impl Logic for Harness {
        #[hdl_gen]
        fn update(&mut self) {
            self.ctl.clock.next = self.clock.val();
            self.ctl.reset.next = self.reset.val();
            self.ctl.in_valid.next = self.in_valid.val();
            self.ctl.in_sof.next = self.in_sof.val();
            self.ctl.shift_sel.next = self.c_zero4.val();
            self.hs.clock.next = self.clock.val();
            self.hs.step.next = self.ctl.step.val();
            self.hs.first.next = self.ctl.first.val();
            self.hs.u.next = self.ctl.u.val();
            self.hs.s.next = self.ctl.s.val();
            self.hs.data_in.next = self.data_in.val();
        }
    }

    /// SPEC §2–3 by brute force: slice `a`'s horizontal stage output of
    /// sample row `row` (channel bytes), exact sum or rounded `lut` byte.
    fn spec_hstage(row: &[u8], m: usize, a: i64, model: Model) -> Vec<u32> {
        let n = row.len() / m;
        (0..row.len())
            .map(|k| {
                let src = (0..m).map(|i| row[src_index(k, i, m, a, n)] as u32);
                match model {
                    Model::Lut { frac_bits } => {
                        let t = lut_table(m, frac_bits);
                        lut_stage(src.map(|x| t[x as usize]).sum(), frac_bits) as u32
                    }
                    _ => src.sum(),
                }
            })
            .collect()
    }

    /// Every slice and channel of [`HShared`] in rust-hdl's simulator against
    /// [`spec_hstage`], over lines of random samples with edge lenses, both
    /// shift signs, m not a power of two, every model, mono and RGB.
    #[test]
    fn shared_stage_matches_spec_for_every_slice() {
        let cases: [(usize, usize, usize, Vec<i64>, Model); 4] = [
            (3, 4, 3, vec![-2, 0, 3], Model::Lut { frac_bits: 4 }),
            (5, 3, 1, vec![-5, 1, 4], Model::Exact),
            (2, 5, 3, vec![-3, -1, 2, 4], Model::Lut { frac_bits: 0 }),
            (6, 3, 1, vec![-4, -2, 0, 2, 4], Model::Lut { frac_bits: 4 }),
        ];
        let mut seed = 0x1234_5678u32;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            (seed >> 24) as u8
        };
        for (m, n, c, shifts, model) in cases {
            let hp = HPlan::new(m, n, &shifts).unwrap();
            let w = m * n;
            let mut h = Harness {
                clock: Default::default(),
                reset: Default::default(),
                in_valid: Default::default(),
                in_sof: Default::default(),
                data_in: Default::default(),
                ctl: HCtl::new(&hp, H_PIPE),
                hs: HShared::new(&hp, c, model),
                c_zero4: Constant::new(0.into()),
            };
            h.connect_all();
            // Three lines; the last one all 255 (saturation).
            let lines: Vec<Vec<u32>> = (0..3)
                .map(|l| {
                    (0..w)
                        .map(|_| {
                            (0..c).fold(0u32, |acc, _| {
                                (acc << 8) | if l == 2 { 255 } else { rnd() as u32 }
                            })
                        })
                        .collect()
                })
                .collect();
            let mut got: Vec<Vec<u32>> = vec![Vec::new(); shifts.len() * c];
            let mut cycle = |h: &mut Harness, valid: bool, sof: bool, px: u32| {
                h.in_valid.next = valid;
                h.in_sof.next = sof;
                h.data_in.next = (px as u64).into();
                h.clock.next = Clock::from(false);
                assert!(simulate(h, 200));
                h.clock.next = Clock::from(true);
                assert!(simulate(h, 200));
                if h.ctl.out_valid.val() {
                    for (q, g) in got.iter_mut().enumerate() {
                        g.push(h.hs.data_out[q].val().to_u64() as u32);
                    }
                }
            };
            for _ in 0..2 {
                cycle(&mut h, false, false, 0);
            }
            for (l, line) in lines.iter().enumerate() {
                for (x, &px) in line.iter().enumerate() {
                    cycle(&mut h, true, l == 0 && x == 0, px);
                }
                for _ in 0..hp.dh + H_PIPE + 2 {
                    cycle(&mut h, false, false, 0);
                }
            }
            for (j, &a) in shifts.iter().enumerate() {
                for ch in 0..c {
                    let mut want = Vec::new();
                    for line in &lines {
                        let bytes: Vec<u8> = line
                            .iter()
                            .map(|&p| (p >> (8 * (c - 1 - ch))) as u8)
                            .collect();
                        want.extend(spec_hstage(&bytes, m, a, model));
                    }
                    assert_eq!(
                        got[j * c + ch],
                        want,
                        "m={m} n={n} a'={a} channel {ch} {model}"
                    );
                }
            }
        }
    }

    /// Tap 0 is the same in every slice and no other tap of two distinct
    /// shifts has the same schedule (so sharing tap 0 is all there is).
    #[test]
    fn only_tap_zero_coincides_between_slices() {
        for m in [2usize, 3, 5, 6, 8] {
            for n in [1usize, 3, 24] {
                let shifts: Vec<i64> = (-6..=6).collect();
                let hp = HPlan::new(m, n, &shifts).unwrap();
                assert!(tap0_shared(&hp));
                let key = |j: usize, i: usize| {
                    let t = &hp.taps[j][i];
                    (t.phase, t.lo, t.hi, hp.pos_event[j][i], hp.pos_start[j][i])
                };
                for j in 0..shifts.len() {
                    for j2 in j + 1..shifts.len() {
                        for i in 1..m {
                            let same = (1..m).any(|i2| key(j, i) == key(j2, i2));
                            // Taps that never load and start alike are equal: only
                            // for a single lens.
                            assert!(!same || n == 1, "m={m} n={n} j={j} j2={j2} i={i}");
                        }
                    }
                }
            }
        }
    }
}
