//! Special angles of an interface: the critical angle (26) and Brewster's angle.

use crate::Real;

/// The critical angle θc = arcsin(η2/η1) in radians (26), beyond which total internal reflection occurs;
/// `None` when η1 ≤ η2 (TIR is then impossible).
#[inline]
pub fn critical_angle<T: Real>(eta1: T, eta2: T) -> Option<T> {
    if eta1 > eta2 {
        Some((eta2 / eta1).asin())
    } else {
        None
    }
}

/// Brewster's angle θB = atan(η2/η1) in radians, where R∥ (27b) vanishes: the reflected light is fully
/// s-polarised. It exists for every pair of indices (for η1 > η2 it lies below the critical angle).
#[inline]
pub fn brewster_angle<T: Real>(eta1: T, eta2: T) -> T {
    eta2.atan2(eta1)
}
