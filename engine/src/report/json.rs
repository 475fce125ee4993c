//! The machine-readable report (`versor verify --format json`).
//!
//! The schema is stable: `version` changes when a field changes meaning. Keys are sorted, values
//! are strings for anything exact (rationals, polynomials) so no precision is lost.

use serde_json::{Value as Json, json};

use super::{item_hypotheses, item_verdict};
use crate::algebra::PolyStyle;
use crate::check::Verdict;
use crate::diag::Diagnostic;
use crate::names::show;
use crate::replay::{Evidence, ItemKind, Replay};

pub const SCHEMA_VERSION: u32 = 1;

pub fn render(r: &Replay) -> String {
    serde_json::to_string_pretty(&report(r)).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

/// The JSON answer for a file that could not be read at all (exit status 2): the same `version`
/// and `verified` keys as a report, and the error.
pub fn error_document(message: &str) -> String {
    json!({ "version": 1, "verified": false, "error": message }).to_string()
}

pub fn report(r: &Replay) -> Json {
    let items: Vec<Json> = r
        .items
        .iter()
        .filter(|i| !matches!(i.kind, ItemKind::Prose(_)))
        .map(|item| {
            let (line, _) = item.span.line_col(&r.source);
            let kind = match &item.kind {
                ItemKind::Prose(_) => "prose",
                ItemKind::Symbols(_) => "symbols",
                ItemKind::Definition(_) => "definition",
                ItemKind::Hypothesis => "hypothesis",
                ItemKind::Claim => "claim",
                ItemKind::Convention(_) => "convention",
            };
            let names = match &item.kind {
                ItemKind::Symbols(n) | ItemKind::Definition(n) => json!(n),
                ItemKind::Convention(c) => json!(c.product),
                _ => Json::Null,
            };

            let links: Vec<Json> = item
                .links
                .iter()
                .map(|l| {
                    json!({
                        "lhs": r.text(l.lhs_span),
                        "rhs": r.text(l.rhs_span),
                        "line": l.lhs_span.line_col(&r.source).0,
                        "verdict": verdict(r, &l.verdict),
                        "side_conditions": l.side_conditions,
                        "over_reals": l.over_reals,
                        "certificates": l.certificates,
                        "chains": l.chains.iter().map(|c| json!({
                            "text": c.text, "groupings": c.groupings, "agree": c.agree
                        })).collect::<Vec<_>>(),
                        "readings": l.readings.iter().map(|(t, v)| json!({
                            "reading": t, "verdict": verdict(r, v)
                        })).collect::<Vec<_>>(),
                    })
                })
                .collect();
            let mut out = json!({
                "label": item.label,
                "kind": kind,
                "names": names,
                "line": line,
                "status": item_verdict(item).map(status),
                "hypotheses": item_hypotheses(item),
                "has_errors": item.has_errors,
                "links": links,
                "erratum": item.erratum.as_ref().map(|e| json!({
                    "printed": e.printed,
                    "reading": e.reading,
                    "reason": e.reason,
                    "confirmed": e.confirmed(),
                    "evidence": e.evidence.iter().map(|ev| evidence(r, ev)).collect::<Vec<_>>(),
                })),
            });
            // A convention item also says the order of a quaternion's 4-vector (`col`, `quat`):
            // the stated one, else the default `scalar-first`. Only there, so that every other
            // item keeps its keys.
            if let (ItemKind::Convention(c), Some(obj)) = (&item.kind, out.as_object_mut()) {
                obj.insert("order".to_string(), json!(c.order()));
            }
            out
        })
        .collect();
    json!({
        "version": SCHEMA_VERSION,
        "file": r.file_name,
        "verified": r.verified(),
        "summary": r.summary(),
        "items": items,
        "diagnostics": r.diagnostics.iter().map(|d| diagnostic(r, d)).collect::<Vec<_>>(),
    })
}

fn status(v: &Verdict) -> &'static str {
    match v {
        Verdict::Holds => "holds",
        Verdict::HoldsUnder(_) => "holds_under",
        Verdict::Fails(_) => "fails",
        Verdict::Undecided(_) => "undecided",
    }
}

fn verdict(r: &Replay, v: &Verdict) -> Json {
    match v {
        Verdict::Holds => json!({ "status": "holds" }),
        Verdict::HoldsUnder(h) => json!({ "status": "holds_under", "hypotheses": h }),
        Verdict::Undecided(why) => json!({ "status": "undecided", "reason": why }),
        Verdict::Fails(f) => {
            let point: serde_json::Map<String, Json> =
                f.point.iter().map(|(v, x)| (r.var_name(*v).to_string(), json!(x.to_string()))).collect();
            json!({
                "status": "fails",
                "entry": f.entry,
                "entry_index": f.entry_index,
                "residual": show(&f.residual, PolyStyle::Ascii, &r.vars),
                "hypotheses": f.hypotheses,
                "counterexample": point,
                "lhs_value": f.lhs_value.to_string(),
                "rhs_value": f.rhs_value.to_string(),
            })
        }
    }
}

fn evidence(r: &Replay, ev: &Evidence) -> Json {
    match ev {
        Evidence::Diagnostic(d) => json!({ "kind": "diagnostic", "diagnostic": diagnostic(r, d) }),
        Evidence::Ambiguous(c) => json!({
            "kind": "ambiguous", "text": c.text, "groupings": c.groupings, "agree": c.agree
        }),
        Evidence::Fails { link, verdict: v } => {
            json!({ "kind": "fails", "link": link, "verdict": verdict(r, v) })
        }
    }
}

pub fn diagnostic(r: &Replay, d: &Diagnostic) -> Json {
    let (line, column) = d.span.line_col(&r.source);
    json!({
        "severity": d.severity,
        "code": d.code,
        "message": d.message,
        "label": d.label,
        "notes": d.notes,
        "file": r.file_name,
        "line": line,
        "column": column,
        "text": r.text(d.span),
    })
}
