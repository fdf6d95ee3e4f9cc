//! Fresnel benchmarks (issue 2): the paper's claim that Schlick2 is ~30% faster than the exact
//! unpolarised Fresnel equations when (1 − cos)⁵ is computed by multiplication, and ~2× slower with `pow`.
//!
//! `cargo bench -p snell-optics` runs three groups per precision:
//! - `scalar_f32` / `scalar_f64`: one evaluation per (cos θi, η1, η2) triple, as a renderer calls it per
//!   hit, over 4096 shuffled triples (four shuffles, taken in turn) mixing 1 → 1.33, 1 → 1.5, 1.33 → 1 and 1.5 → 1 at random angles (so
//!   about a quarter are total internal reflection). The same inputs feed every variant; every result
//!   goes through `black_box`, so nothing is hoisted or vectorised across triples.
//!   `scalar_f64_sorted` runs the f64 variants on the same triples sorted by index pair and angle, so
//!   that every branch is predictable: the difference is the cost of mispredicted branches.
//! - `batch_f32_*` / `batch_f64_*`: `snell_optics::batch` over a contiguous slice of 4096 cos θi at fixed
//!   indices, one group for 1 → 1.5 and one for 1.5 → 1.
//! - `divider_f32` / `divider_f64`: square root and division alone in the same kind of loop (they
//!   vectorise to `sqrtps`/`divps`, 4 × f32, and `sqrtpd`/`divpd`, 2 × f64, at the SSE2 baseline): the
//!   bound for the batched loops.
//!
//! Every group reports `Throughput::Elements`: divide the time by 4096 for ns per evaluation.
//!
//! After criterion, `cargo bench` prints a summary table: for every benchmark, the fastest of many short
//! passes taken in rotation (one pass of each benchmark per round). On a shared machine the minimum of
//! interleaved passes is far steadier than criterion's means, and its ratios compare like with like:
//! a burst of other load hits every variant of a round alike.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, Throughput};
use glam::{DVec3, Vec3};
use snell_optics::{Interface, Real, Vector, batch};
use snell_render::sampling::Pcg32;

/// Inputs per iteration: small enough for L1 (4096 × 32 bytes in f64 with vectors), large enough that a
/// branch predictor cannot learn the sequence.
const N: usize = 4096;

/// The index pairs of the mix, both directions, so that TIR (η1 > η2 past θc) is part of it.
const PAIRS: [(f64, f64); 4] = [(1.0, 1.33), (1.0, 1.5), (1.33, 1.0), (1.5, 1.0)];

/// The project's one generator (snell-render's PCG32), so every run measures the same inputs.
struct Rng(Pcg32);

impl Rng {
    fn new(seed: u64) -> Rng {
        Rng(Pcg32::new(seed, 0))
    }

    fn next_f64(&mut self) -> f64 {
        self.0.next_f64()
    }

    fn below(&mut self, n: usize) -> usize {
        self.0.below(n)
    }

    /// A uniformly distributed unit vector (in f64, for the f64 benches).
    fn unit_vector(&mut self) -> DVec3 {
        self.0.unit_vector().as_dvec3().normalize()
    }
}

/// One hit: cos θi, the indices, R0 of the pair (a per-material constant a renderer hoists), and the
/// unit incident direction and normal it came from.
#[derive(Clone, Copy)]
struct Hit<T, V> {
    cos: T,
    eta1: T,
    eta2: T,
    r0: T,
    i: V,
    n: V,
}

/// N hits, N/4 per index pair, at uniformly random angles in [0°, 90°), shuffled.
fn hits_f64() -> Vec<Hit<f64, DVec3>> {
    let mut rng = Rng::new(0x5eed_2006);
    let mut hits: Vec<Hit<f64, DVec3>> = (0..N)
        .map(|k| {
            let (eta1, eta2) = PAIRS[k % PAIRS.len()];
            let theta = rng.next_f64() * std::f64::consts::FRAC_PI_2;
            let n = rng.unit_vector();
            let helper = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
            let u = n.cross(helper).normalize();
            let i = (-n * theta.cos() + u * theta.sin()).normalize();
            Hit {
                cos: -i.dot(n),
                eta1,
                eta2,
                r0: snell_optics::r0(eta1, eta2),
                i,
                n,
            }
        })
        .collect();
    for k in (1..hits.len()).rev() {
        hits.swap(k, rng.below(k + 1));
    }
    hits
}

fn hits_f32() -> Vec<Hit<f32, Vec3>> {
    hits_f64()
        .into_iter()
        .map(|h| {
            let (i, n) = (h.i.as_vec3(), h.n.as_vec3());
            Hit {
                cos: -i.dot(n),
                eta1: h.eta1 as f32,
                eta2: h.eta2 as f32,
                r0: snell_optics::r0(h.eta1 as f32, h.eta2 as f32),
                i,
                n,
            }
        })
        .collect()
}

/// Orderings of the scalar inputs that successive passes take in turn.
const ORDERS: usize = 4;

/// `hits` and ORDERS − 1 further shuffles of it: the same inputs in different orders.
fn shuffles<T: Copy>(hits: Vec<T>) -> Vec<Vec<T>> {
    let mut rng = Rng::new(0x0_2de5);
    let mut orders = vec![hits];
    while orders.len() < ORDERS {
        let mut next = orders[0].clone();
        for k in (1..next.len()).rev() {
            next.swap(k, rng.below(k + 1));
        }
        orders.push(next);
    }
    orders
}

/// N values of cos θi at uniformly random angles in [0°, 90°).
fn cosines<T: Real>() -> Vec<T> {
    let mut rng = Rng::new(0xc05_2006);
    (0..N)
        .map(|_| T::from_f64((rng.next_f64() * std::f64::consts::FRAC_PI_2).cos()))
        .collect()
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(20)
        .configure_from_args()
}

/// One benchmark: a pass over N inputs.
struct Pass<'a> {
    group: String,
    name: &'static str,
    run: Box<dyn FnMut() + 'a>,
}

/// The scalar variants: one evaluation per hit, as a renderer calls them, each result through
/// `black_box` (so nothing is hoisted or vectorised across hits). Successive passes take the
/// orderings in `orders` in turn: several shuffles of the same hits, so that the branch predictor
/// cannot learn one repeated sequence of 4096 outcomes (a renderer never replays one). Each variant starts from cos θi, η1, η2
/// and pays for what it needs: the compiler drops the cos θt that Schlick does not read.
fn scalar_passes<'a, T: Real, V: Vector<Scalar = T>>(
    group: &str,
    orders: &'a [Vec<Hit<T, V>>],
) -> Vec<Pass<'a>> {
    let mut passes = Vec::new();
    macro_rules! variant {
        ($name:expr, |$h:ident| $body:expr) => {
            passes.push(Pass {
                group: group.to_string(),
                name: $name,
                run: {
                    let mut pass = 0;
                    Box::new(move || {
                        let hits = &orders[pass % orders.len()];
                        pass += 1;
                        for $h in black_box(hits) {
                            black_box($body);
                        }
                    })
                },
            });
        };
    }
    variant!("exact", |h| Interface::new(h.cos, h.eta1, h.eta2)
        .reflectance());
    variant!("schlick_powf", |h| Interface::new(h.cos, h.eta1, h.eta2)
        .schlick_powf());
    variant!("schlick_mul", |h| Interface::new(h.cos, h.eta1, h.eta2)
        .schlick());
    variant!("schlick2_powf", |h| Interface::new(h.cos, h.eta1, h.eta2)
        .schlick2_powf());
    variant!("schlick2_mul", |h| Interface::new(h.cos, h.eta1, h.eta2)
        .schlick2());
    variant!("schlick2_r0_hoisted", |h| Interface::new(
        h.cos, h.eta1, h.eta2
    )
    .schlick2_with_r0(h.r0));
    variant!("directions_exact", |h| Interface::from_directions(
        h.i, h.n, h.eta1, h.eta2
    )
    .reflectance());
    passes
}

/// The batched functions over a contiguous slice of cos θi at fixed indices.
fn batch_passes<'a, T: Real>(group: &str, cos: &'a [T], eta1: f64, eta2: f64) -> Vec<Pass<'a>> {
    let (e1, e2) = (T::from_f64(eta1), T::from_f64(eta2));
    type BatchFn<T> = fn(&[T], T, T, &mut [T]);
    let fns: [(&str, BatchFn<T>); 3] = [
        ("reflectance", batch::reflectance::<T>),
        ("schlick", batch::schlick::<T>),
        ("schlick2", batch::schlick2::<T>),
    ];
    fns.into_iter()
        .map(|(name, f)| {
            let mut out = vec![T::ZERO; cos.len()];
            Pass {
                group: group.to_string(),
                name,
                run: Box::new(move || {
                    f(black_box(cos), black_box(e1), black_box(e2), &mut out);
                    black_box(&mut out);
                }),
            }
        })
        .collect()
}

/// The bound for the batched loops: square root and division alone in the same kind of loop
/// (contiguous slices in L1, the same baseline, so `sqrtps`/`divps` at 4 × f32 and `sqrtpd`/`divpd` at
/// 2 × f64), on operands with full mantissas in [0.5, 2); and the square root of zero, which the
/// batched loops take on every TIR lane.
fn divider_passes<'a, T: Real>(
    group: &str,
    a: &'a [T],
    b: &'a [T],
    zeros: &'a [T],
) -> Vec<Pass<'a>> {
    let mut out1 = vec![T::ZERO; a.len()];
    let mut out2 = vec![T::ZERO; a.len()];
    let mut out3 = vec![T::ZERO; a.len()];
    vec![
        Pass {
            group: group.to_string(),
            name: "sqrt",
            run: Box::new(move || {
                for (o, &x) in out1.iter_mut().zip(black_box(a)) {
                    *o = x.sqrt();
                }
                black_box(&mut out1);
            }),
        },
        Pass {
            group: group.to_string(),
            name: "div",
            run: Box::new(move || {
                for ((o, &x), &y) in out2.iter_mut().zip(black_box(a)).zip(black_box(b)) {
                    *o = x / y;
                }
                black_box(&mut out2);
            }),
        },
        Pass {
            group: group.to_string(),
            name: "sqrt_of_zero",
            run: Box::new(move || {
                for (o, &x) in out3.iter_mut().zip(black_box(zeros)) {
                    *o = x.sqrt();
                }
                black_box(&mut out3);
            }),
        },
    ]
}

fn operands<T: Real>(seed: u64) -> Vec<T> {
    let mut rng = Rng::new(seed);
    (0..N)
        .map(|_| T::from_f64(0.5 + 1.5 * rng.next_f64()))
        .collect()
}

/// Runs every pass through criterion, one group per `Pass::group`.
fn run_criterion(c: &mut Criterion, passes: &mut [Pass<'_>]) {
    let mut k = 0;
    while k < passes.len() {
        let group = passes[k].group.clone();
        let mut g = c.benchmark_group(&group);
        g.throughput(Throughput::Elements(N as u64));
        while k < passes.len() && passes[k].group == group {
            let pass = &mut passes[k];
            g.bench_function(pass.name, |b| b.iter(&mut pass.run));
            k += 1;
        }
        g.finish();
    }
}

/// Rounds of the summary: each round times one pass of every benchmark, starting at a rotating one.
const ROUNDS: usize = 1500;

/// The summary table: the fastest and the median pass of each benchmark over [`ROUNDS`] interleaved
/// rounds, in ns per evaluation (and evaluations per ns), with each variant's ratio to `exact` in its
/// group.
fn summary(passes: &mut [Pass<'_>]) {
    let mut samples = vec![Vec::with_capacity(ROUNDS); passes.len()];
    for p in passes.iter_mut() {
        (p.run)(); // warm up
    }
    for round in 0..ROUNDS {
        for j in 0..passes.len() {
            let k = (round + j) % passes.len();
            let start = Instant::now();
            (passes[k].run)();
            samples[k].push(start.elapsed().as_secs_f64() * 1e9 / N as f64);
        }
    }
    let stats: Vec<(f64, f64)> = samples
        .iter_mut()
        .map(|s| {
            s.sort_by(f64::total_cmp);
            (s[0], s[s.len() / 2])
        })
        .collect();
    println!();
    println!("summary: {ROUNDS} interleaved passes of {N} evaluations each; ns per evaluation");
    println!(
        "{:<18} {:<17} {:>8} {:>8} {:>8} {:>9} {:>9}",
        "group", "benchmark", "min", "median", "eval/ns", "min/exact", "med/exact"
    );
    for (k, p) in passes.iter().enumerate() {
        let (min, med) = stats[k];
        let exact = passes
            .iter()
            .position(|q| q.group == p.group && q.name == "exact");
        let (rmin, rmed) = exact.map_or_else(
            || (String::new(), String::new()),
            |e| {
                (
                    format!("{:.3}", min / stats[e].0),
                    format!("{:.3}", med / stats[e].1),
                )
            },
        );
        println!(
            "{:<18} {:<17} {:>8.3} {:>8.3} {:>8.3} {:>9} {:>9}",
            p.group,
            p.name,
            min,
            med,
            1.0 / min,
            rmin,
            rmed
        );
    }
}

fn main() {
    let (h32, h64) = (shuffles(hits_f32()), shuffles(hits_f64()));
    // The same hits sorted by index pair, then angle: every branch becomes predictable.
    let mut h64_sorted = h64[0].clone();
    h64_sorted.sort_by(|a, b| {
        (a.eta1, a.eta2, b.cos)
            .partial_cmp(&(b.eta1, b.eta2, a.cos))
            .expect("no NaN")
    });
    let h64_sorted = [h64_sorted];
    let (c32, c64) = (cosines::<f32>(), cosines::<f64>());
    let (a32, b32, z32) = (operands::<f32>(1), operands::<f32>(2), vec![0f32; N]);
    let (a64, b64, z64) = (operands::<f64>(1), operands::<f64>(2), vec![0f64; N]);

    // One index pair per call site (a renderer's one material): 1.5 → 1, the pair where Schlick2
    // needs cos θt and TIR occurs, shuffled angles.
    let fixed = |h: &[Hit<f64, DVec3>]| -> Vec<Hit<f64, DVec3>> {
        h.iter()
            .copied()
            .filter(|h| h.eta1 == 1.5 && h.eta2 == 1.0)
            .collect()
    };
    let h64_fixed: Vec<_> = h64.iter().map(|o| fixed(o)).collect();

    let mut passes = Vec::new();
    passes.extend(scalar_passes("scalar_f64_fixed_pair", &h64_fixed));
    passes.extend(scalar_passes("scalar_f32", &h32));
    passes.extend(scalar_passes("scalar_f64", &h64));
    passes.extend(scalar_passes("scalar_f64_sorted", &h64_sorted));
    for (label, eta1, eta2) in [("1_to_1.5", 1.0, 1.5), ("1.5_to_1", 1.5, 1.0)] {
        passes.extend(batch_passes(
            &format!("batch_f32_{label}"),
            &c32,
            eta1,
            eta2,
        ));
        passes.extend(batch_passes(
            &format!("batch_f64_{label}"),
            &c64,
            eta1,
            eta2,
        ));
    }
    passes.extend(divider_passes("divider_f32", &a32, &b32, &z32));
    passes.extend(divider_passes("divider_f64", &a64, &b64, &z64));

    let mut c = config();
    run_criterion(&mut c, &mut passes);
    c.final_summary();
    // `cargo bench` passes --bench; `cargo test --benches` does not: then only criterion's quick check.
    if std::env::args().any(|a| a == "--bench") {
        summary(&mut passes);
    }
}
