//! Every board's project files, by board: the one place `generate` and the
//! tests ask for them (the tops are built in `boards::*`, their files here).

use super::Generated;
use crate::boards::BoardConfig;
use crate::error::{Error, Result};

/// The board's top, constraints and build scripts, `regenerate` in each header.
pub fn project_files(cfg: &BoardConfig, regenerate: &str) -> Result<Vec<Generated>> {
    match cfg.board.name {
        "atlys" => super::atlys::project_files(cfg, regenerate),
        "ulx3s" => super::ulx3s::project_files(cfg, regenerate),
        other => Err(Error::Tool(format!(
            "no project generator for board {other}"
        ))),
    }
}
