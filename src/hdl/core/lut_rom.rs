//! The "sorted product" ROM: `L[x]` of SPEC §3 for every 8-bit `x`, filled by the
//! reference's own [`lut_table`] so hardware and software share one table.
//! For the `exact` model the ROM is the identity (the product of `x` and 1).

use crate::reference::lut::lut_table;
use crate::reference::Model;
use rust_hdl::prelude::*;

/// Product width of every datapath word (yosys trims the bits that stay zero).
pub const WORD: usize = 24;

/// The table the ROM holds for `model` (identity for `exact`).
pub fn rom_table(m: usize, model: Model) -> [u32; 256] {
    match model {
        Model::Lut { frac_bits } => lut_table(m, frac_bits),
        _ => {
            let mut t = [0u32; 256];
            for (x, e) in t.iter_mut().enumerate() {
                *e = x as u32;
            }
            t
        }
    }
}

/// A 256-entry combinational ROM of products.
pub fn lut_rom(m: usize, model: Model) -> ROM<Bits<WORD>, 8> {
    let table = rom_table(m, model);
    ROM::new(
        table
            .iter()
            .enumerate()
            .map(|(x, &v)| (Bits::<8>::from(x as u64), Bits::<WORD>::from(v as u64)))
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rom_simulates_the_reference_table() {
        for (m, f) in [(6usize, 4u32), (7, 0), (16, 12), (2, 8)] {
            let mut rom = lut_rom(m, Model::Lut { frac_bits: f });
            rom.connect_all();
            let t = lut_table(m, f);
            for x in 0..256u64 {
                rom.address.next = x.into();
                assert!(simulate(&mut rom, 10));
                assert_eq!(rom.data.val(), Bits::<WORD>::from(t[x as usize] as u64));
            }
        }
    }
}
