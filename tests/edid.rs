//! EDID (SPEC §10): the 128 bytes parsed by an independent parser written here from
//! the VESA E-EDID 1.3 layout; the checked-in `hdl_out/edid.hex` read back by
//! Icarus' `$readmemh`; and a bit-level I²C master model reading the bytes back
//! through the DDC slave (`EdidRom` = ROM + `I2cSlave` at 0x50) in rust-hdl and as
//! exported Verilog in Icarus: pointer write + repeated start + 128-byte read, a
//! read past 127 (wrap), a current-address read, a wrong device address (no ACK),
//! and spikes on SCL and SDA shorter than the glitch filter.

use refocus_hdl::hdl::video::edid_rom::EdidRom;
use refocus_hdl::reference::edid::{edid_bytes, EdidMode};
use refocus_hdl::sim::tools::{require, run, scratch};
use rust_hdl::prelude::*;
use std::path::PathBuf;
use std::process::Command;

// ------------------------------------------------------------ independent parser

struct Dtd {
    pixel_khz: u32,
    ha: u32,
    hb: u32,
    va: u32,
    vb: u32,
    hso: u32,
    hsw: u32,
    vso: u32,
    vsw: u32,
    digital_separate: bool,
    vpos: bool,
    hpos: bool,
    interlaced: bool,
}

fn parse_dtd(d: &[u8]) -> Option<Dtd> {
    let clk = u16::from_le_bytes([d[0], d[1]]) as u32;
    if clk == 0 {
        return None; // a display descriptor
    }
    let hi = |b: u8, shift: u32| ((b as u32) >> shift) & 0xf;
    Some(Dtd {
        pixel_khz: clk * 10,
        ha: d[2] as u32 | hi(d[4], 4) << 8,
        hb: d[3] as u32 | hi(d[4], 0) << 8,
        va: d[5] as u32 | hi(d[7], 4) << 8,
        vb: d[6] as u32 | hi(d[7], 0) << 8,
        hso: d[8] as u32 | ((d[11] as u32 >> 6) & 3) << 8,
        hsw: d[9] as u32 | ((d[11] as u32 >> 4) & 3) << 8,
        vso: (d[10] as u32 >> 4) | ((d[11] as u32 >> 2) & 3) << 4,
        vsw: (d[10] as u32 & 15) | (d[11] as u32 & 3) << 4,
        interlaced: d[17] & 0x80 != 0,
        digital_separate: d[17] & 0x18 == 0x18,
        vpos: d[17] & 4 != 0,
        hpos: d[17] & 2 != 0,
    })
}

fn check_edid(e: &[u8]) -> Vec<Dtd> {
    assert_eq!(e.len(), 128);
    assert_eq!(&e[0..8], &[0, 255, 255, 255, 255, 255, 255, 0], "header");
    assert_eq!((e[18], e[19]), (1, 3), "version 1.3");
    assert_eq!(
        e.iter().map(|&b| b as u32).sum::<u32>() % 256,
        0,
        "checksum"
    );
    let id = u16::from_be_bytes([e[8], e[9]]);
    assert_eq!(id >> 15, 0, "manufacturer id bit 15 is 0");
    let letters: String = [10, 5, 0]
        .iter()
        .map(|s| (b'A' - 1 + ((id >> s) & 31) as u8) as char)
        .collect();
    assert!(letters.chars().all(|c| c.is_ascii_uppercase()), "{letters}");
    assert!(e[20] & 0x80 != 0, "digital input");
    assert!(e[24] & 0x02 != 0, "1.3: preferred timing bit set");
    assert_eq!(e[126], 0, "no extension blocks");
    let mut dtds = vec![];
    let mut tags = vec![];
    for i in 0..4 {
        let d = &e[54 + 18 * i..72 + 18 * i];
        match parse_dtd(d) {
            Some(t) => {
                assert!(tags.is_empty(), "detailed timings come first");
                dtds.push(t)
            }
            None => tags.push(d[3]),
        }
    }
    assert!(tags.contains(&0xfc), "a monitor name");
    assert!(tags.contains(&0xfd), "range limits");
    dtds
}

fn assert_720p60(t: &Dtd) {
    // SPEC §10: 74.25 MHz; 1280/370, 720/30, sync offsets 110/40 and 5/5, positive
    assert_eq!(t.pixel_khz, 74_250);
    assert_eq!((t.ha, t.hb, t.va, t.vb), (1280, 370, 720, 30));
    assert_eq!((t.hso, t.hsw, t.vso, t.vsw), (110, 40, 5, 5));
    assert!(t.digital_separate && t.hpos && t.vpos && !t.interlaced);
}

#[test]
fn edid_parses_720p60_first_and_1080p30_second() {
    let one = edid_bytes(&[EdidMode::P720_60]).unwrap();
    let d = check_edid(&one);
    assert_eq!(d.len(), 1);
    assert_720p60(&d[0]);
    let two = edid_bytes(&[EdidMode::P720_60, EdidMode::P1080_30]).unwrap();
    let d = check_edid(&two);
    assert_eq!(d.len(), 2);
    assert_720p60(&d[0]);
    let t = &d[1];
    // CEA-861 VIC 34: 2200 x 1125 at 74.25 MHz = 30 Hz
    assert_eq!(t.pixel_khz, 74_250);
    assert_eq!((t.ha, t.hb, t.va, t.vb), (1920, 280, 1080, 45));
    assert_eq!((t.hso, t.hsw, t.vso, t.vsw), (88, 44, 4, 5));
    assert!(t.digital_separate && t.hpos && t.vpos);
    // range limits cover 30..60 Hz, 33.75..45 kHz, 80 MHz
    let r = (0..4)
        .map(|i| &two[54 + 18 * i..72 + 18 * i])
        .find(|d| d[0] == 0 && d[3] == 0xfd)
        .unwrap();
    assert!(r[5] <= 30 && r[6] >= 60 && r[7] <= 33 && r[8] >= 45 && r[9] as u32 * 10 >= 75);
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn checked_in_edid_hex_reads_back_in_icarus() {
    let want = edid_bytes(&refocus_hdl::reference::edid::edid_modes()).unwrap();
    let hex = std::fs::read_to_string(root().join("hdl_out/edid.hex")).unwrap();
    let lines: Vec<&str> = hex.lines().filter(|l| !l.starts_with("//")).collect();
    assert_eq!(lines.len(), 128);
    for (l, b) in lines.iter().zip(&want) {
        assert_eq!(l.len(), 2);
        assert_eq!(u8::from_str_radix(l, 16).unwrap(), *b);
    }
    if !require("iverilog").unwrap() {
        return;
    }
    let dir = scratch(PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("edid_hex")).unwrap();
    let tb = format!(
        "module tb; reg [7:0] m [0:127]; integer i;\n initial begin\n  $readmemh(\"{}\", m);\n  for (i = 0; i < 128; i = i + 1) $display(\"%h\", m[i]);\n end\nendmodule\n",
        root().join("hdl_out/edid.hex").display()
    );
    std::fs::write(dir.join("tb.v"), tb).unwrap();
    run(Command::new("iverilog").args(["-o", "a.out", "tb.v"]), &dir).unwrap();
    let out = run(Command::new("vvp").args(["-n", "a.out"]), &dir).unwrap();
    assert!(!out.to_lowercase().contains("warning"), "{out}");
    let got: Vec<u8> = out
        .lines()
        .filter_map(|l| u8::from_str_radix(l.trim(), 16).ok())
        .collect();
    assert_eq!(got, want.to_vec());
}

// ------------------------------------------------------------ I²C master model

/// Clocks per quarter SCL period (SCL = clock / 64: 1.6 MHz at 100 MHz in the
/// model, 100 kHz with a real DDC master gives far more margin).
const Q: usize = 16;

#[derive(Clone, Copy)]
struct Pin {
    reset: bool,
    scl: bool,
    sda: bool,
}

/// What the master expects back.
enum Check {
    /// slave ACK (bus low) expected (true) or not (false) at this cycle
    Ack(usize, bool),
    /// a byte read: sample cycles MSB first, expected value
    Byte([usize; 8], u8),
}

#[derive(Default)]
struct Master {
    pins: Vec<Pin>,
    checks: Vec<Check>,
    sda: bool,
    busy: bool,
}

impl Master {
    fn new() -> Self {
        let mut m = Master {
            sda: true,
            ..Default::default()
        };
        for _ in 0..4 {
            m.pins.push(Pin {
                reset: true,
                scl: true,
                sda: true,
            });
        }
        m.hold(true, true, 4 * Q);
        m
    }
    fn hold(&mut self, scl: bool, sda: bool, n: usize) {
        self.sda = sda;
        for _ in 0..n {
            self.pins.push(Pin {
                reset: false,
                scl,
                sda,
            });
        }
    }
    /// START from idle, or a repeated START after a bit (SCL low).
    fn start(&mut self) {
        if self.busy {
            // repeated START: SCL low first (a bit ends with SCL high)
            self.hold(false, true, Q);
        }
        self.busy = true;
        self.hold(true, true, 2 * Q);
        self.hold(true, false, 2 * Q);
        self.hold(false, false, Q);
    }
    fn stop(&mut self) {
        self.busy = false;
        let s = self.sda;
        self.hold(false, s, Q);
        self.hold(false, false, Q);
        self.hold(true, false, 2 * Q);
        self.hold(true, true, 4 * Q);
    }
    /// One bit; returns the cycle in the middle of SCL high.
    fn bit(&mut self, b: bool) -> usize {
        let s = self.sda;
        self.hold(false, s, Q);
        self.hold(false, b, Q);
        let mid = self.pins.len() + Q;
        self.hold(true, b, 2 * Q);
        mid
    }
    fn write(&mut self, byte: u8, ack: bool) {
        for i in (0..8).rev() {
            self.bit(byte >> i & 1 == 1);
        }
        let c = self.bit(true);
        self.checks.push(Check::Ack(c, ack));
    }
    fn read(&mut self, want: u8, last: bool) {
        let mut at = [0; 8];
        for a in at.iter_mut() {
            *a = self.bit(true);
        }
        self.checks.push(Check::Byte(at, want));
        self.bit(last); // master ACK (low) or NACK on the last byte
    }
    /// Spikes shorter than the filter on the pin at the last cycles pushed.
    fn spike(&mut self, on_scl: bool, at_from_end: usize, len: usize) {
        let n = self.pins.len();
        for p in &mut self.pins[n - at_from_end..n - at_from_end + len] {
            if on_scl {
                p.scl = !p.scl;
            } else {
                p.sda = !p.sda;
            }
        }
    }
}

fn ddc_script(e: &[u8; 128]) -> Master {
    let mut m = Master::new();
    // 1. pointer 0, repeated start, all 128 bytes
    m.start();
    m.write(0xa0, true);
    m.write(0x00, true);
    m.start();
    m.write(0xa1, true);
    for (i, &b) in e.iter().enumerate() {
        m.read(b, i == 127);
    }
    m.stop();
    // 2. a read past 127: pointer 126, four bytes wrap to 0, 1; with a 3-clock
    //    spike on SCL (low phase) and on SDA (high phase of a 1 bit)
    m.start();
    m.write(0xa0, true);
    m.hold(false, false, Q); // SCL low: spike it
    m.spike(true, Q - 2, 3);
    m.write(0x7e, true);
    m.start();
    m.write(0xa1, true);
    for (i, k) in [126usize, 127, 0, 1].iter().enumerate() {
        m.read(e[*k], i == 3);
    }
    m.stop();
    // 3. current-address read continues at 2, 3; SDA spike in a 1 bit's SCL high
    m.start();
    for i in (0..8).rev() {
        m.bit(0xa1u8 >> i & 1 == 1);
        if i == 7 {
            m.spike(false, Q, 3);
        }
    }
    let c = m.bit(true);
    m.checks.push(Check::Ack(c, true));
    m.read(e[2], false);
    m.read(e[3], true);
    m.stop();
    // 4. another device address (0x51): no ACK
    m.start();
    m.write(0xa2, false);
    m.stop();
    m
}

fn verify(m: &Master, oe: &[bool], who: &str) {
    assert_eq!(oe.len(), m.pins.len());
    let bus = |c: usize| m.pins[c].sda && !oe[c];
    let mut bytes = 0;
    for ch in &m.checks {
        match ch {
            Check::Ack(c, want) => assert_eq!(!bus(*c), *want, "{who}: ACK at cycle {c}"),
            Check::Byte(at, want) => {
                let got = at.iter().fold(0u8, |a, &c| a << 1 | bus(c) as u8);
                assert_eq!(
                    got, *want,
                    "{who}: byte {bytes} (sampled from cycle {})",
                    at[0]
                );
                bytes += 1;
            }
        }
    }
    assert_eq!(bytes, 128 + 4 + 2);
    // The slave only ever drives while SCL is low or for an ACK/data bit: never
    // during the master's START/STOP (no drive while idle).
    let idle_drive = (0..4 * Q).any(|c| oe[c]);
    assert!(!idle_drive, "{who}: drives SDA at idle");
}

fn rusthdl_oe(m: &Master, e: &[u8; 128]) -> Vec<bool> {
    let mut uut = EdidRom::new(e);
    uut.connect_all();
    let mut oe = Vec::with_capacity(m.pins.len());
    for p in &m.pins {
        uut.reset.next = p.reset;
        uut.scl.next = p.scl;
        uut.sda.next = p.sda && !uut.sda_oe.val();
        uut.clock.next = Clock::from(false);
        assert!(simulate(&mut uut, 100));
        uut.clock.next = Clock::from(true);
        assert!(simulate(&mut uut, 100));
        oe.push(uut.sda_oe.val());
    }
    oe
}

#[test]
fn ddc_reads_edid_through_i2c_slave_rusthdl() {
    let e = edid_bytes(&[EdidMode::P720_60]).unwrap();
    let m = ddc_script(&e);
    let t0 = std::time::Instant::now();
    let oe = rusthdl_oe(&m, &e);
    eprintln!(
        "rust-hdl EdidRom: {} cycles in {:.1}s",
        m.pins.len(),
        t0.elapsed().as_secs_f64()
    );
    verify(&m, &oe, "rust-hdl");
}

#[test]
fn ddc_reads_edid_through_i2c_slave_icarus() {
    if !require("iverilog").unwrap() {
        return;
    }
    let e = edid_bytes(&[EdidMode::P720_60]).unwrap();
    let m = ddc_script(&e);
    let mut uut = EdidRom::new(&e);
    uut.connect_all();
    let v = refocus_hdl::gen::verilog::export_verilog(
        &uut,
        "edid_ddc",
        &["EDID DDC slave (test export)".into()],
    )
    .unwrap();
    let dir = scratch(PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("edid_icarus")).unwrap();
    std::fs::write(dir.join("dut.v"), v).unwrap();
    let stim: String = m
        .pins
        .iter()
        .map(|p| {
            format!(
                "{}\n",
                (p.reset as u8) << 2 | (p.scl as u8) << 1 | p.sda as u8
            )
        })
        .collect();
    std::fs::write(dir.join("stim.hex"), stim).unwrap();
    let n = m.pins.len();
    let tb = format!(
        r#"`timescale 1ns/1ps
module tb;
  reg clock = 1'b0, reset = 1'b1, scl = 1'b1, sda_m = 1'b1;
  wire sda_oe;
  wire sda = sda_m & ~sda_oe;
  reg [2:0] stim [0:{last}];
  integer i, f;
  edid_ddc dut(.clock(clock), .reset(reset), .scl(scl), .sda(sda), .sda_oe(sda_oe));
  initial begin
    $readmemh("stim.hex", stim);
    f = $fopen("out.txt", "w");
    for (i = 0; i < {n}; i = i + 1) begin
      reset = stim[i][2]; scl = stim[i][1]; sda_m = stim[i][0];
      #5 clock = 1'b1;
      #1 $fwrite(f, "%b\n", sda_oe);
      #4 clock = 1'b0;
    end
    $fclose(f);
    $display("DONE");
    $finish;
  end
endmodule
"#,
        last = n - 1
    );
    std::fs::write(dir.join("tb.v"), tb).unwrap();
    run(
        Command::new("iverilog").args(["-g2005", "-s", "tb", "-o", "sim.vvp", "tb.v", "dut.v"]),
        &dir,
    )
    .unwrap();
    let log = run(Command::new("vvp").args(["-n", "sim.vvp"]), &dir).unwrap();
    assert!(log.contains("DONE"), "{log}");
    let text = std::fs::read_to_string(dir.join("out.txt")).unwrap();
    let oe: Vec<bool> = text
        .lines()
        .map(|l| match l.trim() {
            "1" => true,
            "0" => false,
            x => panic!("icarus: sda_oe = {x}"),
        })
        .collect();
    verify(&m, &oe, "icarus");
    // and cycle for cycle the same as rust-hdl
    assert!(oe == rusthdl_oe(&m, &e), "icarus differs from rust-hdl");
}
