//! `refocus-hdl generate` (not yet implemented).

/// Arguments of `refocus-hdl generate`.
#[derive(clap::Args, Debug)]
pub struct Args {}

pub fn run(_args: Args) -> crate::Result<()> {
    Err(crate::Error::usage("'generate' is not implemented yet"))
}
