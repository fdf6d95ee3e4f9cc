//! The binary bounding volume hierarchy the wide BVH is collapsed from ([`super::wide`]), built with a
//! binned surface-area heuristic over primitive bounds only (split by box centres).
//!
//! * **Build**: top-down, binned SAH (Wald 2007; pbrt-v4 §7.3.2) with [`SAH_BINS`] bins on all three
//!   axes, leaf/split decided by the SAH cost, at most [`MAX_LEAF_PRIMS`] primitives per leaf. Large
//!   subtrees are built in parallel with `rayon::join`.
//! * **Layout**: one flat array of 32-byte [`BvhNode`]s in depth-first order; the two children of an
//!   interior node are adjacent (`offset`, `offset + 1`, `offset` even) and share one 64-byte-aligned
//!   cache line, so each traversal step costs one cache miss; a leaf names a range of the primitive
//!   index array; a subtree's primitives are one contiguous range of it.

use glam::{Vec3, Vec3A, Vec4};

use crate::core::Aabb;

/// `rayon::join` with the `parallel` feature, else both closures in turn on this thread.
#[cfg(feature = "parallel")]
use rayon::join;
#[cfg(not(feature = "parallel"))]
fn join<A, B>(a: impl FnOnce() -> A, b: impl FnOnce() -> B) -> (A, B) {
    (a(), b())
}

/// Number of SAH bins per axis (at most: see [`bin_count`]).
pub const SAH_BINS: usize = 16;

/// SAH bins per axis for a node of `n` primitives: fewer for small nodes, as Embree's binner
/// (4 + n/20), where sixteen bins mostly stay empty and sweeping them would cost more than binning
/// the primitives.
#[inline]
fn bin_count(n: usize) -> usize {
    (4 + n / 20).min(SAH_BINS)
}
/// Largest leaf the builder makes (unless primitives cannot be separated at all).
pub const MAX_LEAF_PRIMS: usize = 8;
/// Relative cost of one node traversal step against one leaf packet test. Leaves are costed in
/// packets of [`PACKET`] primitives (as Embree's SAH counts "blocks"), because the wide BVH tests a
/// leaf's triangles four at a time: a leaf of 3 costs what a leaf of 4 costs.
const TRAVERSAL_COST: f32 = 1.0;
/// Primitives per leaf packet of the wide BVH.
const PACKET: u32 = 4;

/// SAH cost weight of `n` primitives in a leaf: the number of packets they fill.
#[inline]
fn blocks(n: u32) -> f32 {
    n.div_ceil(PACKET) as f32
}
/// Subtrees with more primitives than this are built with `rayon::join`.
const PARALLEL_THRESHOLD: usize = 4096;
/// The builder caps tree depth below 64 (the wide traversal's stack is sized for it).
const MAX_DEPTH: usize = 62;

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

/// A box in SIMD registers (the builder's working form of [`Aabb`]).
#[derive(Clone, Copy)]
struct Box3A {
    min: Vec3A,
    max: Vec3A,
}

impl Box3A {
    const EMPTY: Box3A = Box3A {
        min: Vec3A::INFINITY,
        max: Vec3A::NEG_INFINITY,
    };

    #[inline(always)]
    fn union(self, o: Box3A) -> Box3A {
        Box3A {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    #[inline(always)]
    fn grow(self, p: Vec3A) -> Box3A {
        Box3A {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// Surface area (0 for an empty box).
    #[inline(always)]
    fn area(self) -> f32 {
        let d = (self.max - self.min).max(Vec3A::ZERO);
        2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
    }

    fn aabb(self) -> Aabb {
        Aabb {
            min: self.min.into(),
            max: self.max.into(),
        }
    }
}

/// A primitive reference as the builder moves it: bounds and id together, so partitioning moves the
/// data and every pass reads memory in order (an index array would make each pass gather scattered
/// bounds, one cache miss per primitive per level). 32 bytes, as Embree's: the id rides in the lower
/// corner's fourth lane and the centroid is not stored but summed from the corners (twice the box
/// centre, which bins exactly as the centre does: scaling by two is exact), halving the memory every
/// binning and partition pass streams through.
#[derive(Clone, Copy)]
#[repr(C, align(32))]
struct PrimRef {
    min: Vec4,
    max: Vec4,
}

/// Added to the id's bits in the fourth lane so that it reads as a normal float for every id below
/// about 2·10⁹: arithmetic on that lane (the centroid sum) then never meets a denormal, which costs a
/// microcode assist on some CPUs. Decoding subtracts it again (wrapping: exact for every `u32`).
const ID_BIAS: u32 = 0x0080_0000;

impl PrimRef {
    #[inline(always)]
    fn new(b: &Aabb, id: u32) -> PrimRef {
        PrimRef {
            min: b.min.extend(f32::from_bits(id.wrapping_add(ID_BIAS))),
            max: b.max.extend(0.0),
        }
    }

    /// The bounds (the fourth lanes are ignored by everything that reads a [`Box3A`]).
    #[inline(always)]
    fn b(&self) -> Box3A {
        Box3A {
            min: Vec3A::from_vec4(self.min),
            max: Vec3A::from_vec4(self.max),
        }
    }

    /// Twice the box centre: the builder bins and splits by this.
    #[inline(always)]
    fn c(&self) -> Vec3A {
        Vec3A::from_vec4(self.min + self.max)
    }

    #[inline(always)]
    fn id(&self) -> u32 {
        self.min.w.to_bits().wrapping_sub(ID_BIAS)
    }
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

impl Bvh {
    /// Build over primitives given by their bounds, split by the boxes' centres. Primitive `i` is
    /// reported to traversal closures as id `i`.
    ///
    /// # Panics
    /// If there are more than `u32::MAX` primitives (a programming error:
    /// [`crate::accel::Geometry::new`] checks the count first).
    pub fn build(bounds: &[Aabb]) -> Bvh {
        assert!(bounds.len() <= u32::MAX as usize, "too many primitives");
        if bounds.is_empty() {
            return Bvh::default();
        }
        // On huge pages (see `super::pages`): tens of megabytes, written once and partitioned in place.
        let mut refs: Vec<PrimRef> = super::pages::huge_vec(bounds.len());
        refs.extend(
            bounds
                .iter()
                .enumerate()
                .map(|(i, b)| PrimRef::new(b, i as u32)),
        );
        let root = build_rec(&mut refs, 0, 0, None);
        let prim_indices: Vec<u32> = refs.iter().map(PrimRef::id).collect();
        drop(refs);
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

    /// Sum over nodes of surface area relative to the root (×[`TRAVERSAL_COST`] for interior nodes,
    /// ×packets for leaves):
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
                    a * blocks(n.count)
                } else {
                    a * TRAVERSAL_COST
                }
            })
            .sum()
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

/// Bounds and centroid bounds of `refs`.
fn range_bounds(refs: &[PrimRef]) -> (Box3A, Box3A) {
    let mut bounds = Box3A::EMPTY;
    let mut cbounds = Box3A::EMPTY;
    for r in refs {
        bounds = bounds.union(r.b());
        cbounds = cbounds.grow(r.c());
    }
    (bounds, cbounds)
}

/// Builds the subtree over `refs` (slots `base..`), whose bounds and centroid bounds are `bc` when the
/// parent's binning already knows them.
fn build_rec(
    idx: &mut [PrimRef],
    base: usize,
    depth: usize,
    bc: Option<(Box3A, Box3A)>,
) -> TmpNode {
    let n = idx.len();
    let (bounds, cbounds) = bc.unwrap_or_else(|| range_bounds(idx));
    let leaf = |bounds: Box3A| TmpNode::Leaf {
        bounds: bounds.aabb(),
        first: base as u32,
        count: n as u32,
    };
    if n <= PACKET as usize {
        // The wide BVH makes every subtree of at most one packet's primitives a single leaf, whatever
        // lies below it: splitting further would be wasted work (and reorders nothing that matters:
        // ties between hits go to the lowest primitive id, whatever the order in a leaf).
        return leaf(bounds);
    }

    let (mid, sides) = match find_split(idx, bounds, cbounds) {
        Split::Leaf if n <= MAX_LEAF_PRIMS || depth >= MAX_DEPTH => return leaf(bounds),
        Split::Leaf => (n / 2, None),
        Split::Bin {
            axis,
            bin,
            left,
            right,
        } => {
            let nb = bin_count(n);
            let (lo, scale) = bin_params(cbounds, axis, nb);
            let (m, lc, rc) = partition(idx, |r| bin_index(r.c()[axis], lo, scale, nb) <= bin);
            if m == 0 || m == n {
                (n / 2, None)
            } else {
                (m, Some(((left, lc), (right, rc))))
            }
        }
    };
    if depth >= MAX_DEPTH {
        // Pathological input (e.g. huge numbers of coincident primitives): stop splitting.
        return leaf(bounds);
    }
    let (l, r) = idx.split_at_mut(mid);
    let (lb, rb) = match sides {
        Some((a, b)) => (Some(a), Some(b)),
        None => (None, None),
    };
    let (left, right) = if n > PARALLEL_THRESHOLD {
        join(
            || build_rec(l, base, depth + 1, lb),
            || build_rec(r, base + mid, depth + 1, rb),
        )
    } else {
        (
            build_rec(l, base, depth + 1, lb),
            build_rec(r, base + mid, depth + 1, rb),
        )
    };
    TmpNode::Interior {
        bounds: bounds.aabb(),
        children: Box::new([left, right]),
    }
}

enum Split {
    /// No split beats a leaf (or centroids coincide).
    Leaf,
    /// Split after `bin` on `axis`; the two sides' bounds.
    Bin {
        axis: usize,
        bin: usize,
        left: Box3A,
        right: Box3A,
    },
}

#[inline]
fn bin_params(cbounds: Box3A, axis: usize, nb: usize) -> (f32, f32) {
    let lo = cbounds.min[axis];
    let extent = cbounds.max[axis] - lo;
    let scale = if extent > 0.0 {
        nb as f32 / extent
    } else {
        0.0
    };
    (lo, scale)
}

#[inline(always)]
fn bin_index(c: f32, lo: f32, scale: f32, nb: usize) -> usize {
    clamp_bin((c - lo) * scale, nb)
}

/// Truncates a bin coordinate to a bin, clamped to `0..nb` (NaN → 0): clamped in float first so that
/// the conversion needs no range checks (a saturating `as usize` costs a dozen instructions).
#[inline(always)]
fn clamp_bin(f: f32, nb: usize) -> usize {
    // `f32::max` returns the other operand for NaN.
    let f = f.max(0.0).min((nb - 1) as f32);
    // SAFETY: `f` is finite and in 0..=nb-1 (at most SAH_BINS - 1), so it fits.
    unsafe { f.to_int_unchecked::<u32>() as usize }
}

/// [`clamp_bin`] of the three lanes at once (the same bins; one SIMD conversion on x86).
#[inline(always)]
fn clamp_bins(f: Vec3A, nb: usize) -> [usize; 3] {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is part of the x86-64 baseline. `maxps` returns its second operand when either is
        // NaN, so NaN → 0 as in `clamp_bin`; then min, then truncation: the same integers.
        let i: [i32; 4] = unsafe {
            let v = _mm_max_ps(__m128::from(f), _mm_setzero_ps());
            let v = _mm_min_ps(v, _mm_set1_ps((nb - 1) as f32));
            std::mem::transmute(_mm_cvttps_epi32(v))
        };
        [i[0] as usize, i[1] as usize, i[2] as usize]
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        [clamp_bin(f.x, nb), clamp_bin(f.y, nb), clamp_bin(f.z, nb)]
    }
}

/// A SAH bin: the bounds of the primitives in it and their number (centroid bounds of the two sides
/// are gathered by the partition instead, which touches every primitive once anyway).
#[derive(Clone, Copy)]
struct Bin {
    bounds: Box3A,
    count: u32,
}

impl Bin {
    const EMPTY: Bin = Bin {
        bounds: Box3A::EMPTY,
        count: 0,
    };

    #[inline(always)]
    fn add(&mut self, o: &Bin) {
        self.bounds = self.bounds.union(o.bounds);
        self.count += o.count;
    }
}

fn find_split(idx: &[PrimRef], bounds: Box3A, cbounds: Box3A) -> Split {
    let n = idx.len();
    let mut bins = [[Bin::EMPTY; SAH_BINS]; 3];
    let nb = bin_count(n);
    let params = [0, 1, 2].map(|a| bin_params(cbounds, a, nb));
    let lo = Vec3A::new(params[0].0, params[1].0, params[2].0);
    let scale = Vec3A::new(params[0].1, params[1].1, params[2].1);
    for r in idx {
        let (c, b) = (r.c(), r.b());
        // The same arithmetic as `bin_index`, three axes at once (axes of zero extent all land in
        // bin 0 and are not evaluated).
        let f = clamp_bins((c - lo) * scale, nb);
        for a in 0..3 {
            let bin = &mut bins[a][f[a]];
            bin.count += 1;
            bin.bounds = bin.bounds.union(b);
        }
    }
    let area = bounds.area();
    let leaf_cost = blocks(n as u32);
    let mut best = (f32::INFINITY, 0, 0);
    for (a, bins) in bins.iter().enumerate() {
        if params[a].1 <= 0.0 {
            continue;
        }
        // Right-to-left sweep: cost contributions of the right side for splits after bin i.
        let mut right_cost = [0.0f32; SAH_BINS];
        let mut acc = Bin::EMPTY;
        for i in (1..nb).rev() {
            acc.add(&bins[i]);
            right_cost[i - 1] = blocks(acc.count) * acc.bounds.area();
        }
        let mut acc = Bin::EMPTY;
        for i in 0..nb - 1 {
            acc.add(&bins[i]);
            if acc.count == 0 || acc.count as usize == n {
                continue;
            }
            let cost = TRAVERSAL_COST
                + (blocks(acc.count) * acc.bounds.area() + right_cost[i])
                    / area.max(f32::MIN_POSITIVE);
            if cost < best.0 {
                best = (cost, a, i);
            }
        }
    }
    if best.0.is_finite() && (best.0 < leaf_cost || n > MAX_LEAF_PRIMS) {
        let (mut l, mut r) = (Bin::EMPTY, Bin::EMPTY);
        for (i, b) in bins[best.1].iter().enumerate() {
            if i <= best.2 { l.add(b) } else { r.add(b) }
        }
        Split::Bin {
            axis: best.1,
            bin: best.2,
            left: l.bounds,
            right: r.bounds,
        }
    } else {
        Split::Leaf
    }
}

/// Reorder `v` so the references satisfying `pred` come first; returns their count and the centroid
/// bounds of both sides.
fn partition(v: &mut [PrimRef], mut pred: impl FnMut(&PrimRef) -> bool) -> (usize, Box3A, Box3A) {
    let (mut lc, mut rc) = (Box3A::EMPTY, Box3A::EMPTY);
    let mut i = 0;
    let mut j = v.len();
    while i < j {
        if pred(&v[i]) {
            lc = lc.grow(v[i].c());
            i += 1;
        } else {
            j -= 1;
            rc = rc.grow(v[i].c());
            v.swap(i, j);
        }
    }
    (i, lc, rc)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_primitive_in_one_leaf_and_subtrees_contiguous() {
        // A row of unit boxes along x.
        let bounds: Vec<Aabb> = (0..100)
            .map(|i| {
                let c = Vec3::new(3.0 * i as f32, 0.0, 0.0);
                Aabb::from_corners(c - 0.5, c + 0.5)
            })
            .collect();
        let bvh = Bvh::build(&bounds);
        assert_eq!(bvh.prim_indices().len(), 100);
        let mut seen = vec![0; 100];
        for n in bvh.nodes().filter(|n| n.is_leaf()) {
            for s in n.offset..n.offset + n.count {
                let p = bvh.prim_indices()[s as usize] as usize;
                seen[p] += 1;
                // The leaf's box holds its primitives.
                assert!(n.bounds().union(bounds[p]) == n.bounds());
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
        // Separated boxes along x: the SAH splits them into small leaves.
        assert!(bvh.nodes().all(|n| n.count as usize <= MAX_LEAF_PRIMS));
    }

    #[test]
    fn ids_survive_the_fourth_lane() {
        // Every id round-trips, including those whose biased bits read as NaN, infinity or negative.
        let b = Aabb::from_corners(Vec3::splat(-1.0), Vec3::ONE);
        for id in [
            0,
            1,
            ID_BIAS - 1,
            ID_BIAS,
            0x7F00_0000,
            0x7F80_0000,
            0x8000_0000,
            u32::MAX - ID_BIAS,
            u32::MAX,
        ] {
            let r = PrimRef::new(&b, id);
            assert_eq!(r.id(), id);
            // The fourth lane does not leak into the box or the centroid.
            assert_eq!(r.b().aabb(), b);
            assert_eq!(Vec3::from(r.c()), Vec3::ZERO);
        }
        // Ids below ~2·10⁹ read as normal floats (no denormal in the centroid sum).
        for id in [0u32, 1, 1 << 20, 1 << 30, 0x7EFF_FFFF] {
            assert!(PrimRef::new(&b, id).min.w.is_normal(), "{id}");
        }
    }

    #[test]
    fn simd_bins_are_the_scalar_bins() {
        let specials = [
            f32::NAN,
            f32::NEG_INFINITY,
            -1e30,
            -0.5,
            -0.0,
            0.0,
            0.999_999_9,
            1.0,
            3.5,
            14.999_999,
            15.0,
            15.9,
            16.0,
            1e30,
            f32::INFINITY,
        ];
        for nb in [4, 7, SAH_BINS] {
            for &x in &specials {
                for &y in &specials {
                    let f = Vec3A::new(x, y, 2.0);
                    let simd = clamp_bins(f, nb);
                    assert_eq!(
                        simd,
                        [clamp_bin(x, nb), clamp_bin(y, nb), clamp_bin(2.0, nb)]
                    );
                    assert!(simd.iter().all(|&b| b < nb));
                }
                // The saturating conversion it replaced (NaN → 0).
                assert_eq!(clamp_bin(x, nb), (x as usize).min(nb - 1), "{x}");
            }
        }
    }

    #[test]
    fn coincident_primitives_terminate() {
        let b = vec![Aabb::from_corners(Vec3::ZERO, Vec3::ONE); 1000];
        let bvh = Bvh::build(&b);
        assert!(
            bvh.nodes()
                .all(|n| !n.is_leaf() || n.count as usize <= MAX_LEAF_PRIMS)
        );
    }
}
