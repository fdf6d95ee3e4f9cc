//! Lights: point, directional, area (any shape can emit), a constant environment and an
//! equirectangular environment map, with Mitsuba 3's parameters and conventions.

use crate::Color;
use crate::error::RenderError;
use crate::geometry::Frame;
use crate::image_io::Image;
use crate::sampling::{Distribution2D, uniform_sphere, uniform_sphere_pdf};
use crate::shape::Shape;
use glam::{Affine3A, Vec2, Vec3};
use std::f32::consts::PI;
use std::sync::Arc;

/// A light source.
#[derive(Clone, Debug)]
pub enum Light {
    /// An isotropic point light of radiant `intensity` (W/sr), Mitsuba's `point`.
    Point {
        /// Position.
        position: Vec3,
        /// Radiant intensity.
        intensity: Color,
    },
    /// Light from infinitely far away, Mitsuba's `directional`.
    Directional {
        /// The direction the light travels in (unit).
        direction: Vec3,
        /// Irradiance on a surface facing the light.
        irradiance: Color,
    },
    /// A shape that emits `radiance` from its front side (the side its normal points to), Mitsuba's `area`.
    Area {
        /// Index of the emitting shape in the scene.
        shape: u32,
        /// Emitted radiance.
        radiance: Color,
    },
    /// Radiance arriving equally from every direction, Mitsuba's `constant`.
    Constant {
        /// The radiance.
        radiance: Color,
    },
    /// An equirectangular environment map, Mitsuba's `envmap`.
    EnvMap(EnvMap),
}

/// An environment map in latitude-longitude layout, importance-sampled by luminance × sin θ.
#[derive(Clone, Debug)]
pub struct EnvMap {
    image: Arc<Image>,
    to_world: Affine3A,
    to_local: Affine3A,
    scale: f32,
    distribution: Arc<Distribution2D>,
}

/// A direction towards a light, chosen by [`Light::sample`].
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// Unit direction from the shading point towards the light.
    pub wi: Vec3,
    /// The point on the light (for shadow rays), `None` for lights at infinity.
    pub point: Option<Vec3>,
    /// Radiance arriving along `wi` (for point lights: intensity / distance²).
    pub radiance: Color,
    /// Solid-angle pdf of `wi`; 1 for delta lights.
    pub pdf: f32,
    /// True for point and directional lights: they cannot be hit by a ray, so no MIS.
    pub delta: bool,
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
    fn uv(&self, world_dir: Vec3) -> Vec2 {
        let v = self
            .to_local
            .transform_vector3(world_dir)
            .normalize_or_zero();
        let u = v.x.atan2(-v.z) * (0.5 / PI);
        Vec2::new(u - u.floor(), v.y.clamp(-1.0, 1.0).acos() / PI)
    }

    fn lookup(&self, uv: Vec2) -> Color {
        let (w, h) = (self.image.width as usize, self.image.height as usize);
        let x = ((uv.x * w as f32) as usize).min(w - 1);
        let y = ((uv.y * h as f32) as usize).min(h - 1);
        self.image.pixels[y * w + x] * self.scale
    }

    /// Radiance arriving from world direction `dir`, travelling against it.
    pub fn eval(&self, dir: Vec3) -> Color {
        self.lookup(self.uv(dir))
    }

    fn pdf(&self, dir: Vec3) -> f32 {
        let uv = self.uv(dir);
        let sin_theta = (uv.y * PI).sin();
        if sin_theta <= 0.0 {
            return 0.0;
        }
        self.distribution.pdf(uv) / (2.0 * PI * PI * sin_theta)
    }

    fn sample(&self, u: Vec2) -> Option<(Vec3, Color, f32)> {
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

impl Light {
    /// True for lights at infinity that a ray escaping the scene sees.
    pub fn is_environment(&self) -> bool {
        matches!(self, Light::Constant { .. } | Light::EnvMap(_))
    }

    /// Radiance an escaping ray travelling along `dir` receives from this light (environment lights only).
    pub fn environment_radiance(&self, dir: Vec3) -> Color {
        match self {
            Light::Constant { radiance } => *radiance,
            Light::EnvMap(m) => m.eval(dir),
            _ => Color::ZERO,
        }
    }

    /// Solid-angle pdf with which [`Light::sample`] picks the escaping direction `dir` (environment only).
    pub fn environment_pdf(&self, dir: Vec3) -> f32 {
        match self {
            Light::Constant { .. } => uniform_sphere_pdf(),
            Light::EnvMap(m) => m.pdf(dir),
            _ => 0.0,
        }
    }

    /// Samples a direction from the shading point `p` towards the light, with random numbers `u`.
    /// `shapes` are the scene's shapes (for area lights).
    pub fn sample(&self, p: Vec3, u: Vec3, shapes: &[Shape]) -> Option<LightSample> {
        match self {
            Light::Point {
                position,
                intensity,
            } => {
                let to = *position - p;
                let d2 = to.length_squared();
                if !(d2 > 0.0 && d2.is_finite()) {
                    return None;
                }
                Some(LightSample {
                    wi: to / d2.sqrt(),
                    point: Some(*position),
                    radiance: *intensity / d2,
                    pdf: 1.0,
                    delta: true,
                })
            }
            Light::Directional {
                direction,
                irradiance,
            } => Some(LightSample {
                wi: -*direction,
                point: None,
                radiance: *irradiance,
                pdf: 1.0,
                delta: true,
            }),
            Light::Area { shape, radiance } => {
                let shape = shapes.get(*shape as usize)?;
                if let Some((c, r)) = shape.as_sphere()
                    && let Some(cone) = SphereCone::new(p, c, r)
                {
                    let (wi, point) = cone.sample(p, c, r, Vec2::new(u.x, u.y));
                    return Some(LightSample {
                        wi,
                        point: Some(point),
                        radiance: *radiance,
                        pdf: cone.pdf(),
                        delta: false,
                    });
                }
                let s = shape.sample_area(u);
                let to = s.p - p;
                let d2 = to.length_squared();
                if !(d2 > 0.0 && d2.is_finite()) {
                    return None;
                }
                let wi = to / d2.sqrt();
                let cos_light = -wi.dot(s.n);
                if cos_light <= 0.0 || s.pdf_area <= 0.0 {
                    return None; // the back of a one-sided emitter, or a degenerate sample
                }
                let pdf = s.pdf_area * d2 / cos_light;
                pdf.is_finite().then_some(LightSample {
                    wi,
                    point: Some(s.p),
                    radiance: *radiance,
                    pdf,
                    delta: false,
                })
            }
            Light::Constant { radiance } => {
                let wi = uniform_sphere(Vec2::new(u.x, u.y));
                Some(LightSample {
                    wi,
                    point: None,
                    radiance: *radiance,
                    pdf: uniform_sphere_pdf(),
                    delta: false,
                })
            }
            Light::EnvMap(m) => {
                let (wi, radiance, pdf) = m.sample(Vec2::new(u.x, u.y))?;
                Some(LightSample {
                    wi,
                    point: None,
                    radiance,
                    pdf,
                    delta: false,
                })
            }
        }
    }

    /// Solid-angle pdf with which [`Light::sample`] from `p` picks the point `p_light` (normal `n_light`)
    /// on this area light.
    pub fn area_pdf(&self, p: Vec3, p_light: Vec3, n_light: Vec3, shapes: &[Shape]) -> f32 {
        let Light::Area { shape, .. } = self else {
            return 0.0;
        };
        let Some(s) = shapes.get(*shape as usize) else {
            return 0.0;
        };
        if let Some((c, r)) = s.as_sphere()
            && let Some(cone) = SphereCone::new(p, c, r)
        {
            return cone.pdf();
        }
        let to = p_light - p;
        let d2 = to.length_squared();
        if d2.is_nan() || d2 <= 0.0 {
            return 0.0;
        }
        let cos_light = -(to / d2.sqrt()).dot(n_light);
        if cos_light <= 0.0 {
            return 0.0;
        }
        let pdf = s.pdf_area() * d2 / cos_light;
        if pdf.is_finite() { pdf } else { 0.0 }
    }
}

/// The cone of directions in which a sphere (centre `c`, radius `r`) is seen from a point outside it:
/// sampling it uniformly (pbrt-v4, Mitsuba 3) wastes no sample on the sphere's far side and gives a
/// pdf that does not blow up for small, distant spheres.
#[derive(Clone, Copy, Debug)]
struct SphereCone {
    /// 1 − cos θmax, computed as sin² θmax / (1 + cos θmax) so that small cones keep their precision.
    one_minus_cos_max: f64,
}

impl SphereCone {
    /// The cone seen from `p`, or `None` when `p` is inside or on the sphere (area sampling then).
    fn new(p: Vec3, c: Vec3, r: f32) -> Option<SphereCone> {
        let d2 = (c - p).as_dvec3().length_squared();
        let r2 = f64::from(r) * f64::from(r);
        // A small margin: points on the surface itself (its error bound) use area sampling.
        if !d2.is_finite() || d2 <= r2 * (1.0 + 1e-4) {
            return None;
        }
        let sin2_max = r2 / d2;
        let cos_max = (1.0 - sin2_max).max(0.0).sqrt();
        let one_minus_cos_max = sin2_max / (1.0 + cos_max);
        (one_minus_cos_max > 0.0).then_some(SphereCone { one_minus_cos_max })
    }

    /// Solid-angle pdf of every direction in the cone.
    fn pdf(&self) -> f32 {
        (1.0 / (2.0 * std::f64::consts::PI * self.one_minus_cos_max)) as f32
    }

    /// A direction uniform in the cone and the point where it meets the sphere.
    fn sample(&self, p: Vec3, c: Vec3, r: f32, u: Vec2) -> (Vec3, Vec3) {
        let to_c = (c - p).as_dvec3();
        let dist = to_c.length();
        let w = to_c / dist;
        // cos θ = 1 − u (1 − cos θmax); sin θ from the same product to keep precision.
        let x = f64::from(u.x) * self.one_minus_cos_max;
        let cos_t = 1.0 - x;
        let sin_t = (x * (2.0 - x)).max(0.0).sqrt();
        let phi = 2.0 * std::f64::consts::PI * f64::from(u.y);
        let frame = Frame::from_normal(w.as_vec3());
        let local = Vec3::new(
            (sin_t * phi.cos()) as f32,
            (sin_t * phi.sin()) as f32,
            cos_t as f32,
        );
        let wi = frame.to_world(local).normalize();
        // The nearer intersection of p + t wi with the sphere (clamped to the tangent point).
        let wi64 = wi.as_dvec3();
        let b = wi64.dot(to_c);
        let disc = (b * b - (dist * dist - f64::from(r) * f64::from(r))).max(0.0);
        let t = b - disc.sqrt();
        (wi, (p.as_dvec3() + t * wi64).as_vec3())
    }
}
