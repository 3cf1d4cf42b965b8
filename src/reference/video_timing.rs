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

    /// CEA-861 VIC 34, 1920 × 1080 at 30 Hz, 74.25 MHz (the 720p60 pixel clock):
    /// 1920 active, 88 front porch, 44 sync, 148 back porch (2200 total); 1080
    /// active, 4, 5, 36 (1125 total); both syncs active high.
    pub const CEA_1080P30: VideoMode = VideoMode {
        h_active: 1920,
        h_front: 88,
        h_sync: 44,
        h_back: 148,
        v_active: 1080,
        v_front: 4,
        v_sync: 5,
        v_back: 36,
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

    pub const fn h_total(&self) -> u32 {
        self.h_active + self.h_front + self.h_sync + self.h_back
    }
    pub const fn v_total(&self) -> u32 {
        self.v_active + self.v_front + self.v_sync + self.v_back
    }
    pub const fn frame_cycles(&self) -> u64 {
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

/// A video mode by name, with its pixel clock: the one catalogue every command,
/// board and test takes its rasters from (after LiteX's named `video_timings`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VideoFormat {
    /// `--video` spelling.
    pub name: &'static str,
    /// CEA-861 video identification code (none for the test mode).
    pub vic: Option<u8>,
    pub mode: VideoMode,
    /// Nominal pixel clock in MHz.
    pub pixel_mhz: f64,
}

impl VideoFormat {
    /// Frames per second at the nominal pixel clock.
    pub fn fps(&self) -> f64 {
        self.pixel_mhz * 1e6 / self.mode.frame_cycles() as f64
    }
    /// Blank lines per frame (`v_total − v_active`).
    pub fn blank_lines(&self) -> u32 {
        self.mode.v_total() - self.mode.v_active
    }
    /// "1650 x 750" — the raster as the messages print it.
    pub fn raster(&self) -> String {
        format!("{} x {}", self.mode.h_total(), self.mode.v_total())
    }
}

/// 720p60 (the default and the paper's), 1080p30 at the same 74.25 MHz, and a
/// tiny raster (24 × 12 cycles) for simulating whole boards in rust-hdl and in
/// Verilog with primitive models; it keeps the 74.25 MHz clock plan.
pub const VIDEO_FORMATS: &[VideoFormat] = &[
    VideoFormat {
        name: "720p60",
        vic: Some(4),
        mode: VideoMode::CEA_720P60,
        pixel_mhz: 74.25,
    },
    VideoFormat {
        name: "1080p30",
        vic: Some(34),
        mode: VideoMode::CEA_1080P30,
        pixel_mhz: 74.25,
    },
    VideoFormat {
        name: "tiny",
        vic: None,
        mode: VideoMode::TINY,
        pixel_mhz: 74.25,
    },
];

/// The catalogue entry named `name`; the error lists the names.
pub fn video_format(name: &str) -> crate::Result<VideoFormat> {
    VIDEO_FORMATS
        .iter()
        .find(|f| f.name == name)
        .copied()
        .ok_or_else(|| {
            let names: Vec<&str> = VIDEO_FORMATS.iter().map(|f| f.name).collect();
            crate::Error::usage(format!(
                "--video {name}: unknown video mode (one of {})",
                names.join(", ")
            ))
        })
}

/// 720p60, the default.
pub fn default_format() -> VideoFormat {
    VIDEO_FORMATS[0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cea_1080p30_numbers() {
        let f = video_format("1080p30").unwrap();
        let m = f.mode;
        assert_eq!((m.h_total(), m.v_total()), (2200, 1125));
        assert_eq!((m.hsync_start(), m.hsync_end()), (2008, 2052));
        assert_eq!((m.vsync_start(), m.vsync_end()), (1084, 1089));
        assert!((f.fps() - 30.0).abs() < 1e-9);
        assert!((video_format("720p60").unwrap().fps() - 60.0).abs() < 1e-9);
        assert_eq!(f.blank_lines(), 45);
        assert!(video_format("1080p60")
            .unwrap_err()
            .to_string()
            .contains("720p60, 1080p30, tiny"));
    }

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
