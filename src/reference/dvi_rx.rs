//! Software side of the DVI receiver (`hdl::dvi_rx`): which 10-bit symbols a DVI 1.0
//! encoder can emit (the receiver's word-error check), and the capture model the
//! tests use to turn encoder symbols into what the serial front end delivers —
//! 10 bits per pixel clock per lane at an arbitrary bit phase and lane skew.

use super::tmds::{decode, transition_minimise, Decoded, CTRL_TOKENS};

/// True if a DVI 1.0 encoder can emit `sym` (a control token, or a data symbol
/// reachable from some running disparity). Derived from the encoder's three
/// output forms: `{0, q_m[8], q_m[7:0]}` and `{1, q_m[8], !q_m[7:0]}`, where a
/// balanced `q_m[7:0]` (four ones) only takes the form with bit 9 = !q_m[8].
pub fn symbol_valid(sym: u16) -> bool {
    let sym = sym & 0x3ff;
    match decode(sym) {
        Decoded::Control(_) => true,
        Decoded::Data(d) => {
            let qm = transition_minimise(d);
            let q8 = (qm >> 8) & 1;
            let low = qm & 0xff;
            let s9 = (sym >> 9) & 1;
            let body = if s9 == 1 { !sym & 0xff } else { sym & 0xff };
            let balanced = low.count_ones() == 4;
            (sym >> 8) & 1 == q8 && body == low && (!balanced || s9 != q8)
        }
    }
}

/// Whether `sym` is one of the four control tokens.
pub fn is_control(sym: u16) -> bool {
    CTRL_TOKENS.contains(&(sym & 0x3ff))
}

/// The serial front end's output for one lane: the symbols sent LSB first, delayed
/// by `delay_bits` bits (idle bits `fill` before the first symbol), cut into
/// 10-bit words (bit 0 received first). Word `n` completes symbol `k` where
/// `n = k + ⌈delay_bits / 10⌉`.
pub fn capture(symbols: &[u16], delay_bits: usize, fill: bool) -> Vec<u16> {
    let mut bits = vec![fill; delay_bits];
    for &s in symbols {
        bits.extend((0..10).map(|i| (s >> i) & 1 == 1));
    }
    bits.chunks(10)
        .filter(|c| c.len() == 10)
        .map(|c| {
            c.iter()
                .enumerate()
                .fold(0u16, |w, (i, &b)| w | ((b as u16) << i))
        })
        .collect()
}

/// Raw word index (from the first word) in which symbol `k` of a lane delayed by
/// `delay_bits` completes.
pub fn completing_word(k: usize, delay_bits: usize) -> usize {
    k + delay_bits.div_ceil(10)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::tmds::{reachable_disparities, TmdsEncoder};
    use std::collections::BTreeSet;

    #[test]
    fn valid_symbols_are_exactly_the_encoders_outputs() {
        let mut emitted: BTreeSet<u16> = CTRL_TOKENS.iter().copied().collect();
        for &c in &reachable_disparities() {
            for d in 0..=255u8 {
                emitted.insert(TmdsEncoder { cnt: c }.encode(true, 0, d));
            }
        }
        for s in 0..1024u16 {
            assert_eq!(symbol_valid(s), emitted.contains(&s), "symbol {s:010b}");
        }
        // 256 bytes × 2 forms minus the balanced ones, plus 4 tokens.
        assert!(
            emitted.len() > 400 && emitted.len() < 520,
            "{}",
            emitted.len()
        );
    }

    #[test]
    fn repeated_tokens_only_match_at_their_own_phase() {
        // Any pair of control tokens back to back: no window straddling them is a
        // token, so character sync cannot lock at a wrong phase in blanking.
        for &a in &CTRL_TOKENS {
            for &b in &CTRL_TOKENS {
                let pair = a as u32 | (b as u32) << 10;
                for off in 1..10 {
                    assert!(
                        !is_control(((pair >> off) & 0x3ff) as u16),
                        "{a:x} {b:x} {off}"
                    );
                }
            }
        }
    }

    #[test]
    fn capture_places_symbols_at_the_bit_delay() {
        let syms = [0x354u16, 0x0ab, 0x1f0, 0x2cc];
        for d in 0..40 {
            let w = capture(&syms, d, false);
            let mut bits: Vec<bool> = Vec::new();
            for x in &w {
                bits.extend((0..10).map(|i| (x >> i) & 1 == 1));
            }
            for (k, &s) in syms.iter().enumerate() {
                if completing_word(k, d) < w.len() {
                    let got = (0..10).fold(0u16, |a, i| a | (bits[d + 10 * k + i] as u16) << i);
                    assert_eq!(got, s);
                    assert_eq!(completing_word(k, d), (d + 10 * k).div_ceil(10));
                }
            }
        }
    }
}
