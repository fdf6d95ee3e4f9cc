//! Cost of one BSDF sample plus one evaluation (what a path vertex with next-event estimation pays)
//! for each microfacet BSDF, `principled` and `bumpmap` against the smooth dielectric.
//!
//! `cargo bench -p snell-render --bench bsdf`. Each iteration runs `sample` and `eval` (plus `pdf`
//! for the smooth lobes, which MIS needs) on 1024 fixed (wo, u) inputs; the reported time divided
//! by 1024 is the cost per call.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::{Vec2, Vec3};
use snell_render::Color;
use snell_render::bsdf::{
    Bsdf, BsdfContext, BumpMap, Conductor, Dielectric, Diffuse, LocalHit, MicrofacetType,
    PLASTIC_EXT_IOR, PLASTIC_INT_IOR, Plastic, Principled, PrincipledThin, RoughConductor,
    RoughDielectric, RoughPlastic, Roughness,
};
use snell_render::sampling::Pcg32;
use snell_render::showcase::{GOLD_ETA, GOLD_K};
use snell_render::texture::Texture;

const N: usize = 1024;

fn inputs() -> Vec<(LocalHit, f32, Vec2, Vec3)> {
    let mut rng = Pcg32::new(1, 2);
    let mut uv_rng = Pcg32::new(3, 4);
    (0..N)
        .map(|_| {
            let mut wo = rng.unit_vector();
            // Mostly from outside, a quarter from inside (dielectrics refract the other way).
            if rng.next_f32() < 0.75 {
                wo.z = wo.z.abs();
            } else {
                wo.z = -wo.z.abs();
            }
            // uv from a stream of its own, so the other inputs are those of earlier runs.
            let uv = Vec2::new(uv_rng.next_f32(), uv_rng.next_f32());
            let h = LocalHit::flat(wo.normalize(), Vec3::Z, uv);
            let wi = rng.unit_vector();
            (
                h,
                rng.next_f32(),
                Vec2::new(rng.next_f32(), rng.next_f32()),
                wi,
            )
        })
        .collect()
}

fn bsdfs() -> Vec<(&'static str, Bsdf)> {
    let diffuse = || Texture::Constant(Color::new(0.6, 0.3, 0.1));
    let a = Roughness::isotropic(0.3);
    vec![
        ("dielectric", Bsdf::Dielectric(Dielectric::new(1.5, 1.0))),
        (
            "roughdielectric_ggx",
            Bsdf::RoughDielectric(RoughDielectric::new(
                1.5,
                1.0,
                MicrofacetType::Ggx,
                a.clone(),
            )),
        ),
        (
            "roughdielectric_beckmann",
            Bsdf::RoughDielectric(RoughDielectric::new(
                1.5,
                1.0,
                MicrofacetType::Beckmann,
                a.clone(),
            )),
        ),
        (
            "roughconductor_ggx",
            Bsdf::RoughConductor(RoughConductor::new(
                Conductor::metal(GOLD_ETA, GOLD_K),
                MicrofacetType::Ggx,
                a.clone(),
            )),
        ),
        (
            "roughconductor_beckmann",
            Bsdf::RoughConductor(RoughConductor::new(
                Conductor::metal(GOLD_ETA, GOLD_K),
                MicrofacetType::Beckmann,
                a,
            )),
        ),
        (
            "plastic",
            Bsdf::Plastic(Plastic::new(PLASTIC_INT_IOR, PLASTIC_EXT_IOR, diffuse())),
        ),
        (
            "roughplastic_ggx",
            Bsdf::RoughPlastic(RoughPlastic::new(
                PLASTIC_INT_IOR,
                PLASTIC_EXT_IOR,
                MicrofacetType::Ggx,
                0.3,
                diffuse(),
            )),
        ),
        (
            "principled_default",
            Bsdf::Principled(Box::new(Principled::new())),
        ),
        (
            "principled_all_lobes",
            Bsdf::Principled(Box::new(all_lobes())),
        ),
        (
            "principledthin_default",
            Bsdf::PrincipledThin(Box::new(PrincipledThin::new())),
        ),
        (
            "principledthin_all_lobes",
            Bsdf::PrincipledThin(Box::new(thin_all_lobes())),
        ),
        ("diffuse", Bsdf::Diffuse(Diffuse::new(Color::splat(0.5)))),
        (
            "bumpmap_diffuse",
            Bsdf::BumpMap(BumpMap::new(
                Bsdf::Diffuse(Diffuse::new(Color::splat(0.5))),
                bumps(),
                0.3,
            )),
        ),
        (
            "bumpmap_roughconductor_ggx",
            Bsdf::BumpMap(BumpMap::new(
                Bsdf::RoughConductor(RoughConductor::new(
                    Conductor::metal(GOLD_ETA, GOLD_K),
                    MicrofacetType::Ggx,
                    Roughness::isotropic(0.3),
                )),
                bumps(),
                0.3,
            )),
        ),
    ]
}

/// A thin principled sheet with every lobe on (α = 0.3 for the specular reflection).
fn thin_all_lobes() -> PrincipledThin {
    let c = |v: f32| Texture::Constant(Color::splat(v));
    let mut p = PrincipledThin::new();
    p.base_color = Texture::Constant(Color::new(0.6, 0.3, 0.1));
    p.roughness = c(0.3f32.sqrt());
    p.spec_trans = c(0.5);
    p.diff_trans = c(0.8);
    p.spec_tint = c(0.3);
    p.sheen = c(0.5);
    p.sheen_tint = c(0.5);
    p.flatness = c(0.3);
    p
}

/// A 64 × 48 grey height field of round bumps for the `bumpmap` rows (read at varying uv).
fn bumps() -> Texture {
    let (w, h) = (64u32, 48u32);
    let pixels = (0..w * h)
        .map(|k| {
            let (x, y) = ((k % w) as f32 / w as f32, (k / w) as f32 / h as f32);
            Color::splat(0.5 + 0.4 * (12.0 * x).sin() * (9.0 * y).cos())
        })
        .collect();
    Texture::bitmap(
        std::sync::Arc::new(snell_render::core::Image {
            width: w,
            height: h,
            pixels,
        }),
        glam::Affine2::IDENTITY,
    )
}

/// A principled BSDF with every lobe on (α = 0.3 for the main lobes, as the others here).
fn all_lobes() -> Principled {
    let c = |v: f32| Texture::Constant(Color::splat(v));
    let mut p = Principled::new();
    p.base_color = Texture::Constant(Color::new(0.6, 0.3, 0.1));
    p.roughness = c(0.3f32.sqrt());
    p.metallic = c(0.3);
    p.spec_trans = c(0.5);
    p.spec_tint = c(0.3);
    p.sheen = c(0.5);
    p.sheen_tint = c(0.5);
    p.flatness = c(0.3);
    p.clearcoat = c(0.8);
    p.clearcoat_gloss = c(0.5);
    p
}

fn bench(c: &mut Criterion) {
    let inputs = inputs();
    let ctx = BsdfContext::default();
    let mut g = c.benchmark_group("bsdf_sample_eval");
    g.throughput(Throughput::Elements(N as u64));
    for (name, bsdf) in bsdfs() {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut acc = Color::ZERO;
                for (h, u1, u2, wi) in &inputs {
                    if let Some(s) = bsdf.sample(&ctx, h, *u1, *u2) {
                        acc += s.weight;
                    }
                    acc += bsdf.eval(&ctx, h, *wi) * bsdf.pdf(&ctx, h, *wi);
                }
                black_box(acc)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
