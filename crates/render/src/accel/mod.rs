//! The scene's geometry: every shape's primitives (each triangle, each analytic shape) under one
//! [`Bvh`], answering closest-hit and shadow (any-hit) queries.
//!
//! Primitive ids are global: shape 0's primitives first (a mesh's triangles in order, an analytic shape
//! one id), then shape 1's, and so on. Triangle vertices are copied in BVH leaf order ("slots"), so a
//! leaf reads its triangles from contiguous memory without an index indirection.
//!
//! [`Instance`]s (`instance.rs`, Mitsuba's `shapegroup` + `instance`) follow the shapes, one primitive
//! id each: the top level of a two-level structure whose lower level is each group's own `Geometry`.

use glam::Vec3;

pub mod bvh;
pub mod instance;
pub mod triangles;

pub use instance::{Instance, ShapeGroup};

use crate::RenderError;
use crate::core::{Aabb, Ray, SurfaceHit};
use crate::shape::{Shape, TriangleRay, intersect_triangle};
use bvh::Bvh;

/// A primitive in slot order.
#[derive(Clone, Copy, Debug)]
enum Slot {
    /// World-space triangle vertices.
    Triangle([Vec3; 3]),
    /// An analytic shape, by index.
    Analytic(u32),
    /// An instance of a shape group, by index into `Geometry::instances`.
    Instance(u32),
}

/// All shapes of a scene under one BVH.
#[derive(Clone, Debug)]
pub struct Geometry {
    shapes: Vec<Shape>,
    /// `prim_start[s]` = first global primitive id of shape `s`; one extra entry at the end.
    prim_start: Vec<u32>,
    bvh: Bvh,
    slots: Vec<Slot>,
    instances: Vec<Instance>,
}

impl Geometry {
    /// Flatten the shapes' primitives and build the BVH.
    pub fn new(shapes: Vec<Shape>) -> Result<Geometry, RenderError> {
        Geometry::with_instances(shapes, Vec::new())
    }

    /// [`Geometry::new`] with instances of shape groups after the shapes, one primitive each (global
    /// primitive ids after the shapes', in order; an instance of an empty group has none).
    pub fn with_instances(
        shapes: Vec<Shape>,
        instances: Vec<Instance>,
    ) -> Result<Geometry, RenderError> {
        let total: usize =
            shapes.iter().map(Shape::primitive_count).sum::<usize>() + instances.len();
        if total > u32::MAX as usize / 2 || shapes.len() > u32::MAX as usize / 2 {
            return Err(RenderError::invalid(
                "primitive count",
                total,
                "fewer than 2³¹ primitives",
            ));
        }
        let mut prim_start = Vec::with_capacity(shapes.len() + 1);
        let mut prims: Vec<Slot> = Vec::with_capacity(total);
        for (s, shape) in shapes.iter().enumerate() {
            prim_start.push(prims.len() as u32);
            if shape.is_mesh() {
                prims.extend(
                    (0..shape.primitive_count())
                        .filter_map(|i| shape.triangle(i).map(Slot::Triangle)),
                );
            } else {
                prims.push(Slot::Analytic(s as u32));
            }
        }
        prim_start.push(prims.len() as u32);
        prims.extend(
            (0..instances.len() as u32)
                .filter(|&i| !instances[i as usize].bounds().is_empty())
                .map(Slot::Instance),
        );
        let bounds: Vec<Aabb> = prims
            .iter()
            .map(|p| match *p {
                Slot::Triangle(t) => Aabb::from_points(t),
                Slot::Analytic(s) => shapes[s as usize].bounds(),
                Slot::Instance(i) => instances[i as usize].bounds(),
            })
            .collect();
        let centroids: Vec<Vec3> = bounds.iter().map(Aabb::centroid).collect();
        let bvh = Bvh::build(&bounds, &centroids);
        drop(bounds);
        drop(centroids);
        let slots = bvh
            .prim_indices()
            .iter()
            .map(|&p| prims[p as usize])
            .collect();
        Ok(Geometry {
            shapes,
            prim_start,
            bvh,
            slots,
            instances,
        })
    }

    /// The instances, in the order given to [`Geometry::with_instances`].
    pub fn instances(&self) -> &[Instance] {
        &self.instances
    }

    /// The shapes, in the order given to [`Geometry::new`].
    pub fn shapes(&self) -> &[Shape] {
        &self.shapes
    }

    /// World bounds of everything.
    pub fn bounds(&self) -> Aabb {
        self.bvh.bounds()
    }

    /// Number of primitives (triangles, analytic shapes and instances).
    pub fn primitive_count(&self) -> usize {
        self.slots.len()
    }

    /// The BVH (for diagnostics).
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// Bytes held by the acceleration structure: BVH nodes, primitive index array and the slot-ordered
    /// triangle copies (the shapes' own vertex arrays are not counted).
    pub fn accel_memory_bytes(&self) -> usize {
        self.bvh.memory_bytes()
            + self.slots.len() * size_of::<Slot>()
            + self
                .instances
                .iter()
                .map(Instance::memory_bytes)
                .sum::<usize>()
    }

    /// Shape index and local primitive index of global primitive `prim` (a shape's primitive; an
    /// instance's hit reports the instance's id in `prim`, and the group shape's id in `shape`).
    #[inline]
    pub fn locate(&self, prim: u32) -> (usize, usize) {
        let s = self.prim_start.partition_point(|&start| start <= prim) - 1;
        (s, (prim - self.prim_start[s]) as usize)
    }

    #[inline(always)]
    fn slot_t(&self, slot: &Slot, tr: &TriangleRay, ray: &Ray, t_max: f32) -> Option<f32> {
        match slot {
            Slot::Triangle(v) => intersect_triangle(tr, v, t_max).map(|h| h.0),
            Slot::Analytic(s) => self.shapes[*s as usize].intersect_analytic(ray, t_max),
            Slot::Instance(i) => self.instances[*i as usize].intersect_t(ray, t_max),
        }
    }

    #[inline(always)]
    fn slot_occluded(&self, slot: &Slot, tr: &TriangleRay, ray: &Ray, t_max: f32) -> bool {
        match slot {
            Slot::Instance(i) => self.instances[*i as usize].occluded(ray, t_max),
            Slot::Triangle(_) | Slot::Analytic(_) => self.slot_t(slot, tr, ray, t_max).is_some(),
        }
    }

    #[inline]
    fn finish(
        &self,
        prim: u32,
        slot: &Slot,
        tr: &TriangleRay,
        ray: &Ray,
        t_max: f32,
    ) -> Option<SurfaceHit> {
        if let Slot::Instance(i) = slot {
            return self.instances[*i as usize].hit(ray, t_max, prim);
        }
        let (s, local) = self.locate(prim);
        let shape = &self.shapes[s];
        match slot {
            Slot::Triangle(v) => {
                let (t, b) = intersect_triangle(tr, v, t_max)?;
                shape.hit_triangle(local, v, t, b, s as u32, prim)
            }
            Slot::Analytic(_) => shape.hit_analytic(ray, t_max, s as u32, prim),
            Slot::Instance(_) => None,
        }
    }

    /// Closest intersection with `0 < t < t_max`.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<SurfaceHit> {
        let tr = TriangleRay::new(ray);
        let slots = &self.slots[..];
        let (slot, t) = self
            .bvh
            .traverse_slots(ray, t_max, |i, r, t| self.slot_t(&slots[i], &tr, r, t))?;
        let prim = self.bvh.prim_indices()[slot];
        // Recompute the winner exactly as during traversal to get its barycentrics / hit record. The
        // distance does not depend on t_max (for analytic shapes the winner is the smallest positive
        // root either way), so the recomputation runs unbounded and cannot lose the hit to rounding.
        let hit = self.finish(prim, &slots[slot], &tr, ray, f32::INFINITY);
        debug_assert!(hit.is_none_or(|h| h.t == t));
        hit
    }

    /// The distance of the closest intersection with `0 < t < t_max`, without its hit record (what an
    /// instance's nested traversal needs).
    pub fn intersect_t(&self, ray: &Ray, t_max: f32) -> Option<f32> {
        let tr = TriangleRay::new(ray);
        let slots = &self.slots[..];
        self.bvh
            .traverse_slots(ray, t_max, |i, r, t| self.slot_t(&slots[i], &tr, r, t))
            .map(|(_, t)| t)
    }

    /// Whether anything lies on the ray within `0 < t < t_max` (shadow rays).
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        let tr = TriangleRay::new(ray);
        let slots = &self.slots[..];
        self.bvh.any_hit_slots(ray, t_max, |i, r, t| {
            self.slot_occluded(&slots[i], &tr, r, t)
        })
    }

    /// [`Geometry::intersect`] by testing every primitive in id order (for tests).
    pub fn intersect_brute_force(&self, ray: &Ray, t_max: f32) -> Option<SurfaceHit> {
        let tr = TriangleRay::new(ray);
        let mut best: Option<(u32, usize, f32)> = None;
        let mut best_t = t_max;
        for (slot, &prim) in self.bvh.prim_indices().iter().enumerate() {
            if let Some(t) = self.slot_t(&self.slots[slot], &tr, ray, best_t) {
                // Lowest id on exact ties, independent of the BVH order.
                let better = match best {
                    None => true,
                    Some((bp, _, bt)) => t < bt || (t == bt && prim < bp),
                };
                if better && t <= best_t {
                    best = Some((prim, slot, t));
                    best_t = t;
                }
            }
        }
        let (prim, slot, _) = best?;
        self.finish(prim, &self.slots[slot], &tr, ray, f32::INFINITY)
    }

    /// [`Geometry::occluded`] by testing every primitive (for tests).
    pub fn occluded_brute_force(&self, ray: &Ray, t_max: f32) -> bool {
        let tr = TriangleRay::new(ray);
        self.slots
            .iter()
            .any(|s| self.slot_occluded(s, &tr, ray, t_max))
    }
}
