//! The generated documents (feature `cli`): `docs/derivation.md` for the embedded annex and the
//! same rendering for any derivation file. The CLI and the staleness test both call these, so the
//! checked-in document is exactly what `versor doc` writes.

use std::string::{String, ToString};
use std::vec::Vec;

use versor_engine::report::markdown::{self, KernelSummary, Options};
use versor_engine::{Limits, replay};

/// The source of the crate's kernels (from the annex and from shepperd.versor), so the document
/// lists exactly what the macro generates.
pub const KERNELS_RS: &str = include_str!("kernels.rs");
/// The vector-rotation kernels, built from `engine/derivations/conventions/rotate-vector.versor`.
pub const ROTATE_RS: &str = include_str!("rotate.rs");

/// Every file of this crate that declares kernels, with the directory its derivation paths are
/// relative to (the crate's manifest directory, as for the macro).
pub fn kernel_sources() -> [(&'static str, Option<&'static std::path::Path>); 2] {
    let dir = Some(std::path::Path::new(env!("CARGO_MANIFEST_DIR")));
    [(KERNELS_RS, dir), (ROTATE_RS, dir)]
}

/// The command that regenerates `docs/derivation.md`.
pub const DOC_COMMAND: &str = "cargo run --release -- doc --output docs/derivation.md";

/// The conventions every generated kernel of this crate follows.
pub const CONVENTIONS: &[&str] = &[
    "Hamilton product: i² = j² = k² = ijk = −1, so q ∘ x′ ∘ q̄ is the annex's rotation.",
    "Scalar-first input `q = [q0, q1, q2, q3]` = `[w, x, y, z]` (nalgebra stores `[i, j, k, w]`).",
    "Active rotation: `x = R x′` maps a point to the rotated point (A.5).",
    "Output as rows: `m[i][j]` is entry (i+1, j+1).",
];

/// The kernels of this crate, as the document's table lists them.
pub fn kernel_summaries() -> Vec<KernelSummary> {
    let mut kernels = Vec::new();
    for (source, base) in kernel_sources() {
        if let Ok(ks) = versor_engine::kernel::kernels_in(source, base) {
            kernels.extend(ks.into_iter().flatten());
        }
    }
    kernels
        .into_iter()
        .map(|k| KernelSummary {
            name: k.name.clone(),
            derivation: k.derivation.clone(),
            form: k.form.name().to_string(),
            claim: k.claim.clone(),
            ops: k.ops.to_string(),
            hypotheses: k.hypotheses.clone(),
        })
        .collect()
}

/// `docs/derivation.md`: the annex, its verdicts, errata and kernels.
pub fn annex_document() -> String {
    let r = replay(versor_engine::ANNEX_A_NAME, versor_engine::ANNEX_A, &Limits::default());
    let opts = Options {
        title: "Annex A, replayed: the rotation matrix of a quaternion".to_string(),
        source_path: "engine/derivations/annex-a.versor".to_string(),
        command: DOC_COMMAND.to_string(),
        expand: ["A.32", "A.37", "A.38", "V.2"].iter().map(|s| s.to_string()).collect(),
        kernels: kernel_summaries(),
        conventions: CONVENTIONS.iter().map(|s| s.to_string()).collect(),
    };
    markdown::render(&r, &opts)
}

/// The document of any derivation file (no kernels), expanding the given labels.
pub fn document(name: &str, source: &str, limits: &Limits, expand: Vec<String>) -> String {
    let r = replay(name, source, limits);
    let opts = Options {
        title: std::format!("{name}, replayed"),
        source_path: name.to_string(),
        command: std::format!("versor doc {name}"),
        expand,
        kernels: Vec::new(),
        conventions: Vec::new(),
    };
    markdown::render(&r, &opts)
}

/// Compares a checked-in `docs/derivation.md` with what `versor doc` writes now; the error names
/// the first differing line and the command that refreshes the file.
pub fn check_current(checked_in: &str) -> Result<(), String> {
    let fresh = annex_document();
    if fresh == checked_in {
        return Ok(());
    }
    let line = fresh
        .lines()
        .zip(checked_in.lines())
        .position(|(a, b)| a != b)
        .map_or_else(|| fresh.lines().count().min(checked_in.lines().count()) + 1, |i| i + 1);
    Err(std::format!(
        "docs/derivation.md is stale (first difference at line {line}); refresh it with `{DOC_COMMAND}`"
    ))
}
