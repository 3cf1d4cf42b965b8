//! Developer aid: export the paper core and synthesise it with Yosys.
use refocus_hdl::gen::core::core_verilog;
use refocus_hdl::hdl::core::CoreConfig;
use refocus_hdl::sim::yosys::{synth_xc6s, XC6SLX45};
fn main() {
    let mut cfg = CoreConfig::paper();
    if let Some(s) = std::env::args().nth(1) {
        cfg.shifts = s.split(',').map(|x| x.parse().unwrap()).collect();
    }
    let (v, t) = core_verilog(&cfg).unwrap();
    println!("{t:?}");
    let r = synth_xc6s(&v, "refocus_core", std::path::Path::new("/tmp/ys2"), &[]).unwrap();
    println!("{}", r.summary(&XC6SLX45));
    println!("{r:?}");
}
