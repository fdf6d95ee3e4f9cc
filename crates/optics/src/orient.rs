//! Which side of a surface a ray is on: the oriented normal and which index is η1.

use crate::{Real, Vector};

/// The result of [`orient`]: the normal on the ray's side and the indices in the paper's order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oriented<V, T> {
    /// The unit normal on the side the ray comes from, so `−i·normal ≥ 0`.
    pub normal: V,
    /// Index of the medium the ray comes from.
    pub eta1: T,
    /// Index of the medium the ray goes into.
    pub eta2: T,
    /// True when the ray comes from the outside (the side the geometric normal points to).
    pub entering: bool,
}

/// Orients an interface for a ray: given the geometric normal (pointing *outside* the object), the
/// incident direction `i` and the indices outside and inside, returns the normal on the ray's side and
/// (η1, η2) for the side the ray comes from.
///
/// Why this matters (the paper's "very important concept"): every formula here, (13) to (32), assumes `n`
/// lies on the side of η1, the medium the ray travels in, so that cos θi = −i·n is positive. A ray leaving
/// a glass sphere meets the outward normal from behind; using that normal as it is, or forgetting to swap
/// the indices, yields cos θi < 0, a wrong refracted direction and no total internal reflection. With
/// nested media (water in a glass) `eta_outside`/`eta_inside` are the two media at *this* interface.
///
/// A ray exactly tangent to the surface (i·n = 0) counts as entering.
#[inline]
pub fn orient<V: Vector>(
    geometric_normal: V,
    i: V,
    eta_outside: V::Scalar,
    eta_inside: V::Scalar,
) -> Oriented<V, V::Scalar> {
    if i.dot(geometric_normal) <= <V::Scalar as Real>::ZERO {
        Oriented {
            normal: geometric_normal,
            eta1: eta_outside,
            eta2: eta_inside,
            entering: true,
        }
    } else {
        Oriented {
            normal: -geometric_normal,
            eta1: eta_inside,
            eta2: eta_outside,
            entering: false,
        }
    }
}
