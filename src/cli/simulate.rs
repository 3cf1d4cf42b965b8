//! `refocus-hdl simulate` (not yet implemented).

/// Arguments of `refocus-hdl simulate`.
#[derive(clap::Args, Debug)]
pub struct Args {}

pub fn run(_args: Args) -> crate::Result<()> {
    Err(crate::Error::usage("'simulate' is not implemented yet"))
}
