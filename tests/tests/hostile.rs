//! Files written to fool the verifier: each states something false, meaningless or not what was
//! written, and must get an error, a warning or the right verdict — never *holds* for nothing.
//!
//! Symbols are real numbers; a verdict is a statement about the real points where the
//! hypotheses hold and every divisor is nonzero, and that set must not be empty.

use versor_engine::check::Verdict;
use versor_engine::{Limits, Replay, replay};

fn run(src: &str) -> Replay {
    replay("hostile.versor", src, &Limits::default())
}

fn verdict<'r>(r: &'r Replay, label: &str) -> Option<&'r Verdict> {
    r.item(label).and_then(|i| i.links.first()).map(|l| &l.verdict)
}

/// The claim `label` has no verdict and the file has an error with `code` whose message says
/// `needle`.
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

#[test]
fn division_by_zero_is_an_error_not_a_verdict() {
    refused("(C.1) 0/0 = 1\n", "C.1", "domain", "identically zero");
    refused("symbols x\n(C.1) (x − x)/(x − x) = 1\n", "C.1", "domain", "identically zero");
    let q = "symbols q0 q1 q2 q3\nlet q = (q0, ⟨q1 q2 q3⟩)\n";
    refused(&format!("{q}(C.1) (q − q)⁻¹ ∘ (q − q) = q\n"), "C.1", "domain", "identically zero");
    refused("(C.1) inv((0, ⟨0 0 0⟩)) = (7, ⟨0 0 0⟩)\n", "C.1", "domain", "identically zero");
    // A zero divisor hidden in a definition is found too.
    refused("symbols x\nlet z = 1/(x − x)\n(C.1) z 0 = 0\n", "C.1", "domain", "identically zero");
    // And the document never says "valid where 0 ≠ 0".
    let r = run("(C.1) 0/0 = 1\n");
    let opts = versor_engine::report::markdown::Options {
        title: "t".into(),
        source_path: "t.versor".into(),
        command: "versor doc".into(),
        expand: Vec::new(),
        kernels: Vec::new(),
        conventions: Vec::new(),
    };
    assert!(!versor_engine::report::markdown::render(&r, &opts).contains("0 ≠ 0"));
}

#[test]
fn a_divisor_that_the_hypotheses_make_zero_is_an_error() {
    refused("symbols x\n(H.1) assume x = 1\n(C.1) (x − 1)/(x − 1) = 2\n", "C.1", "domain", "defined nowhere");
    let q = "symbols q0 q1 q2 q3\nlet q = (q0, ⟨q1 q2 q3⟩)\n";
    refused(
        &format!("{q}(H.1) assume q = (0, ⟨0 0 0⟩)\n(C.1) q ∘ q⁻¹ = (2, ⟨0 0 0⟩)\n"),
        "C.1",
        "domain",
        "defined nowhere",
    );
    // Over the reals: x² + y² = 0 leaves only the origin, where x vanishes.
    refused("symbols x y\n(H.1) assume x² + y² = 0\n(C.1) x/x = 2\n", "C.1", "domain", "defined nowhere");
    // A divisor that merely may vanish is a side condition, shown on the claim's line.
    let r = run("symbols x\n(C.1) x / x = 1\n");
    assert_eq!(verdict(&r, "C.1"), Some(&Verdict::Holds));
    let text = versor_engine::report::text::render(&r, false);
    assert!(text.contains("holds where x ≠ 0"), "{text}");
}

#[test]
fn a_hypothesis_is_restricted_to_where_its_divisors_are_nonzero() {
    // (x y − y)/(x − 1) = 0 says y = 0 where x ≠ 1; x = 1, y = 5 is not on it.
    let r = run("symbols x y\n(H.1) assume (x y − y)/(x − 1) = 0\n(C.1) y = 0\n(C.2) x = 1\n");
    assert_eq!(verdict(&r, "C.1"), Some(&Verdict::HoldsUnder(vec!["H.1".into()])));
    let Some(Verdict::Fails(f)) = verdict(&r, "C.2") else { panic!("x = 1 is false on (H.1)") };
    let x = f.point.iter().find(|(v, _)| r.var_name(*v) == "x").map(|(_, x)| x.to_string());
    assert_ne!(x.as_deref(), Some("1"), "a counterexample never sits where a hypothesis is undefined");
}

#[test]
fn a_chain_with_an_ill_formed_link_has_no_verdict() {
    let r = run("(C.1) i ∘ i = j ∘ j = i ∘ j ∘ k = ⟨1 0 0⟩\n");
    let item = r.item("C.1").expect("the item");
    assert!(item.has_errors && item.links.is_empty(), "{} links", item.links.len());
    assert_eq!(r.summary().holds, 0);
}

#[test]
fn symbols_are_real_sums_of_squares_decide() {
    let r = run("symbols x y\n(H.1) assume x² + y² = 0\n(C.1) x = 0\n(C.2) y = 1\n");
    assert_eq!(verdict(&r, "C.1"), Some(&Verdict::HoldsUnder(vec!["H.1".into()])));
    assert!(r.item("C.1").unwrap().links[0].over_reals);
    assert!(!verdict(&r, "C.2").unwrap().holds());
    let unit = "symbols q0 q1 q2 q3\n(H.1) assume q0² + q1² + q2² + q3² = 1\n(H.2) assume q0 = 1\n";
    let r = run(&format!("{unit}(C.1) q1 = 0\n(C.2) q1 = 1\n"));
    assert_eq!(verdict(&r, "C.1"), Some(&Verdict::HoldsUnder(vec!["H.1".into(), "H.2".into()])));
    assert!(matches!(verdict(&r, "C.2"), Some(Verdict::Fails(_))), "{:?}", verdict(&r, "C.2"));
}

#[test]
fn hypotheses_with_no_real_point_are_errors_and_decide_nothing() {
    refused(
        "symbols q0 q1 q2 q3\n(H.1) assume q0² + q1² + q2² + q3² = −1\n(C.1) q0 = 5\n",
        "C.1",
        "hypothesis",
        "no real point",
    );
    // A contradiction among more than 64 hypotheses is still found.
    let mut src = String::from("symbols x\n");
    for i in 0..70 {
        src.push_str(&format!("(H.{i}) assume x² = x²\n"));
    }
    src.push_str("(H.70) assume x = 1\n(H.71) assume x = 2\n(C.1) x = 7\n");
    refused(&src, "C.1", "hypothesis", "contradict");
}

#[test]
fn an_implied_hypothesis_is_warned() {
    let r = run("symbols x y\n(H.1) assume x = 1\n(H.2) assume x² = 1\n(C.1) x = 1\n");
    assert!(
        r.diagnostics.iter().any(|d| !d.is_error() && d.message.contains("(H.2) follows from")),
        "{:#?}",
        r.diagnostics
    );
}

#[test]
fn complex_only_refutations_are_not_called_false() {
    // 2 x² = 1 has real points (±1/√2) but no rational one.
    let r = run("symbols x\n(H.1) assume 2 x² = 1\n(C.1) x = 0\n");
    let Some(Verdict::Undecided(why)) = verdict(&r, "C.1") else { panic!("no rational point") };
    assert!(why.contains("over the reals not decided") && !why.contains("the claim is false"), "{why}");
}

#[test]
fn refutations_do_not_depend_on_how_the_unit_norm_is_written() {
    for h in ["q0² + q1² + q2² + q3² = 1", "1 = q0² + q1² + q2² + q3²", "q3² + q2² + q1² + q0² = 1"]
    {
        let src = format!("symbols q0 q1 q2 q3\n(H.1) assume {h}\n(C.1) q0² = q1\n");
        let r = run(&src);
        assert!(matches!(verdict(&r, "C.1"), Some(Verdict::Fails(_))), "{h}: {:?}", verdict(&r, "C.1"));
    }
}

#[test]
fn an_empty_file_verifies_nothing() {
    for src in ["", "symbols x\n", "> prose only\n"] {
        let r = run(src);
        assert!(!r.verified(), "{src:?}");
        assert!(versor_engine::report::text::summary_line(&r).contains("states no claim"));
    }
}

#[test]
fn errata_are_confirmed_only_by_what_is_wrong_with_the_printed_form() {
    // A printed form that only hits a limit (or is undecided) is not evidence.
    let src = "symbols a b c d e f\n(E.1) printed (a + b + c + d + e + f)^9 = (a + b + c + d + e + f)^9\n       reading a = a\n       erratum \"too big\"\n";
    let limits = Limits { max_terms: 1000, ..Limits::default() };
    let r = replay("t.versor", src, &limits);
    let e = r.item("E.1").and_then(|i| i.erratum.as_ref()).expect("an erratum");
    assert!(!e.confirmed(), "{:?}", e.evidence);
    // A printed hypothesis is not checked as if it were a claim, and the reading in force is kept.
    let src = "symbols x\n(E.2) printed assume x = 2\n       reading assume x = 1\n       erratum \"not a defect\"\n(C.1) x = 1\n";
    let r = run(src);
    let item = r.item("E.2").expect("the erratum");
    let e = item.erratum.as_ref().expect("an erratum");
    assert!(!e.confirmed(), "a hypothesis cannot fail: {:?}", e.evidence);
    assert_eq!(e.reading, "assume x = 1");
    let text = versor_engine::report::text::render(&r, false);
    assert!(text.contains("reading: assume x = 1"), "{text}");
}

#[test]
fn names_that_print_alike_are_warned() {
    // The second `qo` has a Cyrillic о: two symbols that print the same.
    let r = run("symbols qo q\u{43e}\n(C.1) qo = q\u{43e}\n");
    assert!(
        r.diagnostics.iter().any(|d| d.code == "confusable" && d.message.contains("looks like `qo`")),
        "{:#?}",
        r.diagnostics
    );
    assert!(!verdict(&r, "C.1").unwrap().holds(), "they are two symbols, so the claim is false");
}

#[test]
fn let_such_that_is_refused_when_it_is_not_a_linear_map_or_picks_a_grouping() {
    let v = "symbols a b c v1 v2 v3 a1 a2 a3 b1 b2 b3\nlet 𝐯 = ⟨v1 v2 v3⟩\nlet 𝐚 = ⟨a1 a2 a3⟩\nlet 𝐛 = ⟨b1 b2 b3⟩\n";
    // A denominator in the variables: numerators linear, the map not.
    let r = run(&format!("{v}let M such that 𝐯 / v1 = M 𝐯\n(C.1) M 𝐯 = 𝐯 / v1\n"));
    assert!(
        r.diagnostics.iter().any(|d| d.is_error() && d.message.contains("not linear")),
        "{:#?}",
        r.diagnostics
    );
    assert!(!r.verified());
    // An unbracketed chain would silently pick a grouping.
    let r = run(&format!("{v}let M such that 𝐚 × 𝐛 × 𝐯 = M 𝐯\n(C.1) M 𝐯 = (𝐚 × 𝐛) × 𝐯\n"));
    assert!(r.diagnostics.iter().any(|d| d.is_error() && d.code == "ambiguous"), "{:#?}", r.diagnostics);
    assert!(!r.verified());
}
