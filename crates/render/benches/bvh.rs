//! Wide-BVH build time and single-threaded ray throughput on a ~1.3M-triangle icosphere (on the
//! default SIMD path; `SNELL_SIMD=scalar|sse2|avx2` picks another).
//!
//! `cargo bench -p snell-render --bench bvh`. Primary rays: a pinhole camera grid looking at the mesh.
//! Incoherent rays: origins uniform on a sphere around the mesh, aimed at random points inside it.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use glam::{Affine3A, Vec3};
use snell_render::accel::wide::{Prim, WideBvh};
use snell_render::accel::{Geometry, SimdPath};
use snell_render::core::{Aabb, Ray};
use snell_render::sampling::Pcg32;
use snell_render::shape::Shape;
use snell_render::shape::TriangleMesh;

const SUBDIVISIONS: u32 = 8; // 20 · 4⁸ = 1,310,720 triangles
const RAYS: usize = 1 << 16;

/// A slightly bumpy icosphere, so the mesh is not trivially a sphere.
fn mesh() -> TriangleMesh {
    let mut m = TriangleMesh::icosphere(SUBDIVISIONS);
    for p in &mut m.positions {
        let bump = 1.0 + 0.05 * (9.0 * p.x).sin() * (7.0 * p.y).cos() * (5.0 * p.z).sin();
        *p *= bump;
    }
    m.normals = None;
    m
}

fn primary_rays(n_side: usize) -> Vec<Ray> {
    let eye = Vec3::new(0.0, -0.5, 3.0);
    let fwd = (Vec3::ZERO - eye).normalize();
    let right = fwd.cross(Vec3::Y).normalize();
    let up = right.cross(fwd);
    let tan = (25f32.to_radians()).tan();
    let mut rays = Vec::with_capacity(n_side * n_side);
    for j in 0..n_side {
        for i in 0..n_side {
            let x = (2.0 * (i as f32 + 0.5) / n_side as f32 - 1.0) * tan;
            let y = (1.0 - 2.0 * (j as f32 + 0.5) / n_side as f32) * tan;
            rays.push(Ray::new(eye, (fwd + x * right + y * up).normalize()));
        }
    }
    rays
}

fn incoherent_rays(n: usize) -> Vec<Ray> {
    let mut rng = Pcg32::new(42, 0);
    (0..n)
        .map(|_| {
            let o = rng.unit_vector() * 3.0;
            let target = rng.unit_vector() * rng.next_f32().cbrt();
            Ray::new(o, (target - o).normalize())
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let t0 = Instant::now();
    let shape = Shape::mesh(mesh(), Affine3A::IDENTITY).expect("valid mesh");
    let shape_time = t0.elapsed();
    let tris = shape.primitive_count();
    let bounds: Vec<Aabb> = (0..tris).map(|i| shape.primitive_bounds(i)).collect();
    let verts: Vec<[Vec3; 3]> = (0..tris).map(|i| shape.triangle(i).unwrap()).collect();

    let t0 = Instant::now();
    let geo = Geometry::new(vec![shape.clone()]).expect("geometry");
    let geo_time = t0.elapsed();
    let bvh = geo.bvh();
    let leaves = bvh.leaf_count();
    let shape_bytes = tris * (12 + 4) + tris / 2 * 12; // indices + area CDF + vertices (V ≈ T/2)
    println!(
        "bvh bench: {tris} triangles; Shape::mesh {:.0} ms; Geometry::new {:.0} ms; {} wide nodes \
         ({leaves} leaves, {:.2} tris/leaf, {} packets, {:.2} tris/packet); SIMD path {:?}",
        shape_time.as_secs_f64() * 1e3,
        geo_time.as_secs_f64() * 1e3,
        bvh.node_count(),
        tris as f64 / leaves as f64,
        bvh.packet_count(),
        tris as f64 / bvh.packet_count() as f64,
        SimdPath::auto(),
    );
    println!(
        "bvh bench: bytes/triangle: nodes {:.1} + packets (with the vertex copies) {:.1} = {:.1} in the \
         accelerator; shape's own mesh arrays ≈ {:.1} more",
        (bvh.memory_bytes() - bvh.packet_count() * 160) as f64 / tris as f64,
        (bvh.packet_count() * 160) as f64 / tris as f64,
        geo.accel_memory_bytes() as f64 / tris as f64,
        shape_bytes as f64 / tris as f64
    );

    let mut g = c.benchmark_group("bvh");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    g.throughput(criterion::Throughput::Elements(tris as u64));
    g.bench_function("build_1.3M_tris", |b| {
        b.iter(|| {
            black_box(WideBvh::build(black_box(&bounds), |i| {
                Prim::Triangle(verts[i as usize])
            }))
        })
    });

    for (name, rays) in [
        ("primary_rays", primary_rays(256)),
        ("incoherent_rays", incoherent_rays(RAYS)),
    ] {
        let hits = rays
            .iter()
            .filter(|r| geo.intersect(r, f32::INFINITY).is_some())
            .count();
        println!(
            "bvh bench: {name}: {} rays, {:.1}% hit",
            rays.len(),
            100.0 * hits as f64 / rays.len() as f64
        );
        g.throughput(Throughput::Elements(rays.len() as u64));
        g.bench_function(format!("{name}_closest"), |b| {
            b.iter_batched(
                || (),
                |_| {
                    let mut n = 0u32;
                    for r in &rays {
                        n += geo.intersect(r, f32::INFINITY).is_some() as u32;
                    }
                    black_box(n)
                },
                BatchSize::SmallInput,
            )
        });
        g.bench_function(format!("{name}_occluded"), |b| {
            b.iter(|| {
                let mut n = 0u32;
                for r in &rays {
                    n += geo.occluded(r, f32::INFINITY) as u32;
                }
                black_box(n)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
