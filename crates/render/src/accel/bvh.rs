//! A bounding volume hierarchy over arbitrary primitives, built with a binned surface-area heuristic
//! and traversed closest-first.
//!
//! The BVH knows only primitive bounds and centroids; intersection is a closure, so the same structure
//! serves triangles, analytic shapes or anything else (see [`super::Geometry`]).
//!
//! * **Build**: top-down, binned SAH (Wald 2007; pbrt-v4 §7.3.2) with [`SAH_BINS`] bins on all three
//!   axes, leaf/split decided by the SAH cost, at most [`MAX_LEAF_PRIMS`] primitives per leaf. Large
//!   subtrees are built in parallel with `rayon::join`.
//! * **Layout**: one flat array of 32-byte [`BvhNode`]s in depth-first order; the two children of an
//!   interior node are adjacent (`offset`, `offset + 1`, `offset` even) and share one 64-byte-aligned
//!   cache line, so each traversal step costs one cache miss; a leaf names a range of the primitive
//!   index array. Primitive data can be stored in that order ("slots") so leaves read memory contiguously.
//! * **Traversal**: a fixed-size stack (no allocation per ray), precomputed inverse direction, both
//!   children's boxes tested at their parent and the nearer visited first, stack entries skipped when
//!   their entry distance lies beyond the closest hit found so far.

use glam::{Vec3, Vec3A};

use crate::core::{Aabb, Ray, gamma};

/// `rayon::join` with the `parallel` feature, else both closures in turn on this thread.
#[cfg(feature = "parallel")]
use rayon::join;
#[cfg(not(feature = "parallel"))]
fn join<A, B>(a: impl FnOnce() -> A, b: impl FnOnce() -> B) -> (A, B) {
    (a(), b())
}

/// Number of SAH bins per axis.
pub const SAH_BINS: usize = 16;
/// Largest leaf the builder makes (unless primitives cannot be separated at all).
pub const MAX_LEAF_PRIMS: usize = 8;
/// Relative cost of one node traversal step (two child box tests) against one primitive
/// intersection; 2 measured best on a 1.3M-triangle mesh (1 gives 1.7 triangles per leaf).
const TRAVERSAL_COST: f32 = 2.0;
/// Subtrees with more primitives than this are built with `rayon::join`.
const PARALLEL_THRESHOLD: usize = 4096;
/// Traversal stack depth. The builder caps tree depth below it.
const STACK_SIZE: usize = 64;
const MAX_DEPTH: usize = STACK_SIZE - 2;

const FAR_SCALE: f32 = 1.0 + 2.0 * gamma(3);

/// One node: bounds and either two adjacent children or a range of primitive slots. 32 bytes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct BvhNode {
    /// Lower corner of the bounds.
    pub min: [f32; 3],
    /// Interior: index of the first child (the second is `offset + 1`). Leaf: first slot.
    pub offset: u32,
    /// Upper corner of the bounds.
    pub max: [f32; 3],
    /// Number of primitives for a leaf; 0 for an interior node.
    pub count: u32,
}

impl BvhNode {
    /// The node's bounds.
    pub fn bounds(&self) -> Aabb {
        Aabb {
            min: Vec3::from_array(self.min),
            max: Vec3::from_array(self.max),
        }
    }

    /// Whether the node is a leaf.
    pub fn is_leaf(&self) -> bool {
        self.count > 0
    }
}

/// Two sibling nodes in one cache line.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
struct NodePair([BvhNode; 2]);

/// A flat binned-SAH BVH.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    /// Node `i` is `pairs[i / 2].0[i % 2]`; node 0 is the root, node 1 unused.
    pairs: Vec<NodePair>,
    prim_indices: Vec<u32>,
}

/// Per-ray data for the box tests, computed once per ray.
#[derive(Clone, Copy)]
struct RayBoxData {
    o: Vec3A,
    inv_d: Vec3A,
}

impl RayBoxData {
    #[inline]
    fn new(ray: &Ray) -> Self {
        // Zero (or denormal) direction components would give 1/d = ±∞ and 0·∞ = NaN on slab
        // boundaries; ±f32::MAX keeps every product a number with the right sign.
        let inv = |d: f32| {
            let r = 1.0 / d;
            if r.is_finite() {
                r
            } else {
                f32::MAX.copysign(d)
            }
        };
        RayBoxData {
            o: Vec3A::from(ray.o),
            inv_d: Vec3A::new(inv(ray.d.x), inv(ray.d.y), inv(ray.d.z)),
        }
    }

    /// Entry distance of the node's box within `[0, t_max]`, or `None`.
    #[inline(always)]
    fn hit(&self, n: &BvhNode, t_max: f32) -> Option<f32> {
        let t_lo = (Vec3A::from_array(n.min) - self.o) * self.inv_d;
        let t_hi = (Vec3A::from_array(n.max) - self.o) * self.inv_d;
        // No NaN can arise (finite inverse direction), so plain comparisons suffice.
        let t_near = t_lo.min(t_hi).max_element();
        let t_near = if t_near > 0.0 { t_near } else { 0.0 };
        // pbrt-v4: enlarge the far distance by 1 + 2γ(3) so rounding never culls a grazed box.
        let t_far = t_lo.max(t_hi).min_element() * FAR_SCALE;
        let t_far = if t_far < t_max { t_far } else { t_max };
        if t_near <= t_far { Some(t_near) } else { None }
    }
}

struct BuildInput<'a> {
    bounds: &'a [Aabb],
    centroids: &'a [Vec3],
}

enum TmpNode {
    Leaf {
        bounds: Aabb,
        first: u32,
        count: u32,
    },
    Interior {
        bounds: Aabb,
        children: Box<[TmpNode; 2]>,
    },
}

impl TmpNode {
    fn bounds(&self) -> Aabb {
        match self {
            TmpNode::Leaf { bounds, .. } | TmpNode::Interior { bounds, .. } => *bounds,
        }
    }
}

#[derive(Clone, Copy)]
struct Bin {
    bounds: Aabb,
    count: u32,
}

impl Bvh {
    /// Build over primitives given by their bounds and centroids (same length). Primitive `i` is
    /// reported to traversal closures as id `i`.
    ///
    /// # Panics
    /// If the slices differ in length or hold more than `u32::MAX` primitives (a programming error:
    /// [`crate::accel::Geometry::new`] checks the count first).
    pub fn build(bounds: &[Aabb], centroids: &[Vec3]) -> Bvh {
        assert_eq!(
            bounds.len(),
            centroids.len(),
            "bounds and centroids differ in length"
        );
        assert!(bounds.len() <= u32::MAX as usize, "too many primitives");
        let mut prim_indices: Vec<u32> = (0..bounds.len() as u32).collect();
        if prim_indices.is_empty() {
            return Bvh::default();
        }
        let input = BuildInput { bounds, centroids };
        let root = build_rec(&input, &mut prim_indices, 0, 0);
        let mut pairs = Vec::with_capacity(bounds.len() / 2 + 1);
        pairs.push(NodePair([placeholder(); 2]));
        flatten(root, &mut pairs, 0);
        pairs.shrink_to_fit();
        Bvh {
            pairs,
            prim_indices,
        }
    }

    /// Number of node slots (including the unused slot 1 next to the root; 0 for an empty BVH).
    pub fn node_count(&self) -> usize {
        2 * self.pairs.len()
    }

    /// Node `i`; the root is node 0.
    #[inline(always)]
    pub fn node(&self, i: usize) -> &BvhNode {
        &self.pairs[i >> 1].0[i & 1]
    }

    /// All nodes in storage order (slot 1, next to the root, is an unused empty leaf).
    pub fn nodes(&self) -> impl Iterator<Item = &BvhNode> {
        self.pairs.iter().flat_map(|p| p.0.iter())
    }

    /// Primitive ids in slot order: leaf ranges index this array.
    pub fn prim_indices(&self) -> &[u32] {
        &self.prim_indices
    }

    /// Bounds of everything (empty for an empty BVH).
    pub fn bounds(&self) -> Aabb {
        self.pairs
            .first()
            .map_or(Aabb::empty(), |p| p.0[0].bounds())
    }

    /// Bytes of the node and index arrays.
    pub fn memory_bytes(&self) -> usize {
        self.pairs.len() * size_of::<NodePair>() + self.prim_indices.len() * size_of::<u32>()
    }

    /// Sum over nodes of surface area relative to the root (×1 for interior nodes, ×count for leaves):
    /// the SAH cost of the tree, for diagnostics.
    pub fn sah_cost(&self) -> f32 {
        let root = self.bounds().surface_area();
        if root <= 0.0 {
            return 0.0;
        }
        self.nodes()
            .filter(|n| n.is_leaf() || n.offset > 0)
            .map(|n| {
                let a = n.bounds().surface_area() / root;
                if n.is_leaf() {
                    a * n.count as f32
                } else {
                    a * TRAVERSAL_COST
                }
            })
            .sum()
    }

    /// Closest hit: `intersect(prim, ray, t_max)` returns the hit distance of primitive `prim` if it
    /// is below `t_max`. Returns the closest primitive and its distance.
    #[inline]
    pub fn traverse<F>(&self, ray: &Ray, t_max: f32, mut intersect: F) -> Option<(u32, f32)>
    where
        F: FnMut(u32, &Ray, f32) -> Option<f32>,
    {
        let idx = &self.prim_indices;
        self.traverse_slots(ray, t_max, |slot, r, t| intersect(idx[slot], r, t))
            .map(|(slot, t)| (idx[slot], t))
    }

    /// As [`Bvh::traverse`], but the closure receives the *slot* (position in
    /// [`Bvh::prim_indices`]), for callers that store primitive data in slot order.
    #[inline]
    pub fn traverse_slots<F>(&self, ray: &Ray, t_max: f32, intersect: F) -> Option<(usize, f32)>
    where
        F: FnMut(usize, &Ray, f32) -> Option<f32>,
    {
        self.traverse_core::<false, F>(ray, t_max, intersect)
    }

    /// Any hit within `t_max` (for shadow rays): stops at the first primitive for which
    /// `hit(prim, ray, t_max)` is true.
    #[inline]
    pub fn any_hit<F>(&self, ray: &Ray, t_max: f32, mut hit: F) -> bool
    where
        F: FnMut(u32, &Ray, f32) -> bool,
    {
        let idx = &self.prim_indices;
        self.any_hit_slots(ray, t_max, |slot, r, t| hit(idx[slot], r, t))
    }

    /// As [`Bvh::any_hit`], with slots instead of primitive ids.
    #[inline]
    pub fn any_hit_slots<F>(&self, ray: &Ray, t_max: f32, mut hit: F) -> bool
    where
        F: FnMut(usize, &Ray, f32) -> bool,
    {
        self.traverse_core::<true, _>(ray, t_max, |slot, r, t| hit(slot, r, t).then_some(t))
            .is_some()
    }

    /// The one traversal loop for closest and any hit. `intersect(slot, ray, t)` returns the distance of
    /// a hit closer than `t`. With `ANY` the first hit ends the traversal; otherwise the closest wins, the
    /// nearer child is visited first and stack entries beyond the closest hit so far are skipped.
    #[inline(always)]
    fn traverse_core<const ANY: bool, F>(
        &self,
        ray: &Ray,
        t_max: f32,
        mut intersect: F,
    ) -> Option<(usize, f32)>
    where
        F: FnMut(usize, &Ray, f32) -> Option<f32>,
    {
        let pairs = &self.pairs[..];
        let root = &pairs.first()?.0[0];
        let rd = RayBoxData::new(ray);
        let mut best_t = t_max;
        let mut best = None;
        rd.hit(root, best_t)?;
        let mut stack = [(0u32, 0f32); STACK_SIZE];
        let mut sp = 0usize;
        let mut node = root;
        loop {
            if node.count > 0 {
                let first = node.offset as usize;
                for slot in first..first + node.count as usize {
                    match intersect(slot, ray, best_t) {
                        Some(t) if ANY => return Some((slot, t)),
                        Some(t) if t < best_t => {
                            best_t = t;
                            best = Some(slot);
                        }
                        _ => {}
                    }
                }
            } else {
                let c = node.offset as usize;
                let [l, r] = &pairs[c >> 1].0;
                match (rd.hit(l, best_t), rd.hit(r, best_t)) {
                    (Some(tl), Some(tr)) => {
                        let (near, far, t_far) = if tl <= tr { (l, c + 1, tr) } else { (r, c, tl) };
                        stack[sp] = (far as u32, t_far);
                        sp += 1;
                        node = near;
                        continue;
                    }
                    (Some(_), None) => {
                        node = l;
                        continue;
                    }
                    (None, Some(_)) => {
                        node = r;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            // Pop the next node whose entry distance still lies before the closest hit (always, for
            // any-hit: best_t stays t_max).
            loop {
                if sp == 0 {
                    return best.map(|s| (s, best_t));
                }
                sp -= 1;
                let (n, t_enter) = stack[sp];
                if ANY || t_enter <= best_t {
                    node = &pairs[n as usize >> 1].0[n as usize & 1];
                    break;
                }
            }
        }
    }
}

fn placeholder() -> BvhNode {
    BvhNode {
        min: [0.0; 3],
        offset: 0,
        max: [0.0; 3],
        count: 0,
    }
}

fn flatten(tmp: TmpNode, pairs: &mut Vec<NodePair>, at: usize) {
    let b = tmp.bounds();
    let node = match &tmp {
        TmpNode::Leaf { first, count, .. } => BvhNode {
            min: b.min.to_array(),
            offset: *first,
            max: b.max.to_array(),
            count: *count,
        },
        TmpNode::Interior { .. } => BvhNode {
            min: b.min.to_array(),
            offset: 2 * pairs.len() as u32,
            max: b.max.to_array(),
            count: 0,
        },
    };
    pairs[at >> 1].0[at & 1] = node;
    if let TmpNode::Interior { children, .. } = tmp {
        let c = 2 * pairs.len();
        pairs.push(NodePair([placeholder(); 2]));
        let [l, r] = *children;
        flatten(l, pairs, c);
        flatten(r, pairs, c + 1);
    }
}

fn build_rec(input: &BuildInput, idx: &mut [u32], base: usize, depth: usize) -> TmpNode {
    let n = idx.len();
    let mut bounds = Aabb::empty();
    let mut cbounds = Aabb::empty();
    for &i in idx.iter() {
        bounds = bounds.union(input.bounds[i as usize]);
        cbounds = cbounds.grow(input.centroids[i as usize]);
    }
    let leaf = |bounds| TmpNode::Leaf {
        bounds,
        first: base as u32,
        count: n as u32,
    };
    if n == 1 {
        return leaf(bounds);
    }

    let mid = match find_split(input, idx, bounds, cbounds) {
        Split::Leaf if n <= MAX_LEAF_PRIMS || depth >= MAX_DEPTH => return leaf(bounds),
        Split::Leaf => n / 2,
        Split::Bin { axis, bin } => {
            let (lo, scale) = bin_params(cbounds, axis);
            let m = partition(idx, |i| {
                bin_index(input.centroids[i as usize][axis], lo, scale) <= bin
            });
            if m == 0 || m == n { n / 2 } else { m }
        }
    };
    if depth >= MAX_DEPTH {
        // Pathological input (e.g. huge numbers of coincident primitives): stop splitting.
        return leaf(bounds);
    }
    let (l, r) = idx.split_at_mut(mid);
    let (left, right) = if n > PARALLEL_THRESHOLD {
        join(
            || build_rec(input, l, base, depth + 1),
            || build_rec(input, r, base + mid, depth + 1),
        )
    } else {
        (
            build_rec(input, l, base, depth + 1),
            build_rec(input, r, base + mid, depth + 1),
        )
    };
    TmpNode::Interior {
        bounds,
        children: Box::new([left, right]),
    }
}

enum Split {
    /// No split beats a leaf (or centroids coincide).
    Leaf,
    /// Split after `bin` on `axis`.
    Bin { axis: usize, bin: usize },
}

#[inline]
fn bin_params(cbounds: Aabb, axis: usize) -> (f32, f32) {
    let lo = cbounds.min[axis];
    let extent = cbounds.max[axis] - lo;
    let scale = if extent > 0.0 {
        SAH_BINS as f32 / extent
    } else {
        0.0
    };
    (lo, scale)
}

#[inline]
fn bin_index(c: f32, lo: f32, scale: f32) -> usize {
    // `as usize` saturates (NaN → 0), so this never indexes out of range.
    (((c - lo) * scale) as usize).min(SAH_BINS - 1)
}

fn find_split(input: &BuildInput, idx: &[u32], bounds: Aabb, cbounds: Aabb) -> Split {
    let n = idx.len();
    let empty = Bin {
        bounds: Aabb::empty(),
        count: 0,
    };
    let mut bins = [[empty; SAH_BINS]; 3];
    let params = [0, 1, 2].map(|a| bin_params(cbounds, a));
    for &i in idx {
        let c = input.centroids[i as usize];
        let b = input.bounds[i as usize];
        for a in 0..3 {
            if params[a].1 > 0.0 {
                let bin = &mut bins[a][bin_index(c[a], params[a].0, params[a].1)];
                bin.count += 1;
                bin.bounds = bin.bounds.union(b);
            }
        }
    }
    let area = bounds.surface_area();
    let leaf_cost = n as f32;
    let mut best = (f32::INFINITY, 0, 0);
    for (a, bins) in bins.iter().enumerate() {
        if params[a].1 <= 0.0 {
            continue;
        }
        // Right-to-left sweep: cost contributions of the right side for splits after bin i.
        let mut right_cost = [0.0f32; SAH_BINS];
        let mut acc = empty;
        for i in (1..SAH_BINS).rev() {
            acc.bounds = acc.bounds.union(bins[i].bounds);
            acc.count += bins[i].count;
            right_cost[i - 1] = acc.count as f32 * acc.bounds.surface_area();
        }
        let mut acc = empty;
        for i in 0..SAH_BINS - 1 {
            acc.bounds = acc.bounds.union(bins[i].bounds);
            acc.count += bins[i].count;
            if acc.count == 0 || acc.count as usize == n {
                continue;
            }
            let cost = TRAVERSAL_COST
                + (acc.count as f32 * acc.bounds.surface_area() + right_cost[i])
                    / area.max(f32::MIN_POSITIVE);
            if cost < best.0 {
                best = (cost, a, i);
            }
        }
    }
    if best.0.is_finite() && (best.0 < leaf_cost || n > MAX_LEAF_PRIMS) {
        Split::Bin {
            axis: best.1,
            bin: best.2,
        }
    } else {
        Split::Leaf
    }
}

/// Reorder `v` so the elements satisfying `pred` come first; returns their count.
fn partition(v: &mut [u32], mut pred: impl FnMut(u32) -> bool) -> usize {
    let mut i = 0;
    let mut j = v.len();
    while i < j {
        if pred(v[i]) {
            i += 1;
        } else {
            j -= 1;
            v.swap(i, j);
        }
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn build_and_traverse_boxes() {
        // A row of unit boxes along x; a ray along +x hits box 0 first.
        let bounds: Vec<Aabb> = (0..100)
            .map(|i| {
                let c = Vec3::new(3.0 * i as f32, 0.0, 0.0);
                Aabb::from_corners(c - 0.5, c + 0.5)
            })
            .collect();
        let cents: Vec<Vec3> = bounds.iter().map(Aabb::centroid).collect();
        let bvh = Bvh::build(&bounds, &cents);
        assert_eq!(bvh.prim_indices().len(), 100);
        let ray = Ray::new(Vec3::new(-10.0, 0.0, 0.0), Vec3::X);
        let mut tests = 0;
        let hit = bvh.traverse(&ray, f32::INFINITY, |p, r, t| {
            tests += 1;
            bounds[p as usize]
                .intersect(r, r.d.recip(), t)
                .map(|(t0, _)| t0)
        });
        assert_eq!(hit.map(|h| h.0), Some(0));
        assert!(
            tests < 30,
            "closest-first traversal culls far boxes ({tests} tests)"
        );
        assert!(bvh.any_hit(&ray, 20.0, |p, r, t| bounds[p as usize].hit(r, t)));
        assert!(!bvh.any_hit(&ray, 9.0, |p, r, t| bounds[p as usize].hit(r, t)));
        // Every primitive sits in exactly one leaf.
        let mut seen = vec![0; 100];
        for n in bvh.nodes().filter(|n| n.is_leaf()) {
            for s in n.offset..n.offset + n.count {
                seen[bvh.prim_indices()[s as usize] as usize] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
    }

    #[test]
    fn coincident_primitives_terminate() {
        let b = vec![Aabb::from_corners(Vec3::ZERO, Vec3::ONE); 1000];
        let c = vec![Vec3::splat(0.5); 1000];
        let bvh = Bvh::build(&b, &c);
        assert!(
            bvh.nodes()
                .all(|n| !n.is_leaf() || n.count as usize <= MAX_LEAF_PRIMS)
        );
    }
}
