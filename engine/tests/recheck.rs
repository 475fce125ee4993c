//! The independent re-checker, case by case: true verdicts are confirmed, false ones and
//! corrupted certificates are refused with a reason.

use num_bigint::BigInt;
use num_rational::BigRational;
use versor_engine::Limits;
use versor_engine::recheck::oracle::{Division, Groebner};
use versor_engine::recheck::quad::Elem;
use versor_engine::recheck::{
    Certificate, Claimed, Context, Fact, IdealCertificate, NPoly, Oracle, rabinowitsch_name,
};
use versor_engine::syntax::{ast, parse};

fn q(n: i64, d: i64) -> BigRational {
    BigRational::new(BigInt::from(n), BigInt::from(d))
}

fn v(name: &str) -> NPoly {
    NPoly::var(name)
}

fn c(n: i64) -> NPoly {
    NPoly::integer(n)
}

/// A parsed file (no diagnostics allowed) and its re-checking context.
fn setup(src: &str) -> (&'static ast::File, Context<'static>) {
    let (file, diags) = parse(src, &Limits::default());
    assert!(diags.is_empty(), "{diags:?}");
    // The context borrows the file; a test's few files may live as long as the test.
    let file: &'static ast::File = Box::leak(Box::new(file));
    let ctx = Context::new(file, src).expect("context");
    (file, ctx)
}

fn stmt_of(file: &ast::File, label: &str) -> usize {
    file.stmts
        .iter()
        .position(|s| s.label.as_ref().is_some_and(|l| l.text == label))
        .unwrap_or_else(|| panic!("no statement ({label})"))
}

/// Re-checks link `window` of `(label)` with the division oracle.
fn check(
    src: &str,
    label: &str,
    window: usize,
    picks: &[usize],
    claimed: Claimed,
) -> Result<Certificate, String> {
    let (file, ctx) = setup(src);
    ctx.check_link(stmt_of(file, label), window, picks, &claimed, &mut Division::default())
}

fn fails(entry: usize, point: &[(&str, i64)]) -> Claimed {
    Claimed::Fails {
        entry,
        point: point.iter().map(|(n, x)| (n.to_string(), el(q(*x, 1)))).collect(),
        radicand: None,
    }
}

fn el(a: BigRational) -> Elem {
    Elem::rational(a)
}

fn under(labels: &[&str]) -> Claimed {
    Claimed::HoldsUnder(labels.iter().map(|s| s.to_string()).collect())
}

/// Returns the certificate it was given, whatever it is asked.
struct Fixed(IdealCertificate);

impl Oracle for Fixed {
    fn prove(&mut self, _: &[NPoly], _: &NPoly) -> Option<IdealCertificate> {
        Some(self.0.clone())
    }
}

fn check_with(
    src: &str,
    label: &str,
    claimed: Claimed,
    cert: IdealCertificate,
) -> Result<Certificate, String> {
    let (file, ctx) = setup(src);
    ctx.check_link(stmt_of(file, label), 0, &[], &claimed, &mut Fixed(cert))
}

const ANNEX: &str = versor_engine::ANNEX_A;

#[test]
fn annex_a38_holds_identically() {
    let cert = check(ANNEX, "A.38", 0, &[], Claimed::Holds).expect("(A.38) holds");
    assert!(matches!(cert, Certificate::Identity { vacuous: false, .. }));
    // (A.37): the same matrix applied to 𝐱' — also through `let R such that`.
    check(ANNEX, "A.37", 0, &[], Claimed::Holds).expect("(A.37) holds");
    check(ANNEX, "V.1", 0, &[], Claimed::Holds).expect("(V.1) holds");
}

#[test]
fn annex_a10_with_an_inverse_holds_under_its_hypotheses_only() {
    // (0, R 𝐱') = q ∘ x' ∘ q⁻¹ needs both the unit norm and x' = (0, 𝐱').
    let err = check(ANNEX, "A.10", 0, &[], Claimed::Holds).unwrap_err();
    assert!(err.contains("not an identity"), "{err}");
    let cert = check(ANNEX, "A.10", 0, &[], under(&["A.4", "A.7"])).expect("(A.10) link 1");
    let Certificate::Ideal { divisors, entries } = cert else { panic!("an ideal certificate") };
    let n2 = ["q0", "q1", "q2", "q3"].iter().fold(NPoly::zero(), |acc, x| acc.add(&v(x).pow(2)));
    assert_eq!(divisors, vec![n2], "the divisor of q⁻¹ is |q|²");
    assert!(!entries.is_empty());
    // Under (A.4) alone the division oracle finds no certificate: x'0 is needed.
    assert!(check(ANNEX, "A.10", 0, &[], under(&["A.4"])).is_err());
    // q ∘ x' ∘ q⁻¹ = q ∘ x' ∘ q̄ needs only (A.4).
    check(ANNEX, "A.10", 1, &[], under(&["A.4"])).expect("(A.10) link 2");
    // A label not in force, or not a hypothesis at all.
    assert!(check(ANNEX, "A.10", 1, &[], under(&["A.99"])).unwrap_err().contains("A.99"));
    assert!(check(ANNEX, "A.4", 0, &[], Claimed::Holds).unwrap_err().contains("not a claim"));
}

#[test]
fn annex_v3_divides_by_the_norm_and_holds() {
    let cert = check(ANNEX, "V.3", 0, &[], Claimed::Holds).expect("(V.3) holds");
    let Certificate::Identity { divisors, vacuous } = cert else { panic!() };
    assert!(!vacuous && !divisors.is_empty());
}

#[test]
fn a_false_claim_is_not_an_identity() {
    let src = "symbols a b\n(E.1) (a + b)² = a² + b²\n";
    let err = check(src, "E.1", 0, &[], Claimed::Holds).unwrap_err();
    assert!(err.contains("2*a*b"), "{err}");
    check(src, "E.1", 0, &[], fails(0, &[("a", 1), ("b", 1)])).expect("fails at (1, 1)");
    // The sides agree where a or b is zero: not a counterexample.
    let err = check(src, "E.1", 0, &[], fails(0, &[("a", 0), ("b", 3)])).unwrap_err();
    assert!(err.contains("agree"), "{err}");
    // Every symbol needs a value; unknown names and repeated names are refused.
    assert!(check(src, "E.1", 0, &[], fails(0, &[("a", 1)])).unwrap_err().contains("`b`"));
    assert!(check(src, "E.1", 0, &[], fails(0, &[("a", 1), ("b", 1), ("z", 1)])).is_err());
    assert!(check(src, "E.1", 0, &[], fails(0, &[("a", 1), ("b", 1), ("a", 2)])).is_err());
    assert!(check(src, "E.1", 0, &[], fails(1, &[("a", 1), ("b", 1)])).is_err(), "no entry 1");
}

const CIRCLE: &str = "symbols c s x y\n(H.1) assume c² + s² = 1\n(H.2) assume y = 0\n\
                      (H.3) (c² − s²)² + (2 c s)² = 1\n(H.5) x y = 0\n(H.6) x = 0\n";

/// (c² − s²)² + (2cs)² − 1 = (c² + s² + 1)·(c² + s² − 1).
fn circle_cert(cofactor: NPoly) -> IdealCertificate {
    IdealCertificate { facts: vec![], cofactors: vec![cofactor] }
}

#[test]
fn a_hand_made_certificate_is_accepted_and_a_wrong_cofactor_refused() {
    let good = v("c").pow(2).add(&v("s").pow(2)).add(&c(1));
    check_with(CIRCLE, "H.3", under(&["H.1"]), circle_cert(good.clone())).expect("accepted");
    let wrong = v("c").pow(2).add(&v("s").pow(2));
    let err = check_with(CIRCLE, "H.3", under(&["H.1"]), circle_cert(wrong)).unwrap_err();
    assert!(err.contains("not the residual"), "{err}");
    // One cofactor per generator: (H.1) and (H.2) together have two.
    let err = check_with(CIRCLE, "H.3", under(&["H.1", "H.2"]), circle_cert(good.clone())).unwrap_err();
    assert!(err.contains("cofactors"), "{err}");
    let two = IdealCertificate { facts: vec![], cofactors: vec![good, NPoly::zero()] };
    check_with(CIRCLE, "H.3", under(&["H.1", "H.2"]), two).expect("with a zero cofactor for (H.2)");
    // The division oracle finds it too; and (H.5) needs (H.2), not (H.1).
    check(CIRCLE, "H.3", 0, &[], under(&["H.1"])).expect("division");
    check(CIRCLE, "H.5", 0, &[], under(&["H.2"])).expect("x y = x·(y)");
    assert!(check(CIRCLE, "H.5", 0, &[], under(&["H.1"])).is_err());
    // A claim that is false under the hypotheses gets no certificate.
    assert!(check(CIRCLE, "H.6", 0, &[], under(&["H.1", "H.2"])).is_err());
}

#[test]
fn facts_are_checked_combinations_and_sums_of_squares() {
    let src = "symbols x y\n(S.1) assume x² + 2y² = 0\n(S.2) x = 0\n(S.3) x y = 0\n";
    let sos =
        |weights: Vec<BigRational>| Fact::SumOfSquares { of: 0, weights, squares: vec![v("x"), v("y")] };
    // basis: [x² + 2y², x, y]; x = 1·x.
    let cert = |fact: Fact| IdealCertificate {
        facts: vec![fact],
        cofactors: vec![NPoly::zero(), c(1), NPoly::zero()],
    };
    check_with(src, "S.2", under(&["S.1"]), cert(sos(vec![q(1, 1), q(2, 1)]))).expect("x² + 2y² = 0 ⇒ x = 0");
    let err = check_with(src, "S.2", under(&["S.1"]), cert(sos(vec![q(1, 1), q(1, 1)]))).unwrap_err();
    assert!(err.contains("sum of squares"), "{err}");
    let err = check_with(src, "S.2", under(&["S.1"]), cert(sos(vec![q(1, 1)]))).unwrap_err();
    assert!(err.contains("weights"), "{err}");
    let bad_of = Fact::SumOfSquares { of: 5, weights: vec![q(1, 1), q(2, 1)], squares: vec![v("x"), v("y")] };
    assert!(check_with(src, "S.2", under(&["S.1"]), cert(bad_of)).is_err());
    // A negative weight: x² − y² = 0 does not force x = 0.
    let neg = "symbols x y\n(S.1) assume x² − y² = 0\n(S.2) x = 0\n";
    let err = check_with(neg, "S.2", under(&["S.1"]), cert(sos(vec![q(1, 1), q(-1, 1)]))).unwrap_err();
    assert!(err.contains("not positive"), "{err}");
    let zero_w = cert(sos(vec![q(1, 1), q(0, 1)]));
    assert!(check_with(neg, "S.2", under(&["S.1"]), zero_w).unwrap_err().contains("not positive"));
    // A combination fact: 3x² + 6y² = 3·(x² + 2y²), then x y = (y/3)… no: x y = x·y from the squares.
    let comb = Fact::Combination {
        poly: v("x").pow(2).scale(&q(3, 1)).add(&v("y").pow(2).scale(&q(6, 1))),
        cofactors: vec![c(3)],
    };
    let sos3 = Fact::SumOfSquares { of: 1, weights: vec![q(3, 1), q(6, 1)], squares: vec![v("x"), v("y")] };
    let ok = IdealCertificate {
        facts: vec![comb.clone(), sos3.clone()],
        cofactors: vec![NPoly::zero(), NPoly::zero(), v("y"), NPoly::zero()],
    };
    check_with(src, "S.3", under(&["S.1"]), ok).expect("facts in sequence");
    let bad_comb = Fact::Combination { poly: v("x").pow(2), cofactors: vec![c(1)] };
    let bad = IdealCertificate { facts: vec![bad_comb], cofactors: vec![NPoly::zero(), v("y")] };
    let err = check_with(src, "S.3", under(&["S.1"]), bad).unwrap_err();
    assert!(err.contains("fact 1"), "{err}");
}

#[test]
fn failing_points_must_satisfy_the_hypotheses() {
    let src = "symbols x y\n(F.1) assume x = 1\n(F.2) x + y = 1\n";
    check(src, "F.2", 0, &[], fails(0, &[("x", 1), ("y", 1)])).expect("a counterexample on (F.1)");
    let err = check(src, "F.2", 0, &[], fails(0, &[("x", 2), ("y", 0)])).unwrap_err();
    assert!(err.contains("not on (F.1)"), "{err}");
    assert!(check(src, "F.2", 0, &[], fails(0, &[("x", 1), ("y", 0)])).unwrap_err().contains("agree"));
    // The hypothesis' symbols need values too, even where the claim does not mention them.
    let src2 = "symbols x y z\n(F.1) assume z = 1\n(F.2) x = y\n";
    assert!(check(src2, "F.2", 0, &[], fails(0, &[("x", 1), ("y", 2)])).unwrap_err().contains("`z`"));
    check(src2, "F.2", 0, &[], fails(0, &[("x", 1), ("y", 2), ("z", 1)])).expect("fails");
}

#[test]
fn a_point_on_a_claim_divisor_is_refused() {
    let src = "symbols x y\n(D.1) x / y = 1\n";
    check(src, "D.1", 0, &[], fails(0, &[("x", 2), ("y", 1)])).expect("2/1 ≠ 1");
    let err = check(src, "D.1", 0, &[], fails(0, &[("x", 2), ("y", 0)])).unwrap_err();
    assert!(err.contains("divisor"), "{err}");
}

#[test]
fn hypothesis_divisors_restrict_the_points_and_give_rabinowitsch_generators() {
    let src = "symbols x y\n(R.1) assume x y / y = 0\n(R.2) x = 0\n(R.3) x = 1\n";
    // x = t·(x y) − x·(t y − 1) with t = 1/y: only true where y ≠ 0.
    let t = rabinowitsch_name("R.1", 1);
    let cert = IdealCertificate { facts: vec![], cofactors: vec![v(&t), v("x").neg()] };
    check_with(src, "R.2", under(&["R.1"]), cert).expect("with the Rabinowitsch generator");
    let wrong = IdealCertificate { facts: vec![], cofactors: vec![v(&t), v("x")] };
    assert!(check_with(src, "R.2", under(&["R.1"]), wrong).is_err());
    // (R.3) fails at (0, 1); at (0, 0) the generator x y vanishes but the divisor y does too.
    check(src, "R.3", 0, &[], fails(0, &[("x", 0), ("y", 1)])).expect("fails");
    let err = check(src, "R.3", 0, &[], fails(0, &[("x", 0), ("y", 0)])).unwrap_err();
    assert!(err.contains("divisor of (R.1)"), "{err}");
    // The point cannot set the fresh variable itself.
    let mut point = vec![("x".to_string(), el(q(0, 1))), ("y".to_string(), el(q(1, 1)))];
    point.push((t, el(q(1, 1))));
    assert!(check(src, "R.3", 0, &[], Claimed::Fails { entry: 0, point, radicand: None }).is_err());
}

#[test]
fn zero_divisors_make_identities_vacuous_and_no_counterexample() {
    let src = "symbols x\n(Z.1) 0/0 = 1\n(Z.2) (x − x)⁻¹ (x − x) = x\n(Z.3) inv(x − x) = 0\n";
    for label in ["Z.1", "Z.2"] {
        let cert = check(src, label, 0, &[], Claimed::Holds).expect("the residual is zero");
        assert!(matches!(cert, Certificate::Identity { vacuous: true, .. }), "{label}: {cert:?}");
    }
    let err = check(src, "Z.1", 0, &[], fails(0, &[])).unwrap_err();
    assert!(err.contains("divisor"), "{err}");
    for x in [0, 1, 2] {
        assert!(check(src, "Z.2", 0, &[], fails(0, &[("x", x)])).unwrap_err().contains("divisor"));
        assert!(check(src, "Z.3", 0, &[], fails(0, &[("x", x)])).unwrap_err().contains("divisor"));
    }
}

#[test]
fn a_let_with_a_division_carries_its_divisor_into_the_claim() {
    let src = "symbols x y\nlet r = x / y\n(L.1) r y = x\n(L.2) r = x\n";
    let Certificate::Identity { divisors, .. } = check(src, "L.1", 0, &[], Claimed::Holds).unwrap() else {
        panic!()
    };
    assert_eq!(divisors, vec![v("y")]);
    assert!(check(src, "L.1", 0, &[], fails(0, &[("x", 1), ("y", 0)])).unwrap_err().contains("divisor"));
    check(src, "L.2", 0, &[], fails(0, &[("x", 1), ("y", 2)])).expect("1/2 ≠ 1");
    assert!(check(src, "L.2", 0, &[], fails(0, &[("x", 1), ("y", 0)])).unwrap_err().contains("divisor"));
    assert!(check(src, "L.2", 0, &[], Claimed::Holds).is_err());
}

#[test]
fn patterns_take_values_apart() {
    let src = "symbols a b c d\nlet p = (a, ⟨b c d⟩)\nlet (s, 𝐯) = p\nlet ⟨v1 v2 v3⟩ = 𝐯\n\
               (P.1) v2 = c\n(P.2) s = b\n(P.3) (s, 𝐯) = a + b i + c j + d k\n(P.4) p = 0\n";
    check(src, "P.1", 0, &[], Claimed::Holds).expect("v2 = c");
    assert!(check(src, "P.2", 0, &[], Claimed::Holds).is_err());
    check(src, "P.3", 0, &[], Claimed::Holds).expect("a scalar plus a quaternion");
    // `p = 0` compares with the zero quaternion.
    check(src, "P.4", 0, &[], fails(2, &[("a", 0), ("b", 0), ("c", 1), ("d", 0)])).expect("fails");
    let bad = "symbols a\nlet ⟨x y z⟩ = a\n(P.1) x = a\n";
    assert!(check(bad, "P.1", 0, &[], Claimed::Holds).unwrap_err().contains("pattern"));
}

const CHAINS: &str = include_str!("../../docs/examples/chains.versor");

#[test]
fn cross_chains_are_read_with_the_grouping_given() {
    // (𝐚 × 𝐛) × 𝐚 and 𝐚 × (𝐛 × 𝐚) are both (𝐚 • 𝐚) 𝐛 − (𝐚 • 𝐛) 𝐚.
    for pick in [0, 1] {
        check(CHAINS, "C.1", 0, &[pick], Claimed::Holds).expect("either grouping");
    }
    // (𝐚 × 𝐛) × 𝐜 = (𝐚 • 𝐜) 𝐛 − (𝐛 • 𝐜) 𝐚 holds; 𝐚 × (𝐛 × 𝐜) does not.
    check(CHAINS, "C.2", 0, &[0], Claimed::Holds).expect("left-nested");
    assert!(check(CHAINS, "C.2", 0, &[1], Claimed::Holds).is_err());
    let point =
        [("a1", 1), ("a2", 5), ("a3", 3), ("b1", -1), ("b2", -3), ("b3", 3), ("c1", 5), ("c2", 1), ("c3", 1)];
    check(CHAINS, "C.2", 0, &[1], fails(0, &point)).expect("the documented counterexample");
    assert!(check(CHAINS, "C.2", 0, &[0], fails(0, &point)).is_err());
    // The number of groupings must match the chains, and each must exist.
    assert!(check(CHAINS, "C.2", 0, &[], Claimed::Holds).is_err());
    assert!(check(CHAINS, "C.2", 0, &[0, 0], Claimed::Holds).is_err());
    assert!(check(CHAINS, "C.2", 0, &[2], Claimed::Holds).is_err());
}

#[test]
fn let_such_that_is_the_coefficient_matrix() {
    let src = "symbols a b c\nlet 𝐯 = ⟨a b c⟩\n(M.1) let M such that ⟨2a+b c a⟩ = M 𝐯\n\
               (M.2) M = [2 1 0; 0 0 1; 1 0 0]\n(M.3) M 𝐯 = ⟨2a+b c a⟩\n(M.4) det(M) = 1\n(M.5) trace(M) = 3\n";
    check(src, "M.2", 0, &[], Claimed::Holds).expect("the coefficients");
    check(src, "M.3", 0, &[], Claimed::Holds).expect("applied");
    check(src, "M.4", 0, &[], Claimed::Holds).expect("det M = 1");
    check(src, "M.5", 0, &[], fails(0, &[])).expect("trace M = 2");
    // Not linear: a square, a constant term, a denominator in 𝐯 (the engine accepts this one);
    // an unbracketed chain, which the engine silently reads left-nested in a `such that`.
    for lhs in ["⟨a² b c⟩", "⟨a b c+1⟩", "⟨a b c⟩ / a", "⟨1 2 3⟩ × ⟨3 2 1⟩ × 𝐯"] {
        let bad = format!("symbols a b c\nlet 𝐯 = ⟨a b c⟩\nlet M such that {lhs} = M 𝐯\n(M.2) M = I\n");
        assert!(check(&bad, "M.2", 0, &[], Claimed::Holds).is_err(), "{lhs}");
    }
}

#[test]
fn what_cannot_be_evaluated_is_an_error() {
    let cases = [
        "symbols q\n(T.1) q × q = q\n",
        "symbols a\n(T.1) b = a\n",
        "symbols a\n(T.1) ⟨a a a⟩ + (a, ⟨a a a⟩) = a\n",
        "symbols a\nlet x = y\nlet y = x\n(T.1) x = a\n",
        "symbols a\nlet x = a\nlet x = 2a\n(T.1) x = a\n",
        "symbols a\n(T.1) |a| = a\n",
        "symbols a\n(T.1) ⟨a a a⟩ = a\n",
    ];
    for src in cases {
        assert!(check(src, "T.1", 0, &[], Claimed::Holds).is_err(), "{src}");
    }
}

#[test]
fn certificates_serialise_as_strings() {
    let cert = check(CIRCLE, "H.3", 0, &[], under(&["H.1"])).unwrap();
    let json = serde_json::to_string(&cert).unwrap();
    assert!(json.contains("\"Ideal\"") && json.contains("c^2"), "{json}");
    let sos = Fact::SumOfSquares { of: 0, weights: vec![q(1, 2)], squares: vec![v("x")] };
    assert_eq!(serde_json::to_value(&sos).unwrap()["SumOfSquares"]["weights"][0], "1/2");
    let point = check(
        "symbols x\n(P.1) x = 1\n",
        "P.1",
        0,
        &[],
        Claimed::Fails { entry: 0, point: vec![("x".into(), el(q(1, 3)))], radicand: None },
    )
    .unwrap();
    assert!(serde_json::to_string(&point).unwrap().contains("1/3"));
}

#[test]
fn the_groebner_oracle_finds_what_division_cannot() {
    // y² − x = x·(x y − 1) − y·(x² − y): not a division by the generators in any of the orders.
    let src = "symbols x y\n(G.1) assume x² = y\n(G.2) assume x y = 1\n(G.3) y² = x\n";
    let (file, ctx) = setup(src);
    let s = stmt_of(file, "G.3");
    let claimed = under(&["G.1", "G.2"]);
    let err = ctx.check_link(s, 0, &[], &claimed, &mut Division::default()).unwrap_err();
    assert!(err.contains("no certificate"), "{err}");
    let cert = ctx.check_link(s, 0, &[], &claimed, &mut Groebner::default()).expect("Buchberger");
    let Certificate::Ideal { entries, .. } = cert else { panic!() };
    assert_eq!(entries.len(), 1);
    // Under one of them only, there is no certificate.
    assert!(ctx.check_link(s, 0, &[], &under(&["G.2"]), &mut Groebner::default()).is_err());
}

#[test]
fn every_coefficient_mutant_of_a38_is_refused() {
    let at = ANNEX.find("(A.38) R = [").expect("(A.38)");
    let end = at + ANNEX[at..].find(']').expect("end of the matrix");
    let mut mutants = 0;
    for (k, ch) in ANNEX[at..end].char_indices().filter(|(k, _)| *k > "(A.38) R = [".len()) {
        let Some(swap) = (match ch {
            '2' => Some("3"),
            '+' => Some("-"),
            '−' => Some("+"),
            _ => None,
        }) else {
            continue;
        };
        let pos = at + k;
        let src = format!("{}{swap}{}", &ANNEX[..pos], &ANNEX[pos + ch.len_utf8()..]);
        let (file, diags) = parse(&src, &Limits::default());
        if !diags.is_empty() {
            continue;
        }
        let ctx = Context::new(&file, &src).unwrap();
        let s = stmt_of(&file, "A.38");
        for claimed in [Claimed::Holds, under(&["A.4"]), under(&["A.4", "A.7"])] {
            let got = ctx.check_link(s, 0, &[], &claimed, &mut Groebner::default());
            assert!(got.is_err(), "mutant at byte {pos} ({ch} → {swap}) accepted as {claimed:?}");
        }
        mutants += 1;
    }
    assert!(mutants >= 20, "{mutants} mutants");
}

#[test]
fn explosive_input_is_an_error_not_a_hang() {
    let src =
        "symbols a b c d e f\n(X.1) (a + b + c + d + e + f + 1)^64 = 0\n(X.2) (a + b)^2 = a^2 + 2a b + b^2\n";
    let err = check(src, "X.1", 0, &[], Claimed::Holds).unwrap_err();
    assert!(err.contains("too large"), "{err}");
    check(src, "X.2", 0, &[], Claimed::Holds).expect("small powers are fine");
}

/// Every input the replay fuzzer kept: each link re-checked under each verdict kind, with no
/// panic (errors are expected: most inputs are malformed).
#[test]
fn the_replay_corpus_never_panics_the_rechecker() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/replay");
    let mut files: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    let mut links = 0;
    for path in files {
        let Ok(src) = String::from_utf8(std::fs::read(&path).unwrap()) else { continue };
        let outcome = std::panic::catch_unwind(|| {
            let (file, _) = parse(&src, &Limits::default());
            let Ok(ctx) = Context::new(&file, &src) else { return 0 };
            let labels: Vec<String> =
                file.stmts.iter().filter_map(|s| Some(s.label.as_ref()?.text.clone())).collect();
            let mut n = 0;
            for (i, s) in file.stmts.iter().enumerate() {
                let chain = match &s.kind {
                    ast::StmtKind::Claim(c) | ast::StmtKind::Let { chain: c, .. } => c.len(),
                    ast::StmtKind::Erratum(e) => match &e.reading.kind {
                        ast::StmtKind::Claim(c) | ast::StmtKind::Let { chain: c, .. } => c.len(),
                        _ => 0,
                    },
                    _ => 0,
                };
                for w in 0..chain.saturating_sub(1) {
                    for picks in [vec![], vec![0], vec![1, 0]] {
                        for claimed in [Claimed::Holds, Claimed::HoldsUnder(labels.clone()), fails(0, &[])] {
                            let _ = ctx.check_link(i, w, &picks, &claimed, &mut Division { max_steps: 1000 });
                        }
                    }
                    n += 1;
                }
            }
            n
        });
        links += outcome.unwrap_or_else(|_| panic!("{} panicked the re-checker", path.display()));
    }
    assert!(links > 100, "{links} links");
}

#[test]
fn points_in_a_quadratic_field_are_checked_exactly() {
    // At gimbal lock c = s = ±√2/2: no rational point, but an exact one in Q(√2).
    let src = "symbols c s\n(G.1) assume c^2 + s^2 = 1\n(G.2) assume c = s\n(G.3) c = 0\n";
    let half_root = |sign: i64| Elem { a: q(0, 1), b: q(sign, 2) };
    let at = |c: Elem, s: Elem, d: i64| Claimed::Fails {
        entry: 0,
        point: vec![("c".to_string(), c), ("s".to_string(), s)],
        radicand: Some(q(d, 1)),
    };
    let cert = check(src, "G.3", 0, &[], at(half_root(1), half_root(1), 2)).expect("fails at √2/2");
    let json = serde_json::to_string(&cert).unwrap();
    assert!(json.contains("√2"), "{json}");
    // √4 = 2 is rational: a + b√4 = 0 would not mean a = b = 0, so the radicand is refused.
    let err = check(src, "G.3", 0, &[], at(half_root(1), half_root(1), 4)).unwrap_err();
    assert!(err.contains("square"), "{err}");
    // In Q(√3) the same coordinates are off the circle; with opposite signs off c = s.
    let err = check(src, "G.3", 0, &[], at(half_root(1), half_root(1), 3)).unwrap_err();
    assert!(err.contains("(G.1)"), "{err}");
    let err = check(src, "G.3", 0, &[], at(half_root(1), half_root(-1), 2)).unwrap_err();
    assert!(err.contains("(G.2)"), "{err}");
    // A negative radicand would not be a real point.
    assert!(check(src, "G.3", 0, &[], at(half_root(1), half_root(1), -2)).is_err());
}
