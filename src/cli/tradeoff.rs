//! `refocus-hdl tradeoff` (not yet implemented).

/// Arguments of `refocus-hdl tradeoff`.
#[derive(clap::Args, Debug)]
pub struct Args {}

pub fn run(_args: Args) -> crate::Result<()> {
    Err(crate::Error::usage("'tradeoff' is not implemented yet"))
}
