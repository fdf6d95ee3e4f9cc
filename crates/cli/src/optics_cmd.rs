//! `snell optics`: the Fresnel quantities of one interface, per angle of incidence, as a table for people,
//! CSV or JSON.

use std::fmt::Write as _;
use std::io::{self, Write};

use anyhow::Result;
use clap::{Args, ValueEnum};
use snell_optics::{Interface, brewster_angle, critical_angle, media};

/// The accepted forms of `--theta`, quoted in its error messages.
const THETA_FORM: &str = "expected an angle in degrees in [0, 90] or start:stop:step";

/// At most this many angles per run: a typo such as `0:90:1e-9` is an error, not a hung terminal.
const MAX_ROWS: usize = 10_000_000;

/// Slack for the end of a range, so that `0:1:0.1` includes 1 although 10 × 0.1 rounds above it.
const RANGE_SLACK: f64 = 1e-9;

#[derive(Debug, Args)]
#[command(
    about = "Fresnel table for one interface: θt, TIR, R⊥, R∥, R, T, Schlick and Schlick2 per angle",
    after_help = "Example: snell optics --eta1 1.33 --eta2 1 --theta 0:90:1 --format csv\n\n\
                  Columns: theta_i_deg, theta_t_deg (empty/null on total internal reflection), tir, \
                  r_s (R⊥, 27a), r_p (R∥, 27b), r (29a), t (29b), schlick (30), schlick2 (32). \
                  CSV and JSON print every number in shortest round-trip form."
)]
pub struct OpticsArgs {
    /// Index of refraction of the medium the ray comes from: a positive number or a medium name
    /// (vacuum, air, water, bk7, diamond, glass = 1.5, ...).
    #[arg(long, value_name = "INDEX|MEDIUM", default_value = "1", value_parser = parse_eta, allow_negative_numbers = true)]
    pub eta1: f64,

    /// Index of refraction of the medium the ray goes into: a positive number or a medium name.
    #[arg(long, value_name = "INDEX|MEDIUM", default_value = "1.5", value_parser = parse_eta, allow_negative_numbers = true)]
    pub eta2: f64,

    /// Angle of incidence in degrees, one angle in [0, 90] or an inclusive range start:stop:step
    /// (angles start + k·step up to stop).
    #[arg(long, value_name = "DEG|START:STOP:STEP", default_value = "0:90:1", value_parser = parse_theta, allow_hyphen_values = true)]
    pub theta: ThetaRange,

    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

/// How `snell optics` prints its rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// An aligned table for people, with the critical and Brewster's angles above it.
    Table,
    /// Comma-separated values with a header line.
    Csv,
    /// One JSON object with the indices, the special angles and the rows.
    Json,
}

/// Reads an index of refraction for `--eta1`/`--eta2` (and `snell plot`'s): a positive finite number or
/// a medium name.
pub(crate) fn parse_eta(s: &str) -> Result<f64, String> {
    media::parse_index(s).map_err(|e| e.to_string())
}

/// The angles of `--theta`: `start + k·step` for k = 0, 1, ... while ≤ stop (+1e-9), in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThetaRange {
    start: f64,
    stop: f64,
    step: f64,
}

impl ThetaRange {
    /// Number of angles: k runs from 0 while start + k·step ≤ stop + slack.
    fn len(&self) -> usize {
        if self.start == self.stop {
            return 1;
        }
        let mut n = ((self.stop - self.start) / self.step).floor() as usize;
        // The division can round either way: settle the last k by the same test the rows use.
        while self.start + (n as f64 + 1.0) * self.step <= self.stop + RANGE_SLACK {
            n += 1;
        }
        while n > 0 && self.start + n as f64 * self.step > self.stop + RANGE_SLACK {
            n -= 1;
        }
        n + 1
    }

    /// The angles in degrees, each computed as start + k·step (no accumulated rounding), never past stop.
    pub fn angles(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.len()).map(|k| (self.start + k as f64 * self.step).min(self.stop))
    }
}

fn parse_angle(s: &str, what: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{what} '{s}' is not a number; {THETA_FORM}"))?;
    if !(0.0..=90.0).contains(&v) {
        return Err(format!("{what} {s} is outside [0, 90]; {THETA_FORM}"));
    }
    Ok(v)
}

/// Reads `--theta`: one angle in degrees in [0, 90], or `start:stop:step` with 0 ≤ start ≤ stop ≤ 90 and
/// step > 0.
pub(crate) fn parse_theta(s: &str) -> Result<ThetaRange, String> {
    let parts: Vec<&str> = s.split(':').collect();
    match parts.as_slice() {
        [one] => {
            let v = parse_angle(one, "angle")?;
            Ok(ThetaRange {
                start: v,
                stop: v,
                step: 1.0,
            })
        }
        [start, stop, step] => {
            let start = parse_angle(start, "start")?;
            let stop = parse_angle(stop, "stop")?;
            let step: f64 = step
                .trim()
                .parse()
                .map_err(|_| format!("step '{step}' is not a number; {THETA_FORM}"))?;
            if !(step.is_finite() && step > 0.0) {
                return Err(format!("step must be > 0, found {step}; {THETA_FORM}"));
            }
            if start > stop {
                return Err(format!(
                    "start {start} is greater than stop {stop}; {THETA_FORM}"
                ));
            }
            let range = ThetaRange { start, stop, step };
            if (stop - start) / step >= MAX_ROWS as f64 {
                return Err(format!(
                    "'{s}' gives more than {MAX_ROWS} angles; use a larger step ({THETA_FORM})"
                ));
            }
            Ok(range)
        }
        _ => Err(format!(
            "'{s}' has {} colon-separated parts; {THETA_FORM}",
            parts.len()
        )),
    }
}

/// One line of output: everything read from one [`Interface`].
#[derive(Clone, Copy, Debug)]
struct Row {
    theta_i_deg: f64,
    /// `None` on total internal reflection.
    theta_t_deg: Option<f64>,
    tir: bool,
    r_s: f64,
    r_p: f64,
    r: f64,
    t: f64,
    schlick: f64,
    schlick2: f64,
}

impl Row {
    fn new(theta_i_deg: f64, eta1: f64, eta2: f64) -> Self {
        let it = Interface::new(theta_i_deg.to_radians().cos(), eta1, eta2);
        // atan2 of sin and cos is accurate at both ends (asin loses digits near 90°).
        let theta_t_deg = (!it.tir).then(|| it.sin_theta_t().atan2(it.cos_theta_t).to_degrees());
        Row {
            theta_i_deg,
            theta_t_deg,
            tir: it.tir,
            r_s: it.r_s(),
            r_p: it.r_p(),
            r: it.reflectance(),
            t: it.transmittance(),
            schlick: it.schlick(),
            schlick2: it.schlick2(),
        }
    }
}

const COLUMNS: [&str; 9] = [
    "theta_i_deg",
    "theta_t_deg",
    "tir",
    "r_s",
    "r_p",
    "r",
    "t",
    "schlick",
    "schlick2",
];

/// Runs `snell optics`, writing to stdout.
pub fn run(args: &OpticsArgs) -> Result<()> {
    let stdout = io::stdout();
    let mut out = io::BufWriter::new(stdout.lock());
    let result = write_output(args, &mut out).and_then(|()| out.flush());
    match result {
        // `snell optics | head` closes the pipe early: that is not an error.
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
        r => Ok(r?),
    }
}

fn write_output(args: &OpticsArgs, out: &mut impl Write) -> io::Result<()> {
    let (eta1, eta2) = (args.eta1, args.eta2);
    let rows = args.theta.angles().map(|deg| Row::new(deg, eta1, eta2));
    let critical = critical_angle(eta1, eta2).map(f64::to_degrees);
    let brewster = brewster_angle(eta1, eta2).to_degrees();
    match args.format {
        Format::Csv => write_csv(out, rows),
        Format::Json => write_json(out, eta1, eta2, critical, brewster, rows),
        Format::Table => write_table(out, eta1, eta2, critical, brewster, rows),
    }
}

fn write_csv(out: &mut impl Write, rows: impl Iterator<Item = Row>) -> io::Result<()> {
    writeln!(out, "{}", COLUMNS.join(","))?;
    for r in rows {
        let theta_t = r.theta_t_deg.map(|v| v.to_string()).unwrap_or_default();
        writeln!(
            out,
            "{},{},{},{},{},{},{},{},{}",
            r.theta_i_deg, theta_t, r.tir, r.r_s, r.r_p, r.r, r.t, r.schlick, r.schlick2
        )?;
    }
    Ok(())
}

/// A JSON number: Rust's `Display` for a finite `f64` is the shortest string that reads back to the same
/// bits and never uses an exponent, so it is valid JSON as it is.
fn json_number(v: f64) -> String {
    if v.is_finite() {
        v.to_string()
    } else {
        "null".to_string()
    }
}

fn json_opt(v: Option<f64>) -> String {
    v.map_or_else(|| "null".to_string(), json_number)
}

fn write_json(
    out: &mut impl Write,
    eta1: f64,
    eta2: f64,
    critical: Option<f64>,
    brewster: f64,
    rows: impl Iterator<Item = Row>,
) -> io::Result<()> {
    writeln!(out, "{{")?;
    writeln!(out, "  \"eta1\": {},", json_number(eta1))?;
    writeln!(out, "  \"eta2\": {},", json_number(eta2))?;
    writeln!(out, "  \"critical_angle_deg\": {},", json_opt(critical))?;
    writeln!(out, "  \"brewster_angle_deg\": {},", json_number(brewster))?;
    write!(out, "  \"rows\": [")?;
    let mut first = true;
    for r in rows {
        let mut line = String::new();
        let _ = write!(
            line,
            "{{\"theta_i_deg\": {}, \"theta_t_deg\": {}, \"tir\": {}, \"r_s\": {}, \"r_p\": {}, \
             \"r\": {}, \"t\": {}, \"schlick\": {}, \"schlick2\": {}}}",
            json_number(r.theta_i_deg),
            json_opt(r.theta_t_deg),
            r.tir,
            json_number(r.r_s),
            json_number(r.r_p),
            json_number(r.r),
            json_number(r.t),
            json_number(r.schlick),
            json_number(r.schlick2),
        );
        write!(out, "{}\n    {line}", if first { "" } else { "," })?;
        first = false;
    }
    writeln!(out, "{}]", if first { "" } else { "\n  " })?;
    writeln!(out, "}}")
}

fn write_table(
    out: &mut impl Write,
    eta1: f64,
    eta2: f64,
    critical: Option<f64>,
    brewster: f64,
    rows: impl Iterator<Item = Row>,
) -> io::Result<()> {
    writeln!(out, "η1 = {eta1} → η2 = {eta2}")?;
    match critical {
        Some(c) => writeln!(out, "critical angle: {c:.3}°")?,
        None => writeln!(out, "critical angle: none")?,
    }
    writeln!(out, "Brewster's angle: {brewster:.3}°")?;
    writeln!(out)?;
    const W: usize = 10;
    writeln!(
        out,
        "{:>W$} {:>W$} {:>3} {:>W$} {:>W$} {:>W$} {:>W$} {:>W$} {:>W$}",
        "θi (°)", "θt (°)", "TIR", "R⊥", "R∥", "R", "T", "Schlick", "Schlick2"
    )?;
    for r in rows {
        let theta_t = r
            .theta_t_deg
            .map_or_else(|| "-".to_string(), |v| format!("{v:.6}"));
        writeln!(
            out,
            "{:>W$.6} {:>W$} {:>3} {:>W$.6} {:>W$.6} {:>W$.6} {:>W$.6} {:>W$.6} {:>W$.6}",
            r.theta_i_deg,
            theta_t,
            if r.tir { "yes" } else { "no" },
            r.r_s,
            r.r_p,
            r.r,
            r.t,
            r.schlick,
            r.schlick2
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn angles(s: &str) -> Vec<f64> {
        parse_theta(s).unwrap().angles().collect()
    }

    #[test]
    fn ranges_include_stop_and_do_not_accumulate() {
        assert_eq!(angles("0:90:1").len(), 91);
        let a = angles("0:1:0.1");
        assert_eq!(a.len(), 11);
        assert_eq!(a[3], 3.0 * 0.1);
        assert_eq!(*a.last().unwrap(), 1.0);
        assert_eq!(angles("45"), vec![45.0]);
        assert_eq!(angles("10:10:5"), vec![10.0]);
        assert_eq!(angles("0:10:3"), vec![0.0, 3.0, 6.0, 9.0]);
        assert_eq!(angles("0:90:0.05").len(), 1801);
    }

    #[test]
    fn bad_theta_is_rejected_with_the_form() {
        for bad in [
            "0:90",
            "a:b:c",
            "0:90:0",
            "0:90:-1",
            "50:10:1",
            "91",
            "-1",
            "nan",
            "0:90:nan",
            "",
            "0:1:1e-12",
            "1:2:3:4",
        ] {
            let e = parse_theta(bad).unwrap_err();
            assert!(e.contains("start:stop:step"), "{bad}: {e}");
        }
    }
}
