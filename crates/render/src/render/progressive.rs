//! Rendering in passes: a pass is a range of sample indices over the job's whole crop, and the passes'
//! films are merged exactly (fixed-point integer addition, `Film::merge`), so the image after passes
//! covering samples `0..n` has the same bits as one render of `n` samples per pixel, however the
//! samples were split into passes, on any number of threads, and across processes (checkpoints).
//!
//! Between two passes the caller may stop the render (a cancel flag set by a signal handler), a time
//! limit may end it, and a callback sees the film so far (to write a checkpoint). Pass sizes follow
//! the measured time per sample: the first pass takes one sample per pixel, later ones aim at
//! [`PassOptions::pass_seconds`] each and never past the time limit.

use super::progress::Progress;
use super::{RenderJob, RenderStats};
use crate::RenderError;
use crate::core::clock::Stopwatch;
use crate::film::Film;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

/// How to split a render into passes and when to stop.
#[derive(Clone, Copy, Debug)]
pub struct PassOptions<'a> {
    /// Aimed-at duration of one pass in seconds (the granularity of cancelling and of checkpoints).
    pub pass_seconds: f64,
    /// At most this many samples per pixel per pass.
    pub max_pass_spp: Option<u32>,
    /// Stop at the last pass boundary before this many seconds of rendering (this process's).
    pub time_limit: Option<f64>,
    /// Stop at the next pass boundary once this is true (set by a SIGINT or SIGTERM handler).
    pub cancel: Option<&'a AtomicBool>,
}

impl Default for PassOptions<'_> {
    /// Passes of about 2 s, no pass size limit, no time limit, no cancel flag.
    fn default() -> Self {
        PassOptions {
            pass_seconds: 2.0,
            max_pass_spp: None,
            time_limit: None,
            cancel: None,
        }
    }
}

/// Why the passes ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// Every sample of the job was taken.
    Finished,
    /// The time limit came first.
    TimeLimit,
    /// The cancel flag was set.
    Cancelled,
}

/// The state after a pass, as shown to [`render_passes`]'s callback.
#[derive(Clone, Copy, Debug)]
pub struct PassReport<'a> {
    /// The film so far: samples `0..samples_done` of every pixel of the crop.
    pub film: &'a Film,
    /// Samples per pixel held by the film.
    pub samples_done: u32,
    /// Passes rendered by this call so far.
    pub passes: u32,
    /// Whether this is the last pass (the render finished, or will stop now).
    pub last: bool,
}

/// What [`render_passes`] returns.
#[derive(Debug)]
pub struct PassesResult {
    /// The film: samples `0..samples_done` of the crop (a resumed film's samples included).
    pub film: Film,
    /// Samples per pixel held by the film.
    pub samples_done: u32,
    /// The cost of this call's passes (a resumed film's earlier cost is not known).
    pub stats: RenderStats,
    /// Why it ended.
    pub stop: Stop,
}

/// Checks `job`'s settings as [`render_passes`] will (crop, spp, threads, filter), before any pass:
/// its errors are the caller's bad input, while a pass's errors come from the render itself.
pub fn check(job: &RenderJob<'_>) -> Result<(), RenderError> {
    super::validate(&job.scene.camera, &job.settings).map(|_| ())
}

/// Renders `job` in passes of sample indices, starting after `resume` (a film holding samples
/// `0..k` of the job's crop, from an earlier call) when given, until `job.settings.spp` samples per
/// pixel, the time limit or the cancel flag. After each pass `on_pass` sees the film; an error it
/// returns stops the render and is returned.
///
/// Errors: a job with its own sample range (passes always start at 0 or at the resumed film's end),
/// a resumed film that is not samples `0..k` of exactly this crop and seed, an error of a pass.
pub fn render_passes<E: From<RenderError>>(
    job: &RenderJob<'_>,
    resume: Option<Film>,
    options: &PassOptions<'_>,
    mut on_pass: impl FnMut(&PassReport<'_>) -> Result<(), E>,
) -> Result<PassesResult, E> {
    let settings = &job.settings;
    if settings.samples.is_some() {
        return Err(RenderError::invalid(
            "sample range",
            format!("{:?}", settings.samples),
            "no sample range when rendering in passes (passes start at sample 0)",
        )
        .into());
    }
    let (w, h) = (job.scene.camera.width(), job.scene.camera.height());
    let crop = settings.crop.unwrap_or([0, 0, w, h]);
    let (mut film, mut done) = match resume {
        Some(f) => {
            let done = resumed_samples(&f, crop, settings.seed)?;
            (f, done)
        }
        None => (Film::new(w, h, crop)?, 0),
    };
    let spp = settings.spp;
    if done > spp {
        return Err(RenderError::invalid(
            "resumed film",
            format!("{done} samples per pixel"),
            format!("at most the render's {spp}"),
        )
        .into());
    }
    let pixels = u64::from(crop[2] - crop[0]) * u64::from(crop[3] - crop[1]);
    // One bar for all passes (a pass's own bar would restart each time); without a known end (a time
    // limit) none.
    let bar = Progress::new(
        pixels * u64::from(spp - done),
        settings.progress && options.time_limit.is_none(),
    );
    let clock = Stopwatch::start();
    let mut stats = RenderStats::default();
    let mut passes = 0;
    let mut per_sample: Option<f64> = None;
    let cancelled = || options.cancel.is_some_and(|c| c.load(Ordering::SeqCst));
    let stop = loop {
        if done >= spp {
            break Stop::Finished;
        }
        if cancelled() {
            break Stop::Cancelled;
        }
        let elapsed = clock.seconds();
        let mut n = match per_sample {
            None => 1,
            Some(t) => (options.pass_seconds / t)
                .floor()
                .clamp(1.0, f64::from(spp)) as u32,
        };
        if let Some(m) = options.max_pass_spp {
            n = n.min(m.max(1));
        }
        if let Some(limit) = options.time_limit {
            let left = limit - elapsed;
            if left <= 0.0 {
                break Stop::TimeLimit;
            }
            if let Some(t) = per_sample {
                // Only passes predicted to end within the limit start.
                let fit = (left / t).floor();
                if fit < 1.0 {
                    break Stop::TimeLimit;
                }
                n = n.min(fit as u32);
            }
        }
        let range: Range<u32> = done..done + n.min(spp - done);
        let mut pass = job.clone();
        pass.settings.samples = Some(range.clone());
        pass.settings.progress = false;
        let pass_clock = Stopwatch::start();
        let (f, s) = pass.run()?;
        let secs = pass_clock.seconds();
        film.merge(&f)?;
        bar.inc(pixels * u64::from(range.end - range.start));
        done = range.end;
        passes += 1;
        stats.samples += s.samples;
        stats.rays += s.rays;
        stats.nonfinite += s.nonfinite;
        let t = secs / f64::from(range.end - range.start);
        // Time per sample per pixel, smoothed towards the latest pass (scenes warm up: caches, pages).
        per_sample = Some(per_sample.map_or(t, |p| 0.5 * (p + t)));
        let last = done >= spp
            || cancelled()
            || options.time_limit.is_some_and(|l| clock.seconds() + t > l);
        on_pass(&PassReport {
            film: &film,
            samples_done: done,
            passes,
            last,
        })?;
    };
    bar.finish();
    stats.seconds = clock.seconds();
    Ok(PassesResult {
        film,
        samples_done: done,
        stats,
        stop,
    })
}

/// The `k` of a film that holds samples `0..k` of exactly `crop` with `seed` (one piece).
fn resumed_samples(film: &Film, crop: [u32; 4], seed: u64) -> Result<u32, RenderError> {
    let meta = film.meta();
    match meta.pieces.as_slice() {
        [p] if p.crop == crop && p.samples.start == 0 && meta.seed == seed => Ok(p.samples.end),
        _ => Err(RenderError::invalid(
            "resumed film",
            format!("seed {} with pieces {:?}", meta.seed, meta.pieces),
            format!("samples 0..k of the crop {crop:?} with seed {seed}, in one piece"),
        )),
    }
}
