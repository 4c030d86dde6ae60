//! What every PNG the harness draws shares (the kinematics heat map, the
//! sweep's loss-of-control map and the report figures): text in the embedded DejaVu Sans registered as
//! "sans-serif", an RGB bitmap that starts white, written as an 8-bit RGB PNG.

use std::path::Path;

use plotters::style::FontStyle;

/// Why a PNG was not written; the caller names the file.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("{0}")]
    Create(#[from] std::io::Error),
    #[error("{0}")]
    Draw(String),
}

fn register_font() -> Result<(), String> {
    static ONCE: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    ONCE.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
            .map_err(|_| "the embedded DejaVu Sans font is invalid".to_string())
    })
    .clone()
}

/// Lets `draw` paint a white `size` (width, height) RGB buffer, then writes it
/// to `path` as PNG. The font is registered before `draw` runs.
pub fn write_png(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&mut [u8]) -> Result<(), Box<dyn std::error::Error>>,
) -> Result<(), PlotError> {
    register_font().map_err(PlotError::Draw)?;
    let (w, h) = size;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    draw(&mut buf).map_err(|e| PlotError::Draw(e.to_string()))?;
    let file = std::fs::File::create(path)?;
    let draw_err = |e: png::EncodingError| PlotError::Draw(e.to_string());
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().map_err(draw_err)?;
    writer.write_image_data(&buf).map_err(draw_err)?;
    writer.finish().map_err(draw_err)
}
