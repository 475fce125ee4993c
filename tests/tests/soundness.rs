//! Soundness: single-token mutations of every claim of the shipped derivations are rejected.
//!
//! For each labelled statement with claims, the mutation generator flips a sign, swaps a
//! subscript, drops or doubles a factor 2, exchanges the operands of ∘, ⊗ or ×, puts ∘ for ⊗,
//! changes a vulgar fraction (½ → ⅓), swaps cos and sin (and tan for sin), and replays the file.
//! Each mutant must be *caught* (its claim fails, with a counterexample), *equivalent* (the engine
//! proves the mutated claim true: listed, and cross-checked in floating point when it holds
//! identically), or *unviable* (it no longer parses or type-checks, which also stops it). Where the
//! hypotheses have no rational point (gimbal lock), a caught mutant fails at a point of Q(√d).
//! An undecided mutant is an escape, even one the radical test shows false over ℂ.
//!
//! Every mutant of every claim runs, in CI too (about 2,200 replays, each re-checked
//! independently: a few minutes in a debug build).

use versor_engine::check::Verdict;
use versor_engine::replay::Replay;
use versor_engine::{ANNEX_A, Limits, replay};

/// Mutants of `text` (one statement), each with a description.
fn mutants(text: &str) -> Vec<(String, String)> {
    let chars: Vec<(usize, char)> = text.char_indices().collect();
    let mut out = Vec::new();
    let mut push = |desc: String, s: String| {
        if s != text && !out.iter().any(|(_, t)| *t == s) {
            out.push((desc, s));
        }
    };
    for (k, &(i, c)) in chars.iter().enumerate() {
        let prev = if k > 0 { Some(chars[k - 1].1) } else { None };
        let next = chars.get(k + 1).map(|x| x.1);
        let at = |repl: &str| format!("{}{}{}", &text[..i], repl, &text[i + c.len_utf8()..]);
        match c {
            '+' => push(format!("+→− at {i}"), at("−")),
            '−' if next == Some(' ') => push(format!("−→+ at {i}"), at("+")),
            '−' => push(format!("drop unary − at {i}"), at("")),
            '0'..='3' if matches!(prev, Some('q') | Some('\'') | Some('p')) => {
                for d in ['0', '1', '2', '3'].into_iter().filter(|&d| d != c) {
                    push(format!("index {c}→{d} at {i}"), at(&d.to_string()));
                }
            }
            // An entry index off by one, `R[1,2]` → `R[2,2]`, and a subscripted entry's digits
            // exchanged, `R32` → `R23`.
            '1'..='9' if matches!(prev, Some('[') | Some(',')) && text[i..].contains(']') => {
                let d = c.to_digit(10).unwrap_or(1);
                for e in [d + 1, d - 1].into_iter().filter(|&e| (1..=9).contains(&e)) {
                    push(format!("entry index {c}→{e} at {i}"), at(&e.to_string()));
                }
            }
            '1'..='9'
                if prev.is_some_and(|p| p.is_uppercase())
                    && next.is_some_and(|n| n.is_ascii_digit() && n != c)
                    && !chars.get(k + 2).is_some_and(|x| x.1.is_alphanumeric()) =>
            {
                let n = next.unwrap_or(c);
                let j = i + 1;
                push(
                    format!("subscript {c}{n}→{n}{c} at {i}"),
                    format!("{}{n}{c}{}", &text[..i], &text[j + 1..]),
                );
            }
            // The arguments of an application exchanged: `f(a, b)` → `f(b, a)`.
            '(' if prev.is_some_and(char::is_alphanumeric) => {
                let rest = &text[i + 1..];
                if let Some(close) = rest.find(')') {
                    let inner = &rest[..close];
                    let parts: Vec<&str> = inner.split(',').map(str::trim).collect();
                    let simple =
                        |s: &str| !s.is_empty() && s.chars().all(|ch| ch.is_alphanumeric() || ch == '\'');
                    if let [a, b] = parts[..]
                        && simple(a)
                        && simple(b)
                        && a != b
                        && !inner.contains('(')
                    {
                        let swapped = format!("{}({b}, {a}){}", &text[..i], &rest[close + 1..]);
                        push(format!("swap arguments at {i}"), swapped);
                    }
                }
            }
            '2' if !prev.is_some_and(|p| p.is_alphanumeric() || p == '^') => {
                push(format!("drop 2 at {i}"), at("1"));
                push(format!("2→4 at {i}"), at("4"));
            }
            // cos ↔ sin (and tan → sin): the commonest slip in a formula over angles.
            'c' | 's' | 't' if !prev.is_some_and(char::is_alphanumeric) => {
                for (from, to) in [("cos", "sin"), ("sin", "cos"), ("tan", "sin")] {
                    let Some(after) = text[i..].strip_prefix(from) else { continue };
                    // A name goes on with letters, digits, primes; `cos²θ` is the function.
                    let name_goes_on = after
                        .chars()
                        .next()
                        .is_some_and(|c| c.is_alphabetic() || c.is_ascii_digit() || c == '_' || c == '\'');
                    if !name_goes_on {
                        push(format!("{from}→{to} at {i}"), format!("{}{to}{after}", &text[..i]));
                    }
                }
            }
            // A fraction for another: ½ → ⅓, every other vulgar fraction → ½.
            '½' => push(format!("½→⅓ at {i}"), at("⅓")),
            '⅓' | '⅔' | '¼' | '¾' | '⅛' => push(format!("{c}→½ at {i}"), at("½")),
            // A dropped transpose: `−𝐯ᵀ` in a block matrix, `Lᵀ L`.
            'ᵀ' => push(format!("drop ᵀ at {i}"), at("")),
            '∘' | '×' | '⊗' => {
                // The file's product for Hamilton's: right only where they agree.
                if c == '⊗' {
                    push(format!("⊗→∘ at {i}"), at("∘"));
                }
                // Exchange the two operands when both are single names: `a ∘ b` → `b ∘ a`.
                let before = &text[..i];
                let after = &text[i + c.len_utf8()..];
                let l =
                    before.trim_end().rsplit(|ch: char| ch.is_whitespace() || ch == '(').next().unwrap_or("");
                let r = after
                    .trim_start()
                    .split(|ch: char| ch.is_whitespace() || ch == ')' || ch == ',')
                    .next()
                    .unwrap_or("");
                let simple = |s: &str| {
                    !s.is_empty() && s.chars().all(|ch| ch.is_alphanumeric() || ch == '\'' || ch == '\u{304}')
                };
                if simple(l) && simple(r) && l != r {
                    let lstart = before.trim_end().len() - l.len();
                    let rend = i + c.len_utf8() + (after.len() - after.trim_start().len()) + r.len();
                    let swapped = format!("{}{} {} {}{}", &text[..lstart], r, c, l, &text[rend..]);
                    push(format!("swap operands of {c} at {i}"), swapped);
                }
            }
            _ => {}
        }
    }
    out
}

/// The source span of each labelled statement with claims (the reading, for errata).
fn claim_statements(r: &Replay) -> Vec<(String, std::ops::Range<usize>)> {
    r.items
        .iter()
        .filter(|i| !i.links.is_empty())
        .filter_map(|i| {
            let label = i.label.clone()?;
            let first = i.links.first()?.lhs_span.start as usize;
            let last = i.links.last()?.rhs_span.end as usize;
            Some((label, first..last))
        })
        .collect()
}

#[derive(Default, Debug)]
struct Tally {
    total: usize,
    caught: usize,
    equivalent: Vec<String>,
    /// Caught at a point with irrational coordinates (in Q(√d)), where the hypotheses have no
    /// rational point that refutes the mutant (gimbal lock: cos²(θ/2) = 1/2).
    irrational: usize,
    /// Proved false over ℂ by the radical test, with no real point found: must stay empty.
    refuted: Vec<String>,
    unviable: usize,
}

/// The values of both sides at a random point agree (for mutants proved equivalent without
/// hypotheses): a floating-point cross-check of the exact expansion.
fn numerically_equal(r: &Replay, label: &str) -> bool {
    let item = r.item(label).unwrap();
    let mut seed = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % 2000) as f64 / 1000.0 - 1.0
    };
    let point: Vec<f64> = (0..r.vars.len()).map(|_| next()).collect();
    item.links.iter().filter(|l| l.verdict == Verdict::Holds).all(|l| {
        let Some((a, b)) = &l.values else { return true };
        (0..a.num.len()).all(|k| {
            let x = a.num[k].eval_f64(&point) / a.den.eval_f64(&point);
            let y = b.num[k].eval_f64(&point) / b.den.eval_f64(&point);
            (x - y).abs() <= 1e-9 * (1.0 + x.abs())
        })
    })
}

fn run(name: &str, source: &str) -> Tally {
    let limits = Limits::default();
    let original = replay(name, source, &limits);
    assert!(original.verified(), "{name} must verify before it is mutated");
    let mut t = Tally::default();
    for (label, span) in claim_statements(&original) {
        for (desc, text) in mutants(&source[span.clone()]) {
            let mutated = format!("{}{}{}", &source[..span.start], text, &source[span.end..]);
            let r = replay(name, &mutated, &limits);
            t.total += 1;
            let Some(item) = r.item(&label) else {
                t.unviable += 1;
                continue;
            };
            if item.has_errors || item.links.is_empty() {
                t.unviable += 1;
                continue;
            }
            let worst = item.links.iter().map(|l| &l.verdict).max_by_key(|v| v.severity()).unwrap();
            match worst {
                Verdict::Fails(f) => {
                    assert_ne!(f.lhs_value, f.rhs_value, "({label}) {desc}: not a counterexample");
                    t.caught += 1;
                    if f.full_point.iter().any(|x| x.as_rational().is_none()) {
                        t.irrational += 1;
                    }
                }
                v @ (Verdict::Holds | Verdict::HoldsUnder(_)) => {
                    assert!(numerically_equal(&r, &label), "({label}) {desc}: proved, but numerically false");
                    t.equivalent
                        .push(format!("({label}) {desc}: {}", versor_engine::report::verdict_word(v)));
                }
                // The radical test proves the mutant false over ℂ, but no real point was found.
                Verdict::Undecided(why) if why.contains("not in the radical") => {
                    t.refuted.push(format!("({label}) {desc}"));
                }
                Verdict::Undecided(why) => panic!("({label}) {desc}: escaped as undecided: {why}"),
            }
        }
    }
    t
}

impl Tally {
    fn counts(&self) -> String {
        format!(
            "{} generated, {} caught ({} at an irrational point), {} refuted without a real point, {} equivalent, {} unviable",
            self.total,
            self.caught,
            self.irrational,
            self.refuted.len(),
            self.equivalent.len(),
            self.unviable
        )
    }

    /// Prints the counts and lists the equivalent and refuted mutants (`-- --nocapture`).
    fn print(&self, name: &str) {
        eprintln!("{name} mutants: {}", self.counts());
        for e in &self.equivalent {
            eprintln!("  equivalent: {name} {e}");
        }
        for e in &self.refuted {
            eprintln!("  refuted without a real point: {name} {e}");
        }
    }
}

#[test]
fn every_claim_of_the_annex_rejects_its_mutants() {
    let t = run("annex-a.versor", ANNEX_A);
    t.print("annex-a.versor");
    assert!(t.refuted.is_empty(), "every annex hypothesis has rational points: {t:?}");
    assert_eq!(t.caught + t.equivalent.len() + t.unviable, t.total);
    assert!(t.caught * 2 > t.total, "most mutants must be caught: {t:?}");
}

#[test]
fn every_claim_of_the_convention_files_rejects_its_mutants() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../engine/derivations/conventions");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert!(files.len() >= 7, "the convention files: {files:?}");
    let mut sum = Tally::default();
    for path in files {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let source = std::fs::read_to_string(&path).unwrap();
        let t = run(&name, &source);
        t.print(&name);
        assert!(t.refuted.is_empty(), "{name}: every false mutant fails at a real point: {t:?}");
        assert_eq!(t.caught + t.equivalent.len() + t.unviable, t.total);
        assert!(t.total > 0 && t.caught * 2 > t.total, "{name}: most mutants must be caught: {t:?}");
        sum.total += t.total;
        sum.caught += t.caught;
        sum.irrational += t.irrational;
        sum.unviable += t.unviable;
        sum.equivalent.extend(t.equivalent);
        sum.refuted.extend(t.refuted);
    }
    eprintln!("all convention files: {}", sum.counts());
}

#[test]
fn the_generator_mutates_each_kind_of_token() {
    let m: Vec<String> =
        mutants("p ∘ q = 2 q0 + x'1 − a ½ + p ⊗ q ¾ + Lᵀ L").into_iter().map(|(d, _)| d).collect();
    for kind in [
        "swap operands of ∘",
        "+→−",
        "−→+",
        "index 0→1",
        "index 1→2",
        "drop 2",
        "2→4",
        "½→⅓",
        "¾→½",
        "⊗→∘",
        "swap operands of ⊗",
        "drop ᵀ",
    ] {
        assert!(m.iter().any(|d| d.starts_with(kind)), "no {kind:?} mutant in {m:?}");
    }
    let m: Vec<(String, String)> = mutants("cos θ = sin²(θ/2) + tan θ");
    for (kind, want) in [
        ("cos→sin", "sin θ = sin²(θ/2) + tan θ"),
        ("sin→cos", "cos θ = cos²(θ/2) + tan θ"),
        ("tan→sin", "cos θ = sin²(θ/2) + sin θ"),
        ("drop 2", "cos θ = sin²(θ/1) + tan θ"),
    ] {
        assert!(m.iter().any(|(d, t)| d.starts_with(kind) && t == want), "no {kind:?} mutant in {m:?}");
    }
    assert!(mutants("cost = s").iter().all(|(d, _)| !d.starts_with("cos→")), "names are not functions");
    let m: Vec<(String, String)> = mutants("f(a, b) = R[1,2] + R32");
    for (kind, want) in [
        ("swap arguments", "f(b, a) = R[1,2] + R32"),
        ("entry index 1→2", "f(a, b) = R[2,2] + R32"),
        ("entry index 2→3", "f(a, b) = R[1,3] + R32"),
        ("entry index 2→1", "f(a, b) = R[1,1] + R32"),
        ("subscript 32→23", "f(a, b) = R[1,2] + R23"),
    ] {
        assert!(m.iter().any(|(d, t)| d.starts_with(kind) && t == want), "no {kind:?} mutant in {m:?}");
    }
}

/// The functions and entries of the language (issue 15): argument swaps, entry indices off by
/// one and exchanged subscripts are caught.
#[test]
fn every_claim_with_functions_and_entries_rejects_its_mutants() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/examples/functions.versor");
    let source = std::fs::read_to_string(&path).unwrap();
    let extra =
        "symbols a b\nlet f(x, y) = x − 2y\n(U.6) f(a, b) + 2b = a\n(U.7) R(q)[2,1] − R(q)[1,2] = 4 qw qz\n";
    let source = format!("{source}{extra}");
    let t = run("functions.versor", &source);
    t.print("functions.versor");
    assert_eq!(t.caught + t.equivalent.len() + t.unviable, t.total);
    assert!(t.total > 0 && t.caught * 2 > t.total, "most mutants must be caught: {t:?}");
}

/// The file's `convention` statement is one token too: Trawny's file states the JPL product and
/// the scalar-last order, and stating either otherwise makes claims fail (with a counterexample,
/// re-checked), never silently hold.
#[test]
fn the_convention_statement_of_trawny_rejects_its_mutants() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../engine/derivations/conventions/trawny.versor");
    let source = std::fs::read_to_string(&path).unwrap();
    let stated = "convention jpl scalar-last\n";
    assert!(source.contains(stated), "trawny.versor states `{stated}`");
    assert!(replay("trawny.versor", &source, &Limits::default()).verified());
    // Each mutant, and a claim that must then fail.
    for (desc, to, fails) in [
        ("scalar-last → scalar-first", "convention jpl scalar-first\n", "TR.0"),
        ("the order dropped (scalar first by default)", "convention jpl\n", "TR.5b"),
        ("jpl → hamilton", "convention hamilton scalar-last\n", "TR.2"),
    ] {
        let mutated = source.replacen(stated, to, 1);
        let r = replay("trawny.versor", &mutated, &Limits::default());
        assert!(!r.verified(), "{desc}: trawny.versor must stop verifying");
        assert!(r.diagnostics.iter().all(|d| d.code != "internal"), "{desc}: {:#?}", r.diagnostics);
        let item = r.item(fails).unwrap();
        assert!(
            item.links.iter().any(|l| matches!(l.verdict, Verdict::Fails(_))),
            "{desc}: ({fails}) must fail with a counterexample"
        );
    }
    // The product dropped: every ⊗ is a `convention` error, no verdict.
    let r =
        replay("trawny.versor", &source.replacen(stated, "convention scalar-last\n", 1), &Limits::default());
    assert!(!r.verified());
    assert!(r.diagnostics.iter().any(|d| d.code == "convention"), "{:#?}", r.diagnostics);
    assert!(r.item("TR.2").is_some_and(|i| i.links.iter().all(|l| !l.verdict.holds())));
}
