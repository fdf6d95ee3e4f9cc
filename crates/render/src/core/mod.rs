//! What every other part of the renderer builds on: rays and rounding-error helpers, bounding boxes,
//! surface hits and robust ray spawning, orthonormal frames, in-memory images and a clock.
//!
//! Owns no policy: nothing here knows shapes, materials, lights or files.

pub mod bounds;
pub mod clock;
pub mod frame;
pub mod hit;
pub mod image;
pub mod ray;

pub use bounds::Aabb;
pub use frame::Frame;
pub use hit::{
    SHADOW_EPSILON, SurfaceHit, offset_ray_origin, spawn_ray, spawn_ray_to, spawn_ray_to_hit,
};
pub use image::Image;
pub use ray::{MACHINE_EPSILON, Ray, gamma, next_float_down, next_float_up};
