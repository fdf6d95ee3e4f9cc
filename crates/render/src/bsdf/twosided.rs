//! Mitsuba's `twosided`: one BSDF on the front, one (by default the same) on the back. On the back the
//! hit is mirrored through the tangent plane, so the back BSDF sees the ray arrive on its front.

use super::{Bsdf, BsdfContext, BsdfFlags, BsdfSample, LocalHit};
use crate::Color;
use glam::{Vec2, Vec3};

/// Two BSDFs, one per side of the surface.
#[derive(Clone, Debug)]
pub struct TwoSided {
    /// Used where the ray arrives on the side the geometric normal points to.
    pub front: Box<Bsdf>,
    /// Used on the other side.
    pub back: Box<Bsdf>,
}

impl TwoSided {
    /// The same BSDF on both sides.
    pub fn new(bsdf: Bsdf) -> Self {
        TwoSided {
            front: Box::new(bsdf.clone()),
            back: Box::new(bsdf),
        }
    }

    /// Different BSDFs on the two sides.
    pub fn with_back(front: Bsdf, back: Bsdf) -> Self {
        TwoSided {
            front: Box::new(front),
            back: Box::new(back),
        }
    }

    #[inline]
    pub(super) fn flags(&self) -> BsdfFlags {
        self.front.flags() | self.back.flags()
    }

    #[inline]
    pub(super) fn sample(
        &self,
        ctx: &BsdfContext,
        h: &LocalHit,
        u1: f32,
        u2: Vec2,
    ) -> Option<BsdfSample> {
        if h.front() {
            self.front.sample(ctx, h, u1, u2)
        } else {
            let mut s = self.back.sample(ctx, &h.flipped(), u1, u2)?;
            s.wi.z = -s.wi.z;
            Some(s)
        }
    }

    #[inline]
    pub(super) fn eval(&self, ctx: &BsdfContext, h: &LocalHit, wi: Vec3) -> Color {
        if h.front() {
            self.front.eval(ctx, h, wi)
        } else {
            self.back
                .eval(ctx, &h.flipped(), Vec3::new(wi.x, wi.y, -wi.z))
        }
    }

    #[inline]
    pub(super) fn pdf(&self, ctx: &BsdfContext, h: &LocalHit, wi: Vec3) -> f32 {
        if h.front() {
            self.front.pdf(ctx, h, wi)
        } else {
            self.back
                .pdf(ctx, &h.flipped(), Vec3::new(wi.x, wi.y, -wi.z))
        }
    }
}
