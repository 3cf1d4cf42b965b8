//! The Atlys top with HDMI input (`generate --board atlys --input hdmi`,
//! SPEC §10): J3 → receiver front end ([`DviRxPhy`]) → pixel domain
//! ([`HdmiPipe`]: decoder, received raster, refocusing core, transmitter words)
//! → [`DviPhy`] on J2; EDID on J3's DDC (I²C slave at 0x50 behind an open-drain
//! IOBUF on SDA); clocks from [`HdmiClocking`]. Same module name and the same
//! ports as the pattern top plus the J3 pins and `led_input` (LD6: the input is
//! live — locked and in the generated mode).

use super::hdmi_clocking::HdmiClocking;
use super::{bind_pins, periodic};
use crate::boards::BoardConfig;
use crate::hdl::dvi_rx_phy::phy::DviRxPhy;
use crate::hdl::video::dvi_phy::DviPhy;
use crate::hdl::video::edid_rom::EdidRom;
use crate::hdl::video::hdmi_pipe::HdmiPipe;
use crate::hdl::xilinx::IobufOd;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct RefocusAtlysHdmi<const DW: usize> {
    pub clk100: Signal<In, Clock>,
    pub reset_n: Signal<In, Bit>,
    pub sw: Signal<In, Bits<4>>,
    pub led_locked: Signal<Out, Bit>,
    pub led_sync_error: Signal<Out, Bit>,
    pub led_shift: Signal<Out, Bits<4>>,
    pub led_input: Signal<Out, Bit>,
    pub hdmi_clk_p: Signal<Out, Bit>,
    pub hdmi_clk_n: Signal<Out, Bit>,
    pub hdmi_d0_p: Signal<Out, Bit>,
    pub hdmi_d0_n: Signal<Out, Bit>,
    pub hdmi_d1_p: Signal<Out, Bit>,
    pub hdmi_d1_n: Signal<Out, Bit>,
    pub hdmi_d2_p: Signal<Out, Bit>,
    pub hdmi_d2_n: Signal<Out, Bit>,
    pub hdmi_in_clk_p: Signal<In, Bit>,
    pub hdmi_in_clk_n: Signal<In, Bit>,
    pub hdmi_in_d0_p: Signal<In, Bit>,
    pub hdmi_in_d0_n: Signal<In, Bit>,
    pub hdmi_in_d1_p: Signal<In, Bit>,
    pub hdmi_in_d1_n: Signal<In, Bit>,
    pub hdmi_in_d2_p: Signal<In, Bit>,
    pub hdmi_in_d2_n: Signal<In, Bit>,
    pub hdmi_in_scl: Signal<In, Bit>,
    pub hdmi_in_sda: Signal<InOut, Bit>,
    pub rx: DviRxPhy,
    pub clocks: HdmiClocking,
    pub video: HdmiPipe<DW>,
    pub phy: DviPhy,
    pub edid: EdidRom,
    sda: IobufOd,
}

impl<const DW: usize> RefocusAtlysHdmi<DW> {
    pub fn new(cfg: &BoardConfig) -> crate::Result<Self> {
        let modes = crate::reference::edid::edid_modes_for(&cfg.video);
        let bytes = crate::reference::edid::edid_bytes(&modes)?;
        let mut top = RefocusAtlysHdmi {
            clk100: Default::default(),
            reset_n: Default::default(),
            sw: Default::default(),
            led_locked: Default::default(),
            led_sync_error: Default::default(),
            led_shift: Default::default(),
            led_input: Default::default(),
            hdmi_clk_p: Default::default(),
            hdmi_clk_n: Default::default(),
            hdmi_d0_p: Default::default(),
            hdmi_d0_n: Default::default(),
            hdmi_d1_p: Default::default(),
            hdmi_d1_n: Default::default(),
            hdmi_d2_p: Default::default(),
            hdmi_d2_n: Default::default(),
            hdmi_in_clk_p: Default::default(),
            hdmi_in_clk_n: Default::default(),
            hdmi_in_d0_p: Default::default(),
            hdmi_in_d0_n: Default::default(),
            hdmi_in_d1_p: Default::default(),
            hdmi_in_d1_n: Default::default(),
            hdmi_in_d2_p: Default::default(),
            hdmi_in_d2_n: Default::default(),
            hdmi_in_scl: Default::default(),
            hdmi_in_sda: Default::default(),
            rx: DviRxPhy::new(cfg.video.pixel_mhz)?,
            clocks: HdmiClocking::new(cfg.clock.spartan6(super::TOP)?)?,
            video: HdmiPipe::new(&cfg.pipe()?)?,
            phy: Default::default(),
            edid: EdidRom::new(&bytes),
            sda: Default::default(),
        };
        top.add_pins(cfg)?;
        Ok(top)
    }

    fn add_pins(&mut self, cfg: &BoardConfig) -> crate::Result<()> {
        bind_pins!(
            self,
            cfg,
            "the HDMI-input top",
            [
                clk100,
                reset_n,
                sw,
                led_locked,
                led_sync_error,
                led_shift,
                led_input,
                hdmi_clk_p,
                hdmi_clk_n,
                hdmi_d0_p,
                hdmi_d0_n,
                hdmi_d1_p,
                hdmi_d1_n,
                hdmi_d2_p,
                hdmi_d2_n,
                hdmi_in_clk_p,
                hdmi_in_clk_n,
                hdmi_in_d0_p,
                hdmi_in_d0_n,
                hdmi_in_d1_p,
                hdmi_in_d1_n,
                hdmi_in_d2_p,
                hdmi_in_d2_n,
                hdmi_in_scl,
                hdmi_in_sda
            ]
        );
        periodic(
            &mut self.clk100,
            cfg.board.clock_port,
            cfg.clock.input_mhz(),
        );
        // the TMDS clock: a 720p60 or 1080p30 pixel clock
        periodic(
            &mut self.hdmi_in_clk_p,
            "hdmi_in_clk_p",
            cfg.video.pixel_mhz,
        );
        Ok(())
    }
}

impl<const DW: usize> Logic for RefocusAtlysHdmi<DW> {
    #[hdl_gen]
    fn update(&mut self) {
        self.rx.clk_p.next = self.hdmi_in_clk_p.val();
        self.rx.clk_n.next = self.hdmi_in_clk_n.val();
        self.rx.d0_p.next = self.hdmi_in_d0_p.val();
        self.rx.d0_n.next = self.hdmi_in_d0_n.val();
        self.rx.d1_p.next = self.hdmi_in_d1_p.val();
        self.rx.d1_n.next = self.hdmi_in_d1_n.val();
        self.rx.d2_p.next = self.hdmi_in_d2_p.val();
        self.rx.d2_n.next = self.hdmi_in_d2_n.val();
        self.rx.reset.next = !self.reset_n.val();
        self.clocks.clk100.next = self.clk100.val();
        self.clocks.reset_n.next = self.reset_n.val();
        self.clocks.rx_pclk.next = self.rx.pclk_pll.val();
        self.clocks.rx_locked.next = self.rx.locked.val();
        self.video.clock.next = self.clocks.pclk.val();
        self.video.reset.next = self.clocks.rst_pclk.val();
        self.video.rx_ok.next = self.clocks.on_input.val();
        self.video.raw0.next = self.rx.raw0.val();
        self.video.raw1.next = self.rx.raw1.val();
        self.video.raw2.next = self.rx.raw2.val();
        self.video.sw.next = self.sw.val();
        self.phy.tmds0.next = self.video.tmds0.val();
        self.phy.tmds1.next = self.video.tmds1.val();
        self.phy.tmds2.next = self.video.tmds2.val();
        self.phy.pclk.next = self.clocks.pclk.val();
        self.phy.pclk2x.next = self.clocks.pclk2x.val();
        self.phy.ioclk.next = self.clocks.ioclk.val();
        self.phy.strobe.next = self.clocks.strobe.val();
        self.phy.rst.next = self.clocks.rst_pclk2x.val();
        self.hdmi_d0_p.next = self.phy.d0_p.val();
        self.hdmi_d0_n.next = self.phy.d0_n.val();
        self.hdmi_d1_p.next = self.phy.d1_p.val();
        self.hdmi_d1_n.next = self.phy.d1_n.val();
        self.hdmi_d2_p.next = self.phy.d2_p.val();
        self.hdmi_d2_n.next = self.phy.d2_n.val();
        self.hdmi_clk_p.next = self.phy.clk_p.val();
        self.hdmi_clk_n.next = self.phy.clk_n.val();
        // EDID on the local clock: a source reads it before it sends video
        self.edid.clock.next = self.clocks.lclk.val();
        self.edid.reset.next = self.clocks.rst_lclk.val();
        self.edid.scl.next = self.hdmi_in_scl.val();
        Signal::<InOut, Bit>::link(&mut self.hdmi_in_sda, &mut self.sda.pad);
        self.sda.pull.next = self.edid.sda_oe.val();
        self.edid.sda.next = self.sda.o.val();
        self.led_locked.next = self.clocks.locked.val();
        self.led_sync_error.next = self.video.sync_error.val();
        self.led_shift.next = self.video.shift_index.val();
        self.led_input.next = self.video.live.val();
    }
}
