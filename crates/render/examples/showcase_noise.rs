//! How clean is the showcase? Renders it with two seeds and prints the RMSE between them in sRGB [0, 1]
//! units (the README's goal: below 0.02), with the render time of each.
//!
//!     cargo run --release -p snell-render --example showcase_noise [SPP [DIFF.png [MAX_DEPTH]]]

use snell_render::core::image::linear_to_srgb;
use snell_render::render::{RenderJob, RenderSettings};
use snell_render::showcase::showcase;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut scene = showcase()?;
    if let Some(d) = std::env::args().nth(3) {
        scene.integrator = scene.integrator.with_max_depth(d.parse()?);
    }
    let spp = match std::env::args().nth(1) {
        Some(s) => s.parse()?,
        None => scene.settings.spp,
    };
    let mut images = Vec::new();
    for seed in [0u64, 1] {
        let s = RenderSettings {
            spp,
            seed,
            ..scene.settings.clone()
        };
        let (film, stats) = RenderJob::with_settings(&scene, s).run()?;
        println!("seed {seed}: {stats}");
        images.push(film.full_image());
    }
    let srgb = |v: f32| linear_to_srgb(v.clamp(0.0, 1.0));
    let (a, b) = (&images[0].pixels, &images[1].pixels);
    let sum: f64 = a
        .iter()
        .zip(b)
        .flat_map(|(p, q)| (0..3).map(move |c| (srgb(p[c]) - srgb(q[c])) as f64))
        .map(|d| d * d)
        .sum();
    let rmse = (sum / (a.len() * 3) as f64).sqrt();
    if let Some(path) = std::env::args().nth(2) {
        // A picture of where the two renders differ (|difference| × 4, sRGB), to see where noise lives.
        let mut diff = images[0].clone();
        for (d, q) in diff.pixels.iter_mut().zip(b) {
            for c in 0..3 {
                d[c] = (srgb(d[c]) - srgb(q[c])).abs() * 4.0;
            }
            *d = d.powf(2.2);
        }
        snell_render::io::write_image(std::path::Path::new(&path), &diff, 0.0)?;
    }
    println!("{spp} spp: RMSE between seeds 0 and 1 = {rmse:.4} (sRGB [0, 1] units)");
    Ok(())
}
