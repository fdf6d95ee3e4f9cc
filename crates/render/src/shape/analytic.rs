//! Analytic shapes in object space, intersected in double precision: the unit sphere, the square
//! [-1,1]² and the unit disk in z = 0, the cube [-1,1]³, and the open cylinder x² + y² = 1,
//! 0 ≤ z ≤ 1, under an affine `to_world`.

use glam::{Affine3A, DAffine3, DMat3, DVec3, Vec2, Vec3};

use super::check_transform;
use crate::RenderError;
use crate::core::{Aabb, Frame, Ray, SurfaceHit, gamma};
use crate::sampling::Pcg32;

/// Which analytic shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum AnalyticKind {
    Sphere,
    Rectangle,
    Disk,
    Cuboid,
    /// Mitsuba's `cylinder`, without end caps; its `to_world` scales x and y alike, keeps them
    /// orthogonal to the axis (see [`cylinder_transform`]).
    Cylinder,
}

/// An analytic shape with its transforms and sampling data.
#[derive(Clone, Debug)]
pub(super) struct Analytic {
    /// Which shape.
    pub(super) kind: AnalyticKind,
    pub(super) to_world: DAffine3,
    to_object: DAffine3,
    /// Inverse transpose of the linear part (object normals to world normals).
    pub(super) normal_matrix: DMat3,
    /// |linear part| (element-wise) and |translation|, for the f64 error bound.
    abs_linear: DMat3,
    abs_translation: DVec3,
    /// Sphere: whether the transform is a similarity (uniform area sampling is then direct).
    pub(super) similarity: bool,
    /// Sphere under a non-similarity: a bound on |L⁻ᵀ n| for rejection sampling.
    jacobian_bound: f64,
    /// Cuboid: cumulative areas of the six faces (−x, +x, −y, +y, −z, +z), normalised.
    face_cdf: [f64; 6],
}

fn unit_sphere_dir(u: f64, v: f64) -> DVec3 {
    let z = 1.0 - 2.0 * u;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * std::f64::consts::PI * v;
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

impl Analytic {
    /// Validates `to_world` and precomputes everything: the object-to-world maps, the area (numerically
    /// for a sphere under a non-similarity) and padded world bounds.
    pub(super) fn new(
        kind: AnalyticKind,
        what: &str,
        to_world: Affine3A,
    ) -> Result<(Analytic, f32, Aabb), RenderError> {
        check_transform(what, &to_world)?;
        let tw = to_world.as_daffine3();
        let to_object = tw.inverse();
        let l = tw.matrix3;
        let normal_matrix = l.inverse().transpose();
        let abs_linear = DMat3::from_cols(l.x_axis.abs(), l.y_axis.abs(), l.z_axis.abs());
        let det_abs = l.determinant().abs();
        let (cx, cy, cz) = (l.x_axis, l.y_axis, l.z_axis);
        let mut a = Analytic {
            kind,
            to_world: tw,
            to_object,
            normal_matrix,
            abs_linear,
            abs_translation: tw.translation.abs(),
            similarity: true,
            jacobian_bound: 0.0,
            face_cdf: [0.0; 6],
        };
        let area = match kind {
            AnalyticKind::Sphere => {
                let (lx, ly, lz) = (cx.length(), cy.length(), cz.length());
                let tol = 1e-6 * lx.max(ly).max(lz);
                let orth = cx.dot(cy).abs() <= tol * lx.max(ly)
                    && cy.dot(cz).abs() <= tol * ly.max(lz)
                    && cz.dot(cx).abs() <= tol * lz.max(lx);
                a.similarity = orth && (lx - ly).abs() <= tol && (ly - lz).abs() <= tol;
                if a.similarity {
                    let r2 = det_abs.powf(2.0 / 3.0);
                    4.0 * std::f64::consts::PI * r2
                } else {
                    // |L⁻ᵀ n| ≤ ‖L⁻ᵀ‖_F for unit n.
                    let nm = normal_matrix;
                    a.jacobian_bound = (nm.x_axis.length_squared()
                        + nm.y_axis.length_squared()
                        + nm.z_axis.length_squared())
                    .sqrt();
                    // Area = ∫ |det L| |L⁻ᵀ n| dω over the unit sphere; midpoint rule in (z, φ),
                    // smooth and periodic integrand: relative error ~1e-6.
                    let (nz, nphi) = (512usize, 512usize);
                    let mut sum = 0.0;
                    for i in 0..nz {
                        for j in 0..nphi {
                            let n = unit_sphere_dir(
                                (i as f64 + 0.5) / nz as f64,
                                (j as f64 + 0.5) / nphi as f64,
                            );
                            sum += (nm * n).length();
                        }
                    }
                    det_abs * sum * 4.0 * std::f64::consts::PI / (nz * nphi) as f64
                }
            }
            AnalyticKind::Cylinder => {
                let (r0, r1, len) = (cx.length(), cy.length(), cz.length());
                let tol = 1e-5;
                if (r0 - r1).abs() > tol * r0.max(r1)
                    || cx.dot(cy).abs() > tol * r0 * r1
                    || cx.dot(cz).abs() > tol * r0 * len
                    || cy.dot(cz).abs() > tol * r1 * len
                {
                    return Err(RenderError::invalid(
                        format!("{what} transform"),
                        format!("{l:?}"),
                        "a rotation, one radius across the axis and a length (no shear)",
                    ));
                }
                // 2π r ℓ.
                2.0 * std::f64::consts::PI * r0 * len
            }
            AnalyticKind::Rectangle => 4.0 * cx.cross(cy).length(),
            AnalyticKind::Disk => std::f64::consts::PI * cx.cross(cy).length(),
            AnalyticKind::Cuboid => {
                let fx = 4.0 * cy.cross(cz).length();
                let fy = 4.0 * cz.cross(cx).length();
                let fz = 4.0 * cx.cross(cy).length();
                let faces = [fx, fx, fy, fy, fz, fz];
                let total: f64 = faces.iter().sum();
                let mut acc = 0.0;
                for (k, f) in faces.iter().enumerate() {
                    acc += f / total;
                    a.face_cdf[k] = acc;
                }
                a.face_cdf[5] = 1.0;
                total
            }
        };
        if !(area > 0.0 && area.is_finite() && (area as f32).is_finite() && area as f32 > 0.0) {
            return Err(RenderError::invalid(
                format!("{what} area"),
                area,
                "a positive, finite surface area",
            ));
        }
        let corners: Vec<Vec3> = (0..8)
            .map(|k| {
                let c = DVec3::new(
                    if k & 1 == 0 { -1.0 } else { 1.0 },
                    if k & 2 == 0 { -1.0 } else { 1.0 },
                    match kind {
                        AnalyticKind::Rectangle | AnalyticKind::Disk => 0.0,
                        AnalyticKind::Cylinder => {
                            if k & 4 == 0 {
                                0.0
                            } else {
                                1.0
                            }
                        }
                        AnalyticKind::Sphere | AnalyticKind::Cuboid => {
                            if k & 4 == 0 {
                                -1.0
                            } else {
                                1.0
                            }
                        }
                    },
                );
                tw.transform_point3(c).as_vec3()
            })
            .collect();
        let b = Aabb::from_points(corners);
        // Pad by the rounding of the corners to f32.
        let pad = (b.min.abs().max(b.max.abs())) * gamma(2);
        let bounds = Aabb {
            min: b.min - pad,
            max: b.max + pad,
        };
        Ok((a, area as f32, bounds))
    }

    /// The full hit record, or `None` if the ray misses within `t_max`.
    #[inline]
    pub(super) fn hit(
        &self,
        ray: &Ray,
        t_max: f32,
        flip: bool,
        shape: u32,
        prim: u32,
    ) -> Option<SurfaceHit> {
        let h = self.intersect(ray, t_max)?;
        let p64 = self.to_world.transform_point3(h.p_obj);
        let p = p64.as_vec3();
        let f64_err = (self.abs_linear * h.p_obj.abs() + self.abs_translation) * (2f64).powi(-46);
        // |fl(p) − p| ≤ u |p| ≤ γ(1) |fl(p)| per component, plus the f64 arithmetic.
        let p_error = p.abs() * gamma(1) + f64_err.as_vec3();
        let mut ng = (self.normal_matrix * h.n_obj).normalize().as_vec3();
        if flip {
            ng = -ng;
        }
        // Tangents transform with the linear part and stay orthogonal to the normal; the frame follows
        // ∂p/∂u as in Mitsuba 3.
        let dpdu = (self.to_world.matrix3 * h.dpdu_obj).as_vec3();
        Some(SurfaceHit {
            t: h.t as f32,
            p,
            p_error,
            ng,
            shading: Frame::from_normal_orthogonal_tangent(ng, dpdu),
            uv: h.uv,
            dp_du: (self.to_world.matrix3 * (h.du_scale * h.dpdu_obj)).as_vec3(),
            dp_dv: (self.to_world.matrix3 * h.dpdv_obj).as_vec3(),
            shape,
            prim,
        })
    }
}

/// ∂p/∂v of the unit sphere at unit `p` for v = θ/π: π (z cos φ, z sin φ, −sin θ), as Mitsuba 3's
/// `sphere`; at the poles (sin θ = 0), where φ is undefined, π (1, 0, 0) as Mitsuba takes.
#[inline]
fn sphere_dpdv(p: DVec3) -> DVec3 {
    let rd = (p.x * p.x + p.y * p.y).sqrt();
    let v = if rd > 0.0 {
        DVec3::new(p.z * p.x / rd, p.z * p.y / rd, -rd)
    } else {
        DVec3::X
    };
    std::f64::consts::PI * v
}

struct ObjectHit {
    t: f64,
    p_obj: DVec3,
    n_obj: DVec3,
    /// The direction of ∂p/∂u in object space (zero where the parameterisation is singular): the
    /// shading frame's tangent.
    dpdu_obj: DVec3,
    /// ∂p/∂u = `du_scale` · `dpdu_obj` (2π on the sphere and cylinder, where `dpdu_obj` is (−y, x, 0)).
    du_scale: f64,
    /// ∂p/∂v in object space, as Mitsuba 3 defines it for the shape.
    dpdv_obj: DVec3,
    uv: Vec2,
}

impl Analytic {
    /// The full object-space hit (point, normal, uv): for the closest hit only.
    #[inline]
    fn intersect(&self, ray: &Ray, t_max: f32) -> Option<ObjectHit> {
        self.intersect_impl::<true>(ray, t_max)
    }

    /// Only the distance: what BVH traversal needs for every candidate (no atan2/acos, no normal).
    #[inline]
    pub(super) fn intersect_t(&self, ray: &Ray, t_max: f32) -> Option<f64> {
        self.intersect_impl::<false>(ray, t_max).map(|h| h.t)
    }

    /// The hit on a rectangle or disk at distance `t` and object-space point `p` (z = 0), or `None`
    /// outside the shape; only the distance unless `FULL`.
    #[inline]
    fn planar_hit<const FULL: bool>(&self, t: f64, p: DVec3) -> Option<ObjectHit> {
        if !FULL {
            let inside = if self.kind == AnalyticKind::Rectangle {
                p.x.abs() <= 1.0 && p.y.abs() <= 1.0
            } else {
                p.x * p.x + p.y * p.y <= 1.0
            };
            return inside.then_some(ObjectHit {
                t,
                p_obj: DVec3::ZERO,
                n_obj: DVec3::ZERO,
                dpdu_obj: DVec3::ZERO,
                du_scale: 0.0,
                dpdv_obj: DVec3::ZERO,
                uv: Vec2::ZERO,
            });
        }
        let (uv, dpdu_obj, du_scale, dpdv_obj) = if self.kind == AnalyticKind::Rectangle {
            if p.x.abs() > 1.0 || p.y.abs() > 1.0 {
                return None;
            }
            // u = (x + 1)/2, v = (y + 1)/2.
            (
                Vec2::new(((p.x + 1.0) * 0.5) as f32, ((p.y + 1.0) * 0.5) as f32),
                DVec3::X,
                2.0,
                DVec3::new(0.0, 2.0, 0.0),
            )
        } else {
            let r2 = p.x * p.x + p.y * p.y;
            if r2 > 1.0 {
                return None;
            }
            let mut phi = p.y.atan2(p.x);
            if phi < 0.0 {
                phi += 2.0 * std::f64::consts::PI;
            }
            // u = r: ∂p/∂u is the radial direction; v = φ/2π: ∂p/∂v = 2π (−y, x, 0).
            (
                Vec2::new(
                    r2.sqrt() as f32,
                    (phi / (2.0 * std::f64::consts::PI)) as f32,
                ),
                DVec3::new(phi.cos(), phi.sin(), 0.0),
                1.0,
                2.0 * std::f64::consts::PI * DVec3::new(-p.y, p.x, 0.0),
            )
        };
        Some(ObjectHit {
            t,
            p_obj: p,
            n_obj: DVec3::Z,
            dpdu_obj,
            du_scale,
            dpdv_obj,
            uv,
        })
    }

    #[inline]
    fn intersect_impl<const FULL: bool>(&self, ray: &Ray, t_max: f32) -> Option<ObjectHit> {
        let t_only = |t: f64| ObjectHit {
            t,
            p_obj: DVec3::ZERO,
            n_obj: DVec3::ZERO,
            dpdu_obj: DVec3::ZERO,
            du_scale: 0.0,
            dpdv_obj: DVec3::ZERO,
            uv: Vec2::ZERO,
        };
        // The sign test is exact in f64; the range test uses the f32 distance that is reported.
        let valid = |t: f64| t > 0.0 && (t as f32) < t_max;
        if matches!(self.kind, AnalyticKind::Rectangle | AnalyticKind::Disk) {
            // Planar shapes: the object-space z rows alone decide the distance, so transform those
            // first and the x, y rows only for rays that reach the plane in range. Each coordinate is
            // evaluated exactly as `DAffine3::transform_point3` / `transform_vector3` would.
            let m = &self.to_object.matrix3;
            let tr = self.to_object.translation;
            let (ro, rd) = (ray.o.as_dvec3(), ray.d.as_dvec3());
            let dz = m.x_axis.z * rd.x + m.y_axis.z * rd.y + m.z_axis.z * rd.z;
            if dz == 0.0 {
                return None;
            }
            let oz = m.x_axis.z * ro.x + m.y_axis.z * ro.y + m.z_axis.z * ro.z + tr.z;
            let t = -oz / dz;
            if !valid(t) {
                return None;
            }
            let ox = m.x_axis.x * ro.x + m.y_axis.x * ro.y + m.z_axis.x * ro.z + tr.x;
            let oy = m.x_axis.y * ro.x + m.y_axis.y * ro.y + m.z_axis.y * ro.z + tr.y;
            let dx = m.x_axis.x * rd.x + m.y_axis.x * rd.y + m.z_axis.x * rd.z;
            let dy = m.x_axis.y * rd.x + m.y_axis.y * rd.y + m.z_axis.y * rd.z;
            return self.planar_hit::<FULL>(t, DVec3::new(ox + t * dx, oy + t * dy, 0.0));
        }
        let o = self.to_object.transform_point3(ray.o.as_dvec3());
        let d = self.to_object.transform_vector3(ray.d.as_dvec3());
        match self.kind {
            AnalyticKind::Sphere => {
                let a = d.length_squared();
                let b = o.dot(d);
                let c = o.length_squared() - 1.0;
                // b² − ac = a (1 − |v|²) with v = o − (b/a) d (pbrt-v4's accurate discriminant).
                let v = (o - (b / a) * d).length();
                let disc = a * (1.0 - v) * (1.0 + v);
                if disc < 0.0 || a == 0.0 {
                    return None;
                }
                let root = disc.sqrt();
                let q = -(b + root.copysign(b));
                let (mut t0, mut t1) = (q / a, if q != 0.0 { c / q } else { q / a });
                if t0 > t1 {
                    std::mem::swap(&mut t0, &mut t1);
                }
                let t = if valid(t0) {
                    t0
                } else if valid(t1) {
                    t1
                } else {
                    return None;
                };
                if !FULL {
                    return Some(t_only(t));
                }
                let p = o + t * d;
                let len = p.length();
                if len == 0.0 {
                    return None;
                }
                let p = p / len;
                let mut phi = p.y.atan2(p.x);
                if phi < 0.0 {
                    phi += 2.0 * std::f64::consts::PI;
                }
                let theta = p.z.clamp(-1.0, 1.0).acos();
                Some(ObjectHit {
                    t,
                    p_obj: p,
                    n_obj: p,
                    // u = φ/2π: ∂p/∂u = 2π (−y, x, 0), singular at the poles.
                    dpdu_obj: DVec3::new(-p.y, p.x, 0.0),
                    du_scale: 2.0 * std::f64::consts::PI,
                    dpdv_obj: sphere_dpdv(p),
                    uv: Vec2::new(
                        (phi / (2.0 * std::f64::consts::PI)) as f32,
                        (theta / std::f64::consts::PI) as f32,
                    ),
                })
            }
            AnalyticKind::Cylinder => {
                // x² + y² = 1 in the xy plane; the same accurate discriminant as the sphere's.
                let a = d.x * d.x + d.y * d.y;
                if a == 0.0 {
                    return None;
                }
                let b = o.x * d.x + o.y * d.y;
                let c = o.x * o.x + o.y * o.y - 1.0;
                let (vx, vy) = (o.x - (b / a) * d.x, o.y - (b / a) * d.y);
                let v = (vx * vx + vy * vy).sqrt();
                let disc = a * (1.0 - v) * (1.0 + v);
                if disc < 0.0 {
                    return None;
                }
                let root = disc.sqrt();
                let q = -(b + root.copysign(b));
                let (mut t0, mut t1) = (q / a, if q != 0.0 { c / q } else { q / a });
                if t0 > t1 {
                    std::mem::swap(&mut t0, &mut t1);
                }
                // Open ends: a root counts only where 0 ≤ z ≤ 1 (Mitsuba takes the near root there,
                // else the far one).
                let on = |t: f64| {
                    let z = o.z + t * d.z;
                    (0.0..=1.0).contains(&z)
                };
                let t = if valid(t0) && on(t0) {
                    t0
                } else if valid(t1) && on(t1) {
                    t1
                } else {
                    return None;
                };
                if !FULL {
                    return Some(t_only(t));
                }
                let p = o + t * d;
                let rxy = (p.x * p.x + p.y * p.y).sqrt();
                if rxy == 0.0 {
                    return None;
                }
                let p = DVec3::new(p.x / rxy, p.y / rxy, p.z.clamp(0.0, 1.0));
                let mut phi = p.y.atan2(p.x);
                if phi < 0.0 {
                    phi += 2.0 * std::f64::consts::PI;
                }
                Some(ObjectHit {
                    t,
                    p_obj: p,
                    n_obj: DVec3::new(p.x, p.y, 0.0),
                    // u = φ/2π: ∂p/∂u = 2π (−y, x, 0); v = z along the axis.
                    dpdu_obj: DVec3::new(-p.y, p.x, 0.0),
                    du_scale: 2.0 * std::f64::consts::PI,
                    dpdv_obj: DVec3::Z,
                    uv: Vec2::new((phi / (2.0 * std::f64::consts::PI)) as f32, p.z as f32),
                })
            }
            // Planar shapes returned above.
            AnalyticKind::Rectangle | AnalyticKind::Disk => None,
            AnalyticKind::Cuboid => {
                let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
                let (mut a0, mut a1) = (0usize, 0usize);
                for k in 0..3 {
                    if d[k] == 0.0 {
                        if o[k].abs() > 1.0 {
                            return None;
                        }
                        continue;
                    }
                    let inv = 1.0 / d[k];
                    let (mut near, mut far) = ((-1.0 - o[k]) * inv, (1.0 - o[k]) * inv);
                    if near > far {
                        std::mem::swap(&mut near, &mut far);
                    }
                    if near > t0 {
                        t0 = near;
                        a0 = k;
                    }
                    if far < t1 {
                        t1 = far;
                        a1 = k;
                    }
                }
                if t0 > t1 {
                    return None;
                }
                let (t, axis, sign) = if valid(t0) {
                    (t0, a0, -d[a0].signum())
                } else if valid(t1) {
                    (t1, a1, d[a1].signum())
                } else {
                    return None;
                };
                if !FULL {
                    return Some(t_only(t));
                }
                let mut p = (o + t * d).clamp(DVec3::splat(-1.0), DVec3::splat(1.0));
                p[axis] = sign;
                let mut n = DVec3::ZERO;
                n[axis] = sign;
                let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
                Some(ObjectHit {
                    t,
                    p_obj: p,
                    n_obj: n,
                    // u = (p_i + 1)/2, v = (p_j + 1)/2.
                    dpdu_obj: {
                        let mut e = DVec3::ZERO;
                        e[i] = 1.0;
                        e
                    },
                    du_scale: 2.0,
                    dpdv_obj: {
                        let mut e = DVec3::ZERO;
                        e[j] = 2.0;
                        e
                    },
                    uv: Vec2::new(((p[i] + 1.0) * 0.5) as f32, ((p[j] + 1.0) * 0.5) as f32),
                })
            }
        }
    }

    /// A point and normal in object space whose world image is uniform by world area.
    #[inline]
    pub(super) fn sample_object(&self, u: Vec3) -> (DVec3, DVec3) {
        let u = u.as_dvec3();
        match self.kind {
            AnalyticKind::Sphere => {
                let mut n = unit_sphere_dir(u.x, u.y);
                if !self.similarity {
                    // Rejection against the area scale factor J(n) = |det L| |L⁻ᵀ n|; extra
                    // numbers from a PCG32 stream seeded by a hash of u (deterministic per sample).
                    let mut rng = Pcg32::new(
                        crate::sampling::mix64(
                            u.x.to_bits()
                                ^ u.y.to_bits().rotate_left(21)
                                ^ u.z.to_bits().rotate_left(42),
                        ),
                        0,
                    );
                    let mut next = || rng.next_f64();
                    let mut accept = u.z;
                    for _ in 0..256 {
                        if accept * self.jacobian_bound <= (self.normal_matrix * n).length() {
                            break;
                        }
                        n = unit_sphere_dir(next(), next());
                        accept = next();
                    }
                }
                (n, n)
            }
            AnalyticKind::Rectangle => {
                (DVec3::new(2.0 * u.x - 1.0, 2.0 * u.y - 1.0, 0.0), DVec3::Z)
            }
            AnalyticKind::Cylinder => {
                // Mitsuba's mapping: z = u.x, φ = 2π u.y (uniform by area: the area element is
                // r ℓ dφ dz everywhere).
                let phi = 2.0 * std::f64::consts::PI * u.y;
                let n = DVec3::new(phi.cos(), phi.sin(), 0.0);
                (DVec3::new(n.x, n.y, u.x), n)
            }
            AnalyticKind::Disk => {
                let r = u.x.sqrt();
                let phi = 2.0 * std::f64::consts::PI * u.y;
                (DVec3::new(r * phi.cos(), r * phi.sin(), 0.0), DVec3::Z)
            }
            AnalyticKind::Cuboid => {
                // u.z picks the face, (u.x, u.y) the point: a stratified 2-D sample stays stratified.
                let face = self.face_cdf.partition_point(|&c| c <= u.z).min(5);
                let axis = face / 2;
                let sign = if face % 2 == 0 { -1.0 } else { 1.0 };
                let mut p = DVec3::ZERO;
                p[axis] = sign;
                p[(axis + 1) % 3] = 2.0 * u.x - 1.0;
                p[(axis + 2) % 3] = 2.0 * u.y - 1.0;
                let mut n = DVec3::ZERO;
                n[axis] = sign;
                (p, n)
            }
        }
    }
}

/// Mitsuba 3's `cylinder` placement: `to_world · translate(p0) · to_frame(axis) · scale(r, r, ℓ)` with
/// `axis = (p1 − p0)/ℓ`, `ℓ = |p1 − p0|` and `to_frame` the frame of [`crate::core::Frame::from_normal`]
/// (Duff et al., the same basis as Mitsuba's `coordinate_system`, so the uv seam φ = 0 is where
/// Mitsuba's is). As Mitsuba, the linear part is then split into rotation and stretch (polar
/// decomposition, Newton's iteration Q ← (Q + Q⁻ᵀ)/2) and only the stretch's diagonal (r, r, ℓ) is
/// kept: a shear or a non-uniform scale across the axis is dropped. Returns the unit-cylinder
/// transform `T · Q · diag(r, r, ℓ)`. Normals point outwards also where `Q` is a reflection (as
/// Mitsuba 3.9.1 renders it: checked with a mirrored `to_world`).
pub(super) fn cylinder_transform(
    p0: Vec3,
    p1: Vec3,
    radius: f32,
    to_world: Affine3A,
) -> Option<Affine3A> {
    let (p0, p1) = (p0.as_dvec3(), p1.as_dvec3());
    let axis = p1 - p0;
    let len = axis.length();
    if !(len > 0.0 && len.is_finite() && radius != 0.0 && radius.is_finite()) {
        return None;
    }
    let n = (axis / len).as_vec3();
    let (s, t) = n.any_orthonormal_pair();
    let frame = DMat3::from_cols(s.as_dvec3(), t.as_dvec3(), n.as_dvec3());
    let tw = to_world.as_daffine3();
    let r = f64::from(radius);
    let m = tw.matrix3 * frame * DMat3::from_diagonal(DVec3::new(r, r, len));
    let translation = tw.transform_point3(p0);
    let mut q = m;
    for _ in 0..25 {
        let inv_t = q.inverse().transpose();
        if !inv_t.is_finite() {
            return None;
        }
        q = (q + inv_t) * 0.5;
    }
    let stretch = q.transpose() * m;
    let (radius, length) = (stretch.x_axis.x.abs(), stretch.z_axis.z.abs());
    let unit = DAffine3 {
        matrix3: q * DMat3::from_diagonal(DVec3::new(radius, radius, length)),
        translation,
    };
    let a = Affine3A::from_mat3_translation(unit.matrix3.as_mat3(), unit.translation.as_vec3());
    a.is_finite().then_some(a)
}

impl Analytic {
    /// The uv that a hit at the sampled object-space point `p` (normal `n`, from
    /// [`Analytic::sample_object`]) reports, so textured emitters read the same texel whether their
    /// surface is hit or sampled.
    pub(super) fn uv_of_sample(&self, p: DVec3, n: DVec3) -> Vec2 {
        let tau = 2.0 * std::f64::consts::PI;
        let angle = |y: f64, x: f64| {
            let phi = y.atan2(x);
            if phi < 0.0 { phi + tau } else { phi }
        };
        match self.kind {
            AnalyticKind::Sphere => Vec2::new(
                (angle(p.y, p.x) / tau) as f32,
                (p.z.clamp(-1.0, 1.0).acos() / std::f64::consts::PI) as f32,
            ),
            AnalyticKind::Rectangle => {
                Vec2::new(((p.x + 1.0) * 0.5) as f32, ((p.y + 1.0) * 0.5) as f32)
            }
            AnalyticKind::Cylinder => Vec2::new((angle(p.y, p.x) / tau) as f32, p.z as f32),
            AnalyticKind::Disk => Vec2::new(
                (p.x * p.x + p.y * p.y).sqrt() as f32,
                (angle(p.y, p.x) / tau) as f32,
            ),
            AnalyticKind::Cuboid => {
                let axis = (0..3).find(|&k| n[k] != 0.0).unwrap_or(2);
                let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
                Vec2::new(((p[i] + 1.0) * 0.5) as f32, ((p[j] + 1.0) * 0.5) as f32)
            }
        }
    }
}
