//! `refocus-hdl clocks` (not yet implemented).

/// Arguments of `refocus-hdl clocks`.
#[derive(clap::Args, Debug)]
pub struct Args {}

pub fn run(_args: Args) -> crate::Result<()> {
    Err(crate::Error::usage("'clocks' is not implemented yet"))
}
