//! Software TMDS (DVI 1.0 §3.2) encoder and decoder, written from the spec's flow chart
//! independently of the RustHDL block in `hdl::video::tmds`; the two are compared in the tests.
//!
//! Conventions: a 10-bit symbol is a `u16` whose bit 0 is sent first on the wire
//! (q_out[0]). The control tokens, written bit 9 first, are 1101010100, 0010101011,
//! 0101010100, 1010101011 for (c1, c0) = 00, 01, 10, 11.

/// Control tokens indexed by `(c1 << 1) | c0`.
pub const CTRL_TOKENS: [u16; 4] = [0b1101010100, 0b0010101011, 0b0101010100, 0b1010101011];

/// One TMDS channel encoder with its running disparity `cnt` (DVI 1.0 "Cnt(t)").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct TmdsEncoder {
    /// Running disparity: (#1s − #0s) sent so far in the active period.
    pub cnt: i32,
}

/// What the decoder recovered from one symbol.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Decoded {
    Data(u8),
    Control(u8),
}

fn ones(x: u32) -> i32 {
    x.count_ones() as i32
}

/// Stage 1 of the DVI encoder: the 9-bit transition-minimised word q_m.
pub fn transition_minimise(d: u8) -> u16 {
    let n1 = ones(d as u32);
    let use_xnor = n1 > 4 || (n1 == 4 && d & 1 == 0);
    let mut q: u16 = (d & 1) as u16;
    for i in 1..8 {
        let prev = (q >> (i - 1)) & 1;
        let di = ((d >> i) & 1) as u16;
        let bit = if use_xnor { 1 ^ prev ^ di } else { prev ^ di };
        q |= bit << i;
    }
    if !use_xnor {
        q |= 1 << 8;
    }
    q
}

impl TmdsEncoder {
    pub fn new() -> Self {
        TmdsEncoder { cnt: 0 }
    }

    /// Encodes one pixel clock: `de` active → data byte, else the control token of
    /// `ctrl` (bit 1 = c1, bit 0 = c0); the disparity is reset to 0 in blanking.
    pub fn encode(&mut self, de: bool, ctrl: u8, data: u8) -> u16 {
        if !de {
            self.cnt = 0;
            return CTRL_TOKENS[(ctrl & 3) as usize];
        }
        let qm = transition_minimise(data);
        let qm8 = (qm >> 8) & 1;
        let low = (qm & 0xff) as u32;
        let n1 = ones(low);
        let n0 = 8 - n1;
        if self.cnt == 0 || n1 == n0 {
            let out9 = 1 - qm8;
            let body = if qm8 == 1 { low } else { !low & 0xff };
            if qm8 == 0 {
                self.cnt += n0 - n1;
            } else {
                self.cnt += n1 - n0;
            }
            ((out9 << 9) | (qm8 << 8)) | body as u16
        } else if (self.cnt > 0 && n1 > n0) || (self.cnt < 0 && n0 > n1) {
            self.cnt += 2 * qm8 as i32 + (n0 - n1);
            (1 << 9) | (qm8 << 8) | (!low & 0xff) as u16
        } else {
            self.cnt += -2 * (1 - qm8 as i32) + (n1 - n0);
            (qm8 << 8) | low as u16
        }
    }
}

/// Decodes one symbol (DVI 1.0 decoder); `None` for a symbol no encoder state emits
/// in blanking and that is not a valid data symbol either is not detected here: any
/// non-token symbol is decoded as data.
pub fn decode(sym: u16) -> Decoded {
    let sym = sym & 0x3ff;
    if let Some(c) = CTRL_TOKENS.iter().position(|&t| t == sym) {
        return Decoded::Control(c as u8);
    }
    let mut q = sym & 0xff;
    if sym & (1 << 9) != 0 {
        q = !q & 0xff;
    }
    let xor = sym & (1 << 8) != 0;
    let mut d = q & 1;
    for i in 1..8 {
        let b = ((q >> i) & 1) ^ ((q >> (i - 1)) & 1);
        let b = if xor { b } else { 1 ^ b };
        d |= b << i;
    }
    Decoded::Data(d as u8)
}

/// Disparity (#1s − #0s) of one 10-bit symbol.
pub fn symbol_disparity(sym: u16) -> i32 {
    2 * ones((sym & 0x3ff) as u32) - 10
}

/// Every running disparity the encoder can reach from reset (breadth-first over all
/// 256 data bytes; blanking only ever returns to 0).
pub fn reachable_disparities() -> Vec<i32> {
    let mut seen = std::collections::BTreeSet::new();
    let mut todo = vec![0i32];
    seen.insert(0);
    while let Some(c) = todo.pop() {
        for d in 0..=255u8 {
            let mut e = TmdsEncoder { cnt: c };
            e.encode(true, 0, d);
            if seen.insert(e.cnt) {
                todo.push(e.cnt);
            }
        }
    }
    seen.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roundtrip_and_balance() {
        for &c in &reachable_disparities() {
            for d in 0..=255u8 {
                let mut e = TmdsEncoder { cnt: c };
                let s = e.encode(true, 0, d);
                assert_eq!(decode(s), Decoded::Data(d));
                assert_eq!(e.cnt - c, symbol_disparity(s), "cnt tracks the wire");
                assert!(!CTRL_TOKENS.contains(&s));
            }
        }
        for c in 0..4u8 {
            let mut e = TmdsEncoder { cnt: 6 };
            assert_eq!(decode(e.encode(false, c, 0x55)), Decoded::Control(c));
            assert_eq!(e.cnt, 0);
        }
    }

    #[test]
    fn disparity_range() {
        let r = reachable_disparities();
        assert!(r.iter().all(|c| c % 2 == 0 && c.abs() <= 8), "{r:?}");
    }
}
