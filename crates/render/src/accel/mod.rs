//! The scene's geometry: every shape's primitives (each triangle, each analytic shape) under one
//! 8-wide [`WideBvh`], answering closest-hit and shadow (any-hit) queries.
//!
//! Primitive ids are global: shape 0's primitives first (a mesh's triangles in order, an analytic shape
//! one id), then shape 1's, and so on. Triangle vertices are copied into the BVH's leaf packets, so a
//! leaf reads its triangles from contiguous memory without an index indirection; analytic shapes are
//! "other" primitives of the BVH, intersected here through [`Slot`].
//!
//! [`Instance`]s (`instance.rs`, Mitsuba's `shapegroup` + `instance`) follow the shapes, one primitive
//! id each ("other" primitives too): the top level of a two-level structure whose lower level is each
//! group's own `Geometry`.

use glam::Vec3;

pub mod bvh;
pub mod instance;
mod pages;
pub mod simd;
pub mod triangles;
pub mod wide;

use crate::RenderError;
use crate::core::{Aabb, Ray, SurfaceHit};
use crate::shape::{Shape, TriangleRay, intersect_triangle};
use bvh::Bvh;
pub use instance::{Instance, ShapeGroup};
pub use simd::SimdPath;
use wide::{Found, FoundKind, Prim, WideBvh};

/// A non-triangle primitive, by its BVH payload.
#[derive(Clone, Copy, Debug)]
enum Slot {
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
    bvh: WideBvh,
    /// Non-triangle primitives; a BVH "other" primitive's payload indexes this.
    others: Vec<Slot>,
    instances: Vec<Instance>,
}

/// A primitive as the brute-force reference reads it from the shapes: `(id, shape, local index,
/// triangle vertices or None for an analytic shape)`.
type ShapePrim = (u32, usize, usize, Option<[Vec3; 3]>);

/// A primitive while building.
enum BuildPrim {
    Triangle([Vec3; 3]),
    Other(u32),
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
        let mut prims: Vec<BuildPrim> = Vec::with_capacity(total);
        let mut others = Vec::new();
        for (s, shape) in shapes.iter().enumerate() {
            prim_start.push(prims.len() as u32);
            if shape.is_mesh() {
                prims.extend(
                    (0..shape.primitive_count())
                        .filter_map(|i| shape.triangle(i).map(BuildPrim::Triangle)),
                );
            } else {
                prims.push(BuildPrim::Other(others.len() as u32));
                others.push(Slot::Analytic(s as u32));
            }
        }
        prim_start.push(prims.len() as u32);
        for i in (0..instances.len() as u32).filter(|&i| !instances[i as usize].bounds().is_empty())
        {
            prims.push(BuildPrim::Other(others.len() as u32));
            others.push(Slot::Instance(i));
        }
        let bounds: Vec<Aabb> = prims
            .iter()
            .map(|p| match *p {
                BuildPrim::Triangle(t) => Aabb::from_points(t),
                BuildPrim::Other(o) => match others[o as usize] {
                    Slot::Analytic(s) => shapes[s as usize].bounds(),
                    Slot::Instance(i) => instances[i as usize].bounds(),
                },
            })
            .collect();
        let bvh = WideBvh::build(&bounds, |i| match prims[i as usize] {
            BuildPrim::Triangle(t) => Prim::Triangle(t),
            BuildPrim::Other(o) => Prim::Other(o),
        });
        Ok(Geometry {
            shapes,
            prim_start,
            bvh,
            others,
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
        self.bvh.primitive_count()
    }

    /// The BVH (for diagnostics).
    pub fn bvh(&self) -> &WideBvh {
        &self.bvh
    }

    /// Bytes held by the acceleration structure: BVH nodes and packets (with the triangles' vertex
    /// copies) and the other-primitive table (the shapes' own vertex arrays are not counted).
    pub fn accel_memory_bytes(&self) -> usize {
        self.bvh.memory_bytes()
            + self.others.len() * size_of::<Slot>()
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

    /// Distance to the non-triangle primitive with `payload`, if below `t_max`.
    #[inline(always)]
    fn other_t(&self, payload: u32, ray: &Ray, t_max: f32) -> Option<f32> {
        match self.others[payload as usize] {
            Slot::Analytic(s) => self.shapes[s as usize].intersect_analytic(ray, t_max),
            Slot::Instance(i) => self.instances[i as usize].intersect_t(ray, t_max),
        }
    }

    /// The hit record of what the traversal found.
    #[inline]
    fn finish(&self, found: Found, ray: &Ray) -> Option<SurfaceHit> {
        if let FoundKind::Other(payload) = found.kind
            && let Slot::Instance(i) = self.others[payload as usize]
        {
            return self.instances[i as usize].hit(ray, f32::INFINITY, found.prim);
        }
        let (s, local) = self.locate(found.prim);
        let shape = &self.shapes[s];
        // Recompute the winner exactly as during traversal (the packet test and the scalar test give
        // the same bits) to get its barycentrics / hit record. The distance does not depend on t_max
        // (for analytic shapes the winner is the smallest positive root either way), so the
        // recomputation runs unbounded and cannot lose the hit to rounding.
        let hit = match found.kind {
            FoundKind::Triangle { packet, lane } => {
                let v = self.bvh.packet(packet).triangle(lane as usize);
                let (t, b) = intersect_triangle(&TriangleRay::new(ray), &v, f32::INFINITY)?;
                shape.hit_triangle(local, &v, t, b, s as u32, found.prim)
            }
            FoundKind::Other(payload) => match self.others[payload as usize] {
                Slot::Analytic(_) => shape.hit_analytic(ray, f32::INFINITY, s as u32, found.prim),
                Slot::Instance(_) => None, // handled above
            },
        };
        debug_assert!(hit.is_none_or(|h| h.t == found.t));
        hit
    }

    /// Closest intersection with `0 < t < t_max` (on exact ties the lowest primitive id).
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<SurfaceHit> {
        self.intersect_on(SimdPath::auto(), ray, t_max)
    }

    /// [`Geometry::intersect`] on a given SIMD path (every path gives the same result).
    pub fn intersect_on(&self, path: SimdPath, ray: &Ray, t_max: f32) -> Option<SurfaceHit> {
        let found = self.bvh.closest(path, ray, t_max, |payload, _, r, t| {
            self.other_t(payload, r, t)
        })?;
        self.finish(found, ray)
    }

    /// The distance of the closest intersection with `0 < t < t_max`, without its hit record (what an
    /// instance's nested traversal needs).
    pub fn intersect_t(&self, ray: &Ray, t_max: f32) -> Option<f32> {
        self.bvh
            .closest(SimdPath::auto(), ray, t_max, |payload, _, r, t| {
                self.other_t(payload, r, t)
            })
            .map(|f| f.t)
    }

    /// Whether anything lies on the ray within `0 < t < t_max` (shadow rays).
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        self.occluded_on(SimdPath::auto(), ray, t_max)
    }

    /// [`Geometry::occluded`] on a given SIMD path.
    pub fn occluded_on(&self, path: SimdPath, ray: &Ray, t_max: f32) -> bool {
        self.bvh.any(path, ray, t_max, |payload, _, r, t| {
            self.other_t(payload, r, t)
        })
    }

    /// Every hit with `t0 < t < t1` on the direct shapes `shapes` (indices into [`Geometry::shapes`],
    /// each with an optional [`Bvh`] over its primitives' bounds), in no particular order, found by
    /// testing each primitive whose box the segment touches: the coincident surfaces of touching
    /// nested volumes, which one closest-hit query cannot list (the nearest hides the others at the
    /// same distance). With a shape's `Bvh` only the leaves the segment's box overlaps are tested;
    /// without one every primitive is, so leave it out only for small shapes.
    pub fn hits_on_shapes(
        &self,
        ray: &Ray,
        t0: f32,
        t1: f32,
        shapes: &[(u32, Option<&Bvh>)],
        out: &mut Vec<SurfaceHit>,
    ) {
        let seg = Aabb::from_corners(ray.at(t0.max(0.0)), ray.at(t1));
        let start = Ray::new(ray.at(t0.max(0.0)), ray.d);
        let span = t1 - t0.max(0.0);
        let tr = TriangleRay::new(&start);
        let overlaps = |b: &Aabb| b.min.cmple(seg.max).all() && seg.min.cmple(b.max).all();
        let mut stack: Vec<usize> = Vec::new();
        for &(s, index) in shapes {
            let Some(shape) = self.shapes.get(s as usize) else {
                continue;
            };
            if !overlaps(&shape.bounds()) {
                continue;
            }
            let first = self.prim_start[s as usize];
            let n = (self.prim_start[s as usize + 1] - first) as usize;
            let mut test = |l: usize| {
                let hit = match shape.triangle(l) {
                    // Most triangles lie nowhere near the short segment: a box test first.
                    Some(v)
                        if v[0].min(v[1]).min(v[2]).cmpgt(seg.max).any()
                            || v[0].max(v[1]).max(v[2]).cmplt(seg.min).any() =>
                    {
                        None
                    }
                    Some(v) => intersect_triangle(&tr, &v, span)
                        .and_then(|(t, b)| shape.hit_triangle(l, &v, t, b, s, first + l as u32)),
                    None => shape.hit_analytic(&start, span, s, first + l as u32),
                };
                if let Some(mut h) = hit {
                    h.t += t0.max(0.0);
                    out.push(h);
                }
            };
            match index {
                Some(bvh) if bvh.node_count() > 0 => {
                    stack.clear();
                    stack.push(0);
                    while let Some(i) = stack.pop() {
                        let node = bvh.node(i);
                        if !overlaps(&node.bounds()) {
                            continue;
                        }
                        if node.is_leaf() {
                            let (o, c) = (node.offset as usize, node.count as usize);
                            for &l in &bvh.prim_indices()[o..o + c] {
                                if (l as usize) < n {
                                    test(l as usize);
                                }
                            }
                        } else {
                            stack.push(node.offset as usize);
                            stack.push(node.offset as usize + 1);
                        }
                    }
                }
                Some(_) | None => (0..n).for_each(&mut test),
            }
        }
    }

    /// A [`Bvh`] over the primitives of shape `s` (for [`Geometry::hits_on_shapes`]).
    pub fn shape_index(shape: &Shape) -> Bvh {
        let bounds: Vec<Aabb> = (0..shape.primitive_count())
            .map(|i| shape.primitive_bounds(i))
            .collect();
        Bvh::build(&bounds)
    }

    /// Every primitive straight from the shapes, in id order.
    fn shape_prims(&self) -> impl Iterator<Item = ShapePrim> + '_ {
        self.shapes.iter().enumerate().flat_map(move |(s, shape)| {
            let start = self.prim_start[s];
            let n = self.prim_start[s + 1] - start;
            (0..n).map(move |l| (start + l, s, l as usize, shape.triangle(l as usize)))
        })
    }

    /// [`Geometry::intersect`] by testing every primitive in id order, straight from the shapes (for
    /// tests).
    pub fn intersect_brute_force(&self, ray: &Ray, t_max: f32) -> Option<SurfaceHit> {
        let tr = TriangleRay::new(ray);
        let mut best: Option<(ShapePrim, f32)> = None;
        for (prim, s, l, tri) in self.shape_prims() {
            let bound = best.map_or(t_max, |b| b.1);
            let t = match tri {
                Some(v) => intersect_triangle(&tr, &v, bound).map(|h| h.0),
                None => self.shapes[s].intersect_analytic(ray, bound),
            };
            // Strictly closer only: in id order, the lowest id wins exact ties.
            if let Some(t) = t {
                best = Some(((prim, s, l, tri), t));
            }
        }
        // Instances after the shapes, in id order.
        let mut best_instance: Option<(u32, usize, f32)> = None;
        for (k, i) in self.instance_prims() {
            let bound = best.map_or(t_max, |b| b.1);
            let bound = best_instance.map_or(bound, |b| b.2);
            if let Some(t) = self.instances[i].intersect_t(ray, bound) {
                best_instance = Some((k, i, t));
            }
        }
        if let Some((prim, i, _)) = best_instance {
            return self.instances[i].hit(ray, f32::INFINITY, prim);
        }
        let ((prim, s, l, tri), _) = best?;
        let shape = &self.shapes[s];
        match tri {
            Some(v) => {
                let (t, b) = intersect_triangle(&tr, &v, f32::INFINITY)?;
                shape.hit_triangle(l, &v, t, b, s as u32, prim)
            }
            None => shape.hit_analytic(ray, f32::INFINITY, s as u32, prim),
        }
    }

    /// [`Geometry::occluded`] by testing every primitive (for tests).
    pub fn occluded_brute_force(&self, ray: &Ray, t_max: f32) -> bool {
        let tr = TriangleRay::new(ray);
        self.shape_prims().any(|(_, s, _, tri)| match tri {
            Some(v) => intersect_triangle(&tr, &v, t_max).is_some(),
            None => self.shapes[s].intersect_analytic(ray, t_max).is_some(),
        }) || self
            .instance_prims()
            .any(|(_, i)| self.instances[i].occluded(ray, t_max))
    }

    /// The instances that are primitives (non-empty groups), with their global primitive ids.
    fn instance_prims(&self) -> impl Iterator<Item = (u32, usize)> + '_ {
        let first = *self.prim_start.last().unwrap_or(&0);
        self.instances
            .iter()
            .enumerate()
            .filter(|(_, inst)| !inst.bounds().is_empty())
            .enumerate()
            .map(move |(k, (i, _))| (first + k as u32, i))
    }
}
