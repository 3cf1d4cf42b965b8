//! Memory budgets every command checks before it builds a frame: one home for
//! them, below everything that loads, renders or refocuses frames.

use crate::error::{Error, Result};

/// Largest frame any command builds, in samples (width · height · channels):
/// 32 Mi samples, e.g. 4096 × 2730 RGB or 5792 × 5792 mono.
pub const MAX_FRAME_SAMPLES: u64 = 1 << 25;

/// Scenes also keep `f64` ground truth and a mask per layer: measured peak
/// memory is about `samples · (15 + 11 · layers)` bytes (`simulate`; `render`
/// less, docs/notes/harden.md), so a scene needs `samples · (2 + layers)` within
/// this: at most ~1.5 GB for any layer count.
pub const MAX_SCENE_WORK: u64 = 1 << 27;

/// Refuses a frame of `width × height × channels` above [`MAX_FRAME_SAMPLES`],
/// with the numbers and what to change. `what` names it ("the scene's camera").
pub fn check_frame_budget(width: u64, height: u64, channels: u64, what: &str) -> Result<()> {
    let samples = width
        .checked_mul(height)
        .and_then(|p| p.checked_mul(channels));
    match samples {
        Some(n) if n <= MAX_FRAME_SAMPLES => Ok(()),
        _ => Err(Error::DoesNotFit(format!(
            "{what}: a {width} x {height} x {channels} frame is {} samples, above the memory budget of {MAX_FRAME_SAMPLES} samples (~1 GiB of working memory): use fewer lenses or a smaller m",
            samples.map_or_else(|| "more than 2^64".to_string(), |n| n.to_string())
        ))),
    }
}

/// [`check_frame_budget`], and the scene's ground truth of `layers` layers
/// within [`MAX_SCENE_WORK`].
pub fn check_scene_budget(
    width: u64,
    height: u64,
    channels: u64,
    layers: u64,
    what: &str,
) -> Result<()> {
    check_frame_budget(width, height, channels, what)?;
    let samples = width * height * channels; // bounded by the check above
    let work = samples.saturating_mul(layers.saturating_add(2));
    if work > MAX_SCENE_WORK {
        return Err(Error::DoesNotFit(format!(
            "{what}: {samples} samples with {layers} layer(s) need samples x (2 + layers) = {work} within the memory budget of {MAX_SCENE_WORK} (~1.5 GB): use fewer lenses or layers"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budgets() {
        assert!(check_frame_budget(1140, 720, 3, "x").is_ok());
        let e = check_frame_budget(65536, 65536, 3, "x")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("12884901888 samples") && e.contains("33554432"),
            "{e}"
        );
        assert!(check_frame_budget(u64::MAX, 2, 3, "x").is_err());
        assert!(check_scene_budget(4096, 2730, 3, 2, "x").is_ok());
        let e = check_scene_budget(4096, 2730, 3, 3, "x")
            .unwrap_err()
            .to_string();
        assert!(e.contains("3 layer(s)") && e.contains("134217728"), "{e}");
    }
}
