//! `snell plot`: reflectance curves against the angle of incidence, as SVG or PNG, and the paper's
//! Figures 2, 3 and 4.
//!
//! Text is drawn with the DejaVu Sans font compiled into the binary (registered with plotters' `ab_glyph`
//! font table), so PNGs render the same on a machine without system fonts. SVGs carry `<text>` elements
//! with `font-family="sans-serif"`, laid out with the same font metrics; the viewer supplies the glyphs.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Once;

use anyhow::{Context, Result, anyhow};
use clap::Args;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use snell_optics::{Interface, critical_angle};

use crate::optics_cmd::parse_eta;

/// The bundled font (Bitstream Vera / DejaVu licence: assets/fonts/LICENSE-DejaVu.txt).
static DEJAVU_SANS: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// The font family every text element asks for; the bundled font is registered under this name.
const FONT: &str = "sans-serif";

/// Size of every figure in pixels (SVG user units).
pub const SIZE: (u32, u32) = (800, 560);

/// Angle step of the curves, in degrees (θc and points just below it are added).
const STEP_DEG: f64 = 0.05;

#[derive(Debug, Args)]
#[command(
    about = "Plot R, T and Schlick2 against θi (SVG or PNG), or write the paper's Figures 2, 3 and 4",
    after_help = "Examples:\n  snell plot --eta1 1 --eta2 1.33 -o fig2.svg\n  \
                  snell plot --eta1 water --eta2 air --curves r_s,r_p,schlick -o under-water.png\n  \
                  snell plot --paper-figures docs/figures"
)]
pub struct PlotArgs {
    /// Index of refraction of the medium the ray comes from: a positive number or a medium name
    /// (vacuum, air, water, bk7, diamond, glass = 1.5, ...).
    #[arg(long, value_name = "INDEX|MEDIUM", default_value = "1", value_parser = parse_eta, allow_negative_numbers = true)]
    pub eta1: f64,

    /// Index of refraction of the medium the ray goes into: a positive number or a medium name.
    #[arg(long, value_name = "INDEX|MEDIUM", default_value = "1.5", value_parser = parse_eta, allow_negative_numbers = true)]
    pub eta2: f64,

    /// Output file; its extension picks the format: .svg or .png.
    #[arg(
        short,
        long,
        value_name = "FILE",
        value_parser = parse_output,
        required_unless_present = "paper_figures"
    )]
    pub output: Option<OutputFile>,

    /// Extra curves beside R, T and Schlick2, comma-separated: r_s (R⊥, 27a), r_p (R∥, 27b),
    /// schlick (30), or all.
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = parse_curves)]
    pub curves: Vec<CurveSet>,

    /// Write the paper's Figures 2, 3 and 4 (η = 1 → 1.33, 1.33 → 1, 1 → 5) as fig2.svg, fig2.png,
    /// fig3.svg, ... into DIR (created if missing).
    #[arg(long, value_name = "DIR", conflicts_with_all = ["output", "eta1", "eta2"])]
    pub paper_figures: Option<PathBuf>,
}

/// The file formats `snell plot` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageKind {
    /// Scalable vector graphics.
    Svg,
    /// A PNG bitmap, 8-bit RGB.
    Png,
}

/// An output path whose extension named a supported format.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputFile {
    path: PathBuf,
    kind: ImageKind,
}

/// Reads `--output`: the format comes from the extension, `.svg` or `.png` (any case).
fn parse_output(s: &str) -> Result<OutputFile, String> {
    let path = PathBuf::from(s);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let kind = match ext.as_deref() {
        Some("svg") => ImageKind::Svg,
        Some("png") => ImageKind::Png,
        _ => {
            return Err(format!(
                "'{s}' has no supported extension: expected a file name ending in .svg or .png"
            ));
        }
    };
    Ok(OutputFile { path, kind })
}

/// One curve that can be drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Curve {
    /// Unpolarised reflectance R (29a).
    R,
    /// Transmittance T = 1 − R (29b).
    T,
    /// The paper's Schlick2 (32).
    Schlick2,
    /// s-polarised reflectance R⊥ (27a).
    RS,
    /// p-polarised reflectance R∥ (27b).
    RP,
    /// Schlick's approximation (30).
    Schlick,
}

impl Curve {
    /// The curves drawn without `--curves`.
    const DEFAULT: [Curve; 3] = [Curve::R, Curve::T, Curve::Schlick2];
    /// The extra curves, in the order they are drawn.
    const EXTRA: [Curve; 3] = [Curve::RS, Curve::RP, Curve::Schlick];

    fn value(self, it: &Interface<f64>) -> f64 {
        match self {
            Curve::R => it.reflectance(),
            Curve::T => it.transmittance(),
            Curve::Schlick2 => it.schlick2(),
            Curve::RS => it.r_s(),
            Curve::RP => it.r_p(),
            Curve::Schlick => it.schlick(),
        }
    }

    fn label(self) -> &'static str {
        match self {
            Curve::R => "R, exact (29a)",
            Curve::T => "T = 1 − R (29b)",
            Curve::Schlick2 => "R Schlick2 (32)",
            Curve::RS => "R⊥, s-polarised (27a)",
            Curve::RP => "R∥, p-polarised (27b)",
            Curve::Schlick => "R Schlick (30)",
        }
    }

    fn color(self) -> RGBColor {
        match self {
            Curve::R => RGBColor(31, 87, 180),
            Curve::T => RGBColor(46, 139, 61),
            Curve::Schlick2 => RGBColor(214, 60, 40),
            Curve::RS => RGBColor(140, 80, 170),
            Curve::RP => RGBColor(0, 150, 170),
            Curve::Schlick => RGBColor(230, 140, 20),
        }
    }

    /// Approximations are dashed, so that they stay visible where they lie on the exact curve.
    fn dashed(self) -> bool {
        matches!(self, Curve::Schlick2 | Curve::Schlick)
    }
}

/// The accepted form of `--curves`, quoted in its error message.
const CURVES_FORM: &str = "expected a comma-separated list of r_s, r_p, schlick, or all";

/// One item of `--curves`: one curve, or all the extra ones.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CurveSet(Vec<Curve>);

/// Reads one item of `--curves` (clap splits the list at commas).
fn parse_curves(s: &str) -> Result<CurveSet, String> {
    match s.trim() {
        "r_s" => Ok(CurveSet(vec![Curve::RS])),
        "r_p" => Ok(CurveSet(vec![Curve::RP])),
        "schlick" => Ok(CurveSet(vec![Curve::Schlick])),
        "all" => Ok(CurveSet(Curve::EXTRA.to_vec())),
        other => Err(format!("unknown curve '{other}'; {CURVES_FORM}")),
    }
}

/// What one figure shows.
#[derive(Clone, Debug)]
pub struct Figure {
    /// Index of the medium the ray comes from.
    pub eta1: f64,
    /// Index of the medium the ray goes into.
    pub eta2: f64,
    /// The curves, in drawing order.
    pub curves: Vec<Curve>,
}

impl Figure {
    fn new(eta1: f64, eta2: f64, extra: &[Curve]) -> Self {
        let mut curves = Curve::DEFAULT.to_vec();
        for &c in Curve::EXTRA.iter().filter(|c| extra.contains(c)) {
            curves.push(c);
        }
        Figure { eta1, eta2, curves }
    }

    fn title(&self) -> String {
        format!(
            "Fresnel reflectance, η1 = {} → η2 = {}",
            self.eta1, self.eta2
        )
    }
}

/// The paper's figures: file stem and indices.
const PAPER_FIGURES: [(&str, f64, f64); 3] =
    [("fig2", 1.0, 1.33), ("fig3", 1.33, 1.0), ("fig4", 1.0, 5.0)];

/// Runs `snell plot`.
pub fn run(args: &PlotArgs) -> Result<()> {
    let extra: Vec<Curve> = args
        .curves
        .iter()
        .flat_map(|s| s.0.iter().copied())
        .collect();
    if let Some(dir) = &args.paper_figures {
        fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        for (stem, eta1, eta2) in PAPER_FIGURES {
            let fig = Figure::new(eta1, eta2, &extra);
            for kind in [ImageKind::Svg, ImageKind::Png] {
                let ext = match kind {
                    ImageKind::Svg => "svg",
                    ImageKind::Png => "png",
                };
                let path = dir.join(format!("{stem}.{ext}"));
                write_figure(&fig, &path, kind)?;
                eprintln!("wrote {}", path.display());
            }
        }
        return Ok(());
    }
    let out = args
        .output
        .as_ref()
        .ok_or_else(|| anyhow!("--output: missing; expected a file name ending in .svg or .png"))?;
    let fig = Figure::new(args.eta1, args.eta2, &extra);
    write_figure(&fig, &out.path, out.kind)
}

/// Draws `fig` into `path` as `kind`.
pub fn write_figure(fig: &Figure, path: &Path, kind: ImageKind) -> Result<()> {
    register_bundled_font()?;
    let (w, h) = SIZE;
    match kind {
        ImageKind::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
                draw(&root, fig)?;
                root.present().map_err(plot_error)?;
            }
            fs::write(path, svg).with_context(|| format!("writing {}", path.display()))?;
        }
        ImageKind::Png => {
            let mut buf = vec![0u8; (w * h * 3) as usize];
            {
                let root = BitMapBackend::with_buffer(&mut buf, SIZE).into_drawing_area();
                draw(&root, fig)?;
                root.present().map_err(plot_error)?;
            }
            let img = image::RgbImage::from_raw(w, h, buf).expect("buffer sized for the image");
            img.save_with_format(path, image::ImageFormat::Png)
                .with_context(|| format!("writing {}", path.display()))?;
        }
    }
    Ok(())
}

fn register_bundled_font() -> Result<()> {
    static ONCE: Once = Once::new();
    let mut result = Ok(());
    ONCE.call_once(|| {
        for style in [FontStyle::Normal, FontStyle::Bold] {
            if register_font(FONT, style, DEJAVU_SANS).is_err() {
                result = Err(anyhow!("the bundled font DejaVuSans.ttf could not be read"));
            }
        }
    });
    result
}

fn plot_error<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing the plot: {e}")
}

/// The angles sampled, in degrees: every [`STEP_DEG`] from 0 to 90, plus θc exactly and points closing in
/// on it from below (R has an infinite slope there).
fn sample_angles(fig: &Figure) -> Vec<f64> {
    let n = (90.0 / STEP_DEG).round() as usize;
    let mut angles: Vec<f64> = (0..=n).map(|k| k as f64 * STEP_DEG).collect();
    if let Some(tc) = critical_angle(fig.eta1, fig.eta2).map(f64::to_degrees) {
        angles.push(tc);
        angles.extend((1..=30).map(|k| tc - STEP_DEG * 0.5f64.powi(k)));
    }
    angles.sort_by(f64::total_cmp);
    angles.dedup();
    angles
}

/// Where the legend goes: the first of the middle, top and bottom bands on the left of the plot that no
/// curve crosses over 0°..40°.
fn legend_position(series: &[(Curve, Vec<(f64, f64)>)]) -> SeriesLabelPosition {
    let bands = [
        (0.30, 0.70, SeriesLabelPosition::MiddleLeft),
        (0.60, 1.01, SeriesLabelPosition::UpperLeft),
        (-0.01, 0.40, SeriesLabelPosition::LowerLeft),
    ];
    for (lo, hi, pos) in bands {
        let free = series.iter().all(|(_, pts)| {
            pts.iter()
                .filter(|(x, _)| *x <= 40.0)
                .all(|(_, y)| *y < lo || *y > hi)
        });
        if free {
            return pos;
        }
    }
    SeriesLabelPosition::MiddleRight
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure) -> Result<()> {
    root.fill(&WHITE).map_err(plot_error)?;
    let mut chart = ChartBuilder::on(root)
        .caption(fig.title(), (FONT, 26))
        .margin(16)
        .x_label_area_size(52)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..90.0, 0.0..1.0)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc("angle of incidence θi (degrees)")
        .y_desc("fraction of energy")
        .x_labels(10)
        .y_labels(11)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y:.1}"))
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 18))
        .light_line_style(RGBColor(244, 244, 244))
        .bold_line_style(RGBColor(210, 210, 210))
        .draw()
        .map_err(plot_error)?;

    let angles = sample_angles(fig);
    let series: Vec<(Curve, Vec<(f64, f64)>)> = fig
        .curves
        .iter()
        .map(|&c| {
            let pts = angles
                .iter()
                .map(|&deg| {
                    let it = Interface::new(deg.to_radians().cos(), fig.eta1, fig.eta2);
                    (deg, c.value(&it))
                })
                .collect();
            (c, pts)
        })
        .collect();

    if let Some(tc) = critical_angle(fig.eta1, fig.eta2).map(f64::to_degrees) {
        let grey = RGBColor(90, 90, 90);
        chart
            .draw_series(DashedLineSeries::new(
                [(tc, 0.0), (tc, 1.0)],
                6,
                4,
                grey.stroke_width(1),
            ))
            .map_err(plot_error)?;
        chart
            .draw_series(std::iter::once(Text::new(
                format!("θc = {tc:.2}°"),
                (tc + 0.8, 0.56),
                (FONT, 18).into_font().color(&grey),
            )))
            .map_err(plot_error)?;
    }

    for (curve, pts) in &series {
        let color = curve.color();
        let style = color.stroke_width(2);
        let anno = if curve.dashed() {
            chart
                .draw_series(DashedLineSeries::new(pts.iter().copied(), 9, 5, style))
                .map_err(plot_error)?
        } else {
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), style))
                .map_err(plot_error)?
        };
        let dashed = curve.dashed();
        anno.label(curve.label()).legend(move |(x, y)| {
            let style = color.stroke_width(2);
            if dashed {
                PathElement::new(vec![(x, y), (x + 8, y)], style)
            } else {
                PathElement::new(vec![(x, y), (x + 20, y)], style)
            }
        });
    }

    chart
        .configure_series_labels()
        .position(legend_position(&series))
        .margin(12)
        .label_font((FONT, 16))
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(180, 180, 180))
        .draw()
        .map_err(plot_error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_extension_picks_the_format() {
        assert_eq!(parse_output("a/b.svg").unwrap().kind, ImageKind::Svg);
        assert_eq!(parse_output("B.PNG").unwrap().kind, ImageKind::Png);
        for bad in ["a.jpg", "a", "svg", "a.svg.gz"] {
            let e = parse_output(bad).unwrap_err();
            assert!(e.contains(".svg or .png"), "{bad}: {e}");
        }
    }

    #[test]
    fn samples_include_the_critical_angle() {
        let fig = Figure::new(1.33, 1.0, &[]);
        let tc = critical_angle(1.33f64, 1.0).unwrap().to_degrees();
        let a = sample_angles(&fig);
        assert!(a.contains(&tc));
        assert_eq!(a[0], 0.0);
        assert_eq!(*a.last().unwrap(), 90.0);
        assert!(a.windows(2).all(|w| w[0] < w[1]));
    }
}
