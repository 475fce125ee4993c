//! Engine benchmarks: the whole replay of Annex A, the growth of R(q1 ∘ … ∘ qn) = R(q1)⋯R(qn),
//! and verification + code generation of one kernel.
//!
//! `cargo bench -p versor-engine --bench engine`

use std::fmt::Write;
use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use versor_engine::replay::replay_unchecked;
use versor_engine::{ANNEX_A, Limits, replay};

const TRIPLE: &str = include_str!("triple-composition.versor");

/// A derivation stating R(q1 ∘ … ∘ qn) = R(q1) ⋯ R(qn) for the homogeneous R of (A.38):
/// 4n variables, degree 2n.
pub fn product_identity(n: usize) -> String {
    let r = |w: &str, x: &str, y: &str, z: &str| {
        format!(
            "[({w}^2 + {x}^2 - {y}^2 - {z}^2)  (2*{x}*{y} - 2*{w}*{z})  (2*{x}*{z} + 2*{w}*{y}); \
              (2*{x}*{y} + 2*{w}*{z})  ({w}^2 - {x}^2 + {y}^2 - {z}^2)  (2*{y}*{z} - 2*{w}*{x}); \
              (2*{x}*{z} - 2*{w}*{y})  (2*{y}*{z} + 2*{w}*{x})  ({w}^2 - {x}^2 - {y}^2 + {z}^2)]"
        )
    };
    let mut s = String::from("symbols");
    for i in 1..=n {
        for c in ["w", "x", "y", "z"] {
            let _ = write!(s, " {c}{i}");
        }
    }
    s.push('\n');
    let mut rhs = Vec::new();
    let mut prod = Vec::new();
    for i in 1..=n {
        let _ = writeln!(s, "let q{i} = (w{i}, <x{i} y{i} z{i}>)");
        rhs.push(r(&format!("w{i}"), &format!("x{i}"), &format!("y{i}"), &format!("z{i}")));
        prod.push(format!("q{i}"));
    }
    let _ = writeln!(s, "let (pw, pv) = {}", prod.join(" * "));
    let _ = writeln!(s, "let <px py pz> = pv");
    let _ = writeln!(s, "(G.1) {} = {}", r("pw", "px", "py", "pz"), rhs.join(" "));
    s
}

fn benches(c: &mut Criterion) {
    let limits = Limits::default();
    let mut g = c.benchmark_group("replay");
    g.measurement_time(Duration::from_secs(3)).sample_size(30);
    g.bench_function("annex-a: parse + check every equation", |b| {
        b.iter(|| black_box(replay("annex-a.versor", black_box(ANNEX_A), &limits)))
    });
    // The front end alone, to split the replay's time between reading and checking.
    g.bench_function("annex-a: parse only", |b| {
        b.iter(|| black_box(versor_engine::syntax::parse(black_box(ANNEX_A), &limits)))
    });
    // What the independent re-check of every verdict costs on top of the engine's own checks.
    g.bench_function("annex-a: parse + check, without the re-check", |b| {
        b.iter(|| black_box(replay_unchecked("annex-a.versor", black_box(ANNEX_A), &limits, None)))
    });
    g.finish();

    // Issue 12's ideal-membership case, also run by Singular in `benches/singular.sh`.
    let mut g = c.benchmark_group("triple composition: U(a∘b∘c) U(a∘b∘c)ᵀ = I under three unit norms");
    g.measurement_time(Duration::from_secs(5)).sample_size(10);
    let r = replay("triple-composition.versor", TRIPLE, &limits);
    assert!(r.verified(), "{:?}", r.diagnostics);
    g.bench_function("replay with the re-check", |b| {
        b.iter(|| black_box(replay("triple-composition.versor", black_box(TRIPLE), &limits)))
    });
    g.bench_function("replay without the re-check", |b| {
        b.iter(|| black_box(replay_unchecked("triple-composition.versor", black_box(TRIPLE), &limits, None)))
    });
    g.finish();

    let mut g = c.benchmark_group("growth: R(q1∘…∘qn) = R(q1)⋯R(qn)");
    g.measurement_time(Duration::from_secs(4)).sample_size(10);
    for n in 2..=5 {
        let src = product_identity(n);
        let r = replay("growth.versor", &src, &limits);
        assert!(r.verified(), "n = {n}: {:?}", r.diagnostics);
        g.bench_with_input(BenchmarkId::from_parameter(n), &src, |b, src| {
            b.iter(|| black_box(replay("growth.versor", black_box(src), &limits)))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("kernel: verify + generate");
    g.measurement_time(Duration::from_secs(3)).sample_size(30);
    for form in ["homogeneous", "unit", "normalised"] {
        let args: proc_macro2::TokenStream =
            format!("claim = \"(A.38)\", form = \"{form}\"").parse().unwrap();
        let item: proc_macro2::TokenStream = "pub fn k(q: [f64; 4]) -> [[f64; 3]; 3];".parse().unwrap();
        g.bench_function(format!("{form}, cold (replay included)"), |b| {
            b.iter(|| {
                versor_engine::kernel::clear_replay_cache();
                black_box(versor_engine::kernel::generate(args.clone(), item.clone(), None).is_ok())
            })
        });
        g.bench_function(format!("{form}, warm (replay cached)"), |b| {
            b.iter(|| black_box(versor_engine::kernel::generate(args.clone(), item.clone(), None).is_ok()))
        });
    }
    g.finish();
}

criterion_group!(engine, benches);
criterion_main!(engine);
