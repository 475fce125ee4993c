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
    // x³ = 2 has one real point, ∛2, which no counterexample here can write.
    let r = run("symbols x\n(H.1) assume x³ = 2\n(C.1) x = 0\n");
    let Some(Verdict::Undecided(why)) = verdict(&r, "C.1") else { panic!("no point is found") };
    assert!(why.contains("over the reals not decided") && !why.contains("the claim is false"), "{why}");
}

/// The failure of claim `label` (the test fails if the claim does not fail).
fn failure<'r>(r: &'r Replay, label: &str) -> &'r versor_engine::check::Failure {
    match verdict(r, label) {
        Some(Verdict::Fails(f)) => f,
        v => panic!("({label}) must fail: {v:?}"),
    }
}

#[test]
fn refutations_at_irrational_real_points() {
    // At gimbal lock c = s on the unit circle: c = s = ±√2/2, no rational point at all. A
    // false claim there fails at an exact point of Q(√2), which the re-check confirms.
    let r =
        run("symbols c s\n(H.1) assume c² + s² = 1\n(H.2) assume c = s\n(C.1) c² = 1/3\n(C.2) 2 c² = 1\n");
    let f = failure(&r, "C.1");
    assert!(f.point.iter().all(|(_, x)| x.d.as_ref().is_some_and(|d| d.to_string() == "2")), "{:?}", f.point);
    assert_eq!(f.lhs_value.to_string(), "1/2");
    assert_eq!(verdict(&r, "C.2"), Some(&Verdict::HoldsUnder(vec!["H.1".into(), "H.2".into()])));
    let link = &r.item("C.1").unwrap().links[0];
    assert!(!link.certificates.is_empty() && link.certificates.iter().all(Option::is_some), "re-checked");
    assert!(r.diagnostics.iter().all(|d| d.code != "internal"), "{:#?}", r.diagnostics);
    let text = versor_engine::report::text::render(&r, false);
    assert!(text.contains("√2/2"), "{text}");
    // 2 x² = 1 likewise (its points are ±√2/2).
    let r = run("symbols x\n(H.1) assume 2 x² = 1\n(C.1) x = 0\n");
    let shown = failure(&r, "C.1").lhs_value.to_string();
    assert!(shown == "√2/2" || shown == "−√2/2", "{shown}");
}

#[test]
fn refutations_do_not_depend_on_order_unused_symbols_or_unrelated_hypotheses() {
    let unit = "(H.1) assume q0² + q1² + q2² + q3² = 1\n";
    let tie = "(H.2) assume q1 = q2\n";
    for (first, second) in [(unit, tie), (tie, unit)] {
        for extra in ["", "symbols a b c d e f\n(H.3) assume a² = 0\n"] {
            let src = format!("symbols q0 q1 q2 q3\n{extra}{first}{second}(C.1) q0 = q1 + q3\n");
            let r = run(&src);
            let f = failure(&r, "C.1");
            assert!(f.point.iter().all(|(_, x)| x.as_rational().is_some()), "a rational point exists: {src}");
        }
    }
    // Nine half-angle hypotheses of an Euler derivation: c = h² − k², s = 2 h k, h² + k² = 1
    // for three angles, written in an order that defines before it constrains.
    let mut src = String::from("symbols c1 s1 h1 k1 c2 s2 h2 k2 c3 s3 h3 k3\n");
    for i in 1..=3 {
        src.push_str(&format!("(D.{i}) assume c{i} = h{i}² − k{i}²\n(S.{i}) assume s{i} = 2 h{i} k{i}\n"));
    }
    for i in 1..=3 {
        src.push_str(&format!("(U.{i}) assume h{i}² + k{i}² = 1\n"));
    }
    src.push_str("(C.1) c1² + s1² = 1\n(C.2) c1 s2 = s3 c2\n");
    let r = run(&src);
    assert_eq!(verdict(&r, "C.1").map(Verdict::holds), Some(true), "{:?}", verdict(&r, "C.1"));
    failure(&r, "C.2");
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

#[test]
fn gimbal_lock_refutations_solve_through_the_basis() {
    // cos(pitch) = c² − s² = 0 on the circle: neither hypothesis alone has the point; their
    // basis (c² = s² = 1/2) does. The false claim fails at c, s = ±√2/2.
    let r = run("symbols c s\n(H.1) assume c² + s² = 1\n(H.2) assume c² − s² = 0\n(C.1) c s = 1/2\n");
    let f = failure(&r, "C.1");
    assert!(f.full_point.iter().all(|x| x.as_rational().is_none()), "{:?}", f.full_point);
    assert!(r.diagnostics.iter().all(|d| d.code != "internal"), "{:#?}", r.diagnostics);
}
