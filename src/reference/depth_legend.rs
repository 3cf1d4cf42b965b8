//! `depth_colour.png`'s legend: the coloured depth map over a colour bar, one
//! cell per slice, labelled with its `a'` (SPEC §11). The digits are drawn
//! from a built-in 3 × 5 bitmap font so that the picture is the same on every
//! machine (a system font would make it depend on what is installed).

use super::depth_colour::depth_colour;
use super::frame::Frame;

/// Glyphs of `0`–`9`, `+`, `-`, `a`, `'`: five rows of three bits (bit 2 = left).
fn glyph(c: char) -> [u8; 5] {
    match c {
        '0' => [7, 5, 5, 5, 7],
        '1' => [2, 6, 2, 2, 7],
        '2' => [7, 1, 7, 4, 7],
        '3' => [7, 1, 3, 1, 7],
        '4' => [5, 5, 7, 1, 1],
        '5' => [7, 4, 7, 1, 7],
        '6' => [7, 4, 7, 5, 7],
        '7' => [7, 1, 1, 2, 2],
        '8' => [7, 5, 7, 5, 7],
        '9' => [7, 5, 7, 1, 7],
        '+' => [0, 2, 7, 2, 0],
        '-' => [0, 0, 7, 0, 0],
        'a' => [0, 6, 1, 7, 7],
        '\'' => [2, 2, 0, 0, 0],
        _ => [0; 5],
    }
}

/// Text width in pixels at `scale` (3 columns and a 1-column gap per glyph).
fn text_width(s: &str, scale: usize) -> usize {
    (s.chars().count() * 4).saturating_sub(1) * scale
}

fn draw_text(f: &mut Frame, s: &str, x0: usize, y0: usize, scale: usize, rgb: [u8; 3]) {
    for (n, c) in s.chars().enumerate() {
        for (r, bits) in glyph(c).iter().enumerate() {
            for col in 0..3 {
                if bits >> (2 - col) & 1 == 0 {
                    continue;
                }
                for dy in 0..scale {
                    for dx in 0..scale {
                        let (x, y) = (x0 + (n * 4 + col) * scale + dx, y0 + r * scale + dy);
                        if x < f.width && y < f.height {
                            let i = (y * f.width + x) * 3;
                            f.data[i..i + 3].copy_from_slice(&rgb);
                        }
                    }
                }
            }
        }
    }
}

/// The coloured depth map ([`depth_colour`]) with a legend strip below it: a
/// bar of one colour cell per slice and, under it, `a'` labels at the bar's
/// ends and at as many cells between as fit without overlapping.
pub fn depth_colour_legend(depth: &Frame, shifts: &[i64]) -> Frame {
    let k = shifts.len().max(1);
    let map = depth_colour(depth, k);
    let w = map.width.max(1);
    // Labels twice the font size when the picture is wide enough.
    let scale = if w >= 200 { 2 } else { 1 };
    let (gap, bar, text) = (2 * scale, 6 * scale, 5 * scale);
    let title = "a'";
    let strip = gap + bar + gap + text + gap;
    let mut f = Frame::filled(w, map.height + strip, 3, 255);
    f.data[..map.data.len()].copy_from_slice(&map.data);
    let ramp: Vec<u8> = (0..k as u8).collect();
    let cells = depth_colour(
        &Frame {
            width: k,
            height: 1,
            channels: 1,
            data: ramp,
        },
        k,
    );
    let bar_x0 = text_width(title, scale) + 2 * scale;
    let bar_w = w.saturating_sub(bar_x0).max(k);
    let y_bar = map.height + gap;
    draw_text(&mut f, title, 0, y_bar, scale, [0, 0, 0]);
    for x in 0..w.saturating_sub(bar_x0) {
        let j = (x * k / bar_w).min(k - 1);
        for y in y_bar..y_bar + bar {
            let i = (y * w + bar_x0 + x) * 3;
            f.data[i..i + 3].copy_from_slice(&cells.data[j * 3..j * 3 + 3]);
        }
    }
    // Labels at the cells' centres every `step` cells (as many as fit side by
    // side), the last one too when it does not collide.
    let y_text = y_bar + bar + gap;
    let centre = |j: usize| bar_x0 + (2 * j + 1) * bar_w / (2 * k);
    let label = |j: usize| format!("{:+}", shifts[j]);
    let widest = (0..shifts.len().min(k))
        .map(|j| text_width(&label(j), scale))
        .max()
        .unwrap_or(0)
        + 4 * scale;
    let step = (widest * k).div_ceil(bar_w.max(1)).max(1);
    let mut taken: Vec<(usize, usize)> = vec![];
    let last = shifts.len().min(k).saturating_sub(1);
    let mut order: Vec<usize> = (0..=last).step_by(step).collect();
    order.push(last);
    if shifts.is_empty() {
        order.clear();
    }
    for j in order {
        let s = label(j);
        let tw = text_width(&s, scale);
        let x = centre(j).saturating_sub(tw / 2).min(w.saturating_sub(tw));
        let span = (x.saturating_sub(2 * scale), x + tw + 2 * scale);
        if taken.iter().any(|&(a, b)| span.0 < b && a < span.1) {
            continue;
        }
        taken.push(span);
        draw_text(&mut f, &s, x, y_text, scale, [0, 0, 0]);
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn legend_below_the_map_with_the_end_labels() {
        let d = Frame::from_fn(200, 30, 1, |x, _, _| (x * 25 / 200) as u8);
        let shifts: Vec<i64> = (-12..=12).collect();
        let f = depth_colour_legend(&d, &shifts);
        assert_eq!((f.width, f.channels), (200, 3));
        assert!(f.height > 30);
        // The map is unchanged on top.
        let map = depth_colour(&d, 25);
        assert_eq!(&f.data[..map.data.len()], &map.data[..]);
        // The bar's first cell has slice 0's colour; black label pixels exist.
        let strip = &f.data[map.data.len()..];
        assert!(strip.chunks(3).any(|p| p == [48, 18, 140]));
        assert!(strip.chunks(3).any(|p| p == [200, 30, 30]));
        assert!(strip.chunks(3).any(|p| p == [0, 0, 0]));
        // A one-pixel-wide map and a single slice still draw.
        let one = depth_colour_legend(&Frame::filled(1, 1, 1, 0), &[5]);
        assert_eq!(one.width, 1);
        assert_eq!(depth_colour_legend(&d, &[]).width, 200);
    }
}
