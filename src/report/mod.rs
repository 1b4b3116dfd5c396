//! PNG plots (plotters, with an embedded DejaVu Sans so no system font library is needed)
//! and Markdown reports. This stage reads results and computes nothing the numbers depend on.

pub mod buoyancy_plots;
pub mod diff_plots;
pub mod fit_plots;
pub mod manoeuvring_plots;
pub mod rudder_plots;
pub mod sim_plots;
pub mod stability_plots;
pub mod validation_plots;

use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Register the embedded font under `sans-serif` (once per process).
pub fn register_font() {
    REGISTER.call_once(|| {
        // The font is vendored and valid; a failure would show as a drawing error later.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// A PNG written atomically: draw into a temporary `.png` beside the target, then rename
/// (at the end of the command, see [`crate::io`]).
pub struct Png {
    target: PathBuf,
    tmp: PathBuf,
}

impl Png {
    /// Prepare a PNG at `target` (its folder is created).
    pub fn new(target: &Path) -> Result<Self> {
        register_font();
        crate::io::check_output(target)?;
        let parent = target.parent().unwrap_or(Path::new("."));
        crate::io::create_folder(parent)?;
        Ok(Png {
            target: target.to_path_buf(),
            tmp: crate::io::temporary(target, ".png"),
        })
    }

    /// The drawing area of the temporary file.
    pub fn area(&self, size: (u32, u32)) -> DrawingArea<BitMapBackend<'_>, plotters::coord::Shift> {
        BitMapBackend::new(&self.tmp, size).into_drawing_area()
    }

    /// Rename the finished file into place (after the drawing area was presented and dropped).
    pub fn finish(self) -> Result<PathBuf> {
        crate::io::finish_output(&self.tmp, &self.target)?;
        Ok(self.target)
    }

    /// Remove the temporary file after a drawing error, and turn the error into ours.
    pub fn fail(&self, e: impl std::fmt::Display) -> Error {
        let _ = std::fs::remove_file(&self.tmp);
        Error::format(&self.target, None, format!("plot: {e}"))
    }
}

/// The drawing area a figure draws its panels into (below its title).
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// What a figure's body returns: plotters' drawing errors, boxed.
pub type Drawn = std::result::Result<(), Box<dyn std::error::Error>>;

/// One PNG figure, written atomically: a white canvas of `size` pixels with `title` (font
/// size `title_px`) on top; `body` draws the panels into the area below. A drawing error
/// removes the temporary file and names the target.
pub fn figure(
    path: &Path,
    size: (u32, u32),
    title: &str,
    title_px: u32,
    body: impl FnOnce(&Area<'_>) -> Drawn,
) -> Result<PathBuf> {
    let png = Png::new(path)?;
    let drawn = (|| -> Drawn {
        let root = png.area(size);
        root.fill(&WHITE)?;
        body(&root.titled(title, ("sans-serif", title_px))?)?;
        root.present()?;
        Ok(())
    })();
    drawn.map_err(|e| png.fail(e))?;
    png.finish()
}

/// A range padded by 8 % on each side (and made non-empty).
pub fn padded(lo: f64, hi: f64) -> std::ops::Range<f64> {
    let (lo, hi) = if lo.is_finite() && hi.is_finite() {
        (lo, hi)
    } else {
        (0.0, 1.0)
    };
    let span = (hi - lo).abs().max(1e-9 * (lo.abs() + hi.abs())).max(1e-12);
    let pad = 0.08 * span;
    (lo - pad)..(hi + pad)
}

/// Smallest and largest of some values (infinities for none).
pub fn bounds(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values
        .into_iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
            (a.0.min(v), a.1.max(v))
        })
}
