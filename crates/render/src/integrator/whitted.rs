//! Whitted-style recursive ray tracing: the deterministic reflect/refract tree of the paper.

use crate::Color;
use crate::geometry::{Ray, SurfaceHit, spawn_ray, spawn_ray_to};
use crate::light::Light;
use crate::sampling::Sampler;
use crate::scene::Scene;
use glam::Vec3;
use std::f32::consts::FRAC_1_PI;

pub(super) fn radiance(
    scene: &Scene,
    ray: &Ray,
    t_max: f32,
    max_depth: u32,
    sampler: &mut Sampler,
    rays: &mut u64,
) -> Color {
    trace(scene, ray, t_max, 0, max_depth, sampler, rays)
}

fn trace(
    scene: &Scene,
    ray: &Ray,
    t_max: f32,
    depth: u32,
    max_depth: u32,
    sampler: &mut Sampler,
    rays: &mut u64,
) -> Color {
    *rays += 1;
    let Some(hit) = scene.intersect(ray, t_max) else {
        return scene
            .environment()
            .map(|l| l.environment_radiance(ray.d))
            .sum();
    };
    let d = ray.d;
    let mut l = emitted(scene, &hit, d);
    let material = scene.material(&hit);
    if let Some(rho) = material.diffuse_reflectance(d, &hit) {
        l += rho * FRAC_1_PI * direct(scene, &hit, d, sampler, rays);
    }
    if depth + 1 < max_depth {
        for b in material.branches(d, &hit) {
            if b.weight.max_element() > 0.0 {
                let next = spawn_ray(&hit, b.wi);
                l += b.weight
                    * trace(
                        scene,
                        &next,
                        f32::INFINITY,
                        depth + 1,
                        max_depth,
                        sampler,
                        rays,
                    );
            }
        }
    }
    l
}

/// Radiance emitted towards the viewer by an area light that was hit on its front.
fn emitted(scene: &Scene, hit: &SurfaceHit, d: Vec3) -> Color {
    match scene.area_light(hit) {
        Some((_, Light::Area { radiance, .. })) if d.dot(hit.ng) < 0.0 => *radiance,
        _ => Color::ZERO,
    }
}

/// Σ over point, directional and area lights of Li · cos θ (one shadow ray each; area lights are
/// sampled once per camera sample, so they converge with the sample count).
fn direct(
    scene: &Scene,
    hit: &SurfaceHit,
    d: Vec3,
    sampler: &mut Sampler,
    rays: &mut u64,
) -> Color {
    let n = if hit.ns.dot(hit.ng) < 0.0 {
        -hit.ns
    } else {
        hit.ns
    };
    let mut sum = Color::ZERO;
    for light in scene.lights() {
        if light.is_environment() {
            continue; // classic Whitted: no light from the sky on diffuse surfaces
        }
        let u = sampler.next_2d().extend(sampler.next_1d());
        let Some(ls) = light.sample(hit.p, u, scene.geometry().shapes()) else {
            continue;
        };
        let cos = ls.wi.dot(n);
        if cos <= 0.0 || ls.wi.dot(hit.ng) <= 0.0 || -d.dot(hit.ng) <= 0.0 {
            continue;
        }
        let (shadow, t) = match ls.point {
            Some(p) => spawn_ray_to(hit, p),
            None => (spawn_ray(hit, ls.wi), f32::INFINITY),
        };
        *rays += 1;
        if !scene.occluded(&shadow, t) {
            sum += ls.radiance * (cos / ls.pdf);
        }
    }
    sum
}
