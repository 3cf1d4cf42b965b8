//! The hardware, as RustHDL modules. One block a file; each block's software twin
//! (where it has one) is in `reference/` under the same name.
pub mod atlys;
pub mod clocking;
pub mod serializer;
pub mod test_source;
pub mod tmds;
pub mod video_timing;
pub mod xilinx;
