//! Polynomial arithmetic benchmarks: products in 16 variables (64-bit packed keys) and 20
//! variables (128-bit keys), squaring, and addition.
//!
//! `cargo bench -p versor-engine --bench algebra`

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use versor_engine::algebra::{Monomial, Poly, Rational};

/// A polynomial with exactly `terms` terms in `vars` variables, each term of degree 1..=4 in at
/// most four variables, with small integer coefficients (deterministic: xorshift from `seed`).
fn poly(terms: usize, vars: usize, seed: u64) -> Poly {
    let mut s = seed;
    let mut next = move |n: u64| {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        s % n
    };
    let mut p = Poly::zero();
    while p.len() < terms {
        let mut exps = vec![0u8; vars];
        for _ in 0..1 + next(4) {
            exps[next(vars as u64) as usize] += 1;
        }
        let c = Rational::from_i64(next(19) as i64 - 9);
        p = &p + &Poly::term(Monomial::from_exps(&exps), c);
    }
    p
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("poly");
    g.measurement_time(Duration::from_secs(2)).sample_size(20);
    for vars in [16, 20] {
        let (a, b) = (poly(64, vars, 0x9e37_79b9_7f4a_7c15), poly(64, vars, 0x2545_f491_4f6c_dd1d));
        g.bench_function(format!("mul 64x64 terms, {vars} vars"), |bench| {
            bench.iter(|| black_box(black_box(&a) * black_box(&b)))
        });
    }
    let a = poly(64, 16, 0x0123_4567_89ab_cdef);
    g.bench_function("square 64 terms, 16 vars", |bench| {
        bench.iter(|| black_box(black_box(&a) * black_box(&a)))
    });
    let (a, b) = (poly(100, 16, 0x5851_f42d_4c95_7f2d), poly(100, 16, 0x1405_7b7e_f767_814f));
    g.bench_function("add 100 + 100 terms, 16 vars", |bench| {
        bench.iter(|| black_box(black_box(&a) + black_box(&b)))
    });
    g.finish();
}

criterion_group!(algebra, benches);
criterion_main!(algebra);
