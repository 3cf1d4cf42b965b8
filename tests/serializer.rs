//! The TMDS lane: the serialiser model re-assembles the encoder's words; the
//! exported 10:5 gearbox in Icarus.

mod common;

use common::hdmi::*;
use rust_hdl::prelude::*;
#[allow(unused_imports)]
use std::path::{Path, PathBuf};
#[allow(unused_imports)]
use std::process::Command;

use refocus_hdl::hdl::video::serializer::{TmdsLane, CLOCK_LANE_WORD};
use refocus_hdl::hdl::video::tmds::TmdsEncoder;
use refocus_hdl::hdl::xilinx::BufPll;
use refocus_hdl::reference::tmds::{self as swtmds, Decoded};

/// A data lane fed by a TMDS encoder on a pixel counter, a clock lane, and the
/// BUFPLL model making the strobe; clocks come from the testbench at ×1, ×2, ×10.
#[derive(LogicBlock)]
struct LaneHarness {
    pclk: Signal<In, Clock>,
    pclk2x: Signal<In, Clock>,
    ioclk: Signal<In, Clock>,
    count: DFF<Bits<8>>,
    enc: TmdsEncoder,
    bufpll: BufPll,
    lane: TmdsLane,
    clk_lane: TmdsLane,
}

impl Logic for LaneHarness {
    fn update(&mut self) {
        self.count.clock.next = self.pclk.val();
        self.count.d.next = self.count.q.val() + 1;
        self.enc.clock.next = self.pclk.val();
        let c = self.count.q.val();
        self.enc.de.next = !(c.get_bit(7) & c.get_bit(6));
        self.enc.ctrl.next = c.get_bits::<2>(0);
        self.enc.data.next = c;
        self.bufpll.pllin.next = self.ioclk.val();
        self.bufpll.gclk.next = self.pclk2x.val();
        self.bufpll.locked.next = true;
        for lane in [&mut self.lane, &mut self.clk_lane] {
            lane.pclk.next = self.pclk.val();
            lane.pclk2x.next = self.pclk2x.val();
            lane.ioclk.next = self.bufpll.ioclk.val();
            lane.strobe.next = self.bufpll.serdesstrobe.val();
            lane.rst.next = false;
        }
        self.lane.word.next = self.enc.tmds.val();
        self.clk_lane.word.next = (CLOCK_LANE_WORD as u64).into();
    }
    fn connect(&mut self) {
        self.count.clock.connect();
        self.count.d.connect();
        self.enc.clock.connect();
        self.enc.de.connect();
        self.enc.ctrl.connect();
        self.enc.data.connect();
        self.bufpll.pllin.connect();
        self.bufpll.gclk.connect();
        self.bufpll.locked.connect();
        for lane in [&mut self.lane, &mut self.clk_lane] {
            lane.pclk.connect();
            lane.pclk2x.connect();
            lane.ioclk.connect();
            lane.strobe.connect();
            lane.rst.connect();
            lane.word.connect();
        }
    }
}

#[test]
fn serializer_model_reassembles_encoder_words() {
    let mut uut = LaneHarness {
        pclk: Default::default(),
        pclk2x: Default::default(),
        ioclk: Default::default(),
        count: Default::default(),
        enc: TmdsEncoder::default(),
        bufpll: BufPll::new(5),
        lane: TmdsLane::default(),
        clk_lane: TmdsLane::default(),
    };
    uut.connect_all();
    let mut sim = Simulation::new();
    sim.add_clock(1, |x: &mut Box<LaneHarness>| x.ioclk.next = !x.ioclk.val());
    sim.add_clock(5, |x: &mut Box<LaneHarness>| {
        x.pclk2x.next = !x.pclk2x.val()
    });
    sim.add_clock(10, |x: &mut Box<LaneHarness>| x.pclk.next = !x.pclk.val());
    let rec = std::sync::Arc::new(std::sync::Mutex::new((vec![], vec![], vec![])));
    let rec2 = rec.clone();
    let pixels = 700usize;
    sim.add_testbench(move |mut sim: Sim<LaneHarness>| {
        let mut x = sim.init()?;
        let mut prev_pclk = false;
        for _ in 0..pixels * 10 {
            wait_clock_true!(sim, ioclk, x);
            wait_clock_false!(sim, ioclk, x);
            let mut r = rec2.lock().unwrap();
            r.0.push(x.lane.out_p.val());
            r.1.push(x.clk_lane.out_p.val());
            assert_eq!(x.lane.out_n.val(), !x.lane.out_p.val());
            let p = x.pclk.val().clk;
            if p && !prev_pclk {
                r.2.push(x.lane.word.val().index() as u16);
            }
            prev_pclk = p;
        }
        sim.done(x)
    });
    sim.run(Box::new(uut), 20 * pixels as u64 + 100).unwrap();
    let (bits, cbits, words) = rec.lock().unwrap().clone();
    let assemble = |b: &[bool], k: usize, j: usize| -> u16 {
        (0..10).fold(0u16, |w, i| w | ((b[k + 10 * j + i] as u16) << i))
    };
    // find the bit offset and the lag (in words) of the serial stream behind the
    // recorded words at which the stream re-assembles (LSB first)
    let n = 600;
    let mut found = None;
    'search: for k in 0..10 {
        for lag in 0..8 {
            if (0..n).all(|j| assemble(&bits, k, j + lag) == words[j]) {
                found = Some((k, lag));
                break 'search;
            }
        }
    }
    if found.is_none() {
        let show = |b: &[bool]| {
            b[..80]
                .iter()
                .map(|&x| if x { '1' } else { '0' })
                .collect::<String>()
        };
        eprintln!(
            "data  {}\nclock {}\nwords {:?}",
            show(&bits),
            show(&cbits),
            &words[..8]
                .iter()
                .map(|w| format!("{w:010b}"))
                .collect::<Vec<_>>()
        );
    }
    let (k, lag) = found.expect("serial stream does not re-assemble into the encoder words");
    eprintln!("serialiser: bit offset {k}, word lag {lag} pixel clocks");
    let decoded: Vec<Decoded> = (0..n)
        .map(|j| swtmds::decode(assemble(&bits, k, j + lag)))
        .collect();
    assert!(decoded.iter().any(|d| matches!(d, Decoded::Control(_))));
    assert!(
        decoded
            .iter()
            .filter(|d| matches!(d, Decoded::Data(_)))
            .count()
            > n / 2
    );
    // clock lane: 0000011111 per word, at the same word boundaries
    for j in 0..n {
        assert_eq!(
            assemble(&cbits, k, j + lag),
            CLOCK_LANE_WORD,
            "clock lane word {j}"
        );
    }
}

/// The lane's 10:5 gearbox as exported Verilog (Icarus), pixel and 2× clocks with
/// aligned rising edges as from the PLL; OSERDES2/OBUFDS replaced by empty stubs
/// (their behaviour is the model's, tested above). Every word must come out as its
/// low half then its high half, at a fixed lag.
#[test]
fn serializer_gearbox_verilog_icarus() {
    if !have("iverilog") {
        return;
    }
    let dir = work_dir("gearbox_icarus");
    let mut lane = TmdsLane::default();
    lane.connect_all();
    let dut = dir.join("tmds_lane.v");
    std::fs::write(&dut, export(&lane, "tmds_lane", "// TMDS lane")).unwrap();
    let out = dir.join("halves.txt");
    let tb = format!(
        r#"`timescale 1ns/1ps
module OSERDES2(OQ, SHIFTOUT1, SHIFTOUT2, SHIFTOUT3, SHIFTOUT4, TQ, CLK0, CLK1, CLKDIV,
  D1, D2, D3, D4, IOCE, OCE, RST, SHIFTIN1, SHIFTIN2, SHIFTIN3, SHIFTIN4, T1, T2, T3, T4, TCE, TRAIN);
  parameter BYPASS_GCLK_FF = "FALSE"; parameter DATA_RATE_OQ = "DDR"; parameter DATA_RATE_OT = "DDR";
  parameter integer DATA_WIDTH = 2; parameter OUTPUT_MODE = "SINGLE_ENDED"; parameter SERDES_MODE = "NONE";
  parameter integer TRAIN_PATTERN = 0;
  output OQ, SHIFTOUT1, SHIFTOUT2, SHIFTOUT3, SHIFTOUT4, TQ;
  input CLK0, CLK1, CLKDIV, D1, D2, D3, D4, IOCE, OCE, RST, SHIFTIN1, SHIFTIN2, SHIFTIN3, SHIFTIN4, T1, T2, T3, T4, TCE, TRAIN;
  assign OQ = 1'b0; assign SHIFTOUT1 = 1'b0; assign SHIFTOUT2 = 1'b0; assign SHIFTOUT3 = 1'b0;
  assign SHIFTOUT4 = 1'b0; assign TQ = 1'b0;
endmodule
module OBUFDS(O, OB, I);
  parameter CAPACITANCE = "DONT_CARE"; parameter IOSTANDARD = "DEFAULT"; parameter SLEW = "SLOW";
  output O, OB; input I;
  assign O = I; assign OB = ~I;
endmodule
module tb;
  reg pclk = 1'b0, pclk2x = 1'b0, ioclk = 1'b0, strobe = 1'b0, rst = 1'b1;
  reg [9:0] word = 10'd0;
  wire out_p, out_n;
  wire [4:0] half;
  tmds_lane dut(.pclk(pclk), .pclk2x(pclk2x), .ioclk(ioclk), .strobe(strobe), .rst(rst),
                .word(word), .out_p(out_p), .out_n(out_n), .half(half));
  integer i, f;
  initial begin
    f = $fopen("{out}", "w");
    for (i = 0; i < 4000; i = i + 1) begin
      // one 2x period = 10 ns; pclk rises with every other pclk2x rising edge
      #5 pclk2x = 1'b1; if (i % 2 == 0) pclk = 1'b1;
      #1 $fwrite(f, "%0d %0d\n", i, half);
      if (i % 2 == 0) word = (word * 7 + 13) % 1024;
      if (i == 8) rst = 1'b0;
      #4 pclk2x = 1'b0; if (i % 2 == 1) pclk = 1'b0;
    end
    $fclose(f);
    $display("PASS gearbox dump");
    $finish;
  end
endmodule
"#,
        out = out.display()
    );
    let tbp = dir.join("tb_gearbox.v");
    std::fs::write(&tbp, tb).unwrap();
    run_iverilog(&dir, &[&tbp, &dut], "tb", "PASS gearbox dump");
    let halves: Vec<u16> = std::fs::read_to_string(&out)
        .unwrap()
        .lines()
        .map(|l| l.split(' ').nth(1).unwrap().parse().unwrap())
        .collect();
    // the word sequence the testbench applied (changed after every pclk rising edge)
    let mut words = vec![];
    let mut w = 0u32;
    for _ in 0..2000 {
        w = (w * 7 + 13) % 1024;
        words.push(w as u16);
    }
    let found = (0..2).find_map(|phase| {
        (0..8)
            .find(|&lag| {
                (20..1900).all(|j| {
                    let k = 2 * (j + lag) + phase;
                    (halves[k] | (halves[k + 1] << 5)) == words[j]
                })
            })
            .map(|lag| (phase, lag))
    });
    let (phase, lag) = found.expect("gearbox halves do not re-assemble into the words");
    eprintln!("gearbox (Icarus): phase {phase}, lag {lag} pixel clocks");
}
