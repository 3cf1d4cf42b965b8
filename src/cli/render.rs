//! `refocus-hdl render` (not yet implemented).

/// Arguments of `refocus-hdl render`.
#[derive(clap::Args, Debug)]
pub struct Args {}

pub fn run(_args: Args) -> crate::Result<()> {
    Err(crate::Error::usage("'render' is not implemented yet"))
}
