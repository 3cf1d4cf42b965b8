//! Developer aid: `cargo run --release --example synth_one FILE.v TOP` — Yosys
//! resources and the deepest LUT path's end cell.
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let v = std::fs::read_to_string(&a[1]).unwrap();
    let dir = std::env::temp_dir().join("refocus-synth-one");
    let r = refocus_hdl::sim::yosys::synth_xc6s(&v, &a[2], &dir, &[]).unwrap();
    println!("{}", r.summary(&refocus_hdl::sim::yosys::XC6SLX45));
    println!(
        "deepest ({} LUTs, {} CARRY4): {:?}",
        r.lut_levels, r.carry_on_path, r.deepest_path
    );
}
