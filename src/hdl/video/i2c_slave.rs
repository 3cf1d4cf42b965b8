//! I²C slave for DDC (SPEC §10): a read-only memory at a 7-bit device address
//! (0x50 for EDID), clocked by a fast system clock (≥ 64× SCL, as tested: SDA is seen 13 clocks late).
//!
//! SCL and SDA pass a two-flop synchroniser and a glitch filter (a level is taken
//! only after [`FILTER`] stable clocks; SDA waits [`SDA_EXTRA`] clocks more, which
//! gives the internal SDA hold time after SCL falls that the I²C spec asks of a
//! slave, so a master changing SDA right after SCL falls is not seen as a START or
//! STOP). Protocol: START or repeated START → address byte; ACK only our address.
//! Write: the first data byte sets the byte pointer (later bytes are ACKed and
//! ignored). Read: bytes from the pointer, which advances after each byte and
//! wraps past 127; the master's NACK ends the read. STOP releases the bus. SDA is
//! open drain: `sda_oe` = drive low (the board top makes the tristate).

use rust_hdl::prelude::*;

/// Clocks a level must be stable to pass the glitch filter.
pub const FILTER: usize = 7;
/// Extra SDA delay behind SCL (internal hold time), in clocks.
pub const SDA_EXTRA: usize = 3;

#[derive(LogicBlock)]
pub struct I2cSlave {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub scl: Signal<In, Bit>,
    pub sda: Signal<In, Bit>,
    /// Pull SDA low.
    pub sda_oe: Signal<Out, Bit>,
    /// Byte address of the memory read; `data` must be `mem[addr]` combinationally.
    pub addr: Signal<Out, Bits<7>>,
    pub data: Signal<In, Bits<8>>,
    scl_s: Vec<DFF<Bit>>,
    sda_s: Vec<DFF<Bit>>,
    scl_f: DFF<Bit>,
    sda_f: DFF<Bit>,
    scl_n: DFF<Bits<4>>,
    sda_n: DFF<Bits<4>>,
    sda_d: Vec<DFF<Bit>>,
    scl_p: DFF<Bit>,
    sda_p: DFF<Bit>,
    rise: Signal<Local, Bit>,
    fall: Signal<Local, Bit>,
    start: Signal<Local, Bit>,
    stop: Signal<Local, Bit>,
    sda_now: Signal<Local, Bit>,
    /// 0 idle, 1 address, 2 write, 3 read
    state: DFF<Bits<2>>,
    bits: DFF<Bits<4>>,
    sh: DFF<Bits<8>>,
    tx: DFF<Bits<8>>,
    rw: DFF<Bit>,
    first: DFF<Bit>,
    nack: DFF<Bit>,
    ptr: DFF<Bits<7>>,
    oe: DFF<Bit>,
    k_filt: Constant<Bits<4>>,
    k_n0: Constant<Bits<4>>,
    k_n1: Constant<Bits<4>>,
    k_b8: Constant<Bits<4>>,
    k_b9: Constant<Bits<4>>,
    k_dev: Constant<Bits<7>>,
    k_p1: Constant<Bits<7>>,
    k_s: Vec<Constant<Bits<2>>>,
    k_sh1: Constant<Bits<8>>,
    k_one8: Constant<Bits<8>>,
}

impl I2cSlave {
    /// A slave answering at 7-bit address `dev`.
    pub fn new(dev: u8) -> Self {
        let regs = |n: usize| (0..n).map(|_| DFF::default()).collect::<Vec<_>>();
        Self {
            clock: Default::default(),
            reset: Default::default(),
            scl: Default::default(),
            sda: Default::default(),
            sda_oe: Default::default(),
            addr: Default::default(),
            data: Default::default(),
            scl_s: regs(2),
            sda_s: regs(2),
            scl_f: Default::default(),
            sda_f: Default::default(),
            scl_n: Default::default(),
            sda_n: Default::default(),
            sda_d: regs(SDA_EXTRA),
            scl_p: Default::default(),
            sda_p: Default::default(),
            rise: Default::default(),
            fall: Default::default(),
            start: Default::default(),
            stop: Default::default(),
            sda_now: Default::default(),
            state: Default::default(),
            bits: Default::default(),
            sh: Default::default(),
            tx: Default::default(),
            rw: Default::default(),
            first: Default::default(),
            nack: Default::default(),
            ptr: Default::default(),
            oe: Default::default(),
            k_filt: Constant::new((FILTER as u64).into()),
            k_n0: Constant::new(0u64.into()),
            k_n1: Constant::new(1u64.into()),
            k_b8: Constant::new(8u64.into()),
            k_b9: Constant::new(9u64.into()),
            k_dev: Constant::new((dev as u64).into()),
            k_p1: Constant::new(1u64.into()),
            k_s: (0..4u64).map(|v| Constant::new(v.into())).collect(),
            k_sh1: Constant::new(1u64.into()),
            k_one8: Constant::new(1u64.into()),
        }
    }
}

impl Logic for I2cSlave {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, scl_f, sda_f, scl_n, sda_n, scl_p, sda_p, state, bits, sh, tx, rw, first,
            nack, ptr, oe
        );
        for i in 0..2 {
            self.scl_s[i].clock.next = self.clock.val();
            self.sda_s[i].clock.next = self.clock.val();
        }
        for i in 0..SDA_EXTRA {
            self.sda_d[i].clock.next = self.clock.val();
        }
        // ---- synchronisers and glitch filters ----
        self.scl_s[0].d.next = self.scl.val();
        self.scl_s[1].d.next = self.scl_s[0].q.val();
        self.sda_s[0].d.next = self.sda.val();
        self.sda_s[1].d.next = self.sda_s[0].q.val();
        self.scl_n.d.next = self.k_n0.val();
        if self.scl_s[1].q.val() != self.scl_f.q.val() {
            self.scl_n.d.next = self.scl_n.q.val() + self.k_n1.val();
            if self.scl_n.q.val() == self.k_filt.val() {
                self.scl_f.d.next = self.scl_s[1].q.val();
                self.scl_n.d.next = self.k_n0.val();
            }
        }
        self.sda_n.d.next = self.k_n0.val();
        if self.sda_s[1].q.val() != self.sda_f.q.val() {
            self.sda_n.d.next = self.sda_n.q.val() + self.k_n1.val();
            if self.sda_n.q.val() == self.k_filt.val() {
                self.sda_f.d.next = self.sda_s[1].q.val();
                self.sda_n.d.next = self.k_n0.val();
            }
        }
        self.sda_d[0].d.next = self.sda_f.q.val();
        for i in 1..SDA_EXTRA {
            self.sda_d[i].d.next = self.sda_d[i - 1].q.val();
        }
        // index 2 = SDA_EXTRA - 1 (hdl_gen indices must be literals or loop variables)
        self.sda_now.next = self.sda_d[2].q.val();
        // ---- bus events ----
        self.scl_p.d.next = self.scl_f.q.val();
        self.sda_p.d.next = self.sda_now.val();
        self.rise.next = self.scl_f.q.val() & !self.scl_p.q.val();
        self.fall.next = !self.scl_f.q.val() & self.scl_p.q.val();
        self.start.next =
            self.scl_f.q.val() & self.scl_p.q.val() & !self.sda_now.val() & self.sda_p.q.val();
        self.stop.next =
            self.scl_f.q.val() & self.scl_p.q.val() & self.sda_now.val() & !self.sda_p.q.val();
        // ---- protocol ----
        if self.stop.val() {
            self.state.d.next = self.k_s[0].val();
            self.oe.d.next = false;
        } else if self.start.val() {
            self.state.d.next = self.k_s[1].val();
            self.bits.d.next = self.k_n0.val();
            self.oe.d.next = false;
        } else if self.rise.val() & (self.state.q.val() != self.k_s[0].val()) {
            if self.bits.q.val() < self.k_b8.val() {
                self.bits.d.next = self.bits.q.val() + self.k_n1.val();
                self.sh.d.next = self.sh.q.val() << self.k_sh1.val();
                if self.sda_now.val() {
                    self.sh.d.next = (self.sh.q.val() << self.k_sh1.val()) | self.k_one8.val();
                }
            } else if self.bits.q.val() == self.k_b8.val() {
                self.bits.d.next = self.k_b9.val();
                self.nack.d.next = self.sda_now.val();
            }
        } else if self.fall.val() {
            if self.state.q.val() == self.k_s[1].val() {
                // address byte
                if self.bits.q.val() == self.k_b8.val() {
                    if self.sh.q.val().get_bits::<7>(1) == self.k_dev.val() {
                        self.oe.d.next = true;
                        self.rw.d.next = self.sh.q.val().get_bit(0);
                    } else {
                        self.state.d.next = self.k_s[0].val();
                    }
                } else if self.bits.q.val() == self.k_b9.val() {
                    self.bits.d.next = self.k_n0.val();
                    if self.rw.q.val() {
                        self.state.d.next = self.k_s[3].val();
                        self.tx.d.next = self.data.val();
                        self.oe.d.next = !self.data.val().get_bit(7);
                    } else {
                        self.state.d.next = self.k_s[2].val();
                        self.first.d.next = true;
                        self.oe.d.next = false;
                    }
                }
            } else if self.state.q.val() == self.k_s[2].val() {
                // write: the first byte is the pointer
                if self.bits.q.val() == self.k_b8.val() {
                    self.oe.d.next = true;
                    if self.first.q.val() {
                        self.ptr.d.next = self.sh.q.val().get_bits::<7>(0);
                        self.first.d.next = false;
                    }
                } else if self.bits.q.val() == self.k_b9.val() {
                    self.oe.d.next = false;
                    self.bits.d.next = self.k_n0.val();
                }
            } else if self.state.q.val() == self.k_s[3].val() {
                // read
                if self.bits.q.val() < self.k_b8.val() {
                    self.tx.d.next = self.tx.q.val() << self.k_sh1.val();
                    self.oe.d.next = !self.tx.q.val().get_bit(6);
                } else if self.bits.q.val() == self.k_b8.val() {
                    self.oe.d.next = false;
                    self.ptr.d.next = self.ptr.q.val() + self.k_p1.val();
                } else if self.nack.q.val() {
                    self.state.d.next = self.k_s[0].val();
                    self.oe.d.next = false;
                } else {
                    self.bits.d.next = self.k_n0.val();
                    self.tx.d.next = self.data.val();
                    self.oe.d.next = !self.data.val().get_bit(7);
                }
            }
        }
        if self.reset.val() {
            self.state.d.next = self.k_s[0].val();
            self.oe.d.next = false;
            self.ptr.d.next = self.k_p1.val() - self.k_p1.val();
            // the bus idles high (DFFs have no init value)
            self.scl_f.d.next = true;
            self.sda_f.d.next = true;
            self.scl_p.d.next = true;
            self.sda_p.d.next = true;
            for i in 0..SDA_EXTRA {
                self.sda_d[i].d.next = true;
            }
        }
        self.addr.next = self.ptr.q.val();
        self.sda_oe.next = self.oe.q.val();
    }
}
