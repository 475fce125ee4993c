//! The derivation as one standalone HTML page (`versor doc --format html`): MathML for the
//! equations, which browsers typeset natively, embedded CSS, no script, no network, no fonts to
//! fetch. The same body, without `<html>`, is the fragment the rustdoc page includes
//! ([`fragment`]).
//!
//! It shows what the Markdown document shows ([`super::markdown`]), from the same [`Replay`] and
//! the same [`Options`]: every equation with a verdict badge, the hypotheses and side conditions
//! it relies on, errata with the printed and the corrected form side by side, counterexamples,
//! diagnostics and the generated kernels with their op counts.

use std::fmt::Write;

use super::markdown::Options;
use super::mathml::{self, escape, inline};
use super::text::{evidence_line, qualifiers, squash, summary_line};
use super::{item_hypotheses, item_verdict, paren_labels, verdict_word};
use crate::check::Verdict;
use crate::replay::{Item, ItemKind, Link, Replay};
use crate::syntax::ast::{Expr, Stmt, StmtKind};

/// The style sheet, scoped to `.versor-doc` so that the rustdoc fragment styles only itself.
pub const CSS: &str = r#"
.versor-doc { --ok: #1a7f37; --under: #0b5cad; --bad: #c62828; --undecided: #a15c00; --muted: #5f6670;
  --rule: rgba(127,127,127,.3); --panel: rgba(127,127,127,.08); line-height: 1.5; }
.versor-doc math { font-family: "STIX Two Math", "Cambria Math", "Latin Modern Math", "STIX Math", "TeX Gyre Termes Math", "DejaVu Math TeX Gyre", math; font-size: 1.12em; }
.versor-doc math[display="block"] { overflow-x: auto; overflow-y: hidden; padding: .3em 0; }
.versor-doc .generated, .versor-doc .source { color: var(--muted); font-size: .9em; }
.versor-doc .summary { border: 1px solid var(--rule); border-radius: 8px; padding: .8em 1.1em; background: var(--panel); }
.versor-doc .counts { display: flex; flex-wrap: wrap; gap: .4em; margin: .5em 0; padding: 0; list-style: none; }
.versor-doc .counts li { border: 1px solid var(--rule); border-radius: 999px; padding: .05em .7em; font-size: .92em; }
.versor-doc .step { border-left: 4px solid var(--rule); padding: .25em 0 .25em 1em; margin: 1.2em 0; }
.versor-doc .step.v-holds { border-left-color: var(--ok); }
.versor-doc .step.v-under { border-left-color: var(--under); }
.versor-doc .step.v-fails, .versor-doc .step.v-error { border-left-color: var(--bad); }
.versor-doc .step.v-undecided { border-left-color: var(--undecided); }
.versor-doc .head { display: flex; flex-wrap: wrap; align-items: baseline; gap: .6em; }
.versor-doc .label { font-weight: 700; font-variant-numeric: tabular-nums; min-width: 4.5em; }
.versor-doc .badge { display: inline-block; border-radius: 4px; padding: .05em .55em; font-size: .85em; font-weight: 600; color: #fff; white-space: nowrap; }
.versor-doc .b-holds { background: var(--ok); }
.versor-doc .b-under { background: var(--under); }
.versor-doc .b-fails, .versor-doc .b-error { background: var(--bad); }
.versor-doc .b-undecided { background: var(--undecided); }
.versor-doc .b-hypothesis, .versor-doc .b-defines, .versor-doc .b-unchecked { background: var(--muted); }
.versor-doc .b-erratum { background: transparent; color: var(--bad); border: 1px solid var(--bad); }
.versor-doc .b-verified { background: var(--ok); font-size: 1em; }
.versor-doc .b-not-verified { background: var(--bad); font-size: 1em; }
.versor-doc .notes { margin: .2em 0; padding-left: 1.2em; color: var(--muted); font-size: .93em; }
.versor-doc .links { margin: .2em 0; padding-left: 1.2em; }
.versor-doc .links li { margin: .15em 0; }
.versor-doc .failure { border: 1px solid var(--bad); border-radius: 6px; padding: .4em .9em; margin: .5em 0; }
.versor-doc .erratum { display: grid; grid-template-columns: 1fr 1fr; gap: .8em; margin: .6em 0; }
.versor-doc .erratum > div { border: 1px solid var(--rule); border-radius: 6px; padding: .3em .8em; min-width: 0; }
.versor-doc .erratum .printed { border-color: var(--bad); }
.versor-doc .erratum .reading { border-color: var(--ok); }
.versor-doc .erratum h4 { margin: .2em 0; font-size: .8em; text-transform: uppercase; letter-spacing: .06em; color: var(--muted); }
.versor-doc .erratum .why { grid-column: 1 / -1; border: 0; padding: 0; }
.versor-doc .erratum ul.why { padding-left: 1.2em; margin: 0; }
.versor-doc table { border-collapse: collapse; margin: .6em 0; }
.versor-doc th, .versor-doc td { border: 1px solid var(--rule); padding: .3em .6em; text-align: left; vertical-align: top; }
.versor-doc details { margin: .4em 0; }
.versor-doc summary { cursor: pointer; color: var(--muted); }
.versor-doc code { font-size: .92em; }
.versor-doc .diagnostics li { margin: .2em 0; }
@media (max-width: 700px) { .versor-doc .erratum { grid-template-columns: 1fr; } }
"#;

/// The page's own colours: light, and dark where the reader's system asks for it.
const PAGE_CSS: &str = r#"
:root { color-scheme: light dark; }
body { margin: 0; background: #fdfdfc; color: #1f2328;
  font: 16px/1.5 system-ui, -apple-system, "Segoe UI", "Noto Sans", "DejaVu Sans", sans-serif; }
main.versor-doc { max-width: 62rem; margin: 0 auto; padding: 1.5rem 2rem 3rem; }
h1 { font-size: 1.7em; line-height: 1.25; margin-bottom: .2em; }
h2 { margin-top: 2em; border-bottom: 1px solid rgba(127,127,127,.3); padding-bottom: .2em; }
@media (prefers-color-scheme: dark) {
  body { background: #16181c; color: #e6e6e6; }
  .versor-doc { --ok: #2ea043; --under: #3b82d6; --bad: #e5534b; --undecided: #c98a1b; --muted: #9aa3ad; }
}
"#;

/// One standalone page.
pub fn render(r: &Replay, opts: &Options) -> String {
    let mut out = String::new();
    out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n");
    out.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n");
    let _ = writeln!(out, "<title>{}</title>", escape(&opts.title));
    let _ = writeln!(out, "<style>{CSS}{PAGE_CSS}</style>\n</head>\n<body>\n<main class=\"versor-doc\">");
    let _ = writeln!(out, "<h1>{}</h1>", escape(&opts.title));
    body(&mut out, r, opts);
    out.push_str("</main>\n</body>\n</html>\n");
    out
}

/// The same document as an HTML fragment for rustdoc: one summary line of Markdown, then one
/// `<div>` with its own `<style>` and no blank line, so Markdown passes all of it through as
/// one HTML block (a blank line would end the block and Markdown would mangle the rest).
pub fn fragment(r: &Replay, opts: &Options, summary: &str) -> String {
    let mut b = String::new();
    let _ = writeln!(b, "<div class=\"versor-doc\">\n<style>{CSS}</style>");
    body(&mut b, r, opts);
    b.push_str("</div>\n");
    let lines: Vec<&str> = b.lines().filter(|l| !l.trim().is_empty()).collect();
    format!("{}\n\n{}\n", squash(summary), lines.join("\n"))
}

fn body(out: &mut String, r: &Replay, opts: &Options) {
    let s = r.summary();
    let _ = writeln!(
        out,
        "<p class=\"generated\">Generated by <code>{}</code> from <code>{}</code>. Do not edit: a test fails when this file is stale.</p>",
        escape(&opts.command),
        escape(&opts.source_path)
    );
    out.push_str("<section class=\"summary\">\n");
    let (class, word) =
        if r.verified() { ("verified", "verified") } else { ("not-verified", "NOT verified") };
    let _ = writeln!(
        out,
        "<p><span class=\"badge b-{class}\">{word}</span> Replayed by versor's exact engine: {}.</p>",
        escape(&summary_line(r))
    );
    out.push_str("<ul class=\"counts\">");
    for (n, one, many) in [
        (s.claims, "claim", "claims"),
        (s.holds, "holds identically", "hold identically"),
        (s.holds_under, "holds under hypotheses", "hold under hypotheses"),
        (s.fails, "fails", "fail"),
        (s.undecided, "undecided", "undecided"),
        (s.errata, "erratum", "errata"),
        (s.errors, "error", "errors"),
        (s.warnings, "warning", "warnings"),
    ] {
        let _ = write!(out, "<li><b>{n}</b> {}</li>", if n == 1 { one } else { many });
    }
    out.push_str("</ul>\n");
    let _ = writeln!(
        out,
        "<p>Each claim <i>a</i> = <i>b</i> was expanded into polynomials with exact rational coefficients, entry by \
         entry; <em>holds</em> means <i>a</i> − <i>b</i> is the zero polynomial, <em>holds under (H)</em> that it \
         reduces to zero modulo the Gröbner basis of the hypotheses (H) and of no smaller set. A failing claim is \
         shown with the entry, the residual and an exact counterexample (rational, or in Q(√d) where no rational \
         point exists). Symbols are real numbers: each verdict \
         is a statement about the real points where its hypotheses hold and every divisor is nonzero, and every \
         verdict was re-checked by an independent checker that shares no code with the engine.</p>"
    );
    let hyps: Vec<String> = r.hypotheses().iter().map(|h| format!("({})", h.label)).collect();
    if !hyps.is_empty() {
        let _ = writeln!(out, "<p>Hypotheses stated in the file: {}.</p>", escape(&hyps.join(", ")));
    }
    out.push_str("</section>\n");

    if !r.diagnostics.is_empty() {
        out.push_str("<h2 id=\"diagnostics\">Diagnostics</h2>\n");
        if r.diagnostics.iter().any(|d| d.is_error()) {
            out.push_str("<p>The file has errors; the statements they are in have no verdict.</p>\n");
        }
        out.push_str("<ul class=\"diagnostics\">\n");
        for d in &r.diagnostics {
            let (line, col) = d.span.line_col(&r.source);
            let kind = if d.is_error() { "error" } else { "warning" };
            let _ = writeln!(
                out,
                "<li><span class=\"badge b-{}\">{kind}[{}]</span> <code>{}:{line}:{col}</code> {}</li>",
                if d.is_error() { "error" } else { "undecided" },
                escape(d.code),
                escape(&r.file_name),
                escape(&squash(&d.message))
            );
        }
        out.push_str("</ul>\n");
    }

    out.push_str("<h2 id=\"derivation\">The derivation</h2>\n");
    for (item, stmt) in r.items.iter().zip(&r.file.stmts) {
        render_item(out, r, item, stmt, opts);
    }

    let errata: Vec<&Item> = r.items.iter().filter(|i| i.erratum.is_some()).collect();
    if !errata.is_empty() {
        out.push_str("<h2 id=\"errata\">Errata</h2>\n");
        out.push_str(
            "<p>Found by checking the printed form as written; the corrected reading is what is verified above.</p>\n",
        );
        out.push_str(
            "<table class=\"errata\">\n<tr><th>label</th><th>reason</th><th>found by checking</th></tr>\n",
        );
        for item in errata {
            let e = item.erratum.as_ref().expect("filtered");
            let found: Vec<String> =
                e.evidence.iter().map(|ev| code_spans(&squash(&evidence_line(r, ev)))).collect();
            let label = item.label.as_deref().unwrap_or("");
            let _ = writeln!(
                out,
                "<tr><td><a href=\"#{}\">({})</a></td><td>{}</td><td>{}</td></tr>",
                anchor(label),
                escape(label),
                code_spans(&squash(&e.reason)),
                if found.is_empty() {
                    "nothing: <b>not confirmed</b>".to_string()
                } else {
                    found.join("<br/>")
                }
            );
        }
        out.push_str("</table>\n");
    }

    if !opts.kernels.is_empty() {
        out.push_str("<h2 id=\"kernels\">Generated kernels</h2>\n");
        out.push_str(
            "<p>The <code>#[kernel]</code> macro replays the derivation while the crate compiles and emits these functions only if their claim holds.</p>\n",
        );
        if !opts.conventions.is_empty() {
            out.push_str("<ul>\n");
            for c in &opts.conventions {
                let _ = writeln!(out, "<li>{}</li>", code_spans(c));
            }
            out.push_str("</ul>\n");
        }
        out.push_str(
            "<table class=\"kernels\">\n<tr><th>kernel</th><th>built from</th><th>form</th><th>relies on</th><th>cost</th></tr>\n",
        );
        for k in &opts.kernels {
            let file = k.derivation.rsplit('/').next().unwrap_or(&k.derivation);
            let _ = writeln!(
                out,
                "<tr><td><code>{}</code></td><td><code>{}</code> ({})</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                escape(&k.name),
                escape(file),
                escape(&k.claim),
                escape(&k.form),
                if k.hypotheses.is_empty() {
                    "nothing".to_string()
                } else {
                    escape(&paren_labels(&k.hypotheses))
                },
                escape(&k.ops)
            );
        }
        out.push_str("</table>\n");
    }
}

/// Text with `code` spans (conventions, reasons and messages are written so), escaped.
fn code_spans(s: &str) -> String {
    let mut out = String::new();
    for (k, part) in s.split('`').enumerate() {
        if k % 2 == 1 {
            let _ = write!(out, "<code>{}</code>", escape(part));
        } else {
            out.push_str(&escape(part));
        }
    }
    out
}

/// An `id` for a label: `A.38` → `eq-A.38` (ids may contain dots; anything else odd becomes `-`).
fn anchor(label: &str) -> String {
    let safe: String =
        label.chars().map(|c| if c.is_alphanumeric() || c == '.' || c == '-' { c } else { '-' }).collect();
    format!("eq-{safe}")
}

/// The badge of an item: its CSS class and its words.
fn badge(item: &Item) -> (&'static str, String) {
    match &item.kind {
        ItemKind::Hypothesis => ("hypothesis", "hypothesis".to_string()),
        ItemKind::Definition(_) if item.links.is_empty() => {
            if item.has_errors {
                ("error", "error".to_string())
            } else {
                ("defines", "definition".to_string())
            }
        }
        _ if item.has_errors && item.links.is_empty() => ("error", "error".to_string()),
        _ => match item_verdict(item) {
            Some(Verdict::HoldsUnder(_)) => {
                ("under", format!("holds under {}{}", paren_labels(&item_hypotheses(item)), qualifiers(item)))
            }
            Some(Verdict::Holds) => {
                let q = qualifiers(item);
                (if q.is_empty() { "holds" } else { "under" }, format!("holds{q}"))
            }
            Some(v @ Verdict::Fails(_)) => ("fails", verdict_word(v)),
            Some(v) => ("undecided", verdict_word(v)),
            None => ("unchecked", "not checked".to_string()),
        },
    }
}

fn link_badge(v: &Verdict) -> String {
    let class = match v {
        Verdict::Holds => "holds",
        Verdict::HoldsUnder(_) => "under",
        Verdict::Fails(_) => "fails",
        Verdict::Undecided(_) => "undecided",
    };
    format!("<span class=\"badge b-{class}\">{}</span>", escape(&verdict_word(v)))
}

/// The expressions of a statement's chain, when it has one: link `w` is `chain[w] = chain[w+1]`.
fn chain(stmt: &Stmt) -> Option<&[Expr]> {
    match &stmt.kind {
        StmtKind::Let { chain, .. } | StmtKind::Claim(chain) => Some(chain),
        StmtKind::Erratum(e) => chain(&e.reading),
        _ => None,
    }
}

/// One link as inline mathematics, or its source text when the tree does not have it.
fn link_math(r: &Replay, stmt: &Stmt, l: &Link) -> String {
    match chain(stmt).and_then(|c| c.get(l.window).zip(c.get(l.window + 1))) {
        Some((a, b)) => inline(&mathml::row(&[mathml::expr(a), "<mo>=</mo>".to_string(), mathml::expr(b)])),
        None => format!(
            "<code>{} = {}</code>",
            escape(&squash(r.text(l.lhs_span))),
            escape(&squash(r.text(l.rhs_span)))
        ),
    }
}

fn render_item(out: &mut String, r: &Replay, item: &Item, stmt: &Stmt, opts: &Options) {
    match &item.kind {
        ItemKind::Prose(t) => {
            let _ = writeln!(out, "<p class=\"prose\">{}</p>", escape(&squash(t)));
            return;
        }
        ItemKind::Symbols(names) => {
            let list: Vec<String> = names.iter().map(|n| inline(&mathml::name_mathml(n))).collect();
            let _ = writeln!(out, "<p class=\"symbols\">Symbols (real scalars): {}.</p>", list.join(", "));
            return;
        }
        ItemKind::Convention(c) => {
            let _ = writeln!(out, "<p class=\"symbols\">Convention: {}.</p>", escape(&c.describe()));
            return;
        }
        _ => {}
    }
    let (class, words) = badge(item);
    let id = item.label.as_deref().map(|l| format!(" id=\"{}\"", escape(&anchor(l)))).unwrap_or_default();
    let _ = writeln!(out, "<section class=\"step v-{class}\"{id}>");
    out.push_str("<div class=\"head\">");
    if let Some(l) = &item.label {
        let _ = write!(out, "<span class=\"label\">({})</span>", escape(l));
    }
    let _ = write!(out, "<span class=\"badge b-{class}\">{}</span>", escape(&words));
    if item.erratum.is_some() {
        out.push_str("<span class=\"badge b-erratum\">erratum</span>");
    }
    out.push_str("</div>\n");

    let erratum = match &stmt.kind {
        StmtKind::Erratum(e) => Some(e),
        _ => None,
    };
    match erratum {
        // The corrected reading beside the printed form, as printed (typeset when it parses
        // cleanly, its source text otherwise: a repaired parse would hide the defect).
        Some(e) => {
            out.push_str("<div class=\"erratum\">\n<div class=\"printed\"><h4>printed</h4>");
            match (&e.printed, e.printed_diagnostics.is_empty()) {
                (Some(p), true) => out.push_str(&mathml::stmt_math(p).unwrap_or_default()),
                _ => out.push_str("<p><i>does not parse as printed</i></p>"),
            }
            let _ = writeln!(
                out,
                "<p class=\"source\"><code>{}</code></p></div>",
                escape(&squash(&e.printed_text))
            );
            out.push_str("<div class=\"reading\"><h4>corrected, and checked</h4>");
            out.push_str(&mathml::stmt_math(&e.reading).unwrap_or_default());
            out.push_str("</div>\n");
            if let Some(rep) = &item.erratum {
                let _ =
                    write!(out, "<div class=\"why\"><b>Erratum.</b> {}", code_spans(&squash(&rep.reason)));
                if rep.evidence.is_empty() {
                    out.push_str(" Found nothing against the printed form: <b>not confirmed</b>.");
                }
                out.push_str("</div>\n");
                if !rep.evidence.is_empty() {
                    out.push_str("<ul class=\"notes why\">");
                    for ev in &rep.evidence {
                        let _ = write!(out, "<li>found: {}</li>", code_spans(&squash(&evidence_line(r, ev))));
                    }
                    out.push_str("</ul>\n");
                }
            }
            out.push_str("</div>\n");
        }
        None => {
            if let Some(m) = mathml::stmt_math(stmt) {
                out.push_str(&m);
                out.push('\n');
            }
        }
    }

    let mut notes: Vec<String> = Vec::new();
    match &item.kind {
        ItemKind::Hypothesis => notes.push("Assumed from here on.".to_string()),
        ItemKind::Definition(names) if !item.has_errors => {
            let list: Vec<String> = names.iter().map(|n| inline(&mathml::name_mathml(n))).collect();
            notes.push(format!("Defines {}.", list.join(", ")));
        }
        _ => {}
    }
    let hyps = item_hypotheses(item);
    if !hyps.is_empty() {
        notes.push(format!("Relies on the hypotheses {}.", escape(&paren_labels(&hyps))));
    }
    if item.links.iter().any(|l| l.over_reals && l.verdict.holds()) {
        notes.push("Over ℝ: needs that a vanishing sum of real squares has vanishing terms.".to_string());
    }
    for l in &item.links {
        if !l.side_conditions.is_empty() {
            notes.push(format!("Valid where {}.", escape(&l.side_conditions.join(", "))));
        }
        for c in &l.chains {
            notes.push(format!(
                "The unbracketed chain <code>{}</code> is checked under every grouping; its readings {}.",
                escape(&c.text),
                if c.agree { "agree" } else { "differ" }
            ));
        }
    }
    notes.dedup();
    if item.has_errors && matches!(item.kind, ItemKind::Claim | ItemKind::Definition(_)) {
        notes.push("Not fully checked: see the diagnostics of the file.".to_string());
    }
    if !notes.is_empty() {
        let _ = writeln!(
            out,
            "<ul class=\"notes\">{}</ul>",
            notes.iter().map(|n| format!("<li>{n}</li>")).collect::<String>()
        );
    }

    if item.links.len() > 1 || item.links.iter().any(|l| l.readings.len() > 1) {
        out.push_str("<ul class=\"links\">");
        for l in &item.links {
            let _ = write!(out, "<li>{} {}", link_badge(&l.verdict), link_math(r, stmt, l));
            if l.readings.len() > 1 {
                out.push_str("<ul>");
                for (reading, v) in &l.readings {
                    let _ = write!(
                        out,
                        "<li>{} reading <code>{}</code></li>",
                        link_badge(v),
                        escape(&squash(reading))
                    );
                }
                out.push_str("</ul>");
            }
            out.push_str("</li>");
        }
        out.push_str("</ul>\n");
    }
    for l in &item.links {
        failure(out, r, stmt, l, item.links.len() > 1);
    }
    if item.label.as_ref().is_some_and(|l| opts.expand.contains(l)) {
        expanded(out, r, item);
    }
    out.push_str("</section>\n");
}

/// A failing or undecided link: the entry, the residual, the point and the two values.
fn failure(out: &mut String, r: &Replay, stmt: &Stmt, l: &Link, several: bool) {
    match &l.verdict {
        Verdict::Fails(f) => {
            out.push_str("<div class=\"failure\">");
            if several {
                let _ = write!(out, "<p>In {}:</p>", link_math(r, stmt, l));
            }
            let _ = write!(
                out,
                "<p>{} differs: {}</p>",
                escape(&f.entry),
                inline(&mathml::row(&[
                    "<mi>lhs</mi>".to_string(),
                    "<mo>−</mo>".to_string(),
                    "<mi>rhs</mi>".to_string(),
                    "<mo>=</mo>".to_string(),
                    mathml::poly(&f.residual, &r.vars),
                ]))
            );
            let point: Vec<String> = f
                .point
                .iter()
                .map(|(v, x)| {
                    inline(&mathml::row(&[
                        mathml::name_mathml(r.var_name(*v)),
                        "<mo>=</mo>".to_string(),
                        mathml::number(x),
                    ]))
                })
                .collect();
            let under = if f.hypotheses.is_empty() {
                String::new()
            } else {
                format!(" (which satisfies {})", escape(&paren_labels(&f.hypotheses)))
            };
            let _ = write!(out, "<p>Counterexample{under}: {}</p>", point.join(", "));
            let _ = writeln!(
                out,
                "<p>There lhs = {} and rhs = {}.</p></div>",
                inline(&mathml::number(&f.lhs_value)),
                inline(&mathml::number(&f.rhs_value))
            );
        }
        Verdict::Undecided(why) => {
            let _ = writeln!(out, "<div class=\"failure\"><p>Undecided: {}</p></div>", escape(&squash(why)));
        }
        _ => {}
    }
}

/// The polynomial entries the engine compared, for the key steps.
fn expanded(out: &mut String, r: &Replay, item: &Item) {
    let Some(link) = item.links.last() else { return };
    let Some((lhs, rhs)) = &link.values else { return };
    out.push_str("<details><summary>Expanded entries compared (last link)</summary>\n");
    out.push_str(
        "<table class=\"expanded\">\n<tr><th>entry</th><th>left side</th><th>right side</th></tr>\n",
    );
    let side = |v: &crate::value::Value, i: usize| {
        let num = mathml::poly(&v.num[i], &r.vars);
        let m = if v.has_unit_den() {
            num
        } else {
            format!("<mfrac>{num}{}</mfrac>", mathml::poly(&v.den, &r.vars))
        };
        inline(&m)
    };
    for i in 0..lhs.num.len().min(rhs.num.len()) {
        let _ = writeln!(
            out,
            "<tr><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&lhs.shape.entry_name(i)),
            side(lhs, i),
            side(rhs, i)
        );
    }
    out.push_str("</table>\n</details>\n");
}
