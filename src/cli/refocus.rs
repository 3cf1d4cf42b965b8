//! `refocus-hdl refocus` (not yet implemented).

/// Arguments of `refocus-hdl refocus`.
#[derive(clap::Args, Debug)]
pub struct Args {}

pub fn run(_args: Args) -> crate::Result<()> {
    Err(crate::Error::usage("'refocus' is not implemented yet"))
}
