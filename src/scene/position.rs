//! Positions in a scene file: byte offsets to `line:col`, and errors that
//! start with `file:line:col:`.

use crate::error::Error;
use std::ops::Range;

/// 1-based line and column (in characters) of a byte offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..text.floor_char_boundary_compat(offset)];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

trait FloorCharBoundary {
    fn floor_char_boundary_compat(&self, i: usize) -> usize;
}
impl FloorCharBoundary for str {
    fn floor_char_boundary_compat(&self, mut i: usize) -> usize {
        while i > 0 && !self.is_char_boundary(i) {
            i -= 1;
        }
        i
    }
}

pub(super) struct Ctx<'a> {
    pub(super) text: &'a str,
    pub(super) name: &'a str,
}

impl Ctx<'_> {
    /// `file:line:col` of a span.
    pub(super) fn at(&self, span: Range<usize>) -> String {
        let (l, c) = line_col(self.text, span.start);
        format!("{}:{l}:{c}", self.name)
    }
    pub(super) fn err(&self, span: Option<Range<usize>>, msg: impl std::fmt::Display) -> Error {
        match span {
            Some(s) => {
                let (l, c) = line_col(self.text, s.start);
                Error::input(format!("{}:{l}:{c}: {msg}", self.name))
            }
            None => Error::input(format!("{}: {msg}", self.name)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_from_one() {
        let t = "ab\ncd\né x";
        assert_eq!(line_col(t, 0), (1, 1));
        assert_eq!(line_col(t, 4), (2, 2));
        assert_eq!(line_col(t, 9), (3, 3));
    }
}
