//! Mitsuba 3's `spot`: a point light shining into a cone along its local +z, with a linear falloff
//! in angle between `beam_width` and `cutoff_angle` (Mitsuba 3.9.1's `src/emitters/spot.cpp`,
//! `falloff_curve`).

use glam::{Affine3A, Vec3};

use crate::{Color, RenderError};

/// A spot light (Mitsuba's `spot`, without its projected `texture`).
#[derive(Clone, Debug, PartialEq)]
pub struct Spot {
    position: Vec3,
    to_local: Affine3A,
    intensity: Color,
    cutoff: f32,
    cos_cutoff: f32,
    cos_beam: f32,
    inv_transition: f32,
}

impl Spot {
    /// A spot light at `to_world`'s origin shining along its +z, of radiant `intensity` (W/sr) on
    /// the axis; angles in degrees, `0 < beam_width ≤ cutoff_angle < 90` (Mitsuba's defaults: 20° and
    /// ¾ of the cutoff).
    pub fn new(
        to_world: Affine3A,
        intensity: Color,
        cutoff_angle_deg: f32,
        beam_width_deg: f32,
    ) -> Result<Spot, RenderError> {
        if !(cutoff_angle_deg > 0.0 && cutoff_angle_deg < 90.0) {
            return Err(RenderError::invalid(
                "spot cutoff_angle",
                cutoff_angle_deg,
                "an angle in (0°, 90°)",
            ));
        }
        if !(beam_width_deg > 0.0 && beam_width_deg <= cutoff_angle_deg) {
            return Err(RenderError::invalid(
                "spot beam_width",
                beam_width_deg,
                format!("an angle in (0°, cutoff_angle = {cutoff_angle_deg}°]"),
            ));
        }
        if !intensity.is_finite() || intensity.min_element() < 0.0 {
            return Err(RenderError::invalid(
                "spot intensity",
                intensity,
                "finite and ≥ 0",
            ));
        }
        let (cutoff, beam) = (cutoff_angle_deg.to_radians(), beam_width_deg.to_radians());
        let inverse = to_world.inverse();
        if !inverse.is_finite() {
            return Err(RenderError::invalid(
                "spot to_world",
                "a singular transform",
                "an invertible transform",
            ));
        }
        Ok(Spot {
            position: to_world.translation.into(),
            to_local: inverse,
            intensity,
            cutoff,
            cos_cutoff: cutoff.cos(),
            cos_beam: beam.cos(),
            inv_transition: 1.0 / (cutoff - beam),
        })
    }

    /// The light's position.
    pub fn position(&self) -> Vec3 {
        self.position
    }

    /// Mitsuba's `falloff_curve`: 1 inside the beam, `(cutoff − θ)/(cutoff − beam_width)` in the
    /// transition, 0 outside the cutoff, for a world direction `d` leaving the light.
    pub fn falloff(&self, d: Vec3) -> f32 {
        let cos_theta = self.to_local.transform_vector3(d).normalize_or_zero().z;
        if cos_theta <= self.cos_cutoff {
            0.0
        } else if cos_theta >= self.cos_beam {
            1.0
        } else {
            ((self.cutoff - cos_theta.clamp(-1.0, 1.0).acos()) * self.inv_transition)
                .clamp(0.0, 1.0)
        }
    }

    /// Radiant intensity (W/sr) towards world direction `d` leaving the light.
    pub fn intensity(&self, d: Vec3) -> Color {
        self.intensity * self.falloff(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The falloff against its closed form: 1 up to the beam width, linear in angle to 0 at the
    /// cutoff, on a rotated light.
    #[test]
    fn falloff_is_mitsubas_curve() {
        let tw =
            Affine3A::from_translation(Vec3::new(1.0, 2.0, 3.0)) * Affine3A::from_rotation_x(0.7);
        let s = Spot::new(tw, Color::splat(2.0), 30.0, 10.0).unwrap();
        for deg in [0.0f32, 5.0, 9.9, 12.0, 20.0, 29.0, 30.5, 60.0, 120.0] {
            let t = deg.to_radians();
            let local = Vec3::new(t.sin(), 0.0, t.cos());
            let d = tw.transform_vector3(local);
            let want = if deg < 10.0 {
                1.0
            } else if deg < 30.0 {
                (30.0 - deg) / 20.0
            } else {
                0.0
            };
            assert!(
                (s.falloff(d) - want).abs() < 1e-4,
                "{deg}°: {}",
                s.falloff(d)
            );
        }
        assert!(Spot::new(tw, Color::ONE, 20.0, 25.0).is_err());
        assert!(Spot::new(tw, Color::ONE, 95.0, 25.0).is_err());
    }
}
