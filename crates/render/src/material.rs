//! Materials (BSDFs): how light scatters where a ray meets a surface.
//!
//! Directions follow the optics core's convention at the boundary: `d` is the ray's direction, travelling
//! *towards* the surface (the paper's `i`); sampled directions `wi` travel *away* from it. Dielectric,
//! conductor and mirror weights come from `snell_optics` through one [`snell_optics::Interface`] per hit.
//!
//! As in Mitsuba 3, `diffuse` and `conductor` are one-sided: seen from the back (against the geometric
//! normal) they are black; wrap them in [`Material::TwoSided`] to use both sides. Dielectrics are two-sided
//! by nature: the side decides which index is η1.

mod conductor;
mod dielectric;
mod diffuse;
mod thin;

pub use conductor::Conductor;
pub use dielectric::Dielectric;
pub use diffuse::Diffuse;
pub use thin::ThinDielectric;

use crate::Color;
use crate::geometry::SurfaceHit;
use glam::{Vec2, Vec3};

/// One direction chosen by [`Material::sample`].
#[derive(Clone, Copy, Debug)]
pub struct BsdfSample {
    /// The new direction, travelling away from the surface.
    pub wi: Vec3,
    /// f · |cos θ| / pdf: what the path throughput is multiplied by.
    pub weight: Color,
    /// The solid-angle pdf of `wi`; for a delta lobe the discrete probability of choosing it.
    pub pdf: f32,
    /// True when `wi` was chosen from a delta (perfectly specular) lobe.
    pub delta: bool,
    /// η2/η1 when the ray was refracted into the other medium, 1 otherwise; a path's product of these,
    /// squared, undoes the (η1/η2)² radiance scaling so Russian roulette is not skewed by it.
    pub eta: f32,
}

/// A specular branch for the Whitted integrator: a direction and the weight of the radiance it brings.
#[derive(Clone, Copy, Debug)]
pub struct Branch {
    /// The direction, travelling away from the surface.
    pub wi: Vec3,
    /// Fresnel weight (R, or T with the (η1/η2)² radiance scaling) times the material's tint.
    pub weight: Color,
}

/// A surface's scattering model.
#[derive(Clone, Debug)]
pub enum Material {
    /// Lambertian reflection.
    Diffuse(Diffuse),
    /// A perfect mirror, or a smooth metal with a complex index per RGB channel.
    Conductor(Conductor),
    /// A smooth boundary between two dielectrics (glass, water) with a chosen Fresnel model.
    Dielectric(Dielectric),
    /// A thin pane: reflection and straight transmission with the interreflections summed.
    ThinDielectric(ThinDielectric),
    /// Uses the inner material on both sides, flipping the normals on the back.
    TwoSided(Box<Material>),
}

impl Material {
    /// True when every lobe is a delta lobe: no direct-light sampling is useful.
    pub fn is_delta(&self) -> bool {
        match self {
            Material::Diffuse(_) => false,
            Material::TwoSided(m) => m.is_delta(),
            _ => true,
        }
    }

    /// Samples a scattered direction for a ray travelling along `d` that hit at `hit`, with random
    /// numbers `u1` (lobe choice) and `u2` (direction). `None` when the path ends (black, absorbed,
    /// grazing, or a zero pdf): never a NaN weight.
    pub fn sample(&self, d: Vec3, hit: &SurfaceHit, u1: f32, u2: Vec2) -> Option<BsdfSample> {
        match self {
            Material::Diffuse(m) => m.sample(d, hit, u2),
            Material::Conductor(m) => m.sample(d, hit),
            Material::Dielectric(m) => m.sample(d, hit, u1),
            Material::ThinDielectric(m) => m.sample(d, hit, u1),
            Material::TwoSided(m) => m.sample(d, &front_facing(d, hit), u1, u2),
        }
    }

    /// f · |cos θ| for light arriving from `wi` and leaving towards −`d` (zero for delta lobes).
    pub fn eval(&self, d: Vec3, wi: Vec3, hit: &SurfaceHit) -> Color {
        match self {
            Material::Diffuse(m) => m.eval(d, wi, hit),
            Material::TwoSided(m) => m.eval(d, wi, &front_facing(d, hit)),
            _ => Color::ZERO,
        }
    }

    /// The solid-angle pdf with which [`Material::sample`] picks `wi` (zero for delta lobes).
    pub fn pdf(&self, d: Vec3, wi: Vec3, hit: &SurfaceHit) -> f32 {
        match self {
            Material::Diffuse(m) => m.pdf(d, wi, hit),
            Material::TwoSided(m) => m.pdf(d, wi, &front_facing(d, hit)),
            _ => 0.0,
        }
    }

    /// The deterministic specular branches the Whitted integrator follows (none for diffuse).
    pub fn branches(&self, d: Vec3, hit: &SurfaceHit) -> Vec<Branch> {
        match self {
            Material::Diffuse(_) => Vec::new(),
            Material::Conductor(m) => m.branches(d, hit),
            Material::Dielectric(m) => m.branches(d, hit),
            Material::ThinDielectric(m) => m.branches(d, hit),
            Material::TwoSided(m) => m.branches(d, &front_facing(d, hit)),
        }
    }

    /// The diffuse reflectance at the hit, for Whitted's direct lighting (`None` if not diffuse).
    pub fn diffuse_reflectance(&self, d: Vec3, hit: &SurfaceHit) -> Option<Color> {
        match self {
            Material::Diffuse(m) => m.reflectance_if_front(d, hit),
            Material::TwoSided(m) => m.diffuse_reflectance(d, &front_facing(d, hit)),
            _ => None,
        }
    }
}

/// The hit with its normals flipped so that the ray arrives on the front side.
fn front_facing(d: Vec3, hit: &SurfaceHit) -> SurfaceHit {
    let mut h = *hit;
    if d.dot(h.ng) > 0.0 {
        h.ng = -h.ng;
        h.ns = -h.ns;
    }
    h
}

/// The shading normal made consistent with the geometric normal's side (`ns · ng ≥ 0`).
#[inline]
pub(crate) fn shading_normal(hit: &SurfaceHit) -> Vec3 {
    if hit.ns.dot(hit.ng) < 0.0 {
        -hit.ns
    } else {
        hit.ns
    }
}
