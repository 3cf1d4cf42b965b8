//! DDC from the pins (issue 21): the exported HDMI-input Atlys top, as `generate
//! --input hdmi` writes it, in Verilator with our primitive models
//! (`testbench/primitives/`), read by a bit-level I²C master written here in the
//! Verilog testbench — not the project's I²C slave code. Both bus lines are open
//! drain with the board's pull-ups (`pullup` on the nets; the master and the top's
//! IOBUF only pull low). The master writes the address pointer (0), sends a
//! repeated START and reads all 128 bytes at 0x50 (ACK each, NACK the last, STOP);
//! addresses 0x51 (must not be ACKed); then pointer 126, repeated START, four bytes
//! (the pointer wraps past 127). The bytes must equal the checked-in
//! `hdl_out/edid.hex`; the slave must never pull SDA outside a transfer. No video
//! on J3: a PC reads EDID before it sends any.

use refocus_hdl::sim::tools::{self, require, scratch};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Quarter SCL period (ps): SCL = 833 kHz, 89 local clocks (74.25 MHz) a bit —
/// the slave is specified for a clock ≥ 64× SCL (`hdl/video/i2c_slave.rs`); a real DDC
/// master runs at 100 kHz, 8× slower.
const Q_PS: u64 = 300_000;

const PRIMS: &[&str] = &[
    "DCM_CLKGEN",
    "PLL_BASE",
    "BUFG",
    "BUFGMUX",
    "BUFPLL",
    "OSERDES2",
    "OBUFDS",
    "IBUFDS",
    "BUFIO2",
    "IODELAY2",
    "ISERDES2",
    "IOBUF",
];

fn testbench() -> String {
    format!(
        r#"`timescale 1ps / 1fs
`default_nettype none
module tb;
  reg clk100 = 1'b0, reset_n = 1'b0;
  reg scl_lo = 1'b0, sda_lo = 1'b0;  // the master pulls a line low or lets go
  wire scl, sda;
  pullup(scl);
  pullup(sda);
  assign scl = scl_lo ? 1'b0 : 1'bz;
  assign sda = sda_lo ? 1'b0 : 1'bz;
  wire led_locked, led_sync_error, led_input;
  wire [3:0] led_shift;
  wire ck_p, ck_n, d0p, d0n, d1p, d1n, d2p, d2n;
  refocus_atlys dut(.clk100(clk100), .reset_n(reset_n), .sw(4'd0), .led_locked(led_locked),
    .led_sync_error(led_sync_error), .led_shift(led_shift), .led_input(led_input),
    .hdmi_clk_p(ck_p), .hdmi_clk_n(ck_n), .hdmi_d0_p(d0p), .hdmi_d0_n(d0n),
    .hdmi_d1_p(d1p), .hdmi_d1_n(d1n), .hdmi_d2_p(d2p), .hdmi_d2_n(d2n),
    .hdmi_in_clk_p(1'b0), .hdmi_in_clk_n(1'b1), .hdmi_in_d0_p(1'b0), .hdmi_in_d0_n(1'b1),
    .hdmi_in_d1_p(1'b0), .hdmi_in_d1_n(1'b1), .hdmi_in_d2_p(1'b0), .hdmi_in_d2_n(1'b1),
    .hdmi_in_scl(scl), .hdmi_in_sda(sda));
  always #5000 clk100 = ~clk100;
  localparam integer Q = {q};
  integer f, k, idle_drive = 0;
  reg busy = 1'b0, b;
  reg [7:0] v;
  // the slave pulling SDA while no transfer is on (between STOP and START)
  always @(negedge sda) if (!busy && !sda_lo) idle_drive = idle_drive + 1;
  // START, or a repeated START after a bit (which ends with SCL low)
  task start; begin
    sda_lo = 1'b0; #Q scl_lo = 1'b0; #Q busy = 1'b1;
    sda_lo = 1'b1; #(2*Q) scl_lo = 1'b1; #Q;
  end endtask
  task stop; begin
    sda_lo = 1'b1; #Q scl_lo = 1'b0; #Q sda_lo = 1'b0; #Q busy = 1'b0; #(3*Q);
  end endtask
  // one bit: SDA set while SCL is low, sampled in the middle of SCL high
  task bitx(input x); begin
    sda_lo = ~x; #Q scl_lo = 1'b0; #Q b = sda; #Q scl_lo = 1'b1; #Q;
  end endtask
  task wbyte(input [7:0] x); integer i; begin
    for (i = 7; i >= 0; i = i - 1) bitx(x[i]);
    bitx(1'b1);
    $fwrite(f, "ack %h %0d\n", x, !b);
  end endtask
  task rbyte(input last); integer i; begin
    for (i = 7; i >= 0; i = i - 1) begin bitx(1'b1); v[i] = b; end
    bitx(last);
    $fwrite(f, "byte %h\n", v);
  end endtask
  initial begin
    f = $fopen("ddc.txt", "w");
    #100000 reset_n = 1'b1;
    // the board's clocks lock; whole microseconds (Verilator keeps a delay in a
    // 32-bit count of the 1 fs precision)
    repeat (20) #1000000 k = 0;
    start; wbyte(8'ha0); wbyte(8'h00);
    start; wbyte(8'ha1);
    for (k = 0; k < 128; k = k + 1) rbyte(k == 127);
    stop;
    start; wbyte(8'ha2); stop;
    start; wbyte(8'ha0); wbyte(8'h7e); start; wbyte(8'ha1);
    for (k = 0; k < 4; k = k + 1) rbyte(k == 3);
    stop;
    $fclose(f);
    $display("PASS ddc idle_drive %0d led_locked %b", idle_drive, led_locked);
    $finish;
  end
endmodule
`default_nettype wire
"#,
        q = Q_PS
    )
}

fn hex_bytes(path: &Path) -> Vec<u8> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with("//"))
        .map(|l| u8::from_str_radix(l.trim(), 16).unwrap())
        .collect()
}

#[test]
fn ddc_master_reads_edid_from_the_exported_top_pins_verilator() {
    if !require("verilator").unwrap() {
        return;
    }
    let t0 = std::time::Instant::now();
    let dir = scratch(PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("ddc_pins")).unwrap();
    let gen = dir.join("gen");
    let o = Command::new(env!("CARGO_BIN_EXE_refocus-hdl"))
        .args(["generate", "--input", "hdmi", "--no-synth", "--out"])
        .arg(&gen)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let want = hex_bytes(&root().join("hdl_out/edid.hex"));
    assert_eq!(want.len(), 128);
    assert_eq!(
        hex_bytes(&gen.join("hdl_out/edid.hex")),
        want,
        "generate's edid.hex"
    );
    std::fs::write(dir.join("tb.v"), testbench()).unwrap();
    let prims = root().join("testbench/primitives");
    let mut c = tools::verilator_command("tb", tools::CxxEffort::Long);
    c.args(["--default-language", "1364-2005", "tb.v"])
        .arg(gen.join("hdl_out/refocus_atlys.v"))
        .args(PRIMS.iter().map(|p| prims.join(format!("{p}.v"))));
    tools::run(&mut c, &dir).unwrap();
    let t1 = std::time::Instant::now();
    let log = tools::run(&mut Command::new(dir.join("obj/Vtb")), &dir).unwrap();
    eprintln!(
        "ddc_pins: verilator build {:.1}s, run {:.1}s",
        (t1 - t0).as_secs_f64(),
        t1.elapsed().as_secs_f64()
    );
    assert!(log.contains("PASS ddc idle_drive 0 "), "{log}");
    let text = std::fs::read_to_string(dir.join("ddc.txt")).unwrap();
    let acks: Vec<(String, bool)> = text
        .lines()
        .filter_map(|l| l.strip_prefix("ack "))
        .map(|l| {
            let (a, k) = l.split_once(' ').unwrap();
            (a.to_string(), k == "1")
        })
        .collect();
    let want_acks = [
        ("a0", true),
        ("00", true),
        ("a1", true),
        ("a2", false),
        ("a0", true),
        ("7e", true),
        ("a1", true),
    ];
    let got: Vec<(&str, bool)> = acks.iter().map(|(a, k)| (a.as_str(), *k)).collect();
    assert_eq!(got, want_acks, "ACK/NACK per address and pointer byte");
    let bytes: Vec<u8> = text
        .lines()
        .filter_map(|l| l.strip_prefix("byte "))
        .map(|b| u8::from_str_radix(b, 16).expect("a byte (not x/z)"))
        .collect();
    assert_eq!(bytes.len(), 132);
    for (i, (g, w)) in bytes[..128].iter().zip(&want).enumerate() {
        assert_eq!(g, w, "EDID byte {i} read from the pins");
    }
    assert_eq!(
        &bytes[128..],
        &[want[126], want[127], want[0], want[1]],
        "wrap past 127"
    );
}
