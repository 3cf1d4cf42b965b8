//! `dvi_rx_decoder`: the receiver's pixel domain with exactly SPEC §10's ports
//! (`clock`, `reset`, `raw0/1/2[9:0]`, `locked`, `de`, `hsync`, `vsync`,
//! `red/green/blue[7:0]`), exported alone as `hdl_out/dvi_rx_decoder.v`. The
//! word-error counter stays inside (`core.errors`, Verilog `core__errors`).

use super::core::DviRxCore;
use rust_hdl::prelude::*;

#[derive(LogicBlock, Default)]
pub struct DviRxDecoder {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub raw0: Signal<In, Bits<10>>,
    pub raw1: Signal<In, Bits<10>>,
    pub raw2: Signal<In, Bits<10>>,
    pub locked: Signal<Out, Bit>,
    pub de: Signal<Out, Bit>,
    pub hsync: Signal<Out, Bit>,
    pub vsync: Signal<Out, Bit>,
    pub red: Signal<Out, Bits<8>>,
    pub green: Signal<Out, Bits<8>>,
    pub blue: Signal<Out, Bits<8>>,
    pub core: DviRxCore,
}

impl Logic for DviRxDecoder {
    #[hdl_gen]
    fn update(&mut self) {
        self.core.clock.next = self.clock.val();
        self.core.reset.next = self.reset.val();
        self.core.raw0.next = self.raw0.val();
        self.core.raw1.next = self.raw1.val();
        self.core.raw2.next = self.raw2.val();
        self.locked.next = self.core.locked.val();
        self.de.next = self.core.de.val();
        self.hsync.next = self.core.hsync.val();
        self.vsync.next = self.core.vsync.val();
        self.red.next = self.core.red.val();
        self.green.next = self.core.green.val();
        self.blue.next = self.core.blue.val();
    }
}
