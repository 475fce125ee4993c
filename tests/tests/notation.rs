//! The notation of textbook derivations (issue 15): scalars promoted to quaternions, values of any
//! fixed shape, user functions, entries. Each construct gets the claims it must verify and the
//! false or ill-kinded ones it must refuse; every verdict here is also re-checked independently
//! (`certify`), so a construct the re-checker reads differently fails these tests.
//!
//! Symbols are real numbers; a verdict is a statement about the real points where the
//! hypotheses hold and every divisor is nonzero.

use versor_engine::check::Verdict;
use versor_engine::{Limits, Replay, replay};

fn run(src: &str) -> Replay {
    replay("notation.versor", src, &Limits::default())
}

fn verdict<'r>(r: &'r Replay, label: &str) -> &'r Verdict {
    let item = r.item(label).unwrap_or_else(|| panic!("no ({label}): {:#?}", r.diagnostics));
    assert!(!item.links.is_empty(), "({label}) has no verdict: {:#?}", r.diagnostics);
    item.links.iter().map(|l| &l.verdict).max_by_key(|v| v.severity()).unwrap()
}

/// Every claim of `src` holds (identically or under its hypotheses), with no error.
fn verifies(src: &str) {
    let r = run(src);
    let errors: Vec<_> = r.diagnostics.iter().filter(|d| d.is_error()).collect();
    assert!(errors.is_empty(), "{src}\n{errors:#?}");
    let verdicts: Vec<_> =
        r.items.iter().map(|i| (&i.label, i.links.iter().map(|l| &l.verdict).collect::<Vec<_>>())).collect();
    assert!(r.verified(), "{src}: {verdicts:#?}");
}

/// The claim `label` fails (a counterexample re-checked exactly).
fn fails(src: &str, label: &str) {
    let r = run(src);
    assert!(matches!(verdict(&r, label), Verdict::Fails(_)), "({label}) must fail: {src}");
}

/// The claim `label` gets no verdict and the file an error `code` whose message says `needle`.
fn refused(src: &str, label: &str, code: &str, needle: &str) {
    let r = run(src);
    assert!(!r.verified(), "{src}");
    assert!(
        r.item(label).is_none_or(|i| i.links.iter().all(|l| !l.verdict.holds())),
        "{label} must not hold: {src}"
    );
    assert!(
        r.diagnostics.iter().any(|d| d.is_error() && d.code == code && d.message.contains(needle)),
        "no `{code}` error saying `{needle}`: {:#?}",
        r.diagnostics
    );
}

const Q: &str = "symbols q0 q1 q2 q3 p0 p1 p2 p3 s t\nlet q = (q0, ⟨q1 q2 q3⟩)\nlet p = (p0, ⟨p1 p2 p3⟩)\n";

#[test]
fn a_scalar_is_the_quaternion_s_0_where_a_quaternion_is_expected() {
    verifies(&format!(
        "{Q}(S.1) i ∘ j ∘ k = −1\n(S.2) q ∘ q̄ = |q|²\n(S.3) q + 1 = (q0 + 1, ⟨q1 q2 q3⟩)\n\
         (S.4) 2 ∘ q = q ∘ 2 = 2 q\n(S.5) vec(s) = 0\n(S.6) scalar(s) = s\n(S.7) conj(s) = s\n\
         (S.8) s ∘ t = s t\n(S.9) i ∘ i = −1\n(S.10) −1 = j ∘ j\n"
    ));
    verifies(&format!("{Q}(S.1) assume q ∘ q̄ = 1\n(S.2) q0² + q1² + q2² + q3² = 1\n"));
}

#[test]
fn promotion_does_not_make_false_claims_hold() {
    fails(&format!("{Q}(S.1) i ∘ i = 1\n"), "S.1");
    fails(&format!("{Q}(S.1) q ∘ q̄ = q0²\n"), "S.1");
    fails(&format!("{Q}(S.1) s = (s, ⟨0 0 t⟩)\n"), "S.1");
    fails(&format!("{Q}(S.1) i ∘ j ∘ k = 1\n"), "S.1");
}

#[test]
fn a_scalar_is_never_silently_a_vector_or_a_matrix() {
    refused(&format!("{Q}(S.1) ⟨s t s⟩ = s\n"), "S.1", "type", "a vector and a scalar");
    refused(&format!("{Q}(S.1) I = 1\n"), "S.1", "type", "a matrix and a scalar");
    refused(&format!("{Q}(S.1) s × ⟨s t s⟩ = 0\n"), "S.1", "type", "the cross product needs two vectors");
    refused(&format!("{Q}(S.1) ⟨s t s⟩ ∘ q = q\n"), "S.1", "type", "of a vector and a quaternion");
    refused(&format!("{Q}(S.1) (s, t) = q\n"), "S.1", "type", "(scalar, vector)");
}

const L: &str = "let L = [q0 −q1 −q2 −q3; q1 q0 −q3 q2; q2 q3 q0 −q1; q3 −q2 q1 q0]\n";

#[test]
fn vectors_and_matrices_of_any_size_verify() {
    verifies(&format!(
        "{Q}symbols a b c d v1 v2 v3\nlet v = ⟨v1 v2 v3⟩\n{L}\
         (M.1) col(q ∘ p) = L col(p)\n\
         (M.2) [a b; c d] [d −b; −c a] = (a d − b c) I2\n\
         (M.3) [a b; c d]ᵀ = [a c; b d]\n\
         (M.4) [s −vᵀ; v (s I + skew(v))] = [s −v1 −v2 −v3; v1 s −v3 v2; v2 v3 s −v1; v3 −v2 v1 s]\n\
         (M.5) ⟨a b c d⟩ • ⟨a b c d⟩ = a² + b² + c² + d²\n\
         (M.6) [a b c] ⟨a b c⟩ = a² + b² + c²\n\
         (M.7) [1 2 3; 4 5 6] [1; 1; 1] = ⟨6 15⟩\n\
         (M.8) trace(I4) = 4\n(M.9) L I4 = L\n(M.10) Lᵀ L = |q|² I4\n\
         (M.11) [1 2; 3 4]² = [7 10; 15 22]\n(M.12) outer(⟨a b⟩, ⟨c d s⟩) = [(a c) (a d) (a s); (b c) (b d) (b s)]\n\
         (M.13) [a b]ᵀ = ⟨a b⟩\n(M.14) 2 [a b; c d] − [a b; c d] = [a b; c d]\n"
    ));
}

#[test]
fn a_wrong_entry_size_or_block_is_caught() {
    let pre = format!("{Q}symbols a b c d v1 v2 v3\nlet v = ⟨v1 v2 v3⟩\n{L}");
    fails(&format!("{pre}(M.1) col(p ∘ q) = L col(p)\n"), "M.1");
    fails(
        &format!(
            "{pre}(M.1) [s −vᵀ; v (s I + skew(v))] = [s −v1 −v2 −v3; v1 s −v3 v2; v2 v3 s −v1; v3 v2 v1 s]\n"
        ),
        "M.1",
    );
    fails(
        &format!(
            "{pre}(M.1) [s vᵀ; v (s I + skew(v))] = [s −v1 −v2 −v3; v1 s −v3 v2; v2 v3 s −v1; v3 −v2 v1 s]\n"
        ),
        "M.1",
    );
    fails(&format!("{pre}(M.1) [a b; c d]ᵀ = [a b; c d]\n"), "M.1");
    fails(&format!("{pre}(M.1) [1 2 3; 4 5 6] [1; 1; 1] = ⟨15 6⟩\n"), "M.1");
}

#[test]
fn shapes_are_checked_and_the_errors_name_both() {
    let pre = format!("{Q}symbols a b c d\n");
    refused(
        &format!("{pre}(M.1) [a b; c d] ⟨a b c⟩ = ⟨a b⟩\n"),
        "M.1",
        "type",
        "of a 2×2 matrix and a vector",
    );
    refused(
        &format!("{pre}(M.1) [a b; c d] + I = I\n"),
        "M.1",
        "type",
        "cannot add a 2×2 matrix and a matrix",
    );
    refused(&format!("{pre}(M.1) I2 = I\n"), "M.1", "type", "a 2×2 matrix and a matrix");
    refused(&format!("{pre}(M.1) [q a; a a] = I2\n"), "M.1", "type", "`q` is a quaternion");
    refused(&format!("{pre}(M.1) [a b c d; ⟨a b⟩ I2] = I4\n"), "M.1", "type", "different widths");
    refused(&format!("{pre}(M.1) [a ⟨a b⟩; c d] = I2\n"), "M.1", "type", "need one height");
    refused(&format!("{pre}(M.1) ⟨a b c d⟩ = q\n"), "M.1", "type", "a 4-vector and a quaternion");
    refused(&format!("{pre}(M.1) q = ⟨a b c d⟩\n"), "M.1", "type", "a quaternion and a 4-vector");
    refused(&format!("{pre}(M.1) ⟨a b⟩ × ⟨a b⟩ = 0\n"), "M.1", "type", "a 2-vector and a 2-vector");
    refused(&format!("{pre}(M.1) ⟨a b⟩ • ⟨a b c⟩ = 0\n"), "M.1", "type", "of one length");
    refused(&format!("{pre}(M.1) det(I2) = 1\n"), "M.1", "type", "3×3");
    refused(&format!("{pre}(M.1) [a b c; a b c]² = 0\n"), "M.1", "type", "square");
    refused(&format!("{pre}(M.1) I1 = 1\n"), "M.1", "name", "reserved");
    refused(&format!("{pre}symbols I4\n"), "M.1", "name", "reserved");
}

#[test]
fn sizes_are_bounded_before_anything_is_built() {
    refused(&format!("{Q}(M.1) I1000000 = I1000000\n"), "M.1", "limit", "max_entries");
    refused(&format!("{Q}(M.1) trace(I1000000000000000000000) = 0\n"), "M.1", "limit", "max_entries");
    let small = Limits { max_entries: 8, ..Limits::default() };
    let r = replay("n.versor", "symbols a\n(M.1) ⟨a a a a a a a a a⟩ • ⟨a a a a a a a a a⟩ = 9a²\n", &small);
    assert!(
        r.diagnostics.iter().any(|d| d.code == "limit" && d.message.contains("max_entries")),
        "{:#?}",
        r.diagnostics
    );
    let r = replay("n.versor", "symbols a\n(M.1) outer(⟨a a a⟩, ⟨a a a⟩) = a² I\n", &small);
    assert!(r.diagnostics.iter().any(|d| d.code == "limit"), "{:#?}", r.diagnostics);
    let mut big = Limits::default();
    assert!(big.set("max_entries", 1 << 21).is_err());
    assert!(big.set("max_entries", 1 << 20).is_ok());
}

#[test]
fn an_entry_written_as_a_call_says_what_it_reads_as() {
    let m = "symbols a b c d e f g h n\nlet R = [a b c; d e f; g h n]\n";
    refused(
        &format!("{m}(E.1) R(1,2) = b\n"),
        "E.1",
        "type",
        "reads as `R` times the pair (1,2), not as an entry",
    );
    // A product with a bracketed sum stays a product.
    verifies(&format!("{m}(E.1) a(b + c) = a b + a c\n(E.2) R (1) = R\n"));
}

/// The soundness suite mutates claims; the block matrices of `sola.versor` are function bodies, so
/// here every sign and transpose in them is flipped or dropped in turn: the file must then fail
/// to verify (some claim that uses the matrix is caught), never verify.
#[test]
fn every_sign_and_transpose_of_the_sola_block_matrices_matters() {
    let src = include_str!("../../engine/derivations/conventions/sola.versor");
    assert!(run(src).verified());
    let mut mutants = 0;
    for def in ["let QL(", "let QR("] {
        let start = src.find(def).unwrap_or_else(|| panic!("no `{def}`"));
        let end = start + src[start..].find('\n').unwrap();
        for (i, c) in src[start..end].char_indices().map(|(i, c)| (start + i, c)) {
            let repl = match c {
                '−' => "+",
                '+' => "−",
                'ᵀ' => "",
                _ => continue,
            };
            let mutated = format!("{}{}{}", &src[..i], repl, &src[i + c.len_utf8()..]);
            let r = replay("sola.versor", &mutated, &Limits::default());
            assert!(!r.verified(), "{def}: `{c}` at {i} changed and the file still verifies");
            mutants += 1;
        }
    }
    assert!(mutants >= 6, "{mutants} mutants");
}

// ---- the order of a quaternion's 4-vector (`convention … scalar-last`, `col`, `quat`) --------

/// The worst verdict of `label` in `r`, with no disagreement between the engine and the
/// re-checker (an `internal` error) and the re-checker's certificate on every link.
fn certified<'r>(r: &'r Replay, label: &str) -> &'r Verdict {
    assert!(r.diagnostics.iter().all(|d| d.code != "internal"), "{:#?}", r.diagnostics);
    let item = r.item(label).unwrap_or_else(|| panic!("no ({label}): {:#?}", r.diagnostics));
    for link in &item.links {
        assert!(
            !link.certificates.is_empty() && link.certificates.iter().all(Option::is_some),
            "({label}) is not re-checked: {:?}",
            link.verdict
        );
    }
    verdict(r, label)
}

fn holds(r: &Replay, label: &str) {
    let v = certified(r, label);
    assert!(matches!(v, Verdict::Holds), "({label}) must hold: {v:?} {:#?}", r.diagnostics);
}

fn fails_certified(r: &Replay, label: &str) {
    let v = certified(r, label);
    assert!(matches!(v, Verdict::Fails(_)), "({label}) must fail: {v:?}");
}

/// Where the first error `code` is, as `line:column`.
fn error_at(r: &Replay, code: &str, needle: &str) -> String {
    let d = r
        .diagnostics
        .iter()
        .find(|d| d.is_error() && d.code == code && d.message.contains(needle))
        .unwrap_or_else(|| panic!("no `{code}` error saying `{needle}`: {:#?}", r.diagnostics));
    let (line, col) = d.span.line_col(&r.source);
    format!("{line}:{col}")
}

const ABCD: &str = "symbols a b c d q0 q1 q2 q3\nlet q = (q0, ⟨q1 q2 q3⟩)\nlet v = ⟨a b c d⟩\n";

#[test]
fn col_and_quat_read_the_files_order() {
    // Scalar first: stated, or by default.
    for head in ["", "convention scalar-first\n", "convention hamilton scalar-first\n", "convention jpl\n"] {
        let r = run(&format!(
            "{head}{ABCD}(O.1) col(q) = ⟨q0 q1 q2 q3⟩\n(O.2) quat(v) = (a, ⟨b c d⟩)\n\
             (O.3) col(q) = ⟨q1 q2 q3 q0⟩\n(O.4) quat(v) = (d, ⟨a b c⟩)\n(O.5) col(q)[1] = q0\n"
        ));
        holds(&r, "O.1");
        holds(&r, "O.2");
        fails_certified(&r, "O.3");
        fails_certified(&r, "O.4");
        holds(&r, "O.5");
    }
    // Scalar last, with or without a product, `-` or a space.
    for head in [
        "convention scalar-last\n",
        "convention jpl scalar-last\n",
        "convention Hamilton scalar last\n",
        "convention JPL Scalar-Last\n",
    ] {
        let r = run(&format!(
            "{head}{ABCD}(O.1) col(q) = ⟨q1 q2 q3 q0⟩\n(O.2) quat(v) = (d, ⟨a b c⟩)\n\
             (O.3) col(q) = ⟨q0 q1 q2 q3⟩\n(O.4) quat(v) = (a, ⟨b c d⟩)\n(O.5) col(q)[4] = q0\n\
             (O.6) scalar(quat(v)) = d\n(O.7) vec(quat(v)) = ⟨a b c⟩\n"
        ));
        holds(&r, "O.1");
        holds(&r, "O.2");
        fails_certified(&r, "O.3");
        fails_certified(&r, "O.4");
        holds(&r, "O.5");
        holds(&r, "O.6");
        holds(&r, "O.7");
        // The tuple (s, 𝐯) is scalar first in every file.
        assert_eq!(r.item("O.1").map(|i| i.has_errors), Some(false));
    }
}

#[test]
fn quat_and_col_are_inverse_in_both_orders() {
    for head in ["", "convention scalar-first\n", "convention scalar-last\n", "convention jpl scalar-last\n"]
    {
        let r = run(&format!(
            "{head}{ABCD}(R.1) quat(col(q)) = q\n(R.2) col(quat(v)) = v\n\
             (R.3) quat(col(q) + v) = q + quat(v)\n(R.4) col(2 q) = 2 col(q)\n"
        ));
        for l in ["R.1", "R.2", "R.3", "R.4"] {
            holds(&r, l);
        }
    }
}

#[test]
fn the_order_is_not_ignored() {
    // The same claims, true in one order, fail in the other.
    let body = format!("{ABCD}(T.1) col(q) = ⟨q1 q2 q3 q0⟩\n(T.2) quat(⟨q1 q2 q3 q0⟩) = q\n");
    let last = run(&format!("convention scalar-last\n{body}"));
    holds(&last, "T.1");
    holds(&last, "T.2");
    let first = run(&format!("convention scalar-first\n{body}"));
    fails_certified(&first, "T.1");
    fails_certified(&first, "T.2");
    let unstated = run(&body);
    fails_certified(&unstated, "T.1");
    fails_certified(&unstated, "T.2");
}

#[test]
fn quat_takes_a_4_vector_and_col_a_quaternion() {
    let r = run(&format!("convention scalar-last\n{ABCD}(E.1) quat(q) = q\n"));
    assert_eq!(error_at(&r, "type", "`quat` is"), "5:7");
    assert!(r.item("E.1").is_none_or(|i| i.links.iter().all(|l| !l.verdict.holds())));
    let r = run(&format!("{ABCD}(E.2) quat(⟨a b c⟩) = q\n"));
    assert_eq!(error_at(&r, "type", "`quat` is"), "4:7");
    let r = run(&format!("{ABCD}let s = a\n(E.3) quat(s) = q\n"));
    assert_eq!(error_at(&r, "type", "`quat` is"), "5:7");
    let r = run(&format!("{ABCD}(E.4) quat(v, v) = q\n"));
    assert_eq!(error_at(&r, "type", "takes 1 argument"), "4:7");
    let r = run(&format!("{ABCD}(E.5) col(v) = v\n"));
    assert_eq!(error_at(&r, "type", "`col` is"), "4:7");
    // A quaternion is still not a 4-vector: the note points to col and quat.
    let src = format!("{ABCD}(E.6) q + v = q\n");
    refused(&src, "E.6", "type", "cannot add a quaternion and a 4-vector");
    let r = run(&src);
    assert!(
        r.diagnostics.iter().any(|d| d.notes.iter().any(|n| n.contains("quat(v)"))),
        "{:#?}",
        r.diagnostics
    );
    // `quat` is a builtin: not a name to define.
    assert!(!run(&format!("{ABCD}let quat = 1\n")).verified());
}

#[test]
fn one_convention_statement_and_located_order_words() {
    let twice = run(&format!("convention jpl\nconvention scalar-last\n{ABCD}(C.1) col(q) = ⟨q1 q2 q3 q0⟩\n"));
    assert_eq!(error_at(&twice, "convention", "states its convention twice"), "2:1");
    assert!(!twice.verified());
    assert!(twice.item("C.1").is_none_or(|i| i.links.iter().all(|l| !l.verdict.holds())));
    let same = run(&format!("convention scalar-last\nconvention scalar-last\n{ABCD}"));
    assert_eq!(error_at(&same, "convention", "states its convention twice"), "2:1");
    for (src, at) in [
        ("convention jpl scalar-middle\n", "1:23"),
        ("convention scalar\n", "1:18"),
        ("convention jpl scalar first last\n", "1:29"),
    ] {
        let r = run(src);
        let d = r.diagnostics.iter().find(|d| d.code == "syntax").unwrap_or_else(|| panic!("{src}"));
        let (line, col) = d.span.line_col(&r.source);
        assert_eq!(format!("{line}:{col}"), at, "{src}: {}", d.message);
        assert!(
            d.message.contains("scalar-last") || d.message.contains("end of the statement"),
            "{}",
            d.message
        );
    }
    let r = run("convention upside-down\n");
    assert_eq!(error_at(&r, "syntax", "`scalar-first` or `scalar-last` (the order)"), "1:12");
}

/// Trawny's matrix form of the JPL product on scalar-last 4-vectors: q ⊗ p = L(q) p̄ with
/// L(q) = [q4 I − ⌊𝐪×⌋  𝐪; −𝐪ᵀ  q4]; read in the other order or with Hamilton's ⊗ it fails.
#[test]
fn the_jpl_product_reads_trawnys_left_matrix_scalar_last() {
    let body = "symbols q1 q2 q3 q4 p1 p2 p3 p4\nlet q = quat(⟨q1 q2 q3 q4⟩)\nlet p = quat(⟨p1 p2 p3 p4⟩)\n\
                let 𝐪 = ⟨q1 q2 q3⟩\nlet L = [(q4 I − skew(𝐪)) 𝐪; −𝐪ᵀ q4]\n\
                (L.1) col(q ⊗ p) = L col(p)\n(L.2) L = [q4 q3 −q2 q1; −q3 q4 q1 q2; q2 −q1 q4 q3; −q1 −q2 −q3 q4]\n";
    let jpl = run(&format!("convention jpl scalar-last\n{body}"));
    holds(&jpl, "L.1");
    holds(&jpl, "L.2");
    fails_certified(&run(&format!("convention jpl scalar-first\n{body}")), "L.1");
    fails_certified(&run(&format!("convention hamilton scalar-last\n{body}")), "L.1");
    // The reports say which order is in force.
    let text = versor_engine::report::text::render(&jpl, false);
    assert!(text.contains("⊗ = JPL product, scalar last"), "{text}");
    let json = versor_engine::report::json::report(&jpl);
    let conv = json["items"].as_array().unwrap().iter().find(|i| i["kind"] == "convention").unwrap();
    assert_eq!(conv["names"], "jpl");
    assert_eq!(conv["order"], "scalar-last");
    let only = versor_engine::report::json::report(&run("convention jpl\n"));
    let conv = only["items"].as_array().unwrap().iter().find(|i| i["kind"] == "convention").unwrap();
    assert_eq!((conv["names"].as_str(), conv["order"].as_str()), (Some("jpl"), Some("scalar-first")));
    let order_only = run("convention scalar-last\n");
    let text = versor_engine::report::text::render(&order_only, false);
    assert!(text.contains("4-vectors scalar last"), "{text}");
    let conv = versor_engine::report::json::report(&order_only)["items"][0].clone();
    assert_eq!((conv["names"].is_null(), conv["order"].as_str()), (true, Some("scalar-last")));
}
