//! A board's LPF (Lattice Preference File, as nextpnr-ecp5 reads it): the
//! board's own lines (`BLOCK`, `SYSCONFIG`), one `LOCATE COMP` and one `IOBUF
//! PORT` a pin from the board's pin table, and the oscillator's `FREQUENCY`:
//! nextpnr-ecp5 derives the PLL outputs' constraints from it (a `FREQUENCY NET`
//! cannot name them: Yosys's flattening keeps an unpredictable one of each
//! clock net's hierarchical names); their frequencies are listed as comments.

use crate::boards::Board;
use crate::reference::ecp5_pll::Ecp5Plan;

/// The LPF text for `board` with clock plan `plan` (deterministic).
pub fn board_lpf(board: &Board, plan: &Ecp5Plan, header: &str) -> String {
    let mut s = String::new();
    s.push_str(&format!("# {header}\n#\n"));
    s.push_str(&format!(
        "# {} ({}), top level `{}`.\n",
        board.title,
        board.device.part_name().to_uppercase(),
        board.top
    ));
    s.push_str(
        "# Pins as in the board's public constraints, emard/ulx3s doc/constraints/ulx3s_v20.lpf:\n\
         # 25 MHz oscillator G2; btn[0..6] D6 (power, active low), R1, T1, R18, V1, U1, H16;\n\
         # sw[0..3] E8, D8, D7, E7; led[0..7] B2, C2, C1, D2, D1, E2, E1, H3; GPDI gpdi_dp[0..3]\n\
         # A16 (blue), A14 (green), A12 (red), A17 (clock), LVCMOS33D: the negative legs\n\
         # B16, C14, A13, B18 are driven as complements by the I/O.\n\n",
    );
    for l in board.config_lines {
        s.push_str(l);
        s.push('\n');
    }
    s.push('\n');
    for p in board.pins {
        let name = if board.pins.iter().any(|q| q.port == p.port && q.bit > 0) {
            format!("{}[{}]", p.port, p.bit)
        } else {
            p.port.to_string()
        };
        s.push_str(&format!("LOCATE COMP \"{name}\" SITE \"{}\" ;\n", p.loc));
        let attrs = if p.attrs.is_empty() {
            String::new()
        } else {
            format!(" {}", p.attrs)
        };
        s.push_str(&format!(
            "IOBUF PORT \"{name}\" IO_TYPE={}{attrs} ;\n",
            p.iostandard
        ));
    }
    s.push_str(&format!(
        "\n# The oscillator, and the clocks of the EHXPLLL plan (CLKI_DIV {}, CLKFB_DIV {}, CLKOP_DIV {},\n\
         # CLKOS_DIV {}; pixel {:+.1} ppm from {} MHz).\n",
        plan.clki_div,
        plan.clkfb_div,
        plan.clkop_div,
        plan.clkos_div(),
        plan.ppm(),
        plan.target_mhz
    ));
    s.push_str(&format!(
        "FREQUENCY PORT \"{}\" {:.6} MHz ;\n",
        board.clock_port, board.clock_mhz
    ));
    s.push_str(&format!(
        "# derived by nextpnr from it: CLKOS pixel {:.6} MHz, CLKOS2 gearbox {:.6} MHz,\n\
         # CLKOP ODDRX1F {:.6} MHz\n",
        plan.pixel_mhz(),
        plan.half_mhz(),
        plan.fast_mhz()
    ));
    s
}
