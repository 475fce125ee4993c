//! The fuzz corpus as a regression suite: every input the fuzzers kept (`engine/fuzz/corpus/`)
//! and every crash they found (`engine/fuzz/regressions/`, once fixed) goes through what the two
//! fuzz targets check, in an ordinary `cargo test` — no libFuzzer, no nightly.
//!
//! The fuzzers themselves: `engine/fuzz/run.sh [SECONDS]` (see docs/reliability.md).

use std::path::{Path, PathBuf};

use versor_engine::Limits;

/// The files under `engine/fuzz/<dir>/<target>/`, sorted.
fn inputs(dir: &str, target: &str) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz").join(dir).join(target);
    let Ok(entries) = std::fs::read_dir(&root) else { return Vec::new() };
    let mut files: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).filter(|p| p.is_file()).collect();
    files.sort();
    files
}

/// What `fuzz_targets/parse.rs` checks: no panic, every diagnostic inside the text.
fn parse_target(src: &str) {
    let (_, diags) = versor_engine::syntax::parse(src, &Limits::default());
    for d in &diags {
        assert!(d.span.start <= d.span.end && d.span.end as usize <= src.len());
        assert!(src.is_char_boundary(d.span.start as usize) && src.is_char_boundary(d.span.end as usize));
    }
}

/// What `fuzz_targets/replay.rs` checks: parse + check under tight limits, and both reports
/// render, without a panic.
fn replay_target(src: &str) {
    let limits = Limits {
        max_terms: 20_000,
        max_degree: 24,
        max_groebner_steps: 20_000,
        max_exponent: 12,
        ..Limits::default()
    };
    let r = versor_engine::replay("fuzz.versor", src, &limits);
    assert!(!versor_engine::report::text::render(&r, true).is_empty());
    assert!(!versor_engine::report::json::render(&r).is_empty());
}

fn run(target: &str, check: fn(&str)) -> usize {
    let mut n = 0;
    for dir in ["corpus", "regressions"] {
        for path in inputs(dir, target) {
            let bytes = std::fs::read(&path).unwrap();
            if let Ok(src) = std::str::from_utf8(&bytes) {
                let outcome = std::panic::catch_unwind(|| check(src));
                assert!(outcome.is_ok(), "{} panicked", path.display());
                n += 1;
            }
        }
    }
    n
}

#[test]
fn the_parse_corpus_parses_without_panics() {
    let n = run("parse", parse_target);
    assert!(n >= 100, "only {n} UTF-8 inputs in engine/fuzz/corpus/parse");
}

#[test]
fn the_replay_corpus_replays_without_panics() {
    let n = run("replay", replay_target);
    assert!(n >= 14, "only {n} UTF-8 inputs in engine/fuzz/corpus/replay");
}
