//! The EDID on DDC (SPEC §10): the 128 bytes of `reference::edid::edid_bytes` in a
//! ROM behind an [`I2cSlave`] at address 0x50. Ports: `clock` (any clock ≥ 64× SCL,
//! e.g. the board's 100 MHz), `reset`, `scl`, `sda` (pin levels), `sda_oe` (drive
//! SDA low; the board top makes the open-drain tristate).

use crate::hdl::video::i2c_slave::I2cSlave;
use rust_hdl::prelude::*;

/// The DDC address of an EDID.
pub const EDID_ADDR: u8 = 0x50;

#[derive(LogicBlock)]
pub struct EdidRom {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub scl: Signal<In, Bit>,
    pub sda: Signal<In, Bit>,
    pub sda_oe: Signal<Out, Bit>,
    pub i2c: I2cSlave,
    rom: ROM<Bits<8>, 7>,
}

impl EdidRom {
    pub fn new(bytes: &[u8; 128]) -> Self {
        Self {
            clock: Default::default(),
            reset: Default::default(),
            scl: Default::default(),
            sda: Default::default(),
            sda_oe: Default::default(),
            i2c: I2cSlave::new(EDID_ADDR),
            rom: ROM::new(
                bytes
                    .iter()
                    .enumerate()
                    .map(|(a, &b)| (Bits::<7>::from(a as u64), Bits::<8>::from(b as u64)))
                    .collect(),
            ),
        }
    }
}

impl Logic for EdidRom {
    #[hdl_gen]
    fn update(&mut self) {
        self.i2c.clock.next = self.clock.val();
        self.i2c.reset.next = self.reset.val();
        self.i2c.scl.next = self.scl.val();
        self.i2c.sda.next = self.sda.val();
        self.rom.address.next = self.i2c.addr.val();
        self.i2c.data.next = self.rom.data.val();
        self.sda_oe.next = self.i2c.sda_oe.val();
    }
}
