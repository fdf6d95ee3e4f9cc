//! Random numbers and sample warps.
//!
//! - [`Sampler`] (`sampler.rs`): per-sample Owen-scrambled Sobol points. Every pixel sample
//!   `(seed, x, y, s)` gets its own numbers, so an image is bit-identical for any number of threads,
//!   tiles, crops or machines, and a sample range `a..b` rendered alone draws exactly the numbers it
//!   would draw inside `0..spp`.
//! - `rng.rs`: the one small hash ([`mix64`]) and stream generator ([`Pcg32`]) used everywhere.
//! - `warp.rs`: warps from `[0,1)²` to disks, hemispheres, spheres, cones and triangles, with pdfs.
//! - [`power_heuristic`] for multiple importance sampling (Veach's β = 2).
//! - [`Distribution1D`] / [`Distribution2D`] (`distribution.rs`): piecewise-constant densities for
//!   importance-sampling tabulated functions such as environment maps.
//!
//! Must not know: shapes, materials, lights or the film.

mod distribution;
pub mod rng;
mod sampler;
mod warp;

pub use distribution::{Distribution1D, Distribution2D};
pub use rng::{Pcg32, mix64};
pub use sampler::Sampler;
pub use warp::*;

/// The largest `f32` strictly below 1 (`1 - 2⁻²⁴`): the upper end of every `[0,1)` sample.
pub const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;

/// Veach's power heuristic (β = 2) weight for a sample drawn from strategy f, with `nf` samples of f at
/// density `f_pdf` and `ng` samples of g at density `g_pdf`: `(nf·f)² / ((nf·f)² + (ng·g)²)`.
/// Returns 1 when f's density is infinite (a delta) and 0 when both are zero.
pub fn power_heuristic(nf: u32, f_pdf: f32, ng: u32, g_pdf: f32) -> f32 {
    // In f64 so that squaring large densities cannot overflow.
    let f = f64::from(nf) * f64::from(f_pdf);
    let g = f64::from(ng) * f64::from(g_pdf);
    if f.is_infinite() {
        return 1.0;
    }
    if g.is_infinite() {
        return 0.0;
    }
    let (f2, g2) = (f * f, g * g);
    if f2 + g2 > 0.0 {
        (f2 / (f2 + g2)) as f32
    } else {
        0.0
    }
}

/// Gauss–Legendre nodes and weights `(x, w)` on [−1, 1] for `n` points (Newton iteration on the
/// Legendre polynomial Pₙ, in f64), for tabulating integrals (roughplastic's coating tables, the
/// tests' pdf integrals).
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0f64, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-15 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;
    use std::f32::consts::PI;

    fn samples(n: u32) -> impl Iterator<Item = Sampler> {
        (0..n).map(|i| Sampler::new(7, i % 97, i / 97, i))
    }

    #[test]
    fn sampler_is_deterministic_and_in_unit_interval() {
        let mut a = Sampler::new(1, 2, 3, 4);
        let mut b = Sampler::new(1, 2, 3, 4);
        let mut c = Sampler::new(1, 2, 3, 5);
        let xs: Vec<f32> = (0..64).map(|_| a.next_1d()).collect();
        let ys: Vec<f32> = (0..64).map(|_| b.next_1d()).collect();
        let zs: Vec<f32> = (0..64).map(|_| c.next_1d()).collect();
        assert_eq!(xs, ys);
        assert_ne!(xs, zs);
        assert!(xs.iter().all(|&x| (0.0..1.0).contains(&x)));
        // Mean of many draws is close to 1/2.
        let mut s = Sampler::new(0, 0, 0, 0);
        let mean = (0..100_000).map(|_| f64::from(s.next_1d())).sum::<f64>() / 1e5;
        assert!((mean - 0.5).abs() < 0.005, "{mean}");
        const { assert!(ONE_MINUS_EPSILON < 1.0) };
        assert_eq!(
            (u32::MAX >> 8) as f32 * (1.0 / 16_777_216.0),
            ONE_MINUS_EPSILON
        );
    }

    #[test]
    fn pcg32_matches_reference_sequence() {
        // pcg32_srandom_r(42, 54) from the PCG reference implementation's demo.
        let mut rng = Pcg32::new(42, 54);
        let got: Vec<u32> = (0..6).map(|_| rng.next_u32()).collect();
        assert_eq!(
            got,
            [
                0xa15c02b7, 0x7b47f409, 0xba1d3330, 0x83d2f293, 0xbfa4784b, 0xcbed606e
            ]
        );
    }

    #[test]
    fn warps_land_on_their_domains() {
        for mut s in samples(20_000) {
            let u = s.next_2d();
            let d = uniform_disk_concentric(u);
            assert!(d.length() <= 1.0 + 1e-6);
            let h = cosine_hemisphere(u);
            assert!((h.length() - 1.0).abs() < 1e-5 && h.z >= 0.0);
            let h = uniform_hemisphere(u);
            assert!((h.length() - 1.0).abs() < 1e-5 && h.z >= 0.0);
            let w = uniform_sphere(u);
            assert!((w.length() - 1.0).abs() < 1e-5);
            let c = uniform_cone(u, 0.8);
            assert!((c.length() - 1.0).abs() < 1e-5 && c.z >= 0.8 - 1e-6);
            let (b0, b1) = uniform_triangle(u);
            assert!(b0 >= 0.0 && b1 >= 0.0 && b0 + b1 <= 1.0 + 1e-6);
        }
    }

    #[test]
    fn warps_match_their_pdfs() {
        // Cosine hemisphere: E[1/pdf] over the hemisphere = its solid angle 2π.
        let n = 200_000;
        let mut acc = 0.0f64;
        let mut cone_acc = 0.0f64;
        let mut disk_quadrant = 0u32;
        let mut sphere_up = 0u32;
        let mut tri_b0_small = 0u32;
        for mut s in samples(n) {
            let u = s.next_2d();
            let w = cosine_hemisphere(u);
            acc += 1.0 / f64::from(cosine_hemisphere_pdf(w.z).max(1e-12));
            // E[cos θ] under the cosine density is 2/3.
            cone_acc += f64::from(w.z);
            if uniform_disk_concentric(u).min_element() > 0.0 {
                disk_quadrant += 1;
            }
            if uniform_sphere(u).z > 0.5 {
                sphere_up += 1;
            }
            if uniform_triangle(u).0 < 0.5 {
                tri_b0_small += 1;
            }
        }
        let n = f64::from(n);
        assert!((acc / n / (2.0 * std::f64::consts::PI) - 1.0).abs() < 0.05);
        assert!((cone_acc / n - 2.0 / 3.0).abs() < 0.005);
        assert!((f64::from(disk_quadrant) / n - 0.25).abs() < 0.005);
        assert!((f64::from(sphere_up) / n - 0.25).abs() < 0.005);
        // Area of {b0 < 1/2} in the triangle is 3/4.
        assert!((f64::from(tri_b0_small) / n - 0.75).abs() < 0.005);
        // Densities integrate: uniform densities times measure are 1.
        assert!((uniform_sphere_pdf() * 4.0 * PI - 1.0).abs() < 1e-6);
        assert!((uniform_cone_pdf(0.5) * 2.0 * PI * 0.5 - 1.0).abs() < 1e-6);
        assert!((uniform_disk_pdf() * PI - 1.0).abs() < 1e-6);
    }

    #[test]
    fn power_heuristic_weights() {
        assert_eq!(power_heuristic(1, 1.0, 1, 1.0), 0.5);
        assert_eq!(power_heuristic(1, f32::INFINITY, 1, 1.0), 1.0);
        assert_eq!(power_heuristic(1, 0.0, 1, 0.0), 0.0);
        let w = power_heuristic(1, 2.0, 1, 1.0) + power_heuristic(1, 1.0, 1, 2.0);
        assert!((w - 1.0).abs() < 1e-6);
    }

    #[test]
    fn distribution1d_pdf_integrates_and_sampling_matches() {
        let func = [0.0, 1.0, 3.0, 0.0, 4.0, 2.0, f32::NAN, -1.0];
        let d = Distribution1D::new(&func).unwrap();
        let n = func.len();
        // ∫pdf = Σ pdf(bin centre) / n = 1.
        let integral: f32 = (0..n)
            .map(|i| d.pdf((i as f32 + 0.5) / n as f32))
            .sum::<f32>()
            / n as f32;
        assert!((integral - 1.0).abs() < 1e-6);
        let mut hist = vec![0u32; n];
        let draws = 100_000;
        for mut s in samples(draws) {
            let (x, pdf, i) = d.sample_continuous(s.next_1d());
            assert!((0.0..1.0).contains(&x));
            assert_eq!(i, ((x * n as f32) as usize).min(n - 1));
            assert!((pdf - d.pdf(x)).abs() < 1e-6 && pdf > 0.0);
            hist[i] += 1;
        }
        for (i, &count) in hist.iter().enumerate() {
            let expected = d.pdf((i as f32 + 0.5) / n as f32) / n as f32;
            let got = count as f32 / draws as f32;
            assert!(
                (got - expected).abs() < 0.01,
                "bin {i}: {got} vs {expected}"
            );
        }
        assert!(Distribution1D::new(&[]).is_err());
        // All zero → uniform.
        let z = Distribution1D::new(&[0.0, 0.0]).unwrap();
        assert_eq!(z.pdf(0.3), 1.0);
        assert_eq!(z.sample_continuous(0.75).0, 0.75);
    }

    #[test]
    fn distribution2d_pdf_integrates_and_sampling_matches() {
        let (w, h) = (6, 4);
        let func: Vec<f32> = (0..w * h)
            .map(|i| {
                if i / w == 2 {
                    0.0
                } else {
                    ((i * 7) % 5) as f32 + 0.25
                }
            })
            .collect();
        let d = Distribution2D::new(&func, w, h).unwrap();
        let mut integral = 0.0;
        for y in 0..h {
            for x in 0..w {
                let uv = Vec2::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
                integral += d.pdf(uv) / (w * h) as f32;
            }
        }
        assert!((integral - 1.0).abs() < 1e-5, "{integral}");
        let mut hist = vec![0u32; w * h];
        let draws = 200_000;
        for mut s in samples(draws) {
            let (uv, pdf) = d.sample(s.next_2d());
            assert!((0.0..1.0).contains(&uv.x) && (0.0..1.0).contains(&uv.y));
            assert!(
                (pdf - d.pdf(uv)).abs() <= 1e-5 * pdf.max(1.0),
                "{pdf} {}",
                d.pdf(uv)
            );
            let (x, y) = ((uv.x * w as f32) as usize, (uv.y * h as f32) as usize);
            assert_ne!(y, 2, "sampled a zero row");
            hist[y * w + x] += 1;
        }
        for y in 0..h {
            for x in 0..w {
                let uv = Vec2::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
                let expected = d.pdf(uv) / (w * h) as f32;
                let got = hist[y * w + x] as f32 / draws as f32;
                assert!(
                    (got - expected).abs() < 0.005,
                    "({x},{y}): {got} vs {expected}"
                );
            }
        }
        assert!(Distribution2D::new(&func, 5, 4).is_err());
        assert!(Distribution2D::new(&[], 0, 0).is_err());
    }
}
