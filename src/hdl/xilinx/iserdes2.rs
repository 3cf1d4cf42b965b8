//! A master/slave pair of `ISERDES2` at 1:5 SDR, RETIMED, cascaded as in XAPP495's
//! `serdes_1_to_5_diff_data` and LiteX's `S6DataCapture`: master D from the master
//! IODELAY2 (`d_m`), slave D from the slave IODELAY2 (`d_s`), master SHIFTOUT ->
//! slave SHIFTIN (data), slave SHIFTOUT -> master SHIFTIN (the phase detector's
//! edge sample). `q` = {master Q4, Q3, Q2, Q1, slave Q4}: bit 0 is the first bit
//! received.
//!
//! Model (the same as `testbench/primitives/ISERDES2.v`): at each `ioclk` rising
//! edge `d_m` enters a 5-bit chain and `d_s` is kept as the edge sample; at the
//! edge where `ioce` is high the chain is copied to a parallel register, shown on
//! `q` from the next `divclk` rising edge. Phase detector: for each transition
//! between consecutive master bits the slave's sample between them votes +1 (it
//! equals the later bit: sampling late, increment the delay) or −1; the sum over a
//! word gives `valid` (sum ≠ 0) and `incdec` (sum > 0) with that word's `q`.

use rust_hdl::prelude::*;

#[derive(LogicBlock, Default)]
pub struct Iserdes2x5 {
    pub d_m: Signal<In, Bit>,
    pub d_s: Signal<In, Bit>,
    pub ioclk: Signal<In, Clock>,
    pub divclk: Signal<In, Clock>,
    pub ioce: Signal<In, Bit>,
    pub rst: Signal<In, Bit>,
    pub q: Signal<Out, Bits<5>>,
    pub valid: Signal<Out, Bit>,
    pub incdec: Signal<Out, Bit>,
    _chain: u8,
    _par: u8,
    _edge: bool,
    _m_prev: bool,
    _votes: i32,
    _v_par: bool,
    _id_par: bool,
}

impl Logic for Iserdes2x5 {
    fn update(&mut self) {
        if self.ioclk.pos_edge() {
            if self.ioce.val() {
                self._par = self._chain;
                self._v_par = self._votes != 0;
                self._id_par = self._votes > 0;
                self._votes = 0;
            }
            let d = self.d_m.val();
            if d != self._m_prev {
                self._votes += if self._edge == d { 1 } else { -1 };
            }
            self._chain = (self._chain >> 1) | ((d as u8) << 4);
            self._m_prev = d;
            self._edge = self.d_s.val();
        }
        if self.divclk.pos_edge() {
            self.q.next = (self._par as u64).into();
            self.valid.next = self._v_par;
            self.incdec.next = self._id_par;
        }
        if self.rst.val() {
            self._chain = 0;
            self._par = 0;
            self._edge = false;
            self._m_prev = false;
            self._votes = 0;
            self._v_par = false;
            self._id_par = false;
            self.q.next = 0.into();
            self.valid.next = false;
            self.incdec.next = false;
        }
    }
    fn connect(&mut self) {
        self.q.connect();
        self.valid.connect();
        self.incdec.connect();
    }
    fn hdl(&self) -> Verilog {
        let common = r#".DATA_WIDTH(5), .DATA_RATE("SDR"), .BITSLIP_ENABLE("FALSE"), .INTERFACE_TYPE("RETIMED")"#;
        Verilog::Wrapper(Wrapper {
            code: format!(
                r#"wire pd_edge, cascade;
ISERDES2 #({common}, .SERDES_MODE("MASTER")) iserdes_m (
    .D(d_m), .CE0(1'b1), .CLK0(ioclk), .CLK1(1'b0), .IOCE(ioce), .RST(rst), .CLKDIV(divclk),
    .SHIFTIN(pd_edge), .BITSLIP(1'b0), .FABRICOUT(), .Q4(q[4]), .Q3(q[3]), .Q2(q[2]), .Q1(q[1]),
    .DFB(), .CFB0(), .CFB1(), .VALID(valid), .INCDEC(incdec), .SHIFTOUT(cascade));
ISERDES2 #({common}, .SERDES_MODE("SLAVE")) iserdes_s (
    .D(d_s), .CE0(1'b1), .CLK0(ioclk), .CLK1(1'b0), .IOCE(ioce), .RST(rst), .CLKDIV(divclk),
    .SHIFTIN(cascade), .BITSLIP(1'b0), .FABRICOUT(), .Q4(q[0]), .Q3(), .Q2(), .Q1(),
    .DFB(), .CFB0(), .CFB1(), .VALID(), .INCDEC(), .SHIFTOUT(pd_edge));"#
            ),
            cores: String::new(),
        })
    }
}
