//! `snell render` and `snell merge`: render a scene (the built-in showcase by default) to PNG or EXR,
//! optionally only a crop window and a sample range, and merge such partial renders exactly.

use crate::BadInput;
use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use snell_render::RenderError;
use snell_render::film::Film;
use snell_render::integrator::IntegratorKind;
use snell_render::io::write_image;
use snell_render::render::{Overrides, RenderJob};
use snell_render::scene::Scene;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Which integrator renders.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum IntegratorName {
    /// Recursive reflect/refract tree with direct light on diffuse surfaces.
    Whitted,
    /// Unbiased path tracing with next-event estimation and MIS.
    Path,
    /// Direct illumination only (Mitsuba's `direct`): emitter and BSDF samples with MIS.
    Direct,
    /// Particle (light) tracing, Mitsuba's `ptracer`: light paths splatted onto the film.
    Ptracer,
}

/// Arguments of `snell render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// Scene to render; without one, the built-in showcase (a box with glass, gold, a mirror and water).
    pub scene: Option<PathBuf>,
    /// Output file, `.png` (8-bit sRGB) or `.exr` (linear float, a mergeable partial film).
    /// Default: `<scene name>.png` in the current directory.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Integrator (default: the scene's; the showcase uses `path`).
    #[arg(long, value_enum)]
    pub integrator: Option<IntegratorName>,
    /// Samples per pixel (default: the scene's).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(snell_render::render::MAX_SPP)))]
    pub spp: Option<u32>,
    /// Maximum path depth (Mitsuba's convention: −1 unbounded, 1 emitters seen directly only).
    #[arg(long, allow_hyphen_values = true)]
    pub max_depth: Option<i32>,
    /// Seed of the random sequence; the same seed gives the same image bits (default: the scene's
    /// sampler seed, 0 for the showcase).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Set a scene parameter: `-D name=value` overrides `<default name="name" .../>` and replaces
    /// `$name` in the scene file (as `mitsuba -D`). Repeatable.
    #[arg(short = 'D', value_name = "NAME=VALUE", value_parser = snell_scene::parse_define)]
    pub define: Vec<(String, String)>,
    /// Film size `W,H` replacing the scene's film `width` and `height` (a preview): the field of
    /// view follows the new aspect ratio as Mitsuba's `fov_axis` says. Needs a scene file.
    #[arg(long, value_name = "W,H", value_parser = parse_res)]
    pub res: Option<(u32, u32)>,
    /// Render only the half-open pixel window [x0, x1) × [y0, y1), given as `x0,y0,x1,y1`.
    #[arg(long, value_parser = parse_crop)]
    pub crop: Option<[u32; 4]>,
    /// Render only the half-open range of sample indices [a, b), given as `a..b` (b ≤ spp).
    #[arg(long, value_parser = parse_samples)]
    pub samples: Option<Range<u32>>,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Exposure in stops for PNG output (the pixel values are multiplied by 2^exposure).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub exposure: f32,
}

/// Arguments of `snell merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Partial films (`.exr` written by `snell render`) to merge.
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
    /// Output file, `.png` or `.exr`.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Exposure in stops for PNG output.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub exposure: f32,
}

fn parse_crop(s: &str) -> Result<[u32; 4], String> {
    let v: Vec<&str> = s.split(',').map(str::trim).collect();
    let nums: Option<Vec<u32>> = v.iter().map(|x| x.parse().ok()).collect();
    match nums.as_deref() {
        Some(&[x0, y0, x1, y1]) if x0 < x1 && y0 < y1 => Ok([x0, y0, x1, y1]),
        Some(&[_, _, _, _]) => Err(format!(
            "'{s}' is an empty window; expected x0,y0,x1,y1 with x0 < x1 and y0 < y1"
        )),
        _ => Err(format!(
            "'{s}' is not a window; expected x0,y0,x1,y1 (four whole numbers, half-open)"
        )),
    }
}

fn parse_res(s: &str) -> Result<(u32, u32), String> {
    let max = snell_render::camera::MAX_RESOLUTION;
    let v: Vec<&str> = s.split(',').map(str::trim).collect();
    let nums: Option<Vec<u32>> = v.iter().map(|x| x.parse().ok()).collect();
    match nums.as_deref() {
        Some(&[w, h]) if (1..=max).contains(&w) && (1..=max).contains(&h) => Ok((w, h)),
        _ => Err(format!(
            "'{s}' is not a film size; expected W,H (two whole numbers, each 1 ..= {max})"
        )),
    }
}

fn parse_samples(s: &str) -> Result<Range<u32>, String> {
    let bad = || {
        format!("'{s}' is not a sample range; expected a..b with whole numbers a < b (half-open)")
    };
    let (a, b) = s.split_once("..").ok_or_else(bad)?;
    let (a, b): (u32, u32) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if a < b { Ok(a..b) } else { Err(bad()) }
}

/// Loads the scene to render: the built-in showcase, or a Mitsuba 3 XML scene file (with the `-D`
/// definitions). The loader's warnings go to stderr; its errors are bad input (exit code 2).
fn load_scene(
    path: Option<&Path>,
    defines: &[(String, String)],
    res: Option<(u32, u32)>,
) -> Result<Scene> {
    match path {
        None => {
            if res.is_some() {
                bail!(BadInput(
                    "--res: the built-in showcase has a fixed film; give a scene file".into()
                ));
            }
            if let Some((name, _)) = defines.first() {
                bail!(BadInput(format!(
                    "-D {name}=...: the built-in showcase has no parameters; give a scene file"
                )));
            }
            snell_render::showcase::showcase().map_err(bad_input)
        }
        Some(p) => {
            let (scene, warnings) = snell_scene::load_file_with(
                p,
                defines,
                &snell_scene::LoadOptions { resolution: res },
            )
            .map_err(|e| BadInput(e.to_string()))?;
            for w in &warnings {
                eprintln!("warning: {w}");
            }
            Ok(scene)
        }
    }
}

fn bad_input(e: RenderError) -> anyhow::Error {
    BadInput(e.to_string()).into()
}

fn check_output(path: &Path) -> Result<()> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("png" | "exr") => Ok(()),
        _ => Err(BadInput(format!(
            "--output: '{}' has no supported extension; expected a .png or .exr file",
            path.display()
        ))
        .into()),
    }
}

/// Writes a film: EXR as a mergeable partial film (which also has plain R, G, B), PNG as sRGB.
fn write_film(film: &Film, path: &Path, exposure: f32) -> Result<()> {
    let is_exr = path.extension().and_then(|e| e.to_str()) == Some("exr");
    if is_exr {
        film.write_partial(path)
    } else {
        write_image(path, &film.crop_image(), exposure)
    }
    .with_context(|| format!("writing {}", path.display()))
}

/// Runs `snell render`.
pub fn run(args: &RenderArgs) -> Result<()> {
    let scene = load_scene(args.scene.as_deref(), &args.define, args.res)?;
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.png", scene.name)));
    check_output(&output)?;
    let overrides = Overrides {
        integrator: args.integrator.map(|n| match n {
            IntegratorName::Whitted => IntegratorKind::Whitted,
            IntegratorName::Path => IntegratorKind::Path,
            IntegratorName::Direct => IntegratorKind::Direct,
            IntegratorName::Ptracer => IntegratorKind::PTracer,
        }),
        max_depth: args.max_depth,
        spp: args.spp,
        seed: args.seed,
        crop: args.crop,
        samples: args.samples.clone(),
        threads: args.threads.map(usize::from),
        progress: Some(true),
    };
    // clap has already checked the integrator's name, so only --max-depth can be refused here.
    let job = RenderJob::new(&scene)
        .overrides(&overrides)
        .map_err(|e| BadInput(format!("--max-depth: {e}")))?;
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    let (film, stats) = job.run().map_err(bad_input)?;
    write_film(&film, &output, args.exposure)?;
    println!(
        "wrote {} ({}x{}, {} spp, {}): {stats}",
        output.display(),
        film.crop_size().0,
        film.crop_size().1,
        job.settings
            .samples
            .as_ref()
            .map_or(job.settings.spp, |r| r.end - r.start),
        job.integrator.name(),
    );
    if stats.nonfinite > 0 {
        eprintln!(
            "warning: {} non-finite samples were dropped (a bug: please report it with the scene)",
            stats.nonfinite
        );
    }
    Ok(())
}

/// Runs `snell merge`.
pub fn run_merge(args: &MergeArgs) -> Result<()> {
    check_output(&args.output)?;
    let mut films = args
        .parts
        .iter()
        .map(|p| Film::read_partial(p).map_err(bad_input));
    let Some(first) = films.next() else {
        bail!(BadInput(
            "merge: no parts given; expected one or more partial .exr films".into()
        ));
    };
    let mut merged = first?;
    for f in films {
        merged.merge(&f?).map_err(bad_input)?;
    }
    write_film(&merged, &args.output, args.exposure)?;
    let (w, h) = merged.crop_size();
    println!(
        "merged {} parts into {} ({w}x{h}, {} samples)",
        args.parts.len(),
        args.output.display(),
        merged.total_samples()
    );
    Ok(())
}
