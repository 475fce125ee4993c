//! The derivation a kernel is built from: a file relative to the crate's `Cargo.toml`, or a
//! shipped one by name (`versor:shepperd`), replayed once per file per compilation, and its
//! errors reported once per file per crate.

use std::borrow::Cow;
use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use proc_macro2::Span;

use super::args::KernelArgs;
use super::suggest::did_you_mean;
use super::{Errs, KernelError};
use crate::limits::Limits;
use crate::replay::Replay;
use crate::replay_focused;

/// The derivations shipped with the engine, by the name `derivation = "versor:NAME"` takes.
pub const SHIPPED: &[(&str, &str)] = &[
    ("annex-a", crate::ANNEX_A),
    ("axis-angle", include_str!("../../derivations/conventions/axis-angle.versor")),
    ("axis-angle-angles", include_str!("../../derivations/conventions/axis-angle-angles.versor")),
    ("euler-zyx", include_str!("../../derivations/conventions/euler-zyx.versor")),
    ("euler-zyx-angles", include_str!("../../derivations/conventions/euler-zyx-angles.versor")),
    ("facts", include_str!("../../derivations/conventions/facts.versor")),
    ("forms", include_str!("../../derivations/conventions/forms.versor")),
    ("jacobians", include_str!("../../derivations/conventions/jacobians.versor")),
    ("rotate-vector", include_str!("../../derivations/conventions/rotate-vector.versor")),
    ("shepperd", include_str!("../../derivations/conventions/shepperd.versor")),
    ("sola", include_str!("../../derivations/conventions/sola.versor")),
    ("trawny", include_str!("../../derivations/conventions/trawny.versor")),
];

/// The prefix of a shipped derivation's name.
pub const PREFIX: &str = "versor:";

/// A derivation's text, the name reports and docs cite, and the file to track (none when
/// embedded).
pub(crate) struct Source {
    pub name: String,
    pub text: Cow<'static, str>,
    pub track: Option<PathBuf>,
}

/// The derivation `derivation = "…"` names (the embedded Annex A without one).
pub(crate) fn derivation(
    args: &KernelArgs,
    base_dir: Option<&Path>,
    limits: &Limits,
) -> Result<Source, KernelError> {
    let Some(lit) = &args.derivation else {
        return Ok(Source {
            name: crate::ANNEX_A_NAME.to_string(),
            text: Cow::Borrowed(crate::ANNEX_A),
            track: None,
        });
    };
    let value = lit.value();
    if let Some(short) = value.strip_prefix(PREFIX) {
        let Some((_, text)) = SHIPPED.iter().find(|(n, _)| *n == short) else {
            let names: Vec<String> = SHIPPED.iter().map(|(n, _)| format!("\"{PREFIX}{n}\"")).collect();
            return Err(syn::Error::new(
                lit.span(),
                format!(
                    "no shipped derivation is named \"{value}\"; the shipped ones are {}{}",
                    names.join(", "),
                    did_you_mean(short, SHIPPED.iter().map(|(n, _)| *n), ("\"versor:", "\""))
                ),
            )
            .into());
        };
        let name = if short == "annex-a" { crate::ANNEX_A_NAME.to_string() } else { value.clone() };
        return Ok(Source { name, text: Cow::Borrowed(text), track: None });
    }
    let rel = PathBuf::from(&value);
    let path = match base_dir {
        Some(b) if rel.is_relative() => b.join(&rel),
        _ => rel.clone(),
    };
    let text = crate::read_source(&path, limits).map_err(|m| {
        syn::Error::new(lit.span(), format!("{m} (paths are relative to the crate's Cargo.toml)"))
    })?;
    Ok(Source { name: rel.display().to_string(), text: Cow::Owned(text), track: Some(path) })
}

/// A replay, the claims it checked, and the limits it ran under.
struct Cached {
    name: String,
    text: Cow<'static, str>,
    limits: String,
    focus: Vec<String>,
    replay: Rc<RefCell<Replay>>,
}

thread_local! {
    /// Replays of this compilation: several kernels from one file replay it once.
    static REPLAYS: RefCell<Vec<Cached>> = const { RefCell::new(Vec::new()) };
    /// For each derivation file with errors, the kernel that reported them.
    static REPORTED: RefCell<HashMap<(String, String), String>> = RefCell::new(HashMap::new());
}

/// Forgets the cached replays and which files' errors were reported (benchmarks measure the cold
/// path with it).
pub fn clear_replay_cache() {
    REPLAYS.with(|c| c.borrow_mut().clear());
    REPORTED.with(|c| c.borrow_mut().clear());
}

/// The replay of `source` that checked at least the claims in `focus`: a cached one if there is
/// one, else a new replay checking exactly those.
pub(crate) fn replay(source: &Source, limits: &Limits, focus: &[String]) -> Rc<RefCell<Replay>> {
    let limits_key = format!("{limits:?}");
    REPLAYS.with(|c| {
        let mut c = c.borrow_mut();
        let hit = c.iter().find(|e| {
            e.name == source.name
                && e.text == source.text
                && e.limits == limits_key
                && focus.iter().all(|f| e.focus.contains(f))
        });
        if let Some(e) = hit {
            return e.replay.clone();
        }
        let replay = Rc::new(RefCell::new(replay_focused(&source.name, &source.text, limits, Some(focus))));
        c.push(Cached {
            name: source.name.clone(),
            text: source.text.clone(),
            limits: limits_key,
            focus: focus.to_vec(),
            replay: replay.clone(),
        });
        replay
    })
}

/// The file's errors as one error on `span`, in full for the first kernel of the crate that
/// uses the file (`kernel` identifies it) and as a pointer to that kernel for the others.
pub(crate) fn file_errors(
    r: &Replay,
    source: &Source,
    kernel: &str,
    span: Span,
    errs: &Errs,
) -> Result<(), KernelError> {
    let errors: Vec<_> = r.diagnostics.iter().filter(|d| d.is_error()).cloned().collect();
    if errors.is_empty() {
        return Ok(());
    }
    let plural = if errors.len() == 1 { "" } else { "s" };
    let first = REPORTED.with(|c| {
        c.borrow_mut()
            .entry((source.name.clone(), source.text.to_string()))
            .or_insert_with(|| kernel.to_string())
            .clone()
    });
    if first != kernel {
        let (first_name, _) = first.split_once(' ').unwrap_or((&first, ""));
        return Err(errs.at(
            span,
            format!(
                "the derivation `{}` has {} error{plural}, reported once, on `{first_name}` (the first kernel built from it)",
                source.name,
                errors.len()
            ),
        ));
    }
    const SHOWN: usize = 5;
    let mut rendered = crate::diag::render(&r.file_name, &r.source, &errors[..errors.len().min(SHOWN)]);
    if errors.len() > SHOWN {
        rendered.push_str(&format!(
            "… and {} more (`versor verify` on the file shows them all)\n",
            errors.len() - SHOWN
        ));
    }
    Err(errs.at(
        span,
        format!("the derivation `{}` has {} error{plural}:\n{rendered}", source.name, errors.len()),
    ))
}
