//! The claim a kernel is built from: found by its label (with suggestions and the file's labels
//! when it is not there), every link holding, and what its verdict rests on.

use std::rc::Rc;

use super::suggest::did_you_mean;
use super::{Errs, KernelError};
use crate::algebra::PolyStyle;
use crate::check::Verdict;
use crate::names::show;
use crate::replay::{ItemKind, Replay};
use crate::report::verdict_word;
use crate::value::Value;

/// A claim that holds, as the kernel builds from it: its first link, and what all its links'
/// verdicts needed.
pub(crate) struct Claim {
    pub label: String,
    /// The first link's verdict.
    pub verdict: Verdict,
    /// The hypotheses the verdicts of all its links needed, in file order (all stated before it:
    /// a hypothesis is in force from where it is stated on).
    pub hypotheses: Vec<String>,
    /// The divisors of the claim that must not vanish (`|q|² ≠ 0`), over all its links.
    pub side_conditions: Vec<String>,
    pub lhs_text: String,
    pub rhs_text: String,
    pub lhs_node: Option<crate::typed::Id>,
    pub rhs_node: Option<crate::typed::Id>,
    /// The right side of the last link (`a = b = c`: `c`), the form a chain arrives at.
    pub last_rhs_node: Option<crate::typed::Id>,
    pub lhs: Rc<Value>,
    pub rhs: Rc<Value>,
}

/// The label a claim literal names: `"(A.38)"` → `A.38`.
pub(crate) fn label_of(lit: &syn::LitStr) -> String {
    lit.value().trim().trim_start_matches('(').trim_end_matches(')').to_string()
}

/// The labels of the file's claims (statements with at least one equation), in file order.
fn claim_labels(r: &Replay) -> Vec<String> {
    let mut labels: Vec<String> = Vec::new();
    for it in &r.items {
        let is_claim = matches!(it.kind, ItemKind::Claim | ItemKind::Definition(_)) && !it.links.is_empty();
        if let Some(l) = it.label.as_ref().filter(|_| is_claim) {
            if !labels.contains(l) {
                labels.push(l.clone());
            }
        }
    }
    labels
}

/// `(A.1), (A.2), …, (A.38)`, at most `max` of them with a count of the rest.
fn label_list(labels: &[String], max: usize) -> String {
    let mut shown: Vec<String> = labels.iter().take(max).map(|l| format!("({l})")).collect();
    if labels.len() > max {
        shown.push(format!("and {} more", labels.len() - max));
    }
    shown.join(", ")
}

/// Finds the claim a literal such as `"(A.38)"` names, and checks that every link of it holds;
/// otherwise an error on the literal that names the verdict and the failing entry.
pub(crate) fn find(r: &Replay, lit: &syn::LitStr, name: &str, errs: &Errs) -> Result<Claim, KernelError> {
    let label = label_of(lit);
    let Some(it) = r.items.iter().find(|i| i.label.as_deref() == Some(label.as_str())) else {
        let labels = claim_labels(r);
        let suggestion = did_you_mean(&label, labels.iter().map(String::as_str), ("(", ")"));
        let listed = if labels.is_empty() {
            "; it has no labelled claims".to_string()
        } else {
            format!("; its claims are {}", label_list(&labels, 40))
        };
        return Err(
            errs.at(lit.span(), format!("`{name}` has no claim labelled ({label}){listed}{suggestion}"))
        );
    };
    let Some(link) = it.links.first() else {
        return Err(errs.at(lit.span(), format!("({label}) in `{name}` states no equation to build from")));
    };
    if let Some(bad) = it.links.iter().find(|l| !l.verdict.holds()) {
        let detail = match &bad.verdict {
            Verdict::Fails(f) => format!(
                "{}: lhs − rhs = {}; counterexample {}",
                f.entry,
                show(&f.residual, PolyStyle::Unicode, &r.vars),
                crate::names::show_point(&f.point, &r.vars)
            ),
            Verdict::Undecided(why) => why.clone(),
            _ => String::new(),
        };
        let (line, _) = bad.lhs_span.line_col(&r.source);
        return Err(errs.at(
            lit.span(),
            format!(
                "({label}) does not hold ({name}:{line}), so no kernel is generated: {} — {detail}",
                verdict_word(&bad.verdict)
            ),
        ));
    }
    // What every link's verdict needed, in file order.
    let needed: Vec<&String> = it.links.iter().flat_map(|l| l.verdict.hypotheses()).collect();
    let hypotheses: Vec<String> =
        r.hypotheses().iter().map(|h| &h.label).filter(|l| needed.contains(l)).fold(
            Vec::new(),
            |mut v, l| {
                if !v.contains(l) {
                    v.push(l.clone());
                }
                v
            },
        );
    // A hypothesis is in force from where it is stated on: a verdict cannot rest on a later one.
    if let Some(late) =
        r.hypotheses().iter().find(|h| hypotheses.contains(&h.label) && h.span.start >= it.span.start)
    {
        return Err(errs.at(
            lit.span(),
            format!("internal error: ({label}) rests on ({}), which is stated after it", late.label),
        ));
    }
    let mut side_conditions: Vec<String> = Vec::new();
    for c in it.links.iter().flat_map(|l| &l.side_conditions) {
        if !side_conditions.contains(c) {
            side_conditions.push(c.clone());
        }
    }
    let Some((lhs, rhs)) = link.values.clone() else {
        return Err(errs.at(lit.span(), format!("({label}) has no value to build from")));
    };
    Ok(Claim {
        label,
        verdict: link.verdict.clone(),
        hypotheses,
        side_conditions,
        lhs_text: r.text(link.lhs_span).to_string(),
        rhs_text: r.text(link.rhs_span).to_string(),
        lhs_node: link.nodes.map(|(l, _)| l),
        rhs_node: link.nodes.map(|(_, r)| r),
        last_rhs_node: it.links.last().and_then(|l| l.nodes).map(|(_, r)| r),
        lhs,
        rhs,
    })
}
