//! Orthonormal frames: the local shading frame every BSDF works in.

use glam::Vec3;

/// An orthonormal basis `(s, t, n)` around a unit normal `n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// First tangent.
    pub s: Vec3,
    /// Second tangent (`n × s`).
    pub t: Vec3,
    /// The normal.
    pub n: Vec3,
}

impl Frame {
    /// The branchless basis of Duff et al., "Building an Orthonormal Basis, Revisited" (JCGT 2017),
    /// through glam's `any_orthonormal_pair`. `n` must have unit length.
    #[inline]
    pub fn from_normal(n: Vec3) -> Self {
        let (s, t) = n.any_orthonormal_pair();
        Frame { s, t, n }
    }

    /// The frame of normal `n` whose first tangent is `dpdu` made orthogonal to `n` (Gram-Schmidt), as
    /// Mitsuba 3's shading frame; [`Frame::from_normal`] where `dpdu` is zero, parallel to `n` or not
    /// finite. `n` must have unit length.
    #[inline]
    pub fn from_normal_tangent(n: Vec3, dpdu: Vec3) -> Self {
        let s = dpdu - n * n.dot(dpdu);
        let len2 = s.length_squared();
        // Relative threshold: a tangent within ~1e-6 rad of the normal carries no direction.
        if len2 > 1e-12 * dpdu.length_squared() && len2.is_finite() && len2 > 0.0 {
            let s = s / len2.sqrt();
            Frame {
                s,
                t: n.cross(s),
                n,
            }
        } else {
            Frame::from_normal(n)
        }
    }

    /// The frame of normal `n` whose first tangent is `tangent` normalised, for a tangent already
    /// orthogonal to `n` (an analytic shape's ∂p/∂u: orthogonal to the normal in object space, and an
    /// affine map keeps a tangent orthogonal to the inverse-transpose-mapped normal);
    /// [`Frame::from_normal`] where it is zero or not finite.
    #[inline]
    pub fn from_normal_orthogonal_tangent(n: Vec3, tangent: Vec3) -> Self {
        let len2 = tangent.length_squared();
        if len2 > 0.0 && len2.is_finite() {
            let s = tangent * len2.sqrt().recip();
            Frame {
                s,
                t: n.cross(s),
                n,
            }
        } else {
            Frame::from_normal(n)
        }
    }

    /// World direction `v` expressed in the frame: `(v·s, v·t, v·n)`.
    #[inline]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }

    /// Local direction `v` back in world space: `v.x s + v.y t + v.z n`.
    #[inline]
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        v.x * self.s + v.y * self.t + v.z * self.n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_orthonormal_and_right_handed() {
        for n in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::X,
            Vec3::new(0.3, -0.4, 0.866).normalize(),
            Vec3::new(1e-8, 0.0, -1.0).normalize(),
        ] {
            let f = Frame::from_normal(n);
            assert!((f.s.length() - 1.0).abs() < 1e-6);
            assert!((f.t.length() - 1.0).abs() < 1e-6);
            assert!(f.s.dot(f.t).abs() < 1e-6 && f.s.dot(n).abs() < 1e-6);
            assert!((f.s.cross(f.t) - n).length() < 1e-5);
            let v = Vec3::new(0.2, -0.7, 0.5);
            assert!((f.to_world(f.to_local(v)) - v).length() < 1e-6);
        }
    }

    #[test]
    fn tangent_frame_follows_dpdu() {
        let n = Vec3::new(0.0, 0.6, 0.8);
        let dpdu = Vec3::new(2.0, 1.0, 0.0);
        let f = Frame::from_normal_tangent(n, dpdu);
        let expected = Vec3::new(2.0, 0.64, -0.48).normalize(); // dpdu − n (n·dpdu), normalised
        assert!((f.s - expected).length() < 1e-6, "{:?}", f.s);
        assert!(f.s.dot(n).abs() < 1e-6 && (f.s.cross(f.t) - n).length() < 1e-5);
        // Degenerate tangents fall back to a valid frame.
        for d in [Vec3::ZERO, n * 3.0, Vec3::NAN] {
            let g = Frame::from_normal_tangent(n, d);
            assert!((g.s.length() - 1.0).abs() < 1e-6 && g.s.dot(n).abs() < 1e-6);
        }
    }
}
