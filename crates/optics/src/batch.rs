//! Fresnel reflectance over slices of cos θi, written branch-free so the compiler vectorises the loops.
//!
//! Each function gives, element for element, exactly the bits of the scalar [`crate::Interface`] method
//! of the same name: the same operations in the same order, with the TIR branch turned into a select.
//! Inputs and outputs pair up with `zip`: the shorter of the two slices sets how many are written.

use crate::{Real, interface::pow5_one_minus, r0};

/// Exact unpolarised reflectance (29a) for each cos θi, from `eta1` into `eta2`.
pub fn reflectance<T: Real>(cos_theta_i: &[T], eta1: T, eta2: T, out: &mut [T]) {
    let eta = eta1 / eta2;
    if eta1 == eta2 {
        // Matched indices reflect nothing (and (27) would be 0/0 at grazing incidence).
        out.iter_mut()
            .zip(cos_theta_i)
            .for_each(|(o, _)| *o = T::ZERO);
        return;
    }
    for (o, &c) in out.iter_mut().zip(cos_theta_i) {
        let c = c.clamp_to(T::ZERO, T::ONE);
        let sin2_t = eta * eta * (T::ONE - c * c); // (23)
        let cos_t = (T::ONE - sin2_t).max(T::ZERO).sqrt(); // (28), 0 on TIR
        let a = eta * c;
        let qs = (a - cos_t) / (a + cos_t); // (27a)
        let b = eta * cos_t;
        let qp = (c - b) / (c + b); // (27b)
        let r = T::HALF * (qs * qs + qp * qp);
        *o = if sin2_t >= T::ONE { T::ONE } else { r }; // (29a)
    }
}

/// The paper's Schlick2 (32) for each cos θi, the fifth power by multiplication.
pub fn schlick2<T: Real>(cos_theta_i: &[T], eta1: T, eta2: T, out: &mut [T]) {
    let r0 = r0(eta1, eta2);
    if eta1 <= eta2 {
        for (o, &c) in out.iter_mut().zip(cos_theta_i) {
            let c = c.clamp_to(T::ZERO, T::ONE);
            *o = r0 + (T::ONE - r0) * pow5_one_minus(c); // (30) in cos θi
        }
        return;
    }
    let eta = eta1 / eta2;
    for (o, &c) in out.iter_mut().zip(cos_theta_i) {
        let c = c.clamp_to(T::ZERO, T::ONE);
        let sin2_t = eta * eta * (T::ONE - c * c);
        let cos_t = (T::ONE - sin2_t).max(T::ZERO).sqrt();
        let r = r0 + (T::ONE - r0) * pow5_one_minus(cos_t); // (32) in cos θt
        *o = if sin2_t >= T::ONE { T::ONE } else { r };
    }
}

/// Schlick's approximation (30) for each cos θi, the fifth power by multiplication.
pub fn schlick<T: Real>(cos_theta_i: &[T], eta1: T, eta2: T, out: &mut [T]) {
    let r0 = r0(eta1, eta2);
    for (o, &c) in out.iter_mut().zip(cos_theta_i) {
        let c = c.clamp_to(T::ZERO, T::ONE);
        *o = r0 + (T::ONE - r0) * pow5_one_minus(c);
    }
}
