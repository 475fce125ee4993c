//! The fuzz corpus as a regression suite: every input the fuzzers kept (`engine/fuzz/corpus/`)
//! and every crash they found (`engine/fuzz/regressions/`, once fixed) goes through what the two
//! fuzz targets check, in an ordinary `cargo test` — no libFuzzer, no nightly.
//!
//! The fuzzers themselves: `engine/fuzz/run.sh [SECONDS]` (see docs/reliability.md).

use std::path::{Path, PathBuf};

use versor_engine::fuzzing::{parse_target, replay_target};

/// The files under `engine/fuzz/<dir>/<target>/`, sorted.
fn inputs(dir: &str, target: &str) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz").join(dir).join(target);
    let Ok(entries) = std::fs::read_dir(&root) else { return Vec::new() };
    let mut files: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).filter(|p| p.is_file()).collect();
    files.sort();
    files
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
