//! The hardware, as RustHDL modules. One block a file; each block's software twin
//! (where it has one) is in `reference/` under the same name.
pub mod serializer;
pub mod tmds;
pub mod video_timing;
pub mod xilinx;
