//! The GIF options shared by `sbp solve`, `sbp view` and `sbp mapf` (`--gif`, `--max-frames`,
//! `--cell-px`, `--gif-width`), a leaf below the commands and `pictures`.

use std::path::{Path, PathBuf};

use anyhow::bail;
use clap::Args;
use sbp::draw::movie::{self, GifOptions};

/// The GIF options of `sbp solve`, `sbp view` and `sbp mapf`.
#[derive(Debug, Args)]
pub struct GifArgs {
    /// Write the solution or plan as an animated GIF (loops; plays in chats and issue
    /// trackers): at most --max-frames frames, sampled evenly over a longer solution (the
    /// start and the end always in), at --cell-px pixels per cell.
    #[arg(long, value_name = "FILE.gif")]
    pub gif: Option<PathBuf>,
    /// With --gif: the most frames (at least 2); longer solutions are sampled evenly.
    #[arg(long, value_name = "N", default_value_t = movie::DEFAULT_MAX_FRAMES, requires = "gif", value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(2..=100_000))]
    pub max_frames: usize,
    /// With --gif: pixels per cell (default: as many as fit --gif-width, at most 40).
    #[arg(long, value_name = "PX", requires = "gif", value_parser = clap::value_parser!(u32).range(1..=512))]
    pub cell_px: Option<u32>,
    /// With --gif and no --cell-px: the widest board in pixels.
    #[arg(long, value_name = "PX", default_value_t = movie::DEFAULT_MAX_WIDTH, requires = "gif", value_parser = clap::value_parser!(u32).range(16..=4096))]
    pub gif_width: u32,
}

impl GifArgs {
    /// The options of the GIF at `fps` frames per second.
    pub fn options(&self, fps: f64) -> GifOptions {
        GifOptions {
            max_frames: self.max_frames,
            cell_px: self.cell_px,
            max_width: self.gif_width,
            fps,
        }
    }

    /// Refuses a bad name or speed before any work.
    pub fn check(&self, fps: f64) -> anyhow::Result<()> {
        if let Some(p) = &self.gif {
            check_gif_path("--gif", p)?;
            if !(fps.is_finite() && (0.1..=movie::MAX_FPS).contains(&fps)) {
                bail!(
                    "--fps must be between 0.1 and {} frames per second for a GIF, got {}",
                    movie::MAX_FPS,
                    super::short_number(fps)
                );
            }
        }
        Ok(())
    }
}

/// Refuses a `--gif` path named for another image format (`--gif x.png`).
///
/// # Errors
/// The path and the way out.
pub fn check_gif_path(flag: &str, path: &Path) -> anyhow::Result<()> {
    if ["svg", "png", "jpg", "jpeg", "webp", "html", "apng"]
        .iter()
        .any(|f| path.extension().is_some_and(|e| e.eq_ignore_ascii_case(f)))
    {
        bail!(
            "{flag} {}: {flag} writes an animated GIF; name the file `.gif`",
            path.display()
        );
    }
    Ok(())
}
