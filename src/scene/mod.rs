//! TOML scenes (SPEC §7): parse, render raw micro-image frames, ground truth.
