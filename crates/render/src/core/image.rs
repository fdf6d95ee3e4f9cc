//! Linear-RGB images in memory, the sRGB transfer curve, and small statistics helpers. Reading and
//! writing files is in `crate::io` (the `io` feature).
//!
//! Pixels are row-major, row 0 at the top, in linear RGB (the renderer's working space).

use crate::{Color, RenderError};

/// A linear-RGB image, row-major with row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` pixels, row by row from the top.
    pub pixels: Vec<Color>,
}

impl Image {
    /// A black image.
    pub fn new(width: u32, height: u32) -> Image {
        Image {
            width,
            height,
            pixels: vec![Color::ZERO; width as usize * height as usize],
        }
    }

    /// The pixel at column `x`, row `y` (row 0 at the top). Panics outside the image.
    pub fn get(&self, x: u32, y: u32) -> Color {
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// Errors unless width and height are at least 1 and there are `width × height` pixels.
    pub fn check(&self) -> Result<(), RenderError> {
        if self.pixels.len() != self.width as usize * self.height as usize
            || self.width == 0
            || self.height == 0
        {
            return Err(RenderError::invalid(
                "image",
                format!(
                    "{}×{} with {} pixels",
                    self.width,
                    self.height,
                    self.pixels.len()
                ),
                "width, height ≥ 1 and width·height pixels",
            ));
        }
        Ok(())
    }
}

/// The sRGB transfer function (linear → encoded), both in `[0, 1]`.
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The inverse sRGB transfer function (encoded → linear), both in `[0, 1]`.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// One linear channel value to an 8-bit sRGB code: scaled by `2^exposure_stops`, clamped to `[0,1]`
/// (NaN → 0), sRGB-encoded and rounded to nearest. 0 → 0, 1 → 255, 0.5 → 188.
pub fn encode_srgb8(linear: f32, exposure_stops: f32) -> u8 {
    let v = linear * exposure_stops.exp2();
    let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    (linear_to_srgb(v) * 255.0).round() as u8
}

/// The mean colour over the pixels whose three components are all finite (in f64, then rounded), and
/// the number of pixels with a NaN or infinite component.
pub fn image_stats(image: &Image) -> (Color, u64) {
    let mut sum = [0.0f64; 3];
    let mut finite = 0u64;
    let mut nonfinite = 0u64;
    for c in &image.pixels {
        if c.is_finite() {
            finite += 1;
            for (s, v) in sum.iter_mut().zip(c.to_array()) {
                *s += f64::from(v);
            }
        } else {
            nonfinite += 1;
        }
    }
    let n = finite.max(1) as f64;
    (
        Color::new(
            (sum[0] / n) as f32,
            (sum[1] / n) as f32,
            (sum[2] / n) as f32,
        ),
        nonfinite,
    )
}

/// The root-mean-square difference over all channels of all pixels (in f64). Errors when the
/// resolutions differ. A non-finite pixel makes the result non-finite.
pub fn rmse(a: &Image, b: &Image) -> Result<f64, RenderError> {
    if a.width != b.width || a.height != b.height || a.pixels.len() != b.pixels.len() {
        return Err(RenderError::invalid(
            "image pair for rmse",
            format!("{}×{} vs {}×{}", a.width, a.height, b.width, b.height),
            "equal resolutions",
        ));
    }
    if a.pixels.is_empty() {
        return Ok(0.0);
    }
    let sum: f64 = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .map(|(p, q)| {
            let d = *p - *q;
            d.to_array()
                .iter()
                .map(|&v| f64::from(v) * f64::from(v))
                .sum::<f64>()
        })
        .sum();
    Ok((sum / (3 * a.pixels.len()) as f64).sqrt())
}
