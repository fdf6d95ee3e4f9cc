//! Samples per second of the built-in showcase scene with 1 and 2 threads.
//!
//!     cargo bench -p snell-render --bench showcase

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use snell_render::render::{RenderJob, RenderSettings};
use snell_render::showcase::showcase_with;
use std::hint::black_box;
use std::time::Duration;

fn showcase(c: &mut Criterion) {
    // A quarter of the default resolution per side keeps each iteration short; samples/s is what counts.
    let (w, h, spp) = (160u32, 120u32, 4u32);
    let scene = showcase_with(w, h).expect("showcase");
    let mut group = c.benchmark_group("showcase");
    group.throughput(Throughput::Elements(u64::from(w * h * spp)));
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(8));
    for threads in [1usize, 2] {
        let settings = RenderSettings {
            spp,
            threads: Some(threads),
            progress: false,
            ..scene.settings.clone()
        };
        group.bench_function(format!("{threads}_threads"), |b| {
            b.iter(|| {
                black_box(
                    RenderJob::with_settings(&scene, settings.clone())
                        .run()
                        .expect("render"),
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, showcase);
criterion_main!(benches);
