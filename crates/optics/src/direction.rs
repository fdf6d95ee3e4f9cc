//! Reflected and refracted directions by vector arithmetic (the paper's sections 2 and 3).
//!
//! Convention (the paper's, and the whole crate's): `i` is the incident direction travelling *towards* the
//! surface, `n` the unit normal on the side the ray comes from, so `cos θi = −i·n ≥ 0`. Use
//! [`crate::orient`] to get that `n` from a geometric normal.

use crate::{Interface, Real, Vector};

/// The reflected direction `r = i − 2 (i·n) n` (13).
///
/// `r` has the length of `i` (14): for unit `i` and `n` it is a unit vector without normalising. The sign
/// of `i·n` does not matter, so this also mirrors a direction about a normal on the other side.
#[inline]
pub fn reflect<V: Vector>(i: V, n: V) -> V {
    let two = <V::Scalar as Real>::TWO;
    i - n * (two * i.dot(n))
}

/// The refracted direction (22) from η1 (the medium `i` travels in) into η2, or `None` on total internal
/// reflection (24).
///
/// Computes the [`Interface`] and calls [`Interface::refract`]; a renderer that also needs Fresnel
/// weights should build the interface once and use it for both.
#[inline]
pub fn refract<V: Vector>(i: V, n: V, eta1: V::Scalar, eta2: V::Scalar) -> Option<V> {
    Interface::from_directions(i, n, eta1, eta2).refract(i, n)
}
