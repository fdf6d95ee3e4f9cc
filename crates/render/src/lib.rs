//! # snell-render
//!
//! A multithreaded ray tracer built on [`snell_optics`]: shapes and triangle meshes under a BVH, a
//! perspective or thin-lens camera, diffuse, mirror, conductor and dielectric materials, point, area,
//! directional and environment lights, and two integrators: `whitted` (the deterministic reflect/refract
//! tree the paper assumes) and `path` (an unbiased path tracer with next-event estimation and MIS).
//!
//! Every reflection, refraction and Fresnel weight comes from `snell_optics` through its per-hit
//! [`snell_optics::Interface`]. This crate knows nothing of scene file formats: scenes are built with its
//! API (see `crates/scene` for Mitsuba XML).

#![warn(missing_docs)]

pub mod accel;
pub mod bvh;
pub mod camera;
pub mod driver;
pub mod error;
pub mod film;
pub mod filter;
pub mod geometry;
pub mod image_io;
pub mod integrator;
pub mod light;
pub mod material;
pub mod mesh;
pub mod sampling;
pub mod scene;
pub mod shape;
pub mod showcase;
pub mod texture;

pub use error::RenderError;

/// Linear RGB radiance, reflectance or throughput.
pub type Color = glam::Vec3;
