//! Agreement with Mitsuba 3 for every real scene of `../shared/real-scenes/` that snell loads: the
//! scene file is loaded unedited (with the manifest's defines), rendered by snell at 64 spp, and
//! compared with Mitsuba 3.9.1's renders of the same file (`tests/references/real_*`, made by
//! `scripts/reference/render_real_scenes.py`):
//!
//! - the image mean (per channel) is within 1% of the high-sample Mitsuba reference;
//! - snell's per-pixel RMSE against the reference is at most 1.25× the RMSE of an independent
//!   Mitsuba render at the same sample count (seed 1).
//!
//! Large films are compared on a window (the same window of the same film in both renderers).
//!
//! A scene may be marked with a known renderer gap (a change issue 9 still needs in `crates/render`):
//! its figures are printed and only a looser mean bound (3%) is asserted, until the renderer change
//! lands and the mark is removed. `thindielectric_water_matpreview` is one: mean −0.51%, RMSE ratio
//! 1.66 at 64 spp, but mean +0.07% (worst channel) at 1024 spp, so no bias is left (the thin
//! dielectric uses the shading normal and the envmap is Mitsuba's bilinear lookup); what differs is
//! the noise. Measured cause: the scene's film uses Mitsuba's default `gaussian` filter, and Mitsuba
//! *splats* every sample onto all pixels within the filter radius (2 px), weighting by the filter and
//! dividing by the summed weights, so each pixel averages samples from about π pixels' worth of
//! area; snell importance-samples the filter (pbrt-v4), one pixel per sample, an unbiased estimate of
//! the same filtered image with about π× the variance (√π ≈ 1.77× the RMSE). With `box` filters
//! (an edited copy, for the diagnosis only: the window rendered by Mitsuba at 1024 spp seed 0 and
//! 64 spp seed 1, and by snell at 64 spp), snell's RMSE ratio is 0.94. The fix is a splatting film
//! for non-box filters (weights summed in fixed point, tiles and crops with a margin of the filter
//! radius), the same machinery `ptracer` needs.
//!
//! The microfacet real scenes load unedited and are marked too (64 spp, seed 0; figures of
//! 2026-12-15, snell's image against Mitsuba's 1024-spp reference):
//!
//! - `roughdielectric_matpreview` (crop as above): with the nearest-texel envmap, means −0.44%,
//!   −0.23%, −0.08% and RMSE ratio 1.79; with Mitsuba's bilinear envmap (merged since), means within
//!   0.22% and RMSE ratio 1.75. `roughconductor_aniso_aluminium`: means within 0.13%, RMSE ratio 1.27
//!   (1.34 before the envmap). Both use thindielectric_water_matpreview's film and gaussian filter and
//!   show its RMSE excess, whose cause there was measured (above): suspected to be the same, not
//!   separately verified.
//!   The anisotropy's orientation is not the cause: with `alpha_u` and `alpha_v` swapped (an edited
//!   copy) snell's RMSE against the reference rises from 0.079 to 0.513 and the means by 3–5%.
//! - `veach_mis_roughconductor`: mean −2.1% (Mitsuba's own 64-spp render is within 0.3–0.9% of its
//!   reference), RMSE ratio 1.10. The 46 pixels brighter than 20 in the reference (the sphere
//!   emitters seen directly) contribute 0.2752 to Mitsuba's mean and 0.2612 to snell's (−5.1%); the
//!   other 9170 pixels, the four roughconductor plates included, agree within +0.24%. With the
//!   scene's `tent` rfilter replaced by `box` (an edited copy, for the diagnosis only; 512 spp in
//!   both renderers) the means agree within −0.05%, −0.21%, −0.27% and the emitter pixels within
//!   0.5%: the gap is in how the tent filter reconstructs the tiny, very bright emitters (snell's
//!   filter importance sampling against Mitsuba's splatting), not in the rough conductor.

mod common;

use snell_render::core::image::{Image, image_stats, rmse};
use snell_render::io::read_exr_rgb;
use snell_render::render::RenderJob;
use std::path::PathBuf;

const SPP: u32 = 64;
/// Scene name, crop window `[x0, y0, x1, y1)` of its film (None: the whole film; keep in sync with
/// `scripts/reference/render_real_scenes.py`), and the known renderer gap, if any.
/// A compared scene: name, crop window, known renderer gap.
type Compared = (&'static str, Option<[u32; 4]>, Option<&'static str>);
const SCENES: &[Compared] = &[
    (
        "thindielectric_water_matpreview",
        Some([360, 270, 600, 450]),
        Some(
            "Mitsuba splats each sample over the gaussian filter's footprint (lower noise per \
             pixel); snell importance-samples the filter, one pixel per sample",
        ),
    ),
    ("directional_floating_sphere", None, None),
    ("mask_leaf", Some([360, 200, 600, 380]), None),
    ("sphere_grid_envmap", None, None),
    ("spot_textured_constant", Some([160, 160, 480, 400]), None),
    (
        "roughdielectric_matpreview",
        Some([360, 270, 600, 450]),
        Some(
            "RMSE ratio 1.75 with the means within 0.22% (since the bilinear envmap): the same \
             matpreview film and gaussian filter as thindielectric_water_matpreview, whose excess \
             was measured to be Mitsuba's filter splatting (suspected here, not separately verified)",
        ),
    ),
    (
        "roughconductor_aniso_aluminium",
        Some([360, 270, 600, 450]),
        Some(
            "RMSE ratio 1.27 with the means within 0.13% (since the bilinear envmap): the \
             matpreview gaussian filter's splatting, as above (suspected, not separately verified)",
        ),
    ),
    (
        "veach_mis_roughconductor",
        None,
        Some(
            "mean -2.1%, all of it in the 46 pixels that see the small sphere emitters directly \
             (snell 5.1% below Mitsuba there), and gone with a box rfilter: the tent filter's \
             reconstruction of tiny bright emitters; the rough plates agree within +0.24%",
        ),
    ),
];

fn read(path: &std::path::Path) -> Image {
    read_exr_rgb(path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()))
}

#[test]
fn loading_real_scenes_agree_with_mitsuba3() {
    let refs = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/references");
    let manifest = common::manifest();
    let mut failures = Vec::new();
    for (name, crop, gap) in SCENES {
        let (_, path, defines) = manifest
            .iter()
            .find(|(n, _, _)| n == name)
            .unwrap_or_else(|| panic!("{name} is not in the manifest"));
        let (scene, _) = snell_scene::load_file(path, defines).unwrap_or_else(|e| panic!("{e}"));
        let mut settings = scene.settings.clone();
        // `SNELL_REAL_SPP=n` renders at n spp instead (to tell bias from noise while debugging; the
        // RMSE criterion only holds at the test's sample count).
        settings.spp = std::env::var("SNELL_REAL_SPP")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(SPP);
        settings.seed = 0;
        settings.crop = *crop;
        let (film, stats) = RenderJob::with_settings(&scene, settings)
            .run()
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(stats.nonfinite, 0, "{name}: non-finite samples");
        let image = film.crop_image();
        // `SNELL_DUMP_DIR=dir` writes snell's image there (to look at a disagreement).
        if let Some(dir) = std::env::var_os("SNELL_DUMP_DIR") {
            let out = PathBuf::from(dir).join(format!("real_{name}_snell.exr"));
            snell_render::io::write_image(&out, &image, 0.0).unwrap();
        }
        let reference = read(&refs.join(format!("real_{name}_ref.exr")));
        let independent = read(&refs.join(format!("real_{name}_spp{SPP}_seed1.exr")));
        let (ms, _) = image_stats(&image);
        let (mr, _) = image_stats(&reference);
        let (ms, mr) = (ms.to_array(), mr.to_array());
        let mean_error = (0..3)
            .map(|c| (ms[c] / mr[c] - 1.0).abs())
            .fold(0.0, f32::max);
        let rs = rmse(&image, &reference).unwrap();
        let rm = rmse(&independent, &reference).unwrap();
        let line = format!(
            "{name}: mean snell {ms:?} vs Mitsuba {mr:?} (worst channel {:+.2}%); RMSE snell {rs:.5} \
             vs independent Mitsuba {rm:.5} at {SPP} spp (ratio {:.3})",
            100.0 * mean_error,
            rs / rm
        );
        match gap {
            None => {
                eprintln!("{line}");
                if mean_error > 0.01 || rs / rm > 1.25 {
                    failures.push(line);
                }
            }
            Some(why) => {
                eprintln!("{line} [known renderer gap: {why}]");
                if mean_error > 0.03 {
                    failures.push(format!("{line} (beyond the 3% allowed for the gap: {why})"));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "snell and Mitsuba 3 disagree:\n{}",
        failures.join("\n")
    );
}
