//! The generation-time schedule of the refocusing core: where each FIR tap reads,
//! when its hold register loads, how deep the delay line and the row banks are.
//!
//! Everything the RustHDL blocks need as constants is computed here in plain Rust,
//! and [`HPlan::simulate_sources`] / [`VPlan::simulate_sources`] replay the
//! schedule in software so a unit test can prove it reproduces SPEC §2's
//! `src(k, i)` for every output position, edge lens and shift.
//!
//! ## Horizontal (one tap `i` per view)
//! For output column `k`, tap `i` needs sensor column `src(k, i)`; for fixed `i`
//! that column only changes where `(k + i·a')` crosses a multiple of `m` (the
//! nearest-neighbour upsampling). So each tap is a *hold register* that loads
//! from a fixed delay-line position at its phase `k ≡ −i·a' (mod m)` — the
//! paper's per-phase switch — and keeps its value otherwise. Edge lenses are
//! replicated by not loading past the last lens, and by a line-start load that
//! picks the clamped lens for `k = 0`.

use crate::error::{Error, Result};
use crate::reference::shift::floor_div;
use crate::reference::Interp;

/// Per-tap constants of one shift for a hold-register FIR stage.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TapPlan {
    /// Output phase (`k mod m`) at which the tap loads a new lens.
    pub phase: usize,
    /// Load only when the output lens counter is in `lo..=hi` (empty if `lo > hi`).
    pub lo: usize,
    pub hi: usize,
    /// Lens index reached at a load event, minus the output lens counter.
    pub lens_offset: i64,
    /// Lead of the loaded source over the output position at a load event.
    pub lead_event: i64,
    /// Source of output position 0 (clamped).
    pub src0: usize,
}

/// Sentinel for "never loads" (`lo > hi`).
pub const NEVER: usize = 4095;

/// Lens offsets `d` of the sub-taps of one view: tap `t` of `m·len` reads lens
/// `clamp(floor((k + i·a' + d_t)/m))` of view `i = t mod m`. Nearest: `[0]`
/// (SPEC §2). Linear (SPEC §9): `j = floor(P/2m) = floor((k + i·a' − c)/m)`
/// with `c = ⌊m/2⌋`, so the pair is `[−c, m − c]` (lenses `j`, `j + 1`).
pub fn lens_offsets(m: usize, interp: Interp) -> Vec<i64> {
    match interp {
        Interp::Nearest => vec![0],
        Interp::Linear => {
            let c = (m / 2) as i64;
            vec![-c, m as i64 - c]
        }
    }
}

/// Sensor column (or row) sub-tap `t` reads for output position `k`.
pub fn sub_src(k: usize, t: usize, m: usize, shift: i64, lenses: usize, interp: Interp) -> usize {
    let i = t % m;
    let d = lens_offsets(m, interp)[t / m];
    let lens = floor_div(k as i64 + i as i64 * shift + d, m as i64).clamp(0, lenses as i64 - 1);
    (m - 1 - i) + m * lens as usize
}

fn tap_plans(m: usize, shift: i64, lenses: usize, interp: Interp) -> Vec<TapPlan> {
    let offs = lens_offsets(m, interp);
    (0..m * offs.len())
        .map(|t| {
            let (i, d) = (t % m, offs[t / m]);
            let ia = i as i64 * shift + d;
            let phase = (-ia).rem_euclid(m as i64) as usize;
            let lens_offset = floor_div(phase as i64 + ia, m as i64);
            let lo = (1 - lens_offset).max(0);
            let hi = lenses as i64 - 1 - lens_offset;
            let (lo, hi) = if hi < lo || hi < 0 {
                (NEVER, 0)
            } else {
                (lo as usize, hi as usize)
            };
            TapPlan {
                phase,
                lo,
                hi,
                lens_offset,
                lead_event: (m as i64 - 1 - i as i64) + ia,
                src0: sub_src(0, t, m, shift, lenses, interp),
            }
        })
        .collect()
}

/// Horizontal stage plan for all generated shifts.
#[derive(Clone, Debug)]
pub struct HPlan {
    pub m: usize,
    pub interp: Interp,
    pub lenses: usize,
    pub shifts: Vec<i64>,
    /// Steps from an input column to the output column of the same index.
    pub dh: usize,
    /// Delay-line registers.
    pub depth: usize,
    /// `[shift][tap]` constants.
    pub taps: Vec<Vec<TapPlan>>,
    /// `[shift][tap]` delay-line position loaded at a phase event.
    pub pos_event: Vec<Vec<usize>>,
    /// `[shift][tap]` delay-line position loaded at line start (`k = 0`).
    pub pos_start: Vec<Vec<usize>>,
}

impl HPlan {
    pub fn new(m: usize, lenses: usize, shifts: &[i64]) -> Result<Self> {
        Self::with_interp(m, lenses, shifts, Interp::Nearest)
    }

    /// The plan of `m` taps (nearest) or `2m` sub-taps (linear: tap `t` reads
    /// lens `j` for `t < m`, lens `j + 1` of view `t − m` otherwise).
    pub fn with_interp(m: usize, lenses: usize, shifts: &[i64], interp: Interp) -> Result<Self> {
        let taps: Vec<Vec<TapPlan>> = shifts
            .iter()
            .map(|&a| tap_plans(m, a, lenses, interp))
            .collect();
        // The hold register loads one step before its output needs it, from the
        // registered delay line, so every lead needs one more step.
        let mut lead = 0i64;
        for t in taps.iter().flatten() {
            if t.lo <= t.hi {
                lead = lead.max(t.lead_event);
            }
            lead = lead.max(t.src0 as i64);
        }
        let dh = (lead + 1) as usize;
        let pos_event: Vec<Vec<usize>> = taps
            .iter()
            .map(|ts| {
                ts.iter()
                    .map(|t| {
                        if t.lo <= t.hi {
                            (dh as i64 - 1 - t.lead_event) as usize
                        } else {
                            0
                        }
                    })
                    .collect()
            })
            .collect();
        let pos_start: Vec<Vec<usize>> = taps
            .iter()
            .map(|ts| ts.iter().map(|t| dh - 1 - t.src0).collect())
            .collect();
        let depth = 1 + pos_event
            .iter()
            .chain(pos_start.iter())
            .flatten()
            .copied()
            .max()
            .unwrap_or(0);
        if depth > MAX_DELAY {
            return Err(Error::DoesNotFit(format!(
                "horizontal delay line of {depth} products exceeds the {MAX_DELAY} the generator allows \
                 (shift too large for m = {m})"
            )));
        }
        Ok(HPlan {
            m,
            interp,
            lenses,
            shifts: shifts.to_vec(),
            dh,
            depth,
            taps,
            pos_event,
            pos_start,
        })
    }

    /// Replays the hold-register schedule: which sensor column each tap holds
    /// for every output column, as the hardware will (a second model of `src`).
    pub fn simulate_sources(&self, shift_index: usize) -> Vec<Vec<usize>> {
        let (m, n) = (self.m, self.lenses);
        let w = m * n;
        let mut hold = vec![usize::MAX; self.taps[shift_index].len()];
        let mut out = Vec::with_capacity(w);
        // Step t shifts in column t; line[j] (registered) holds column t − 1 − j.
        for t in 0..w + self.dh {
            if t >= self.dh {
                let k = t - self.dh;
                let (u, s) = (k % m, k / m);
                for (i, tp) in self.taps[shift_index].iter().enumerate() {
                    let col = |pos: usize| (t as i64 - 1 - pos as i64) as usize;
                    if k == 0 {
                        hold[i] = col(self.pos_start[shift_index][i]);
                    } else if u == tp.phase && s >= tp.lo && s <= tp.hi {
                        hold[i] = col(self.pos_event[shift_index][i]);
                    }
                }
                out.push(hold.clone());
            }
        }
        out
    }
}

/// Upper bound on the horizontal delay line (registers per channel).
pub const MAX_DELAY: usize = 1024;

/// Vertical stage plan: row banks (one per view) in block RAM.
///
/// Rows of view `v = y mod m` are only ever read by tap `g = m − 1 − v`, so each
/// tap owns one bank holding the last `slots[g]` rows of its view, written in
/// lens order into a circular buffer of rows. Tap `g` reads its current lens'
/// slot; it advances one slot at each of its phase events (same rule as the
/// horizontal taps).
#[derive(Clone, Debug)]
pub struct VPlan {
    pub m: usize,
    pub interp: Interp,
    pub lenses: usize,
    pub width: usize,
    pub shifts: Vec<i64>,
    /// Rows from an input row to the output row of the same index.
    pub dv: usize,
    /// `[tap]` rows held by each bank.
    pub slots: Vec<usize>,
    /// `[shift][tap]` constants.
    pub taps: Vec<Vec<TapPlan>>,
}

impl VPlan {
    pub fn new(m: usize, lenses: usize, width: usize, shifts: &[i64]) -> Result<Self> {
        Self::with_interp(m, lenses, width, shifts, Interp::Nearest)
    }

    /// Banks stay one per view; with `linear` both sub-taps of view `g` read
    /// its bank (lenses `j` and `j + 1`, adjacent slots), so the slot count is
    /// made even and the bank is split into an even-slot and an odd-slot half:
    /// two adjacent slots are never in the same half, one read port each.
    pub fn with_interp(
        m: usize,
        lenses: usize,
        width: usize,
        shifts: &[i64],
        interp: Interp,
    ) -> Result<Self> {
        let h = m * lenses;
        let taps: Vec<Vec<TapPlan>> = shifts
            .iter()
            .map(|&a| tap_plans(m, a, lenses, interp))
            .collect();
        let nt = taps[0].len();
        let mut lead = 0i64;
        for &a in shifts {
            for r in 0..h {
                for t in 0..nt {
                    lead = lead.max(sub_src(r, t, m, a, lenses, interp) as i64 - r as i64);
                }
            }
        }
        // A tap may read the row being written in the same row time: the bank
        // then bypasses the RAM (see `vfir`), so no extra row of lead is needed.
        let dv = lead as usize;
        let mut slots = vec![1usize; m];
        for &a in shifts {
            let mut last_use = vec![None::<usize>; h];
            for r in 0..h {
                for t in 0..nt {
                    let s = sub_src(r, t, m, a, lenses, interp);
                    last_use[s] = Some(last_use[s].map_or(r, |x: usize| x.max(r)));
                }
            }
            for (row, lu) in last_use.iter().enumerate() {
                if let Some(r) = lu {
                    let g = m - 1 - row % m;
                    // Row `row` is overwritten by row `row + m·slots` at row time
                    // `row + m·slots`; its last read is at row time `r + dv`.
                    let need = (r + dv - row) / m + 1;
                    slots[g] = slots[g].max(need);
                }
            }
        }
        if interp == Interp::Linear {
            for s in slots.iter_mut() {
                *s = s.div_ceil(2).max(1) * 2;
            }
        }
        if slots.iter().any(|&s| s * width > MAX_BANK_WORDS) {
            return Err(Error::DoesNotFit(format!(
                "a row bank would need {} words, more than the {MAX_BANK_WORDS} a 16-bit address reaches",
                slots.iter().max().unwrap() * width
            )));
        }
        Ok(VPlan {
            m,
            interp,
            lenses,
            width,
            shifts: shifts.to_vec(),
            dv,
            slots,
            taps,
        })
    }

    /// Slot of (sub-)tap `t`'s lens at output row 0 (its bank is `t mod m`).
    pub fn slot0(&self, shift_index: usize, t: usize) -> usize {
        (self.taps[shift_index][t].src0 / self.m) % self.slots[t % self.m]
    }

    /// Replays the bank schedule: for every output row and tap, the sensor row
    /// the hardware reads (checking that the slot still holds it).
    pub fn simulate_sources(
        &self,
        shift_index: usize,
    ) -> std::result::Result<Vec<Vec<usize>>, String> {
        let (m, n) = (self.m, self.lenses);
        let h = m * n;
        // bank[g][slot] = sensor row stored there.
        let mut bank: Vec<Vec<Option<usize>>> = self.slots.iter().map(|&s| vec![None; s]).collect();
        let mut wslot = vec![0usize; m];
        let nt = self.taps[shift_index].len();
        let mut rslot: Vec<usize> = (0..nt).map(|t| self.slot0(shift_index, t)).collect();
        let mut out = Vec::with_capacity(h);
        for rho in 0..h + self.dv {
            // The input row `rho` is written during row time `rho` (a read of
            // it in the same row time gets the new word through the bypass) ...
            if rho < h {
                let g = m - 1 - rho % m;
                bank[g][wslot[g]] = Some(rho);
                wslot[g] = (wslot[g] + 1) % self.slots[g];
            }
            // ... and the taps read for output row `rho − dv`.
            if rho >= self.dv {
                let r = rho - self.dv;
                if r > 0 {
                    let (u, s) = (r % m, r / m);
                    for (t, tp) in self.taps[shift_index].iter().enumerate() {
                        if u == tp.phase && s >= tp.lo && s <= tp.hi {
                            rslot[t] = (rslot[t] + 1) % self.slots[t % m];
                        }
                    }
                }
                let mut rows = Vec::with_capacity(nt);
                for t in 0..nt {
                    match bank[t % m][rslot[t]] {
                        Some(row) => rows.push(row),
                        None => return Err(format!("row {r} tap {t}: empty slot")),
                    }
                }
                // Linear: the two reads of a bank hit its two halves, or one slot.
                if nt == 2 * m {
                    for g in 0..m {
                        let (a, b) = (rslot[g], rslot[g + m]);
                        if a != b && a % 2 == b % 2 {
                            return Err(format!("row {r} bank {g}: slots {a}, {b} in one half"));
                        }
                    }
                }
                out.push(rows);
            }
        }
        Ok(out)
    }

    /// Words (rows × width) per bank.
    pub fn bank_words(&self) -> Vec<usize> {
        self.slots.iter().map(|&s| s * self.width).collect()
    }
}

/// Linear blend (SPEC §9): `e = 1` for even `m`, else 0, so every weight is
/// `w = 2ρ + e` with `ρ` in `0..=m − e` (the products' table index).
pub fn weight_parity(m: usize) -> usize {
    usize::from(m.is_multiple_of(2))
}

/// Table index `ρ` of lens `j + 1`'s weight `w` for output `k`, view `i`:
/// `w = 2·((k + i·a' − ⌊m/2⌋) mod m) + e`; lens `j` has `2m − w`, index `m − e − ρ`.
pub fn weight_index(k: usize, i: usize, m: usize, shift: i64) -> usize {
    (k as i64 + i as i64 * shift - (m / 2) as i64).rem_euclid(m as i64) as usize
}

/// `ρ` of sub-tap `t` (lens `j` for `t < m`, lens `j + 1` otherwise).
pub fn sub_weight_index(k: usize, t: usize, m: usize, shift: i64) -> usize {
    let r = weight_index(k, t % m, m, shift);
    if t < m {
        m - weight_parity(m) - r
    } else {
        r
    }
}

/// Largest bank a 16-bit address reaches.
pub const MAX_BANK_WORDS: usize = 1 << 16;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::shift::src_index;

    #[test]
    fn horizontal_schedule_reproduces_src() {
        for m in 2..=9 {
            for n in [1usize, 2, 3, 5, 8] {
                let shifts: Vec<i64> = (-2 * m as i64..=2 * m as i64).collect();
                let plan = HPlan::new(m, n, &shifts).unwrap();
                for (si, &a) in shifts.iter().enumerate() {
                    let got = plan.simulate_sources(si);
                    for (k, taps) in got.iter().enumerate() {
                        for (i, &c) in taps.iter().enumerate() {
                            assert_eq!(
                                c,
                                src_index(k, i, m, a, n),
                                "m={m} n={n} a={a} k={k} i={i}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn vertical_schedule_reproduces_srcv() {
        for m in 2..=9 {
            for n in [1usize, 2, 3, 5, 8] {
                let shifts: Vec<i64> = (-2 * m as i64..=2 * m as i64).collect();
                for &a in &shifts {
                    // Single-shift plans (the tightest banks) and the shared plan.
                    let plan = VPlan::new(m, n, 4, &[a]).unwrap();
                    let got = plan.simulate_sources(0).unwrap();
                    for (r, taps) in got.iter().enumerate() {
                        for (g, &row) in taps.iter().enumerate() {
                            assert_eq!(
                                row,
                                src_index(r, g, m, a, n),
                                "m={m} n={n} a={a} r={r} g={g}"
                            );
                        }
                    }
                }
                let plan = VPlan::new(m, n, 4, &shifts).unwrap();
                for (si, &a) in shifts.iter().enumerate() {
                    let got = plan.simulate_sources(si).unwrap();
                    for (r, taps) in got.iter().enumerate() {
                        for (g, &row) in taps.iter().enumerate() {
                            assert_eq!(row, src_index(r, g, m, a, n));
                        }
                    }
                }
            }
        }
    }

    /// SPEC §9 written out: `(lens_j, lens_j+1, w)` for output `k`, view `i`.
    fn spec9(k: usize, i: usize, m: usize, a: i64, n: usize) -> (usize, usize, usize) {
        let p = 2 * (k as i64 + i as i64 * a) - (m as i64 - 1);
        let j = p.div_euclid(2 * m as i64);
        let w = (p - 2 * m as i64 * j) as usize;
        let col = |l: i64| (m - 1 - i) + m * l.clamp(0, n as i64 - 1) as usize;
        (col(j), col(j + 1), w)
    }

    #[test]
    fn linear_sources_and_weights_follow_spec9() {
        for m in 2..=16 {
            for n in [1usize, 2, 5] {
                for a in -3 * m as i64..=3 * m as i64 {
                    for k in 0..m * n {
                        for i in 0..m {
                            let (c0, c1, w) = spec9(k, i, m, a, n);
                            let l = Interp::Linear;
                            assert_eq!(sub_src(k, i, m, a, n, l), c0, "m={m} a={a} k={k} i={i}");
                            assert_eq!(sub_src(k, i + m, m, a, n, l), c1);
                            let e = weight_parity(m);
                            assert_eq!(2 * sub_weight_index(k, i + m, m, a) + e, w);
                            assert_eq!(2 * sub_weight_index(k, i, m, a) + e, 2 * m - w);
                            // ... and the reference's own tap rule.
                            let r = crate::reference::linear::linear_taps(k, i, m, a, n);
                            assert_eq!(r, [(c0, (2 * m - w) as u32), (c1, w as u32)]);
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn linear_schedules_reproduce_spec9() {
        let l = Interp::Linear;
        for m in 2..=9 {
            for n in [1usize, 2, 3, 5, 8] {
                let shifts: Vec<i64> = (-2 * m as i64..=2 * m as i64).collect();
                let hp = HPlan::with_interp(m, n, &shifts, l).unwrap();
                let vshared = VPlan::with_interp(m, n, 4, &shifts, l).unwrap();
                for (si, &a) in shifts.iter().enumerate() {
                    let vsingle = VPlan::with_interp(m, n, 4, &[a], l).unwrap();
                    assert!(vsingle.slots.iter().all(|s| s % 2 == 0));
                    let hs = hp.simulate_sources(si);
                    let v1 = vsingle.simulate_sources(0).unwrap();
                    let vs = vshared.simulate_sources(si).unwrap();
                    for k in 0..m * n {
                        for t in 0..2 * m {
                            let want = sub_src(k, t, m, a, n, l);
                            assert_eq!(hs[k][t], want, "h m={m} n={n} a={a} k={k} t={t}");
                            assert_eq!(v1[k][t], want, "v m={m} n={n} a={a} r={k} t={t}");
                            assert_eq!(vs[k][t], want);
                        }
                    }
                }
            }
        }
    }

    /// Frames back to back as the hardware runs them: write slots run on
    /// across frames, each frame's read slots start at its first write slot
    /// plus `slot0`, frame `f + 1` starts `h + gap` row times after frame `f`
    /// (a late start of its row inside a flush row counts as one gap less, so
    /// `gap ≥ 0` covers every arrival); every read must find its own frame's row.
    fn replay_frames(plan: &VPlan, sels: &[usize], gap: usize) -> std::result::Result<(), String> {
        let (m, n) = (plan.m, plan.lenses);
        let h = m * n;
        let mut bank: Vec<Vec<Option<(usize, usize)>>> =
            plan.slots.iter().map(|&s| vec![None; s]).collect();
        let mut wslot = vec![0usize; m];
        let starts: Vec<usize> = (0..sels.len()).map(|f| f * (h + gap)).collect();
        let mut rslot: Vec<Vec<usize>> = vec![vec![]; sels.len()];
        let end = starts[sels.len() - 1] + h + plan.dv;
        for time in 0..end {
            // writes of the frame whose input rows are at this row time
            for (f, &t0) in starts.iter().enumerate() {
                if (t0..t0 + h).contains(&time) {
                    let rho = time - t0;
                    if rho == 0 {
                        let q = sels[f];
                        rslot[f] = (0..plan.taps[q].len())
                            .map(|t| (wslot[t % m] + plan.slot0(q, t)) % plan.slots[t % m])
                            .collect();
                    }
                    let g = m - 1 - rho % m;
                    bank[g][wslot[g]] = Some((f, rho));
                    wslot[g] = (wslot[g] + 1) % plan.slots[g];
                }
            }
            // reads of the frame whose output rows are at this row time
            for (f, &t0) in starts.iter().enumerate() {
                if time < t0 + plan.dv || time >= t0 + plan.dv + h {
                    continue;
                }
                let (r, q) = (time - t0 - plan.dv, sels[f]);
                let a = plan.shifts[q];
                for (t, tp) in plan.taps[q].iter().enumerate() {
                    let (u, s) = (r % m, r / m);
                    if r > 0 && u == tp.phase && s >= tp.lo && s <= tp.hi {
                        rslot[f][t] = (rslot[f][t] + 1) % plan.slots[t % m];
                    }
                    let want = sub_src(r, t, m, a, n, plan.interp);
                    let got = bank[t % m][rslot[f][t]];
                    if got != Some((f, want)) {
                        return Err(format!(
                            "frame {f} row {r} tap {t}: read {got:?}, want row {want}"
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    #[test]
    fn back_to_back_frames_keep_the_previous_frames_rows() {
        for interp in [Interp::Nearest, Interp::Linear] {
            for m in 2..=9 {
                for n in [1usize, 2, 3, 5] {
                    let shifts: Vec<i64> = (-2 * m as i64..=2 * m as i64).step_by(3).collect();
                    let shared = VPlan::with_interp(m, n, 4, &shifts, interp).unwrap();
                    let k = shifts.len();
                    let sels: Vec<usize> = (0..k + 1).map(|i| (i * 5) % k).collect();
                    for gap in [0, 1, 2] {
                        replay_frames(&shared, &sels, gap)
                            .unwrap_or_else(|e| panic!("{interp:?} m={m} n={n} gap={gap}: {e}"));
                    }
                    for &a in &shifts {
                        let single = VPlan::with_interp(m, n, 4, &[a], interp).unwrap();
                        assert!(
                            single.dv < m * n,
                            "dv < h keeps two frames in flight at most"
                        );
                        replay_frames(&single, &[0, 0, 0], 0)
                            .unwrap_or_else(|e| panic!("{interp:?} m={m} n={n} a={a}: {e}"));
                    }
                }
            }
        }
    }

    #[test]
    fn paper_default_plan() {
        let h = HPlan::new(6, 190, &[4]).unwrap();
        let v = VPlan::new(6, 120, 1140, &[4]).unwrap();
        assert!(h.dh <= 32 && v.dv <= 29, "dh={} dv={}", h.dh, v.dv);
    }
}
