//! Architecture invariants that a grep can check.

use std::path::Path;

/// The independent checker shares no code with what it checks: nothing under `recheck/` names
/// the engine's algebra, typed DAG, values, lowering, checker, sampler or replay.
#[test]
fn the_rechecker_imports_nothing_it_checks() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/recheck");
    let forbidden = [
        "crate::algebra",
        "crate::typed",
        "crate::value",
        "crate::lower",
        "crate::check",
        "crate::sample",
        "crate::replay",
        "crate::certify",
        "crate::kernel",
        "crate::codegen",
        "super::super",
    ];
    let mut files = 0;
    for entry in std::fs::read_dir(&dir).expect("engine/src/recheck") {
        let path = entry.expect("an entry").path();
        if path.extension().is_some_and(|e| e == "rs") {
            files += 1;
            let text = std::fs::read_to_string(&path).expect("readable");
            for f in forbidden {
                assert!(!text.contains(f), "{} uses `{f}`", path.display());
            }
            for line in text.lines().filter(|l| l.trim_start().starts_with("use crate::")) {
                assert!(line.contains("crate::syntax"), "{}: `{line}`", path.display());
            }
        }
    }
    assert!(files >= 4, "the checker's files were found ({files})");
}
