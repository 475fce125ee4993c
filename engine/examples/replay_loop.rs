//! Times the stages of one replay of Annex A (a profiling aid:
//! `cargo run --release --example replay_loop [N] [recheck]`; with `recheck`, only the
//! independent re-check is timed, for a profiler).
fn main() {
    let n: u32 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(200);
    let only_recheck = std::env::args().nth(2).is_some_and(|a| a == "recheck");
    let limits = versor_engine::Limits::default();
    if !only_recheck {
        let t = std::time::Instant::now();
        for _ in 0..n {
            std::hint::black_box(versor_engine::syntax::parse(versor_engine::ANNEX_A, &limits));
        }
        eprintln!("parse: {:?}", t.elapsed() / n);
        let t = std::time::Instant::now();
        for _ in 0..n {
            std::hint::black_box(versor_engine::replay("a", versor_engine::ANNEX_A, &limits));
        }
        eprintln!("replay (parse and re-check included): {:?}", t.elapsed() / n);
    }
    let mut r = versor_engine::replay("a", versor_engine::ANNEX_A, &limits);
    let t = std::time::Instant::now();
    for _ in 0..n {
        versor_engine::certify::certify(&mut r);
    }
    eprintln!("independent re-check alone: {:?}", t.elapsed() / n);
}
