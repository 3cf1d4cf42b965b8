//! Horizontal FIR with linear interpolation (SPEC §9), one colour channel.
//!
//! Every view `i` blends lens `j` (weight `2m − w`) and lens `j + 1` (weight
//! `w`), and `w` depends only on the output phase `k mod m`. Over its `m`
//! phases a view needs each input pixel under `m` different weights, the same
//! set `{2ρ + e}` for every view (`e = 1` for even `m`). So the products are
//! formed once, at the input: `np = m + 1 − e` ROMs `L_{2ρ+e}[x]` (the same
//! 256-entry ROMs as nearest's one), and the delay line carries the `np`
//! products of each pixel. The `2m` sub-taps are hold registers as in
//! [`super::hfir`] (schedule in [`super::plan`]), holding the whole product
//! vector of their lens; each clock a registered index `ρ` picks the product
//! the phase needs. Then pair sums, the 16-input tree and the rounding.
//!
//! The block is a leaf with hand-written Verilog (the 2-D product arrays do
//! not fit `#[hdl_gen]`, whose indices must be loop variables), and a Rust model
//! of the same registers for rust-hdl's simulator; both are checked against the
//! reference in every engine.

use super::hfir::stage_rounding;
use super::lut_rom::WORD;
use super::plan::{weight_parity, HPlan, NEVER};
use crate::reference::linear::linear_lut_table;
use crate::reference::Model;
use rust_hdl::prelude::*;
use std::fmt::Write;

/// Cycles from a step to the stage output: hold, pick, pair, 4 tree levels, round.
pub const H_PIPE_LIN: usize = 8;

/// The product table of weight `w` for `model`: `L_w[x] = rdiv(x·w·2^F, 2m²)`
/// (`lut`), or `w·x` (`exact`: the sums stay exact until the final division).
pub fn weight_table(m: usize, w: usize, model: Model) -> [u32; 256] {
    let mut t = [0u32; 256];
    for (x, e) in t.iter_mut().enumerate() {
        *e = (x * w) as u32;
    }
    match model {
        // The reference's own table, so hardware and software share it.
        Model::Lut { frac_bits } => linear_lut_table(m, w as u32, frac_bits),
        _ => t,
    }
}

/// Per-shift constants of one sub-tap.
#[derive(Clone, Debug)]
struct SubK {
    pos_event: usize,
    pos_start: usize,
    phase: usize,
    lo: usize,
    hi: usize,
    /// `(k + i·a' − ⌊m/2⌋) mod m = (u + roff) mod m`.
    roff: usize,
}

#[derive(LogicBlock)]
pub struct HLin {
    pub clock: Signal<In, Clock>,
    pub step: Signal<In, Bit>,
    pub first: Signal<In, Bit>,
    pub sel: Signal<In, Bits<4>>,
    pub u: Signal<In, Bits<5>>,
    pub s: Signal<In, Bits<12>>,
    pub data_in: Signal<In, Bits<8>>,
    /// Stage output: 8 bits for `lut`, the exact sum `Σ w·x` for `exact`.
    pub data_out: Signal<Out, Bits<WORD>>,
    _m: usize,
    _np: usize,
    _depth: usize,
    _tables: Vec<[u32; 256]>,
    /// `[shift][sub-tap]`.
    _k: Vec<Vec<SubK>>,
    _round: (u64, u64, bool),
    _st: State,
}

#[derive(Clone, Debug, Default)]
struct State {
    line: Vec<Vec<u64>>,
    hold: Vec<Vec<u64>>,
    rsel: Vec<usize>,
    pick: Vec<u64>,
    pair: Vec<u64>,
    l1: Vec<u64>,
    l2: Vec<u64>,
    l3: Vec<u64>,
    l4: u64,
    out: u64,
}

const MASK: u64 = (1 << WORD) - 1;

impl HLin {
    pub fn new(plan: &HPlan, model: Model) -> Self {
        let m = plan.m;
        let e = weight_parity(m);
        let np = m + 1 - e;
        let k = (0..plan.shifts.len())
            .map(|q| {
                (0..2 * m)
                    .map(|t| {
                        let tp = &plan.taps[q][t];
                        let ia = (t % m) as i64 * plan.shifts[q] - (m / 2) as i64;
                        SubK {
                            pos_event: plan.pos_event[q][t],
                            pos_start: plan.pos_start[q][t],
                            phase: tp.phase,
                            lo: tp.lo,
                            hi: tp.hi,
                            roff: ia.rem_euclid(m as i64) as usize,
                        }
                    })
                    .collect()
            })
            .collect();
        let st = State {
            line: vec![vec![0; np]; plan.depth],
            hold: vec![vec![0; np]; 2 * m],
            rsel: vec![0; 2 * m],
            pick: vec![0; 2 * m],
            pair: vec![0; 16],
            l1: vec![0; 8],
            l2: vec![0; 4],
            l3: vec![0; 2],
            l4: 0,
            out: 0,
        };
        HLin {
            clock: Default::default(),
            step: Default::default(),
            first: Default::default(),
            sel: Default::default(),
            u: Default::default(),
            s: Default::default(),
            data_in: Default::default(),
            data_out: Default::default(),
            _m: m,
            _np: np,
            _depth: plan.depth,
            _tables: (0..np).map(|r| weight_table(m, 2 * r + e, model)).collect(),
            _k: k,
            _round: stage_rounding(model),
            _st: st,
        }
    }

    /// `ρ` of sub-tap `t` at phase `u` under shift constants `k`.
    fn rho(&self, t: usize, u: usize, k: &SubK) -> usize {
        let m = self._m;
        let r = (u + k.roff) % m;
        if t < m {
            m - weight_parity(m) - r
        } else {
            r
        }
    }

    fn clock_edge(&mut self) {
        let m = self._m;
        let old = self._st.clone();
        let mut n = old.clone();
        if self.step.val() {
            let x = self.data_in.val().to_u64() as usize;
            n.line[0] = self._tables.iter().map(|t| t[x] as u64).collect();
            for j in 1..self._depth {
                n.line[j] = old.line[j - 1].clone();
            }
            let sel = self.sel.val().to_u64() as usize;
            let u = self.u.val().to_u64() as usize;
            let s = self.s.val().to_u64() as usize;
            let first = self.first.val();
            // Out-of-range shift_sel: the constants of shift 0, no loads (as nearest).
            let (q, valid) = if sel < self._k.len() {
                (sel, true)
            } else {
                (0, false)
            };
            for t in 0..2 * m {
                let k = &self._k[q][t];
                if valid && u == k.phase && s >= k.lo && s <= k.hi && k.lo != NEVER {
                    n.hold[t] = old.line[k.pos_event].clone();
                }
                if first {
                    n.hold[t] = old.line[k.pos_start].clone();
                }
                n.rsel[t] = self.rho(t, u, k);
            }
        }
        for t in 0..2 * m {
            n.pick[t] = old.hold[t].get(old.rsel[t]).copied().unwrap_or(0);
        }
        for i in 0..16 {
            n.pair[i] = if i < m {
                (old.pick[i] + old.pick[m + i]) & MASK
            } else {
                0
            };
        }
        for i in 0..8 {
            n.l1[i] = (old.pair[2 * i] + old.pair[2 * i + 1]) & MASK;
        }
        for i in 0..4 {
            n.l2[i] = (old.l1[2 * i] + old.l1[2 * i + 1]) & MASK;
        }
        for i in 0..2 {
            n.l3[i] = (old.l2[2 * i] + old.l2[2 * i + 1]) & MASK;
        }
        n.l4 = (old.l3[0] + old.l3[1]) & MASK;
        let (round, fbits, sat) = self._round;
        let r = ((old.l4 + round) & MASK) >> fbits;
        n.out = if sat && r > 255 { 255 } else { r };
        self._st = n;
    }

    fn verilog(&self) -> String {
        let (m, np, d) = (self._m, self._np, self._depth);
        let nq = self._k.len();
        let mut v = String::new();
        let w = WORD;
        let _ = writeln!(
            v,
            "// Linear horizontal stage: {np} product ROMs, {d}-deep product delay line, {} sub-taps.",
            2 * m
        );
        for p in 0..np {
            for j in 0..d {
                let _ = writeln!(v, "reg [{}:0] ln{p}_{j};", w - 1);
            }
            let _ = writeln!(v, "reg [{}:0] prod{p};", w - 1);
        }
        // The product ROMs (combinational, like rust-hdl's ROM).
        let _ = writeln!(v, "always @(*) begin\n   case (data_in)");
        for x in 0..256 {
            let _ = write!(v, "      8'd{x}: begin");
            for p in 0..np {
                let _ = write!(v, " prod{p} = {w}'d{};", self._tables[p][x]);
            }
            let _ = writeln!(v, " end");
        }
        let _ = writeln!(v, "   endcase\nend");
        for q in 0..nq {
            let _ = writeln!(v, "wire hit{q} = (sel == 4'd{q});");
        }
        // Per-shift constants of each sub-tap, selected by `sel`.
        let pick = |f: &dyn Fn(usize) -> String, dflt: String| -> String {
            let mut e = dflt;
            for q in (0..nq).rev() {
                e = format!("hit{q} ? {} : {e}", f(q));
            }
            e
        };
        for t in 0..2 * m {
            let k = |q: usize| &self._k[q][t];
            let mut ld = Vec::new();
            for q in 0..nq {
                if k(q).lo != NEVER {
                    ld.push(format!(
                        "(hit{q} & (u == 5'd{}) & (s >= 12'd{}) & (s <= 12'd{}))",
                        k(q).phase,
                        k(q).lo,
                        k(q).hi
                    ));
                }
            }
            if ld.is_empty() {
                ld.push("1'b0".into());
            }
            let _ = writeln!(v, "wire ld{t} = {};", ld.join(" | "));
            let _ = writeln!(
                v,
                "wire [5:0] ro{t} = {};",
                pick(
                    &|q| format!("6'd{}", k(q).roff),
                    format!("6'd{}", k(0).roff)
                )
            );
            let _ = writeln!(v, "wire [5:0] rw{t} = {{1'b0, u}} + ro{t};");
            let _ = writeln!(
                v,
                "wire [5:0] rr{t} = (rw{t} >= 6'd{m}) ? rw{t} - 6'd{m} : rw{t};"
            );
            if t < m {
                let _ = writeln!(v, "wire [5:0] rx{t} = 6'd{} - rr{t};", m - weight_parity(m));
            } else {
                let _ = writeln!(v, "wire [5:0] rx{t} = rr{t};");
            }
            let _ = writeln!(v, "reg [3:0] rs{t};\nreg [{}:0] pk{t};", w - 1);
            for p in 0..np {
                let _ = writeln!(v, "reg [{}:0] hd{t}_{p};", w - 1);
            }
        }
        for i in 0..16 {
            let _ = writeln!(v, "reg [{}:0] pr{i};", w - 1);
        }
        for (n, l) in [(8, "a1"), (4, "a2"), (2, "a3"), (1, "a4")] {
            for i in 0..n {
                let _ = writeln!(v, "reg [{}:0] {l}_{i};", w - 1);
            }
        }
        let (round, fbits, sat) = self._round;
        let _ = writeln!(v, "reg [{}:0] outr;", w - 1);
        let _ = writeln!(
            v,
            "wire [{}:0] rnd = (a4_0 + {w}'d{round}) >> {fbits};",
            w - 1
        );
        let _ = writeln!(v, "always @(posedge clock) begin\n   if (step) begin");
        for p in 0..np {
            let _ = writeln!(v, "      ln{p}_0 <= prod{p};");
            for j in 1..d {
                let _ = writeln!(v, "      ln{p}_{j} <= ln{p}_{};", j - 1);
            }
        }
        // Loads from the line positions of the selected shift (sel out of
        // range: no event loads, line-start loads of shift 0, as nearest).
        for t in 0..2 * m {
            let k = |q: usize| &self._k[q][t];
            for p in 0..np {
                if nq == 1 {
                    let _ = writeln!(v, "      if (ld{t}) hd{t}_{p} <= ln{p}_{};", k(0).pos_event);
                    let _ = writeln!(v, "      if (first) hd{t}_{p} <= ln{p}_{};", k(0).pos_start);
                } else {
                    let _ = writeln!(v, "      if (ld{t}) case (sel)");
                    for q in 0..nq {
                        let _ =
                            writeln!(v, "         4'd{q}: hd{t}_{p} <= ln{p}_{};", k(q).pos_event);
                    }
                    let _ = writeln!(
                        v,
                        "         default: hd{t}_{p} <= hd{t}_{p};\n      endcase"
                    );
                    let _ = writeln!(v, "      if (first) case (sel)");
                    for q in 1..nq {
                        let _ =
                            writeln!(v, "         4'd{q}: hd{t}_{p} <= ln{p}_{};", k(q).pos_start);
                    }
                    let _ = writeln!(
                        v,
                        "         default: hd{t}_{p} <= ln{p}_{};\n      endcase",
                        k(0).pos_start
                    );
                }
            }
            let _ = writeln!(v, "      rs{t} <= rx{t}[3:0];");
        }
        let _ = writeln!(v, "   end");
        for t in 0..2 * m {
            let _ = writeln!(v, "   case (rs{t})");
            for p in 0..np {
                let _ = writeln!(v, "      4'd{p}: pk{t} <= hd{t}_{p};");
            }
            let _ = writeln!(v, "      default: pk{t} <= {w}'d0;\n   endcase");
        }
        for i in 0..16 {
            if i < m {
                let _ = writeln!(v, "   pr{i} <= pk{i} + pk{};", m + i);
            } else {
                let _ = writeln!(v, "   pr{i} <= {w}'d0;");
            }
        }
        for i in 0..8 {
            let _ = writeln!(v, "   a1_{i} <= pr{} + pr{};", 2 * i, 2 * i + 1);
        }
        for i in 0..4 {
            let _ = writeln!(v, "   a2_{i} <= a1_{} + a1_{};", 2 * i, 2 * i + 1);
        }
        for i in 0..2 {
            let _ = writeln!(v, "   a3_{i} <= a2_{} + a2_{};", 2 * i, 2 * i + 1);
        }
        let _ = writeln!(v, "   a4_0 <= a3_0 + a3_1;");
        if sat {
            let _ = writeln!(v, "   outr <= (rnd > {w}'d255) ? {w}'d255 : rnd;");
        } else {
            let _ = writeln!(v, "   outr <= rnd;");
        }
        let _ = writeln!(v, "end\nalways @(*) data_out = outr;");
        v
    }
}

impl Logic for HLin {
    fn update(&mut self) {
        if self.clock.pos_edge() {
            self.clock_edge();
        }
        self.data_out.next = self._st.out.into();
    }
    fn connect(&mut self) {
        self.data_out.connect();
    }
    fn hdl(&self) -> Verilog {
        Verilog::Custom(self.verilog())
    }
}
