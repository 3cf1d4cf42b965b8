use refocus_hdl::hdl::core::{CoreConfig, RefocusCore};
use refocus_hdl::reference::Model;
use rust_hdl::prelude::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let cfg = if args.len() > 1 {
        CoreConfig::paper()
    } else {
        CoreConfig {
            m: 3,
            lenses: (4, 3),
            channels: 3,
            shifts: vec![1, 2],
            model: Model::Lut { frac_bits: 4 },
        }
    };
    let mut core = RefocusCore::<24>::new(&cfg).unwrap();
    core.connect_all();
    print!(
        "{}",
        refocus_hdl::gen::verilog::export_verilog(&core, "refocus_core", &["x".into()]).unwrap()
    );
}
