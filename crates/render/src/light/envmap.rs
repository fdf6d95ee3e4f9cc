//! Mitsuba 3's `envmap`: an equirectangular environment map, importance-sampled by luminance × sin θ.

use std::f32::consts::PI;
use std::sync::Arc;

use glam::{Affine3A, Vec2, Vec3};

use crate::core::Image;
use crate::sampling::Distribution2D;
use crate::{Color, RenderError};

/// An environment map in latitude-longitude layout, importance-sampled by luminance × sin θ.
#[derive(Clone, Debug)]
pub struct EnvMap {
    image: Arc<Image>,
    to_world: Affine3A,
    to_local: Affine3A,
    scale: f32,
    distribution: Arc<Distribution2D>,
}

impl EnvMap {
    /// An environment map from a linear-RGB image, rotated by `to_world` and multiplied by `scale`.
    pub fn new(image: Arc<Image>, to_world: Affine3A, scale: f32) -> Result<Self, RenderError> {
        if image.width == 0 || image.height == 0 {
            return Err(RenderError::invalid(
                "envmap resolution",
                "0",
                "at least 1×1",
            ));
        }
        if !(scale.is_finite() && scale >= 0.0) {
            return Err(RenderError::invalid(
                "envmap scale",
                scale,
                "a finite number ≥ 0",
            ));
        }
        let (w, h) = (image.width as usize, image.height as usize);
        let mut func = Vec::with_capacity(w * h);
        for y in 0..h {
            let sin_theta = (PI * (y as f32 + 0.5) / h as f32).sin();
            for x in 0..w {
                let p = image.pixels[y * w + x];
                let lum = 0.2126 * p.x + 0.7152 * p.y + 0.0722 * p.z;
                func.push(if lum.is_finite() {
                    lum.max(0.0) * sin_theta
                } else {
                    0.0
                });
            }
        }
        let distribution = Arc::new(Distribution2D::new(&func, w, h)?);
        Ok(EnvMap {
            image,
            to_world,
            to_local: to_world.inverse(),
            scale,
            distribution,
        })
    }

    /// Mitsuba's mapping: local direction (x, y, z), y up → (u, v) = (atan2(x, −z)/2π, acos(y)/π).
    #[inline]
    fn uv(&self, world_dir: Vec3) -> Vec2 {
        let v = self
            .to_local
            .transform_vector3(world_dir)
            .normalize_or_zero();
        let u = v.x.atan2(-v.z) * (0.5 / PI);
        Vec2::new(u - u.floor(), v.y.clamp(-1.0, 1.0).acos() / PI)
    }

    #[inline]
    fn lookup(&self, uv: Vec2) -> Color {
        let (w, h) = (self.image.width as usize, self.image.height as usize);
        let x = ((uv.x * w as f32) as usize).min(w - 1);
        let y = ((uv.y * h as f32) as usize).min(h - 1);
        self.image.pixels[y * w + x] * self.scale
    }

    /// Radiance arriving from world direction `dir`, travelling against it.
    #[inline]
    pub fn eval(&self, dir: Vec3) -> Color {
        self.lookup(self.uv(dir))
    }

    #[inline]
    pub(super) fn pdf(&self, dir: Vec3) -> f32 {
        let uv = self.uv(dir);
        let sin_theta = (uv.y * PI).sin();
        if sin_theta <= 0.0 {
            return 0.0;
        }
        self.distribution.pdf(uv) / (2.0 * PI * PI * sin_theta)
    }

    #[inline]
    pub(super) fn sample(&self, u: Vec2) -> Option<(Vec3, Color, f32)> {
        let (uv, pdf_uv) = self.distribution.sample(u);
        let (theta, phi) = (uv.y * PI, uv.x * 2.0 * PI);
        let sin_theta = theta.sin();
        if pdf_uv <= 0.0 || sin_theta <= 0.0 {
            return None;
        }
        let local = Vec3::new(sin_theta * phi.sin(), theta.cos(), -sin_theta * phi.cos());
        let wi = self.to_world.transform_vector3(local).normalize_or_zero();
        Some((wi, self.lookup(uv), pdf_uv / (2.0 * PI * PI * sin_theta)))
    }
}
