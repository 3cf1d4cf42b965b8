//! The Digilent Atlys (XC6SLX45-3CSG324) and its top level `refocus_atlys`
//! (SPEC §5–6): clocking from the 100 MHz oscillator, the pixel domain
//! ([`VideoPipe`]: test source → refocusing core → DVI transmitter), the serial
//! half ([`DviPhy`]) on HDMI out J2, PLL lock on LED 0, `sync_error` on LED 1,
//! slide switches 0–3 choosing the shift at run time, shown on LEDs 2–5.
//!
//! The top is built from a [`BoardConfig`]: the same `--m`, `--lenses`,
//! `--channels`, `--model`, `--frac-bits` as the core, the switch-selectable
//! `--board-shifts`, and `--video`. Its port names are fixed (the pin table's).

pub mod hdmi_clocking;
pub mod hdmi_in;
pub mod pins;

use crate::boards::{Board, BoardConfig};
use crate::hdl::video::clocking::Clocking;
use crate::hdl::video::dvi_phy::DviPhy;
use crate::hdl::video::video_pipe::VideoPipe;
use rust_hdl::prelude::*;

/// Name of the exported top module.
pub const TOP: &str = "refocus_atlys";

/// The board as data.
pub const ATLYS: Board = Board {
    name: "atlys",
    title: "Digilent Atlys",
    device: &crate::device::XC6SLX45,
    clock_port: pins::CLOCK_PORT,
    clock_mhz: pins::CLOCK_MHZ,
    pins: pins::PINS,
    async_inputs: pins::ASYNC_INPUTS,
    config_lines: pins::CONFIG_LINES,
    hdmi_input: true,
    top: TOP,
    constraints: crate::boards::ConstraintFormat::Ucf,
    constraints_path: "constraints/atlys.ucf",
    clocking: "DCM_CLKGEN -> PLL_BASE -> BUFG (pixel, 2x) and BUFPLL (10x serial)",
    serialiser: "cascaded OSERDES2 pairs at 5:1 SDR, OBUFDS (TMDS_33)",
};

/// The Atlys as the HDMI-input top sees it: the same board with J3, its DDC and
/// LD6 in the pin table and the DDC among the asynchronous inputs.
pub fn hdmi_in_board() -> &'static Board {
    static B: std::sync::OnceLock<Board> = std::sync::OnceLock::new();
    B.get_or_init(|| Board {
        pins: Box::leak(pins::hdmi_in_pins(&ATLYS).into_boxed_slice()),
        async_inputs: pins::HDMI_IN_ASYNC_INPUTS,
        ..ATLYS
    })
}

/// The Atlys top level; `DW = 8·C` is the core's bus width.
#[derive(LogicBlock)]
pub struct RefocusAtlys<const DW: usize> {
    pub clk100: Signal<In, Clock>,
    pub reset_n: Signal<In, Bit>,
    pub sw: Signal<In, Bits<4>>,
    pub led_locked: Signal<Out, Bit>,
    pub led_sync_error: Signal<Out, Bit>,
    pub led_shift: Signal<Out, Bits<4>>,
    pub hdmi_clk_p: Signal<Out, Bit>,
    pub hdmi_clk_n: Signal<Out, Bit>,
    pub hdmi_d0_p: Signal<Out, Bit>,
    pub hdmi_d0_n: Signal<Out, Bit>,
    pub hdmi_d1_p: Signal<Out, Bit>,
    pub hdmi_d1_n: Signal<Out, Bit>,
    pub hdmi_d2_p: Signal<Out, Bit>,
    pub hdmi_d2_n: Signal<Out, Bit>,
    pub clocking: Clocking,
    pub video: VideoPipe<DW>,
    pub phy: DviPhy,
}

impl<const DW: usize> RefocusAtlys<DW> {
    pub fn new(cfg: &BoardConfig) -> crate::Result<Self> {
        let mut top = RefocusAtlys {
            clk100: Default::default(),
            reset_n: Default::default(),
            sw: Default::default(),
            led_locked: Default::default(),
            led_sync_error: Default::default(),
            led_shift: Default::default(),
            hdmi_clk_p: Default::default(),
            hdmi_clk_n: Default::default(),
            hdmi_d0_p: Default::default(),
            hdmi_d0_n: Default::default(),
            hdmi_d1_p: Default::default(),
            hdmi_d1_n: Default::default(),
            hdmi_d2_p: Default::default(),
            hdmi_d2_n: Default::default(),
            clocking: Clocking::new(cfg.clock.spartan6(TOP)?),
            video: VideoPipe::new(&cfg.pipe()?)?,
            phy: Default::default(),
        };
        top.add_pins(cfg)?;
        Ok(top)
    }

    fn add_pins(&mut self, cfg: &BoardConfig) -> crate::Result<()> {
        bind_pins!(
            self,
            cfg,
            "refocus_atlys",
            [
                clk100,
                reset_n,
                sw,
                led_locked,
                led_sync_error,
                led_shift,
                hdmi_clk_p,
                hdmi_clk_n,
                hdmi_d0_p,
                hdmi_d0_n,
                hdmi_d1_p,
                hdmi_d1_n,
                hdmi_d2_p,
                hdmi_d2_n
            ]
        );
        periodic(
            &mut self.clk100,
            cfg.board.clock_port,
            cfg.clock.input_mhz(),
        );
        Ok(())
    }
}

/// Puts every pin of the board's table (LOC, IOSTANDARD) on the port of
/// `$top` it names, one match arm a port; a pin on a port the top does not have
/// is an error naming it.
macro_rules! bind_pins {
    ($top:ident, $cfg:expr, $what:expr, [$($port:ident),* $(,)?]) => {
        for p in $cfg.board.pins {
            let sig: &mut dyn $crate::boards::atlys::PinTarget = match p.port {
                $(stringify!($port) => &mut $top.$port,)*
                other => {
                    return Err($crate::Error::Tool(format!(
                        "the {} pin table names a port {} does not have: {other}",
                        $cfg.board.title, $what
                    )))
                }
            };
            sig.pin(p.bit, p.loc, p.iostandard);
        }
    };
}
pub(crate) use bind_pins;

/// A UCF `PERIOD` on input clock port `net` at `mhz`.
pub(crate) fn periodic<D: Direction, T: Synth>(sig: &mut Signal<D, T>, net: &str, mhz: f64) {
    sig.add_constraint(PinConstraint {
        index: 0,
        constraint: Constraint::Timing(Timing::Periodic(PeriodicTiming {
            net: net.into(),
            period_nanoseconds: 1000.0 / mhz,
            duty_cycle: 50.0,
        })),
    });
}

/// Adds LOC and IOSTANDARD to one bit of a port.
pub(crate) trait PinTarget {
    fn pin(&mut self, bit: usize, loc: &str, std: &str);
}

impl<D: Direction, T: Synth> PinTarget for Signal<D, T> {
    fn pin(&mut self, bit: usize, loc: &str, std: &str) {
        self.add_location(bit, loc);
        let kind = match std {
            "LVCMOS33" => SignalType::LowVoltageCMOS_3v3,
            other => SignalType::Custom(other.into()),
        };
        self.add_signal_type(bit, kind);
    }
}

impl<const DW: usize> Logic for RefocusAtlys<DW> {
    #[hdl_gen]
    fn update(&mut self) {
        self.clocking.clk100.next = self.clk100.val();
        self.clocking.reset_n.next = self.reset_n.val();
        self.video.clock.next = self.clocking.pclk.val();
        self.video.reset.next = self.clocking.rst_pclk.val();
        self.video.sw.next = self.sw.val();
        self.phy.tmds0.next = self.video.tmds0.val();
        self.phy.tmds1.next = self.video.tmds1.val();
        self.phy.tmds2.next = self.video.tmds2.val();
        self.phy.pclk.next = self.clocking.pclk.val();
        self.phy.pclk2x.next = self.clocking.pclk2x.val();
        self.phy.ioclk.next = self.clocking.ioclk.val();
        self.phy.strobe.next = self.clocking.strobe.val();
        self.phy.rst.next = self.clocking.rst_pclk2x.val();
        self.hdmi_d0_p.next = self.phy.d0_p.val();
        self.hdmi_d0_n.next = self.phy.d0_n.val();
        self.hdmi_d1_p.next = self.phy.d1_p.val();
        self.hdmi_d1_n.next = self.phy.d1_n.val();
        self.hdmi_d2_p.next = self.phy.d2_p.val();
        self.hdmi_d2_n.next = self.phy.d2_n.val();
        self.hdmi_clk_p.next = self.phy.clk_p.val();
        self.hdmi_clk_n.next = self.phy.clk_n.val();
        self.led_locked.next = self.clocking.locked.val();
        self.led_sync_error.next = self.video.sync_error.val();
        self.led_shift.next = self.video.shift_index.val();
    }
}

/// Builds the top for `cfg` (its bus width from the channel count) and hands it
/// to `f`.
pub fn with_top<R>(
    cfg: &BoardConfig,
    f: impl FnOnce(&dyn AtlysTop) -> crate::Result<R>,
) -> crate::Result<R> {
    cfg.validate()?;
    if cfg.input == crate::boards::Input::Hdmi {
        return match cfg.core.channels {
            3 => {
                let mut top = hdmi_in::RefocusAtlysHdmi::<24>::new(cfg)?;
                top.connect_all();
                f(&top)
            }
            1 => {
                let mut top = hdmi_in::RefocusAtlysHdmi::<8>::new(cfg)?;
                top.connect_all();
                f(&top)
            }
            c => Err(crate::Error::usage(format!(
                "{}: channels = {c} (must be 1 or 3)",
                cfg.design()
            ))),
        };
    }
    match cfg.core.channels {
        3 => {
            let mut top = RefocusAtlys::<24>::new(cfg)?;
            top.connect_all();
            f(&top)
        }
        1 => {
            let mut top = RefocusAtlys::<8>::new(cfg)?;
            top.connect_all();
            f(&top)
        }
        c => Err(crate::Error::usage(format!(
            "{}: channels = {c} (must be 1 or 3)",
            cfg.design()
        ))),
    }
}

/// What the generators need of a top, whatever its bus width.
pub trait AtlysTop {
    /// The top as a block, for the Verilog export (module [`TOP`]).
    fn block(&self) -> &dyn Block;
    /// rust-hdl's UCF lines for the pin constraints.
    fn ucf_lines(&self) -> String;
}

impl<const DW: usize> AtlysTop for hdmi_in::RefocusAtlysHdmi<DW> {
    fn block(&self) -> &dyn Block {
        self
    }
    fn ucf_lines(&self) -> String {
        rust_hdl::fpga::toolchains::ise::generate_ucf(self)
    }
}

impl<const DW: usize> AtlysTop for RefocusAtlys<DW> {
    fn block(&self) -> &dyn Block {
        self
    }
    fn ucf_lines(&self) -> String {
        rust_hdl::fpga::toolchains::ise::generate_ucf(self)
    }
}
