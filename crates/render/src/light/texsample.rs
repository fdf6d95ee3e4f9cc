//! Drawing a texture's (u, v) in proportion to its brightness, for textured emitters (the
//! projector's image, a textured area light's radiance).

use glam::{Affine2, Vec2};

use crate::sampling::Distribution2D;
use crate::texture::{Texture, luminance};

/// A density on `[0, 1)²` that roughly follows a texture's luminance and is positive wherever the
/// texture can be: for an untransformed bitmap, pixel `(i, j)` weighs the largest luminance of its
/// 3 × 3 neighbourhood (bilinear filtering reaches one texel out), so the bilinear texture is never
/// non-zero where the density is zero, and estimates `value / pdf` stay unbiased; every other
/// texture is drawn uniformly. (Mitsuba samples the bilinear texture itself; only the noise differs.)
#[derive(Clone, Debug)]
pub(super) struct TexelSampler {
    dist: Option<Distribution2D>,
}

impl TexelSampler {
    pub(super) fn new(t: &Texture) -> TexelSampler {
        let Texture::Bitmap { image, to_uv, .. } = t else {
            return TexelSampler { dist: None };
        };
        if *to_uv != Affine2::IDENTITY || image.width == 0 || image.height == 0 {
            return TexelSampler { dist: None };
        }
        let (w, h) = (image.width as i64, image.height as i64);
        let lum: Vec<f32> = image
            .pixels
            .iter()
            .map(|&c| {
                let l = luminance(c.max(crate::Color::ZERO));
                if l.is_finite() { l } else { 0.0 }
            })
            .collect();
        let mut weight = vec![0.0f32; lum.len()];
        for y in 0..h {
            for x in 0..w {
                let mut m = 0.0f32;
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let (xx, yy) = ((x + dx).rem_euclid(w), (y + dy).rem_euclid(h));
                        m = m.max(lum[(yy * w + xx) as usize]);
                    }
                }
                weight[(y * w + x) as usize] = m;
            }
        }
        TexelSampler {
            dist: Distribution2D::new(&weight, w as usize, h as usize).ok(),
        }
    }

    /// `(uv, pdf)` with the pdf in `[0, 1)²` measure.
    pub(super) fn sample(&self, u: Vec2) -> (Vec2, f32) {
        match &self.dist {
            Some(d) => d.sample(u),
            None => (u, 1.0),
        }
    }

    /// The density of [`TexelSampler::sample`] at `uv`, wrapped into `[0, 1)²` as the bitmap repeats.
    pub(super) fn pdf(&self, uv: Vec2) -> f32 {
        match &self.dist {
            Some(d) => d.pdf(uv - uv.floor()),
            None => 1.0,
        }
    }
}
