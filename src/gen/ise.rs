//! Xilinx ISE build files for a board: an `xtclsh` script (synthesis through
//! bitgen for the board's part) and a Makefile calling it, both from askama
//! templates; the part comes from the board's [`Device`].

use crate::device::Device;
use askama::Template;

#[derive(Template)]
#[template(path = "atlys_build.tcl", escape = "none")]
struct TclTemplate<'a> {
    header: &'a str,
    top: &'a str,
    family: &'a str,
    device: &'a str,
    package: &'a str,
    speed: &'a str,
    sources: &'a [String],
    ucf: &'a str,
}

#[derive(Template)]
#[template(path = "atlys.mk", escape = "none")]
struct MakeTemplate<'a> {
    header: &'a str,
    top: &'a str,
    device: &'a str,
    package: &'a str,
    speed: &'a str,
    sources: &'a [String],
    ucf: &'a str,
}

/// The build script; `sources` and `ucf` relative to where it runs.
pub fn build_tcl(dev: &Device, top: &str, sources: &[String], ucf: &str, header: &str) -> String {
    TclTemplate {
        header,
        top,
        family: dev.family,
        device: dev.part,
        package: dev.package,
        speed: dev.speed,
        sources,
        ucf,
    }
    .render()
    .expect("Tcl template renders")
}

pub fn makefile(dev: &Device, top: &str, sources: &[String], ucf: &str, header: &str) -> String {
    MakeTemplate {
        header,
        top,
        device: dev.part,
        package: dev.package,
        speed: dev.speed,
        sources,
        ucf,
    }
    .render()
    .expect("Makefile template renders")
}
