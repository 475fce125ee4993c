//! The generated documents: `core/docs/derivation.md` for the embedded annex (the runtime crate
//! embeds it as `versor::derivation`) and the same rendering for any derivation file. The CLI and the staleness test both call these, so the
//! checked-in document is exactly what `versor doc` writes.

use std::string::{String, ToString};
use std::vec::Vec;

use versor_engine::report::markdown::{self, KernelSummary, Options};
use versor_engine::{Limits, replay};

/// The source of the runtime crate's `kernels` module (from the annex and from shepperd.versor).
pub const KERNELS_RS: &str = kernel_source("kernels.rs");

/// A file of [`versor::KERNEL_SOURCES`], the runtime crate's one list of its kernel sources.
const fn kernel_source(name: &str) -> &'static str {
    let mut i = 0;
    while i < versor::KERNEL_SOURCES.len() {
        let (n, text) = versor::KERNEL_SOURCES[i];
        if n.len() == name.len() && bytes_eq(n.as_bytes(), name.as_bytes()) {
            return text;
        }
        i += 1;
    }
    panic!("not a kernel source of the runtime crate")
}

const fn bytes_eq(a: &[u8], b: &[u8]) -> bool {
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// Every file of the runtime crate that declares kernels, so the document and `versor emit`
/// list exactly what the macro generates. Its kernels name shipped derivations
/// (`versor:NAME`), so no directory is needed to resolve them.
pub fn kernel_sources() -> impl Iterator<Item = (&'static str, Option<&'static std::path::Path>)> {
    versor::KERNEL_SOURCES.iter().map(|&(_, text)| (text, None))
}

/// The command that regenerates `core/docs/derivation.md`.
pub const DOC_COMMAND: &str = "cargo run --release -- doc --output core/docs/derivation.md";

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

/// `core/docs/derivation.md`: the annex, its verdicts, errata and kernels.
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

/// Compares a checked-in `core/docs/derivation.md` with what `versor doc` writes now; the error names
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
        "core/docs/derivation.md is stale (first difference at line {line}); refresh it with `{DOC_COMMAND}`"
    ))
}
