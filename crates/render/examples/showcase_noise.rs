//! How clean is the showcase? Renders it with two seeds and prints the RMSE between them in sRGB [0, 1]
//! units (the README's goal: below 0.02), with the render time of each.
//!
//!     cargo run --release -p snell-render --example showcase_noise [SPP]

use snell_render::driver::RenderSettings;
use snell_render::image_io::linear_to_srgb;
use snell_render::showcase::showcase;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scene = showcase()?;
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
        let (film, stats) = scene.render(&s)?;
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
    println!("{spp} spp: RMSE between seeds 0 and 1 = {rmse:.4} (sRGB [0, 1] units)");
    Ok(())
}
