//! Derivatives: `∂(f)/∂x`, `∂R/∂q`, `d(f)/d(x)` and `jacobian(f, q)` (docs/language.md,
//! "Derivatives").
//!
//! A derivative is the derivative of the expression as written, every symbol independent, at the
//! real points where every divisor of it is nonzero; hypotheses never enter. The textbook
//! derivatives below must hold (and be re-checked by the independent checker, which has its own
//! derivative), the false ones must fail with a counterexample, and every reading a text could
//! take two ways, or a variable that is no symbol, must be a located error.

use versor_engine::check::Verdict;
use versor_engine::{Limits, Replay, replay};

fn run(src: &str) -> Replay {
    replay("derivatives.versor", src, &Limits::default())
}

/// The worst verdict of claim `label`, if it has one.
fn verdict<'r>(r: &'r Replay, label: &str) -> Option<&'r Verdict> {
    let item = r.item(label)?;
    item.links.iter().map(|l| &l.verdict).max_by_key(|v| v.severity())
}

/// No disagreement between the engine and the re-checker, and every link that holds (or fails)
/// carries the re-checker's certificate.
fn certified(r: &Replay) {
    assert!(r.diagnostics.iter().all(|d| d.code != "internal"), "{:#?}", r.diagnostics);
    for item in &r.items {
        for link in &item.links {
            if link.verdict.holds() || matches!(link.verdict, Verdict::Fails(_)) {
                assert!(
                    !link.certificates.is_empty() && link.certificates.iter().all(Option::is_some),
                    "({:?}) is not re-checked: {:?}",
                    item.label,
                    link.verdict
                );
            }
        }
    }
}

/// Every claim of `src` holds, each re-checked, with no error.
fn verifies(src: &str) -> Replay {
    let r = run(src);
    let errors: Vec<_> = r.diagnostics.iter().filter(|d| d.is_error()).collect();
    assert!(errors.is_empty(), "{src}\n{errors:#?}");
    assert!(r.verified(), "{src}\n{}", versor_engine::report::text::render(&r, false));
    certified(&r);
    r
}

/// Claim `label` holds identically (no hypothesis), re-checked.
fn holds_identically(r: &Replay, label: &str) {
    assert_eq!(verdict(r, label), Some(&Verdict::Holds), "({label}): {:#?}", r.diagnostics);
}

/// Claim `label` of `src` FAILS, with a counterexample re-checked exactly.
fn fails(src: &str, label: &str) -> Replay {
    let r = run(src);
    match verdict(&r, label) {
        Some(Verdict::Fails(f)) => assert_ne!(f.lhs_value, f.rhs_value, "({label}): not a counterexample"),
        v => panic!("({label}) must fail: {v:?}\n{src}\n{:#?}", r.diagnostics),
    }
    assert!(!r.verified());
    certified(&r);
    r
}

/// `src` has an error `code` whose message contains `needle`, at `line:col`, and claim `label`
/// does not hold.
fn refused(src: &str, label: &str, code: &str, needle: &str, line_col: (usize, usize)) {
    let r = run(src);
    let d = r
        .diagnostics
        .iter()
        .find(|d| d.is_error() && d.code == code && d.message.contains(needle))
        .unwrap_or_else(|| {
            panic!("no `{code}` error containing {needle:?} for {src:?}; got {:#?}", r.diagnostics)
        });
    assert_eq!(d.span.line_col(src), line_col, "{src:?}: {d:?}");
    assert!(!r.verified(), "{src}");
    assert!(verdict(&r, label).is_none_or(|v| !v.holds()), "({label}) must not hold: {src}");
    assert!(r.diagnostics.iter().all(|d| d.code != "internal"), "{:#?}", r.diagnostics);
}

const Q: &str = "symbols w x y z pw px py pz ax ay az\n\
                 let q = (w, ⟨x y z⟩)\nlet 𝐯 = ⟨x y z⟩\nlet p = (pw, ⟨px py pz⟩)\nlet a = ⟨ax ay az⟩\n";

/// Solà's R{q} in homogeneous form, (A.38): a rotation matrix times |q|².
const R: &str = "let R((qw, ⟨qx qy qz⟩)) = [qw² + qx² − qy² − qz²  2(qx qy − qw qz)  2(qx qz + qw qy);\
 2(qx qy + qw qz)  qw² − qx² + qy² − qz²  2(qy qz − qw qx);  2(qx qz − qw qy)  2(qy qz + qw qx)  qw² − qx² − qy² + qz²]\n";

/// The same matrix in unit form: equal to R where |q| = 1, and nowhere else.
const RU: &str = "let Ru((qw, ⟨qx qy qz⟩)) = [1 − 2(qy² + qz²)  2(qx qy − qw qz)  2(qx qz + qw qy);\
 2(qx qy + qw qz)  1 − 2(qx² + qz²)  2(qy qz − qw qx);  2(qx qz − qw qy)  2(qy qz + qw qx)  1 − 2(qx² + qy²)]\n";

/// Solà's ∂(q a q*)/∂q, (J.1) of the brief: the Jacobian of the rotated vector by q.
const SOLA: &str = "2 [(w a + 𝐯 × a)  ((𝐯 • a) I + outer(𝐯, a) − outer(a, 𝐯) − w skew(a))]";

// ---------------------------------------------------------------------------------------------
// Textbook derivatives that hold.

#[test]
fn polynomials_in_every_notation() {
    let r = verifies(
        "symbols x y\n\
         (D.1) ∂(x^3 y + 2 x)/∂x = 3 x^2 y + 2\n\
         (D.2) ∂(x^3 y + 2 x)/∂y = x^3\n\
         (D.3) d(x^2 y − y^3)/d(y) = x^2 − 3 y^2\n\
         (D.4) ∂(x^3)/∂(x) = 3 x²\n\
         (D.5) ∂(7)/∂x = 0\n\
         (D.6) ∂(∂(x^3 y^2)/∂x)/∂y = ∂(∂(x^3 y^2)/∂y)/∂x = 6 x^2 y\n\
         (D.7) ∂(∂(x^4)/∂x)/∂x = 12 x^2\n\
         (D.8) 2 ∂(x y)/∂x − ∂(x^2)/∂x = 2 y − 2 x\n\
         (D.9) jacobian(⟨(x^2) y⟩, x) = ∂(⟨(x^2) y⟩)/∂x = ⟨(2 x) 0⟩\n",
    );
    for label in ["D.1", "D.2", "D.3", "D.4", "D.5", "D.6", "D.7", "D.8", "D.9"] {
        holds_identically(&r, label);
    }
}

#[test]
fn a_name_whose_value_is_a_symbol_may_be_differentiated_and_by() {
    let r = verifies("symbols x y\nlet f = x^2 y\nlet u = x\n(D.1) ∂f/∂x = 2 x y\n(D.2) ∂f/∂u = 2 x y\n");
    holds_identically(&r, "D.1");
    holds_identically(&r, "D.2");
}

#[test]
fn rational_functions_by_the_quotient_rule_with_their_side_conditions() {
    let r = verifies(
        "symbols x y\n\
         (D.1) x^2 ∂(1/x)/∂x = −1\n\
         (D.2) ∂(x/(x + y))/∂x = y/(x + y)^2\n\
         (D.3) ∂(x/y)/∂x = 1/y\n\
         (D.4) ∂((x^2 − 1)/(x − 1))/∂x = 1\n",
    );
    let conds = |l: &str| r.item(l).unwrap().links[0].side_conditions.clone();
    // A derivative is defined where f is: its only divisor is f's.
    assert_eq!(conds("D.1"), ["x ≠ 0"]);
    // The right side's divisors, as written, are its own.
    assert_eq!(conds("D.2"), ["(x + y) ≠ 0", "(x + y)^2 ≠ 0"]);
    assert_eq!(conds("D.3"), ["y ≠ 0"]);
    assert_eq!(conds("D.4"), ["(x − 1) ≠ 0"]);
    let text = versor_engine::report::text::render(&r, false);
    assert!(text.contains("holds where x ≠ 0"), "{text}");
}

#[test]
fn the_product_rule_on_quaternions() {
    let r = verifies(
        "symbols t a b c d e f w x y z\n\
         let P = (a + b t, ⟨(c t^2) d t⟩)\n\
         let Q = (t^3, ⟨e (f t) 1⟩)\n\
         let q = (w, ⟨x y z⟩)\n\
         (D.1) ∂(P ∘ Q)/∂t = ∂P/∂t ∘ Q + P ∘ ∂Q/∂t\n\
         (D.2) ∂(q̄ ∘ q)/∂w = 2 w\n\
         (D.3) ∂(q ∘ q)/∂x = 2 (−x, ⟨w 0 0⟩)\n\
         (D.4) ∂(q⁻¹)/∂w = −q⁻¹ ∘ q⁻¹\n",
    );
    holds_identically(&r, "D.1");
    let conds = r.item("D.4").unwrap().links[0].side_conditions.clone();
    assert_eq!(conds, ["q ≠ 0"]);
}

#[test]
fn jacobians_of_the_product_are_the_right_and_left_matrices() {
    // q ∘ p = [p]R q = [q]L p (Solà, eqs. 17-18), so ∂(q ∘ p)/∂q = [p]R and ∂(q ∘ p)/∂p = [q]L,
    // written out as 4×4 literals (entries scalar first).
    let src = format!(
        "{Q}\
         (J.1) jacobian(q ∘ p, q) = [pw −px −py −pz; px pw pz −py; py −pz pw px; pz py −px pw]\n\
         (J.2) jacobian(q ∘ p, p) = [w −x −y −z; x w −z y; y z w −x; z −y x w]\n\
         (J.3) ∂(q ∘ p)/∂q = jacobian(q ∘ p, q)\n\
         (J.4) jacobian(x^2 y, ⟨x y⟩) = [(2 x y) x^2]\n\
         (J.5) jacobian(|q|², q) = 2 [w x y z]\n\
         (J.6) jacobian(𝐯 × a, 𝐯) = −skew(a)\n\
         (J.7) jacobian(𝐯 × a, a) = skew(𝐯)\n"
    );
    let r = verifies(&src);
    for label in ["J.1", "J.2", "J.3", "J.4", "J.5", "J.6", "J.7"] {
        holds_identically(&r, label);
    }
}

#[test]
fn solas_jacobian_of_the_rotated_vector() {
    let src = format!(
        "{Q}{R}\
         (J.1) jacobian(vec(q ∘ (0, a) ∘ q̄), q) = {SOLA}\n\
         (J.2) ∂(R(q) a)/∂q = {SOLA}\n\
         (J.3) jacobian(R(q) a, a) = R(q)\n\
         (J.4) ∂(R(q))/∂w = 2 [w (−z) y; z w (−x); (−y) x w]\n"
    );
    let r = verifies(&src);
    for label in ["J.1", "J.2", "J.3", "J.4"] {
        holds_identically(&r, label);
    }
}

#[test]
fn derivatives_by_an_angle_follow_the_chain_rule() {
    let r = verifies(
        "symbols θ\n\
         (G.1) ∂(cos θ)/∂θ = −sin θ\n\
         (G.2) d(sin(θ/2))/d(θ) = cos(θ/2)/2\n\
         (G.3) ∂(sin θ cos θ)/∂θ = cos²θ − sin²θ\n\
         (G.4) ∂(cos²θ + sin²θ)/∂θ = 0\n\
         (G.5) ∂(∂(sin θ)/∂θ)/∂θ = −sin θ\n",
    );
    for label in ["G.1", "G.2", "G.3", "G.4", "G.5"] {
        holds_identically(&r, label);
    }
}

#[test]
fn the_rotation_about_z_and_tan() {
    let r = verifies(
        "symbols θ\n\
         let Rz = [cos θ −sin θ 0; sin θ cos θ 0; 0 0 1]\n\
         (G.1) ∂Rz/∂θ = skew(⟨0 0 1⟩) Rz\n\
         (G.2) d(tan θ)/d(θ) = 1 + tan²θ\n\
         (G.3) ∂(tan θ)/∂θ cos²θ = 1\n",
    );
    holds_identically(&r, "G.1");
    holds_identically(&r, "G.2");
    let conds = r.item("G.2").unwrap().links[0].side_conditions.clone();
    assert_eq!(conds, ["cos θ ≠ 0"]);
    // 1/cos²θ only on the circle: the built-in hypothesis is named.
    assert_eq!(verdict(&r, "G.3"), Some(&Verdict::HoldsUnder(vec!["cos²θ + sin²θ = 1".into()])));
}

// ---------------------------------------------------------------------------------------------
// False statements that must fail.

#[test]
fn a_wrong_sign_or_factor_fails() {
    fails("symbols x y\n(D.1) ∂(x^3 y)/∂x = −3 x^2 y\n", "D.1");
    fails("symbols x y\n(D.1) ∂(x^3 y)/∂x = 6 x^2 y\n", "D.1");
    fails("symbols x y\n(D.1) ∂(x/y)/∂y = x/y^2\n", "D.1");
    fails("symbols x\n(D.1) ∂(1/x)/∂x = 1/x^2\n", "D.1");
    // The Jacobian of the rotated vector, a factor 2 off and one sign wrong.
    let half = SOLA.replacen("2 [", "[", 1);
    fails(&format!("{Q}(J.1) jacobian(vec(q ∘ (0, a) ∘ q̄), q) = {half}\n"), "J.1");
    let sign = SOLA.replacen("− w skew(a)", "+ w skew(a)", 1);
    fails(&format!("{Q}(J.1) jacobian(vec(q ∘ (0, a) ∘ q̄), q) = {sign}\n"), "J.1");
    // [q]L for [p]R: the factors' roles exchanged.
    fails(&format!("{Q}(J.1) jacobian(q ∘ p, q) = [w −x −y −z; x w −z y; y z w −x; z −y x w]\n"), "J.1");
}

#[test]
fn hypotheses_never_enter_a_derivative() {
    // s² − 2 is 0 where s² = 2, but its derivative 2s is not.
    let r = fails("symbols s\n(H.1) assume s^2 = 2\n(D.1) ∂(s^2 − 2)/∂s = 0\n", "D.1");
    let Some(Verdict::Fails(f)) = verdict(&r, "D.1") else { unreachable!() };
    // The counterexample is a point of the hypothesis: s = ±√2.
    assert!(f.point.iter().all(|(_, x)| x.d.as_ref().is_some_and(|d| d.to_string() == "2")), "{:?}", f.point);
    let src = "symbols x y\n(H.1) assume x y = 1\n(D.1) ∂(x y − 1)/∂x = 0\n(D.2) ∂(x y)/∂x = y\n";
    let r = fails(src, "D.1");
    holds_identically(&r, "D.2");
    // A definition equal to a constant under the hypothesis is differentiated as written.
    fails("symbols x y\n(H.1) assume x = y\nlet u = x − y\n(D.1) ∂u/∂x = 0\n", "D.1");
}

#[test]
fn expressions_equal_under_the_unit_norm_have_different_jacobians() {
    let src = format!(
        "{Q}{R}{RU}(H.1) assume w² + x² + y² + z² = 1\n\
         (D.1) Ru(q) = R(q)\n\
         (D.2) ∂(Ru(q) a)/∂q = ∂(R(q) a)/∂q\n\
         (D.3) ∂(Ru(q) a)/∂q = {SOLA}\n\
         (D.4) ∂(R(q) a)/∂q = {SOLA}\n"
    );
    let r = fails(&src, "D.2");
    assert_eq!(verdict(&r, "D.1"), Some(&Verdict::HoldsUnder(vec!["H.1".into()])));
    assert!(matches!(verdict(&r, "D.3"), Some(Verdict::Fails(_))), "{:?}", verdict(&r, "D.3"));
    holds_identically(&r, "D.4");
}

#[test]
fn an_angle_is_not_differentiated_as_if_its_atoms_were_independent() {
    let r = fails("symbols θ\n(G.1) ∂(cos θ)/∂θ = sin θ\n(G.2) ∂(cos²θ + sin²θ)/∂θ = 0\n", "G.1");
    holds_identically(&r, "G.2");
    let Some(Verdict::Fails(f)) = verdict(&r, "G.1") else { unreachable!() };
    assert_eq!(r.vars, ["cos θ", "sin θ"]);
    // The point is on the circle.
    let (c, s) = (f.full_point[0].as_rational().unwrap(), f.full_point[1].as_rational().unwrap());
    let mut n = c.clone();
    n *= c;
    let mut s2 = s.clone();
    s2 *= s;
    n += &s2;
    assert!(n.is_one(), "({c}, {s}) is off the circle");
    let text = versor_engine::report::text::render(&r, false);
    assert!(text.contains("the angles there: θ ≈"), "{text}");
    // By the half angle too.
    fails("symbols θ\n(G.1) d(sin(θ/2))/d(θ) = cos(θ/2)\n", "G.1");
    fails(
        "symbols θ\nlet Rz = [cos θ −sin θ 0; sin θ cos θ 0; 0 0 1]\n(G.1) ∂Rz/∂θ = skew(⟨0 0 1⟩)ᵀ Rz\n",
        "G.1",
    );
}

// ---------------------------------------------------------------------------------------------
// Errors: what one may not differentiate by, and readings a text could take two ways.

#[test]
fn one_differentiates_by_symbols_only() {
    refused("symbols x\n(D.1) ∂(x^2)/∂(2x) = 1\n", "D.1", "syntax", "the name to differentiate by", (2, 16));
    refused(
        "symbols x\nlet u = 2 x\n(D.1) ∂(x^2)/∂u = x\n",
        "D.1",
        "type",
        "cannot differentiate by `u`: it is not a symbol",
        (3, 15),
    );
    refused(
        "symbols x y\n(D.1) jacobian(x y, ⟨x x y⟩) = [y x 0]\n",
        "D.1",
        "type",
        "the symbol `x` is two of its entries",
        (2, 21),
    );
    refused(
        "symbols x\n(D.1) ∂(x)/∂i = 0\n",
        "D.1",
        "type",
        "cannot differentiate by `i`: its scalar part is not a symbol",
        (2, 13),
    );
    refused(
        "symbols x y\nlet M = [x y; y x]\n(D.1) ∂(x)/∂M = 0\n",
        "D.1",
        "type",
        "cannot differentiate by `M`: it is a 2×2 matrix",
        (3, 13),
    );
    refused(
        "symbols x y\n(D.1) jacobian(x y, ⟨x (y + 1)⟩) = [y x]\n",
        "D.1",
        "type",
        "component 2 is not a symbol",
        (2, 21),
    );
}

#[test]
fn d_is_a_derivative_only_where_it_is_no_name() {
    refused(
        "symbols d x\n(D.1) d(x^2)/d(x) = 2 x\n",
        "D.1",
        "name",
        "`d(…)/d(…)` reads as a derivative, but `d` is also a name of this file",
        (2, 7),
    );
    // A function `d` of the file: the application d(x²)/d(x) = x.
    let r = run("symbols x\nlet d(t) = t\n(D.1) d(x^2)/d(x) = x\n(D.2) d(x^2)/d(x) = 2 x\n");
    assert!(verdict(&r, "D.1").is_some_and(Verdict::holds), "{:#?}", r.diagnostics);
    assert!(matches!(verdict(&r, "D.2"), Some(Verdict::Fails(_))));
    certified(&r);
}

#[test]
fn the_jacobian_of_a_matrix_by_a_vector_is_an_error() {
    refused(
        "symbols x y\n(D.1) jacobian([x y], ⟨x y⟩) = 0\n",
        "D.1",
        "type",
        "the Jacobian of a row 2-vector by the 2 entries of `⟨x y⟩` is not a matrix",
        (2, 7),
    );
    refused(
        &format!("{Q}{R}(D.1) jacobian(R(q), q) = 0\n"),
        "D.1",
        "type",
        "the Jacobian of a matrix by the 4 entries of `q` is not a matrix",
        (7, 7),
    );
    refused(&format!("{Q}{R}(D.1) ∂(R(q))/∂q = 0\n"), "D.1", "type", "is not a matrix", (7, 7));
}

#[test]
fn a_transposed_jacobian_is_a_kind_error() {
    // ∂(q a q*)/∂q is 3×4: the 4×3 transpose is another kind, never compared entry by entry.
    refused(
        &format!("{Q}(J.1) jacobian(vec(q ∘ (0, a) ∘ q̄), q) = ({SOLA})ᵀ\n"),
        "J.1",
        "type",
        "the two sides are of different kinds: a 3×4 matrix and a 4×3 matrix",
        (6, 7),
    );
}

#[test]
fn jacobian_takes_two_arguments() {
    refused(
        "symbols x\n(D.1) jacobian(x^2) = 2 x\n",
        "D.1",
        "syntax",
        "`jacobian` takes two arguments, not 1",
        (2, 7),
    );
    refused(
        "symbols x y\n(D.1) jacobian(x, ⟨x y⟩, y) = [1 0]\n",
        "D.1",
        "syntax",
        "`jacobian` takes two arguments, not 3",
        (2, 7),
    );
}

#[test]
fn higher_orders_and_powers_are_written_as_nested_derivatives() {
    refused(
        "symbols x\n(D.1) ∂²(x^3)/∂x² = 6 x\n",
        "D.1",
        "syntax",
        "a higher derivative is written as derivatives of derivatives",
        (2, 8),
    );
    refused(
        "symbols x\n(D.1) ∂(x^3)/∂x² = 6 x\n",
        "D.1",
        "syntax",
        "a power or transpose written on the name differentiated by",
        (2, 15),
    );
    // Bracketed, the name reads the same way: ∂f/∂(x)² is as often the second derivative.
    refused(
        "symbols x\n(D.1) ∂(x^3)/∂(x)² = 9 x^4\n",
        "D.1",
        "syntax",
        "a power or transpose written on the name differentiated by",
        (2, 16),
    );
    refused(
        "symbols x\n(D.1) d(x^3)/d(x)^2 = 9 x^4\n",
        "D.1",
        "syntax",
        "a power or transpose written on the name differentiated by",
        (2, 16),
    );
    refused(
        "symbols x\nlet f = x^3\n(D.1) ∂/∂x f = 3 x^2\n",
        "D.1",
        "syntax",
        "`∂/∂x` before an expression is not read",
        (3, 7),
    );
    refused(
        "symbols x\nlet f(t) = t^3\n(D.1) ∂f(x)/∂x = 3 x^2\n",
        "D.1",
        "syntax",
        "bracket the expression to differentiate",
        (3, 8),
    );
    // A power of the derivative is written around it.
    let r = verifies("symbols x\n(D.1) (∂(x^3)/∂x)² = 9 x^4\n");
    holds_identically(&r, "D.1");
}

#[test]
fn a_derivative_by_an_angle_is_refused_where_the_angle_is_a_component() {
    // An angle appears only inside cos, sin and tan: differentiate by it alone, `∂(f)/∂θ`.
    refused(
        "symbols θ x\n(G.1) jacobian(cos θ, ⟨θ x⟩) = [(−sin θ) 0]\n",
        "G.1",
        "type",
        "`θ` is an angle here",
        (2, 24),
    );
}

#[test]
fn a_function_body_holds_no_derivative() {
    // Substituting first and differentiating after would read g(y) = ∂(y·y)/∂y = 2y, where
    // g(x) = ∂(x y)/∂x = y: a derivative in a body is refused, by a parameter or by a symbol.
    refused(
        "symbols x y\nlet g(t) = ∂(t y)/∂t\n(D.1) g(y) = 2 y\n",
        "D.1",
        "type",
        "a function body cannot hold a derivative",
        (2, 12),
    );
    refused(
        "symbols x y\nlet g(t) = ∂(t y)/∂y\n(D.1) g(y) = 2 y\n",
        "D.1",
        "type",
        "a function body cannot hold a derivative",
        (2, 12),
    );
    refused(
        "symbols x y\nlet g(t) = jacobian(t y, ⟨x y⟩)\n(D.1) g(x) = [y x]\n",
        "D.1",
        "type",
        "a function body cannot hold a derivative",
        (2, 12),
    );
}

// ---------------------------------------------------------------------------------------------
// Mutants: one token changed in each verifying claim, and none may still verify.

const CLAIMS: &str = "symbols x y θ\n\
                      (M.1) ∂(x^3 y)/∂x = 3 x^2 y\n\
                      (M.2) ∂(x/(x + y))/∂x = y/(x + y)^2\n\
                      (M.3) d(x^2 y − y^3)/d(y) = x^2 − 3 y^2\n\
                      (M.4) ∂(cos θ)/∂θ = −sin θ\n\
                      (M.5) ∂(sin θ cos θ)/∂θ = cos²θ − sin²θ\n\
                      (M.6) jacobian(x^2 y, ⟨x y⟩) = [(2 x y) x^2]\n\
                      (M.7) ∂(sin(θ/2))/∂θ = ½ cos(θ/2)\n";

/// Mutants of one claim line: each sign flipped, each unary minus dropped, each coefficient 2 or
/// 3 changed, ½ for ⅓, cos for sin and back, the variable differentiated by for another symbol.
fn mutants(line: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    let mut push = |desc: String, s: String| {
        if s != line && !out.iter().any(|(_, t)| *t == s) {
            out.push((desc, s));
        }
    };
    let chars: Vec<(usize, char)> = line.char_indices().collect();
    for (k, &(i, c)) in chars.iter().enumerate() {
        let prev = if k > 0 { Some(chars[k - 1].1) } else { None };
        let next = chars.get(k + 1).map(|x| x.1);
        let at = |repl: &str| format!("{}{}{}", &line[..i], repl, &line[i + c.len_utf8()..]);
        match c {
            '+' => push(format!("+→− at {i}"), at("−")),
            '−' if next == Some(' ') => push(format!("−→+ at {i}"), at("+")),
            '−' => push(format!("drop unary − at {i}"), at("")),
            '2' | '3' if !prev.is_some_and(|p| p.is_alphanumeric() || p == '^' || p == '.' || p == '/') => {
                push(format!("{c}→4 at {i}"), at("4"));
                push(format!("{c}→1 at {i}"), at("1"));
            }
            '½' => push(format!("½→⅓ at {i}"), at("⅓")),
            _ => {}
        }
    }
    for (from, to) in [("cos", "sin"), ("sin", "cos")] {
        for (i, _) in line.match_indices(from) {
            push(format!("{from}→{to} at {i}"), format!("{}{to}{}", &line[..i], &line[i + from.len()..]));
        }
    }
    // The variable: `/∂x`, `/d(y)` and the vector of a Jacobian, for each other symbol.
    for (pat, close) in [("/∂", ""), ("/d(", ")")] {
        for (i, _) in line.match_indices(pat) {
            let start = i + pat.len();
            let name: String = line[start..].chars().take_while(|c| c.is_alphanumeric()).collect();
            for other in ["x", "y", "θ"].into_iter().filter(|o| *o != name) {
                let end = start + name.len();
                push(
                    format!("by {other} for {name}"),
                    format!("{}{other}{close}{}", &line[..start], &line[end + close.len()..]),
                );
            }
        }
    }
    if let Some(i) = line.find("⟨x y⟩") {
        push("the Jacobian's variables exchanged".into(), line.replacen("⟨x y⟩", "⟨y x⟩", 1));
        let _ = i;
    }
    out
}

#[test]
fn every_derivative_claim_rejects_its_mutants() {
    let original = verifies(CLAIMS);
    let lines: Vec<&str> = CLAIMS.lines().collect();
    let mut total = 0;
    let mut caught = 0;
    for (n, line) in lines.iter().enumerate().filter(|(_, l)| l.starts_with("(M.")) {
        let label = &line[1..4];
        assert!(original.item(label).is_some(), "no ({label})");
        let ms = mutants(line);
        assert!(ms.len() >= 3, "({label}) has too few mutants: {ms:?}");
        for (desc, text) in ms {
            let mut mutated: Vec<&str> = lines.clone();
            mutated[n] = &text;
            let src = mutated.join("\n") + "\n";
            let r = run(&src);
            total += 1;
            let v = verdict(&r, label);
            assert!(
                v.is_none_or(|v| !v.holds()),
                "({label}) {desc} still holds: {text}\n{}",
                versor_engine::report::text::render(&r, false)
            );
            assert!(
                r.diagnostics.iter().all(|d| d.code != "internal"),
                "({label}) {desc}: {:#?}",
                r.diagnostics
            );
            if let Some(Verdict::Fails(f)) = v {
                assert_ne!(f.lhs_value, f.rhs_value, "({label}) {desc}: not a counterexample");
                caught += 1;
            }
        }
    }
    // Most mutants are caught by a counterexample, not merely by an error.
    assert!(total >= 30 && caught * 3 > total * 2, "{caught} of {total} caught");
}
