//! Software model of a video raster (SPEC §5): counters, sync pulses, data enable.
//!
//! Horizontal order per line: active, front porch, sync, back porch; vertical likewise
//! in lines. The vertical sync starts and ends at the leading edge of a horizontal
//! sync (CEA-861 for progressive modes): it is asserted from pixel
//! (`h_active + h_front`, `v_active + v_front`) up to, not including, the same pixel
//! of line `v_active + v_front + v_sync`.

/// Raster parameters, in pixels (horizontal) and lines (vertical).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VideoMode {
    pub h_active: u32,
    pub h_front: u32,
    pub h_sync: u32,
    pub h_back: u32,
    pub v_active: u32,
    pub v_front: u32,
    pub v_sync: u32,
    pub v_back: u32,
    /// true: hsync is active high.
    pub hsync_pos: bool,
    /// true: vsync is active high.
    pub vsync_pos: bool,
}

/// The raster signals during one pixel clock.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RasterPixel {
    /// Pin levels (polarity applied).
    pub hsync: bool,
    pub vsync: bool,
    pub de: bool,
    /// Counters: 0 ≤ x < h_total, 0 ≤ y < v_total; (x, y) is the active pixel when `de`.
    pub x: u32,
    pub y: u32,
}

impl VideoMode {
    /// CEA-861 VIC 4, 1280 × 720 at 60 Hz, 74.25 MHz: 1650 × 750 total.
    pub const CEA_720P60: VideoMode = VideoMode {
        h_active: 1280,
        h_front: 110,
        h_sync: 40,
        h_back: 220,
        v_active: 720,
        v_front: 5,
        v_sync: 5,
        v_back: 20,
        hsync_pos: true,
        vsync_pos: true,
    };

    /// A tiny mode for RustHDL simulation (24 × 12 total), with negative syncs so
    /// that polarity is exercised.
    pub const TINY: VideoMode = VideoMode {
        h_active: 16,
        h_front: 2,
        h_sync: 3,
        h_back: 3,
        v_active: 6,
        v_front: 2,
        v_sync: 2,
        v_back: 2,
        hsync_pos: false,
        vsync_pos: false,
    };

    pub fn h_total(&self) -> u32 {
        self.h_active + self.h_front + self.h_sync + self.h_back
    }
    pub fn v_total(&self) -> u32 {
        self.v_active + self.v_front + self.v_sync + self.v_back
    }
    pub fn frame_cycles(&self) -> u64 {
        self.h_total() as u64 * self.v_total() as u64
    }
    pub fn hsync_start(&self) -> u32 {
        self.h_active + self.h_front
    }
    pub fn hsync_end(&self) -> u32 {
        self.hsync_start() + self.h_sync
    }
    pub fn vsync_start(&self) -> u32 {
        self.v_active + self.v_front
    }
    pub fn vsync_end(&self) -> u32 {
        self.vsync_start() + self.v_sync
    }

    /// Checks that every interval is non-empty and the counters fit `bits` bits.
    pub fn validate(&self, bits: u32) -> crate::Result<()> {
        let parts = [
            self.h_active,
            self.h_front,
            self.h_sync,
            self.h_back,
            self.v_active,
            self.v_front,
            self.v_sync,
            self.v_back,
        ];
        if parts.contains(&0) {
            return Err(crate::Error::usage(format!(
                "video mode has an empty interval: {self:?}"
            )));
        }
        if self.h_total() > (1 << bits) || self.v_total() > (1 << bits) {
            return Err(crate::Error::usage(format!(
                "video mode {} x {} does not fit {bits}-bit counters",
                self.h_total(),
                self.v_total()
            )));
        }
        Ok(())
    }

    /// Position `n` cycles after (0, 0) in raster order (modulo one frame).
    pub fn advance(&self, n: u64) -> (u32, u32) {
        let n = n % self.frame_cycles();
        (
            (n % self.h_total() as u64) as u32,
            (n / self.h_total() as u64) as u32,
        )
    }

    /// The raster signals at counter position (x, y).
    pub fn at(&self, x: u32, y: u32) -> RasterPixel {
        let hs = x >= self.hsync_start() && x < self.hsync_end();
        let (vs0, vs1, hs0) = (self.vsync_start(), self.vsync_end(), self.hsync_start());
        let vs = (y == vs0 && x >= hs0) || (y > vs0 && y < vs1) || (y == vs1 && x < hs0);
        RasterPixel {
            hsync: hs == self.hsync_pos,
            vsync: vs == self.vsync_pos,
            de: x < self.h_active && y < self.v_active,
            x,
            y,
        }
    }

    /// One whole frame, one entry per pixel clock, starting at (0, 0).
    pub fn frame(&self) -> Vec<RasterPixel> {
        let mut v = Vec::with_capacity(self.frame_cycles() as usize);
        for y in 0..self.v_total() {
            for x in 0..self.h_total() {
                v.push(self.at(x, y));
            }
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cea_720p60_numbers() {
        let m = VideoMode::CEA_720P60;
        assert_eq!((m.h_total(), m.v_total()), (1650, 750));
        let f = m.frame();
        assert_eq!(f.iter().filter(|p| p.de).count(), 1280 * 720);
        // 5 lines of vsync, in line-periods of hsync leading edges
        assert_eq!(f.iter().filter(|p| p.vsync).count(), 5 * 1650);
        assert_eq!(f.iter().filter(|p| p.hsync).count(), 40 * 750);
        assert!(f[725 * 1650 + 1390].vsync && !f[725 * 1650 + 1389].vsync);
        assert!(f[730 * 1650 + 1389].vsync && !f[730 * 1650 + 1390].vsync);
    }
}
