//! Everything a command writes, all or nothing.
//!
//! - [`write_atomic`]: one file through a temporary file beside it, fsync,
//!   rename: the path holds the old content or the new, never a part.
//! - [`Tree`]: several files under one root directory (`generate --out`, a
//!   focal stack, `render --truth`, `tradeoff --out`). Guarantees:
//!   1. every path is validated before anything is written (a file where a
//!      directory must go, a directory where a file must go, `..`);
//!   2. every file is written and fsynced into a staging directory on the same
//!      file system (`ROOT/.refocus-staging-*`, or beside ROOT when ROOT does
//!      not exist yet) before any target changes; an error or an interrupt in
//!      this phase (ENOSPC, SIGINT, SIGKILL) leaves every target as it was;
//!   3. then a journal is written and the files are renamed over their targets
//!      (renames only: no data is written, so a full disk cannot strike here);
//!      SIGINT/SIGTERM/SIGHUP are held until the renames are done. A new ROOT
//!      is one rename of the whole staging directory.
//!   4. if the process dies in step 3 anyway (SIGKILL, power), the journal
//!      stays and the next `Tree::commit` to the same ROOT finishes the renames
//!      first (roll forward); staging without a journal is removed (roll back).
//!
//!   Files of the old tree that the new one does not contain are left alone.
//! - [`TempDir`]: a unique scratch directory, removed on drop (also on error).
//! - [`check_not_input`]: refuses an output that is one of the inputs (same
//!   canonical path or same device and inode).
//! - [`out`] / [`outln!`]: stdout that never panics: a closed pipe (EPIPE)
//!   quietly discards the rest of stdout and the command finishes with its own
//!   status; any other write error is an exit-2 one-line error.
//!
//! Test-only hooks (environment, read by the writers here): `REFOCUS_TEST_WRITE_LIMIT=N`
//! makes writes fail with ENOSPC once N bytes were written by this process;
//! `REFOCUS_TEST_WRITE_DELAY_MS=N` sleeps N ms after each staged file.

//!
//! One job a file: `file.rs` (single files and path checks), `temp.rs`,
//! `tree.rs` (trees and staging), `recovery.rs` (journal roll-forward),
//! `signals.rs`, `stdout.rs`.

mod file;
mod recovery;
mod signals;
mod stdout;
mod temp;
mod tree;

pub use file::{
    check_dir_target, check_file_target, check_not_input, check_png_path, unique_name, write_atomic,
};
pub use stdout::out;
pub use temp::TempDir;
pub use tree::{validate, Staged, Tree};
