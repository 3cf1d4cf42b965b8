//! What a focal-stack directory says about itself (SPEC §11): slice file names
//! that sort in index order (`slice_00_a-12.png` … `slice_24_a+12.png`, the
//! index zero-padded to the width of the count) and `stack.toml`, the index →
//! shift list, so the depth map can be read without the terminal.

use crate::reference::{Anchor, Interp, Model};

/// The list's file name in the stack directory.
pub const STACK_TOML: &str = "stack.toml";

/// `slice_JJ_a±A.png` for every shift, in index order.
pub fn slice_names(shifts: &[i64]) -> Vec<String> {
    let w = shifts.len().to_string().len();
    shifts
        .iter()
        .enumerate()
        .map(|(j, a)| format!("slice_{j:0w$}_a{a:+}.png"))
        .collect()
}

/// A file a previous stack may have left: a slice (this naming or the older
/// `shift_±AA.png`) or the list.
pub fn is_slice_file(name: &str) -> bool {
    name == STACK_TOML
        || ((name.starts_with("slice_") || name.starts_with("shift_")) && name.ends_with(".png"))
}

#[derive(serde::Serialize, serde::Deserialize, Debug, PartialEq)]
pub struct StackList {
    /// Pixels per micro-image side.
    pub m: usize,
    pub model: String,
    pub interp: String,
    pub anchor: String,
    pub slice: Vec<SliceEntry>,
}

#[derive(serde::Serialize, serde::Deserialize, Debug, PartialEq)]
pub struct SliceEntry {
    /// Depth index (the value in `depth.png`).
    pub index: usize,
    /// `a'`: upsampled pixels per view.
    pub shift: i64,
    /// `a = a'/m`: lenses per view.
    pub a: f64,
    pub file: String,
}

/// `stack.toml` for `shifts` (index order), with the command's settings.
pub fn stack_toml(
    m: usize,
    shifts: &[i64],
    model: Model,
    interp: Interp,
    anchor: Anchor,
) -> String {
    let list = StackList {
        m,
        model: model.to_string(),
        interp: interp.to_string(),
        anchor: anchor.to_string(),
        slice: shifts
            .iter()
            .zip(slice_names(shifts))
            .enumerate()
            .map(|(index, (&shift, file))| SliceEntry {
                index,
                shift,
                a: shift as f64 / m as f64,
                file,
            })
            .collect(),
    };
    let body = toml::to_string(&list).expect("a stack list serialises");
    format!("# refocus-hdl refocus: the focal stack's slices (SPEC §11); index = depth.png value, shift = a', a = a'/m\n{body}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_sort_in_index_order_and_the_list_round_trips() {
        let s: Vec<i64> = (-12..=12).collect();
        let n = slice_names(&s);
        assert_eq!(n[0], "slice_00_a-12.png");
        assert_eq!(n[12], "slice_12_a+0.png");
        assert_eq!(n[24], "slice_24_a+12.png");
        let mut sorted = n.clone();
        sorted.sort();
        assert_eq!(sorted, n);
        assert_eq!(slice_names(&[3]), ["slice_0_a+3.png"]);
        let t = stack_toml(10, &s, Model::Exact, Interp::Nearest, Anchor::Centre);
        let back: StackList = toml::from_str(&t).unwrap();
        assert_eq!(back.slice.len(), 25);
        assert_eq!((back.slice[0].index, back.slice[0].shift), (0, -12));
        assert_eq!(back.slice[0].a, -1.2);
        assert_eq!(back.anchor, "centre");
        assert!(is_slice_file(&back.slice[3].file) && is_slice_file("stack.toml"));
    }
}
