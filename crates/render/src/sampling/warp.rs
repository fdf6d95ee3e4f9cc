//! Warps from `[0,1)²` to disks, hemispheres, spheres, cones and triangles, each with its pdf (with
//! respect to area on the disk/triangle, solid angle on the sphere), as in pbrt-v4 §A.5 and Mitsuba 3's
//! `warp` namespace.

use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use glam::{Vec2, Vec3};

/// Shirley & Chiu's concentric map from `[0,1)²` to the unit disk (area-preserving, low distortion).
/// Density: uniform, pdf [`uniform_disk_pdf`] = 1/π with respect to area.
pub fn uniform_disk_concentric(u: Vec2) -> Vec2 {
    let o = 2.0 * u - Vec2::ONE;
    if o.x == 0.0 && o.y == 0.0 {
        return Vec2::ZERO;
    }
    let (r, theta) = if o.x.abs() > o.y.abs() {
        (o.x, FRAC_PI_4 * (o.y / o.x))
    } else {
        (o.y, FRAC_PI_2 - FRAC_PI_4 * (o.x / o.y))
    };
    r * Vec2::new(theta.cos(), theta.sin())
}

/// The area density of [`uniform_disk_concentric`]: 1/π.
pub fn uniform_disk_pdf() -> f32 {
    1.0 / PI
}

/// A cosine-weighted direction on the hemisphere around local +z (Malley's method: a uniform disk
/// point lifted onto the hemisphere). Density [`cosine_hemisphere_pdf`] = cos θ / π per steradian.
pub fn cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = uniform_disk_concentric(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
}

/// The solid-angle density of [`cosine_hemisphere`] for a direction with `cos θ = cos_theta`:
/// `max(cos θ, 0) / π`.
pub fn cosine_hemisphere_pdf(cos_theta: f32) -> f32 {
    cos_theta.max(0.0) / PI
}

/// A uniform direction on the hemisphere around local +z. Density [`uniform_hemisphere_pdf`].
pub fn uniform_hemisphere(u: Vec2) -> Vec3 {
    let z = u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// The solid-angle density of [`uniform_hemisphere`]: 1/(2π).
pub fn uniform_hemisphere_pdf() -> f32 {
    1.0 / (2.0 * PI)
}

/// A uniform direction on the unit sphere (Archimedes: z uniform in `[-1,1]`, φ uniform).
/// Density [`uniform_sphere_pdf`] = 1/(4π) per steradian.
pub fn uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// The solid-angle density of [`uniform_sphere`]: 1/(4π).
pub fn uniform_sphere_pdf() -> f32 {
    1.0 / (4.0 * PI)
}

/// A uniform direction in the cone around local +z with `cos θ ≥ cos_theta_max` (e.g. the cone a
/// sphere light subtends). Density [`uniform_cone_pdf`] = 1/(2π(1 − cos θmax)).
pub fn uniform_cone(u: Vec2, cos_theta_max: f32) -> Vec3 {
    let cos_theta = (1.0 - u.x) + u.x * cos_theta_max;
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta)
}

/// The solid-angle density of [`uniform_cone`]: 1/(2π(1 − cos θmax)).
pub fn uniform_cone_pdf(cos_theta_max: f32) -> f32 {
    1.0 / (2.0 * PI * (1.0 - cos_theta_max))
}

/// Uniform barycentrics `(b0, b1)` on a triangle (`b2 = 1 − b0 − b1`), by the square-root map
/// (pbrt-v3 §13.6.5): `b0 = 1 − √u₀`, `b1 = u₁√u₀`. The density is 1/area of the triangle.
pub fn uniform_triangle(u: Vec2) -> (f32, f32) {
    let su0 = u.x.sqrt();
    (1.0 - su0, u.y * su0)
}
