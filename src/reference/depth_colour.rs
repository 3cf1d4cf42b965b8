//! The depth map coloured for people (`refocus --all-in-focus` writes it as
//! `depth_colour.png`; SPEC §11's `depth.png` is the plain index).

use super::frame::Frame;

/// The depth map coloured for people: index 0 (the first shift) dark blue
/// through cyan, green and yellow to red for the last; a one-slice stack is
/// mid green. Deterministic (a fixed ramp, linear between its stops).
pub fn depth_colour(depth: &Frame, slices: usize) -> Frame {
    const STOPS: [[u8; 3]; 5] = [
        [48, 18, 140],
        [30, 150, 220],
        [60, 200, 90],
        [240, 210, 40],
        [200, 30, 30],
    ];
    let lut: Vec<[u8; 3]> = (0..slices.max(1))
        .map(|j| {
            // Position along the ramp in 1/1024ths.
            let p = if slices <= 1 {
                512
            } else {
                j * 1024 / (slices - 1)
            };
            let seg = p * (STOPS.len() - 1);
            let i = (seg / 1024).min(STOPS.len() - 2);
            let t = (seg - i * 1024) as i32;
            let (a, b) = (STOPS[i], STOPS[i + 1]);
            [0, 1, 2].map(|ch| (a[ch] as i32 + (b[ch] as i32 - a[ch] as i32) * t / 1024) as u8)
        })
        .collect();
    let mut data = Vec::with_capacity(depth.data.len() * 3);
    for &d in &depth.data {
        data.extend_from_slice(&lut[(d as usize).min(lut.len() - 1)]);
    }
    Frame {
        width: depth.width,
        height: depth.height,
        channels: 3,
        data,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_ramp_ends() {
        let d = Frame {
            width: 3,
            height: 1,
            channels: 1,
            data: vec![0, 1, 2],
        };
        let c = depth_colour(&d, 3);
        assert_eq!(&c.data[..3], &[48, 18, 140]);
        assert_eq!(&c.data[6..], &[200, 30, 30]);
        assert_eq!(&c.data[3..6], &[60, 200, 90]);
    }
}
