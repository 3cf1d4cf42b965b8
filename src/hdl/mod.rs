//! The hardware, as RustHDL modules. One block a file; each block's software twin
//! (where it has one) is in `reference/` under the same name.

pub mod channel;
pub mod core;
pub mod divider;
pub mod hfir;
pub mod lut_rom;
pub mod plan;
pub mod row_ram;
pub mod vfir;
