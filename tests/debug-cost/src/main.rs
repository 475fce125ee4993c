//! Times `versor_engine::kernel::generate` for every kernel the `versor` crate declares, as a
//! user's default debug build runs it: the engine at opt-level 0 (this crate is its own
//! workspace, so the main workspace's `opt-level = 2` override for the engine does not apply).
//!
//! `cargo run --manifest-path tests/debug-cost/Cargo.toml --target-dir target/debug-cost`
//!
//! Each kernel is generated in file order with the engine's per-file caches as a crate's
//! compilation leaves them (what one `cargo build` pays), then each again with every cache
//! cleared (what it pays when it is the only kernel of its file).

use std::path::Path;
use std::time::Instant;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let core = root.join("core");
    let runs: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(3);
    let mut sources = Vec::new();
    for f in ["kernels.rs", "rotate.rs"] {
        let text = std::fs::read_to_string(core.join("src").join(f)).expect("core source");
        sources.push((f, text));
    }
    println!(
        "engine built by this crate's dev profile (opt-level 0 unless CARGO_PROFILE_DEV_OPT_LEVEL says otherwise; debug assertions: {}), best of {runs} runs",
        cfg!(debug_assertions)
    );
    println!("{:<34} {:>12} {:>12}", "kernel", "in sequence", "alone (cold)");
    let mut seq_total = 0.0;
    let mut cold_total = 0.0;
    let mut n = 0;
    // Best of `runs` for both columns.
    let mut rows: Vec<(String, f64, f64)> = Vec::new();
    for run in 0..runs {
        versor_engine::kernel::clear_replay_cache();
        let mut i = 0;
        for (file, text) in &sources {
            for (name, args, item) in versor_engine::kernel::declared_kernels(text).expect("parses") {
                let t = Instant::now();
                let k = versor_engine::kernel::generate(args, item, Some(&core));
                let seq = t.elapsed().as_secs_f64();
                assert!(k.is_ok(), "{file}: {name} does not generate");
                if run == 0 {
                    rows.push((name, seq, f64::INFINITY));
                } else {
                    rows[i].1 = rows[i].1.min(seq);
                }
                i += 1;
            }
        }
        let mut i = 0;
        for (_, text) in &sources {
            for (_, args, item) in versor_engine::kernel::declared_kernels(text).expect("parses") {
                versor_engine::kernel::clear_replay_cache();
                let t = Instant::now();
                let _ = versor_engine::kernel::generate(args, item, Some(&core));
                rows[i].2 = rows[i].2.min(t.elapsed().as_secs_f64());
                i += 1;
            }
        }
    }
    for (name, seq, cold) in &rows {
        println!("{name:<34} {:>9.1} ms {:>9.1} ms", seq * 1e3, cold * 1e3);
        seq_total += seq;
        cold_total += cold;
        n += 1;
    }
    println!(
        "{:<34} {:>9.1} ms {:>9.1} ms   ({n} kernels: {:.1} ms per kernel in sequence)",
        "total",
        seq_total * 1e3,
        cold_total * 1e3,
        seq_total * 1e3 / n as f64
    );
}
