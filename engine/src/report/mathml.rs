//! Presentation MathML from the syntax tree (the tree [`super::markdown::expr_latex`] walks), and
//! from exact polynomials, for the HTML document: browsers typeset it natively, so the page needs
//! no script and no network.
//!
//! Every function returns exactly one MathML element (an `<mrow>` when there are several parts),
//! so results nest anywhere a single child is required (`<msup>`, `<mfrac>`, …). All text from the
//! file goes through [`escape`]: names and numbers are canonical after lexing, but a renderer
//! should not rely on that.

use crate::algebra::{Monomial, Poly, Rational};
use crate::syntax::ast::{BinOp, DiffNotation, Expr, ExprKind, Pattern, Stmt, StmtKind};

/// Escapes text for HTML and XML content and attribute values; control characters other than
/// tab and newline become U+FFFD (the lexer refuses them, but this is the last line of defence).
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            '\t' | '\n' => out.push(c),
            c if c.is_control() || invisible(c) => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

/// Bidirectional controls and zero-width characters, which could reorder or hide what is shown.
fn invisible(c: char) -> bool {
    matches!(c, '\u{200B}'..='\u{200F}' | '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}' | '\u{FEFF}')
}

/// A whole statement as a block `<math>`; `None` for statements without mathematics (prose,
/// symbol lists). Chains of three or more expressions are set one `= …` per row, aligned.
pub fn stmt_math(stmt: &Stmt) -> Option<String> {
    let body = stmt_body(stmt)?;
    Some(format!("<math display=\"block\">{body}</math>"))
}

/// An inline `<math>` around one element.
pub fn inline(element: &str) -> String {
    format!("<math>{element}</math>")
}

fn stmt_body(stmt: &Stmt) -> Option<String> {
    match &stmt.kind {
        StmtKind::Let { pattern, chain } => {
            let mut all = vec![pattern_mathml(pattern)];
            all.extend(chain.iter().map(expr));
            Some(chain_rows(&all))
        }
        StmtKind::LetSuchThat { name, lhs, rhs } => Some(row(&[
            name_mathml(&name.name),
            "<mtext>&#xA0;such that&#xA0;</mtext>".to_string(),
            expr(lhs),
            "<mo>=</mo>".to_string(),
            expr(rhs),
        ])),
        StmtKind::Assume { lhs, rhs } => Some(row(&[expr(lhs), "<mo>=</mo>".to_string(), expr(rhs)])),
        StmtKind::Claim(c) => Some(chain_rows(&c.iter().map(expr).collect::<Vec<_>>())),
        StmtKind::Function { name, params, body } => {
            let mut inner = Vec::new();
            for (k, p) in params.iter().enumerate() {
                if k > 0 {
                    inner.push(op(","));
                }
                inner.push(pattern_mathml(p));
            }
            let head = row(&[
                name_mathml(&name.name),
                "<mo>&#x2061;</mo>".to_string(),
                fenced("(", row(&inner), ")"),
            ]);
            Some(row(&[head, "<mo>=</mo>".to_string(), expr(body)]))
        }
        StmtKind::Erratum(e) => stmt_body(&e.reading),
        StmtKind::Prose(_) | StmtKind::Symbols(_) | StmtKind::Convention(_) => None,
    }
}

/// `a = b` on one line; `a = b = c …` as a table: `a | = b`, then `| = c`, … (MathML has no line
/// breaking that browsers implement, and the annex's chains are wider than a page).
fn chain_rows(items: &[String]) -> String {
    const EQ: &str = "<mo>=</mo>";
    match items {
        [] => "<mrow></mrow>".to_string(),
        [one] => one.clone(),
        [a, b] => row(&[a.clone(), EQ.to_string(), b.clone()]),
        [first, rest @ ..] => {
            let mut out = String::from("<mtable class=\"chain\">");
            for (k, e) in rest.iter().enumerate() {
                let lhs = if k == 0 { first.as_str() } else { "" };
                out.push_str(&format!(
                    "<mtr><mtd style=\"text-align:right\">{lhs}</mtd><mtd style=\"text-align:left\">{}</mtd></mtr>",
                    row(&[EQ.to_string(), e.clone()])
                ));
            }
            out.push_str("</mtable>");
            out
        }
    }
}

/// Wraps several elements in one `<mrow>`; one element stays as it is.
pub fn row(parts: &[String]) -> String {
    if parts.len() == 1 { parts[0].clone() } else { format!("<mrow>{}</mrow>", parts.concat()) }
}

fn op(s: &str) -> String {
    format!("<mo>{}</mo>", escape(s))
}

/// Brackets around `inner`: stretched only around fractions and matrices. Browsers stretch every
/// fence to its neighbours by default, and a stretched glyph is wider: `trace ( R )`.
fn fenced(open: &str, inner: String, close: &str) -> String {
    if inner.contains("<mfrac") || inner.contains("<mtable") {
        row(&[op(open), inner, op(close)])
    } else {
        let fixed = |s: &str| format!("<mo stretchy=\"false\">{}</mo>", escape(s));
        row(&[fixed(open), inner, fixed(close)])
    }
}

/// The parts of a name: `x'1` → base `x`, one prime, subscript `1`.
struct NameParts {
    base: String,
    primes: usize,
    sub: String,
}

fn name_parts(name: &str) -> NameParts {
    let letters: String = name.chars().take_while(|c| c.is_alphabetic() || *c == '_').collect();
    let rest = &name[letters.len()..];
    let primes = rest.chars().take_while(|&c| c == '\'').count();
    let sub = &rest[primes..];
    if !sub.chars().all(|c| c.is_ascii_digit()) {
        // Not a canonical name (they are letters, primes, digits): shown whole, escaped.
        return NameParts { base: name.to_string(), primes: 0, sub: String::new() };
    }
    NameParts { base: letters, primes, sub: sub.to_string() }
}

/// The base of a name with its primes, as one element: `<mi>x</mi>` or `x′` as a row.
fn name_base(p: &NameParts) -> String {
    // One letter is italic by MathML's default; `qv` (several letters) is upright, as in LaTeX's
    // \mathrm. Bold letters (𝐪) are kept as the mathematical bold characters they are.
    let base =
        if p.base.is_empty() { "<mi></mi>".to_string() } else { format!("<mi>{}</mi>", escape(&p.base)) };
    if p.primes == 0 {
        base
    } else {
        let primes = "′".repeat(p.primes);
        row(&[base, format!("<mo lspace=\"0\" rspace=\"0\">{primes}</mo>")])
    }
}

fn sub_element(sub: &str) -> String {
    format!("<mn>{}</mn>", escape(sub))
}

/// A name: `q0` → q with subscript 0, `x'1` → x′ with subscript 1, `𝐪` → bold q.
pub fn name_mathml(name: &str) -> String {
    let p = name_parts(name);
    if p.sub.is_empty() {
        name_base(&p)
    } else {
        format!("<msub>{}{}</msub>", name_base(&p), sub_element(&p.sub))
    }
}

/// `base^sup`, set as `<msubsup>` when the base is a subscripted name (q₀² rather than (q₀)²).
fn power_of_name(name: &str, sup: String) -> String {
    let p = name_parts(name);
    if p.sub.is_empty() {
        format!("<msup>{}{sup}</msup>", name_base(&p))
    } else {
        format!("<msubsup>{}{}{sup}</msubsup>", name_base(&p), sub_element(&p.sub))
    }
}

fn pattern_mathml(p: &Pattern) -> String {
    match p {
        Pattern::Name(n) => name_mathml(&n.name),
        Pattern::Quat { scalar, vector, .. } => {
            fenced("(", row(&[pattern_mathml(scalar), op(","), pattern_mathml(vector)]), ")")
        }
        Pattern::Vector { items, .. } => vector(items.iter().map(pattern_mathml).collect()),
    }
}

/// `⟨a b c⟩`: components separated by space, as printed.
fn vector(items: Vec<String>) -> String {
    let mut parts = Vec::new();
    for (k, it) in items.into_iter().enumerate() {
        if k > 0 {
            parts.push("<mspace width=\"0.5em\"></mspace>".to_string());
        }
        parts.push(it);
    }
    fenced("⟨", row(&parts), "⟩")
}

fn exponent(e: i64) -> String {
    if e < 0 { row(&[op("−"), format!("<mn>{}</mn>", e.unsigned_abs())]) } else { format!("<mn>{e}</mn>") }
}

fn transposed(base: String) -> String {
    format!("<msup>{base}<mi mathvariant=\"normal\">T</mi></msup>")
}

fn conjugated(base: String) -> String {
    format!("<mover accent=\"true\">{base}<mo>¯</mo></mover>")
}

/// An expression, as one element.
pub fn expr(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Num(n) => match n.split_once('/') {
            // A vulgar fraction (`½`) as a small fraction.
            Some((a, b)) => format!("<mfrac><mn>{}</mn><mn>{}</mn></mfrac>", escape(a), escape(b)),
            None => format!("<mn>{}</mn>", escape(n)),
        },
        ExprKind::Name(id) => name_mathml(&id.name),
        ExprKind::Paren(a) => fenced("(", expr(a), ")"),
        ExprKind::Neg(a) => row(&[op("−"), expr(a)]),
        ExprKind::Binary { op: o, lhs, rhs, .. } => match o {
            // The fraction bar groups: brackets directly under it are dropped, as in print.
            BinOp::Div => format!("<mfrac>{}{}</mfrac>", unparen(lhs), unparen(rhs)),
            _ => row(&[expr(lhs), binop(*o), expr(rhs)]),
        },
        ExprKind::CrossChain { items, .. } => {
            let mut parts = Vec::new();
            for (k, it) in items.iter().enumerate() {
                if k > 0 {
                    parts.push(op("×"));
                }
                parts.push(expr(it));
            }
            row(&parts)
        }
        ExprKind::Call { func, args } => {
            let a: Vec<String> = args.iter().map(expr).collect();
            match (func.name.as_str(), a.as_slice()) {
                ("conj", [x]) => conjugated(x.clone()),
                ("norm2", [x]) => format!("<msup>{}<mn>2</mn></msup>", fenced("|", x.clone(), "|")),
                ("transpose", [x]) => transposed(x.clone()),
                ("inv", [x]) => format!("<msup>{x}{}</msup>", exponent(-1)),
                ("dot", [x, y]) => row(&[x.clone(), op("•"), y.clone()]),
                ("cross", [x, y]) => row(&[x.clone(), op("×"), y.clone()]),
                (f, _) => {
                    let mut inner = Vec::new();
                    for (k, x) in a.iter().enumerate() {
                        if k > 0 {
                            inner.push(op(","));
                        }
                        inner.push(x.clone());
                    }
                    // A builtin in upright letters; a function of the file as its name is written.
                    let head = if crate::lower::FUNCTIONS.iter().any(|b| b.0 == f) {
                        format!("<mi>{}</mi>", escape(f))
                    } else {
                        name_mathml(f)
                    };
                    row(&[head, "<mo>&#x2061;</mo>".to_string(), fenced("(", row(&inner), ")")])
                }
            }
        }
        ExprKind::Tuple(items) => {
            let mut inner = Vec::new();
            for (k, x) in items.iter().enumerate() {
                if k > 0 {
                    inner.push(op(","));
                }
                inner.push(expr(x));
            }
            fenced("(", row(&inner), ")")
        }
        ExprKind::VecLit(items) => vector(items.iter().map(expr).collect()),
        ExprKind::MatLit(rows) => {
            let mut t = String::from("<mtable>");
            for r in rows {
                t.push_str("<mtr>");
                for x in r {
                    t.push_str(&format!("<mtd>{}</mtd>", expr(x)));
                }
                t.push_str("</mtr>");
            }
            t.push_str("</mtable>");
            fenced("[", t, "]")
        }
        ExprKind::Pow { base, exp, .. } => match &base.kind {
            ExprKind::Name(id) => power_of_name(&id.name, exponent(*exp)),
            _ => format!("<msup>{}{}</msup>", expr(base), exponent(*exp)),
        },
        ExprKind::Transpose(a) => transposed(expr(a)),
        ExprKind::Conj(a) => conjugated(expr(a)),
        ExprKind::Abs(a) => fenced("|", expr(a), "|"),
        ExprKind::Diff { expr: f, wrt, notation } => {
            let d = if *notation == DiffNotation::Ascii {
                "<mi mathvariant=\"normal\">d</mi>"
            } else {
                "<mo>∂</mo>"
            };
            format!("<mfrac>{}{}</mfrac>", row(&[d.to_string(), expr(f)]), row(&[d.to_string(), expr(wrt)]))
        }
        ExprKind::Index { base, index, .. } => {
            let mut i = Vec::new();
            for (k, n) in index.iter().enumerate() {
                if k > 0 && index.iter().any(|&n| n >= 10) {
                    i.push(op(","));
                }
                i.push(format!("<mn>{n}</mn>"));
            }
            format!("<msub>{}{}</msub>", expr(base), row(&i))
        }
    }
}

fn unparen(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Paren(a) => expr(a),
        _ => expr(e),
    }
}

fn binop(o: BinOp) -> String {
    match o {
        // Juxtaposition is a product: U+2062 INVISIBLE TIMES, so `2 q0` sets as 2q₀.
        BinOp::Juxt => "<mo>&#x2062;</mo>".to_string(),
        BinOp::Star => op("∗"),
        BinOp::Sub => op("−"),
        o => op(o.symbol()),
    }
}

/// A rational number: an integer as `<mn>`, otherwise a fraction; the sign in front.
pub fn rational(c: &Rational) -> String {
    let sign = c.is_negative();
    let body = unsigned_rational(&c.abs());
    if sign { row(&[op("−"), body]) } else { body }
}

/// A real a + b√d of a counterexample: `√2/2` as a fraction over a square root.
pub fn number(x: &crate::algebra::surd::Number) -> String {
    let Some(d) = x.d.as_ref().filter(|_| !x.b.is_zero()) else { return rational(&x.a) };
    let (n, den) = x.b.abs().numer_denom();
    let root = format!("<msqrt><mn>{d}</mn></msqrt>");
    let top = if n == 1.into() { root } else { row(&[format!("<mn>{n}</mn>"), root]) };
    let surd = if den == 1.into() { top } else { format!("<mfrac>{top}<mn>{den}</mn></mfrac>") };
    let sign = op(if x.b.is_negative() { "−" } else { "+" });
    match (x.a.is_zero(), x.b.is_negative()) {
        (true, false) => surd,
        (true, true) => row(&[sign, surd]),
        (false, _) => row(&[rational(&x.a), sign, surd]),
    }
}

fn unsigned_rational(c: &Rational) -> String {
    let (n, d) = c.numer_denom();
    if d == 1.into() { format!("<mn>{n}</mn>") } else { format!("<mfrac><mn>{n}</mn><mn>{d}</mn></mfrac>") }
}

fn monomial(m: &Monomial, names: &[String]) -> Vec<String> {
    let mut parts = Vec::new();
    for (k, (v, e)) in m.vars().enumerate() {
        if k > 0 {
            parts.push("<mo>&#x2062;</mo>".to_string());
        }
        let name = names.get(v.0 as usize).cloned().unwrap_or_else(|| format!("v{}", v.0));
        parts.push(if e > 1 { power_of_name(&name, format!("<mn>{e}</mn>")) } else { name_mathml(&name) });
    }
    parts
}

/// A polynomial, `names[i]` naming variable `i`, leading term first.
pub fn poly(p: &Poly, names: &[String]) -> String {
    if p.is_zero() {
        return "<mn>0</mn>".to_string();
    }
    let mut parts = Vec::new();
    for (k, (m, c)) in p.terms().iter().enumerate() {
        match (k, c.is_negative()) {
            (0, false) => {}
            (_, true) => parts.push(op("−")),
            (_, false) => parts.push(op("+")),
        }
        let a = c.abs();
        if m.is_one() {
            parts.push(unsigned_rational(&a));
            continue;
        }
        if !a.is_one() {
            parts.push(unsigned_rational(&a));
            parts.push("<mo>&#x2062;</mo>".to_string());
        }
        parts.extend(monomial(m, names));
    }
    row(&parts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algebra::Var;
    use crate::syntax;

    /// The MathML of the last statement of `src`.
    fn claim(src: &str) -> String {
        let (file, diags) = syntax::parse(src, &crate::Limits::default());
        assert!(diags.is_empty(), "{src}: {diags:?}");
        stmt_math(file.stmts.last().expect("a statement")).expect("math")
    }

    #[test]
    fn names_get_subscripts_primes_and_bold() {
        assert_eq!(name_mathml("q0"), "<msub><mi>q</mi><mn>0</mn></msub>");
        assert_eq!(
            name_mathml("x'1"),
            "<msub><mrow><mi>x</mi><mo lspace=\"0\" rspace=\"0\">′</mo></mrow><mn>1</mn></msub>"
        );
        assert_eq!(name_mathml("𝐪"), "<mi>𝐪</mi>");
        assert_eq!(name_mathml("θ"), "<mi>θ</mi>");
        assert_eq!(name_mathml("qv"), "<mi>qv</mi>");
    }

    #[test]
    fn irrational_coordinates_are_typeset_as_roots() {
        use crate::algebra::{Rational, surd::Number};
        let q = |n, d| Rational::new(n, d).unwrap();
        let half_root = Number { a: Rational::zero(), b: q(1, 2), d: Some(q(2, 1)) };
        assert_eq!(number(&half_root), "<mfrac><msqrt><mn>2</mn></msqrt><mn>2</mn></mfrac>");
        let n = number(&Number { a: q(1, 2), b: q(-3, 1), d: Some(q(5, 1)) });
        assert!(n.contains("<mo>−</mo>") && n.contains("<mn>3</mn><msqrt><mn>5</mn></msqrt>"), "{n}");
        assert_eq!(number(&q(3, 4).into()), rational(&q(3, 4)));
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(escape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
        assert_eq!(escape("x\u{202E}y\u{7}"), "x\u{FFFD}y\u{FFFD}");
        assert_eq!(name_mathml("a<b"), "<mi>a&lt;b</mi>");
    }

    #[test]
    fn products_powers_and_fractions() {
        let m = claim("symbols q0 q1\nq0² + 2 q1 = (q0 + 1) / 2\n");
        assert!(m.contains("<msubsup><mi>q</mi><mn>0</mn><mn>2</mn></msubsup>"), "{m}");
        assert!(m.contains("<mn>2</mn><mo>&#x2062;</mo><msub><mi>q</mi><mn>1</mn></msub>"), "{m}");
        // The bracket directly under the fraction bar is dropped.
        assert!(
            m.contains(
                "<mfrac><mrow><msub><mi>q</mi><mn>0</mn></msub><mo>+</mo><mn>1</mn></mrow><mn>2</mn></mfrac>"
            ),
            "{m}"
        );
        assert!(m.starts_with("<math display=\"block\">") && m.ends_with("</math>"), "{m}");
    }

    #[test]
    fn quaternion_operators_vectors_and_matrices() {
        let m = claim("symbols a b c\nlet q = (a, <a b c>)\n");
        assert!(
            m.contains(
                "<mo stretchy=\"false\">⟨</mo><mrow><mi>a</mi><mspace width=\"0.5em\"></mspace><mi>b</mi>"
            ),
            "{m}"
        );
        let m = claim("symbols a b\nlet q = (a, <a b b>)\nq ∘ q̄ = conj(q) ∘ q\n");
        assert!(m.contains("<mo>∘</mo>"), "{m}");
        assert_eq!(m.matches("<mover accent=\"true\"><mi>q</mi><mo>¯</mo></mover>").count(), 2, "{m}");
        let m = claim("symbols a b\n[a b; b a]ᵀ <a b> = transpose([a b; b a]) <a b>\n");
        assert!(m.contains("<mo>[</mo><mtable><mtr><mtd><mi>a</mi></mtd><mtd><mi>b</mi></mtd></mtr>"), "{m}");
        assert_eq!(m.matches("<mi mathvariant=\"normal\">T</mi></msup>").count(), 2, "{m}");
        let m = claim("symbols a b c\nlet v = <a b c>\nv × (v × v) = cross(v, v) • v\n");
        assert!(m.contains("<mo>×</mo>") && m.contains("<mo>•</mo>"), "{m}");
    }

    #[test]
    fn long_chains_are_set_one_link_per_row() {
        let m = claim("symbols a\na = a + 0 = 0 + a\n");
        assert_eq!(m.matches("<mtr>").count(), 2, "{m}");
        assert_eq!(m.matches("<mo>=</mo>").count(), 2, "{m}");
    }

    #[test]
    fn polynomials_sign_coefficients_and_powers() {
        let names = vec!["q0".to_string(), "q1".to_string()];
        let q0 = Poly::var(Var(0));
        let q1 = Poly::var(Var(1));
        let half = Poly::constant(Rational::new(-1, 2).expect("nonzero"));
        let p = q0.mul(&q0).add(&half.mul(&q1)).sub(&Poly::one());
        let m = poly(&p, &names);
        assert!(m.starts_with("<mrow><msubsup><mi>q</mi><mn>0</mn><mn>2</mn></msubsup><mo>−</mo><mfrac><mn>1</mn><mn>2</mn></mfrac>"), "{m}");
        assert!(m.ends_with("<mo>−</mo><mn>1</mn></mrow>"), "{m}");
        assert_eq!(poly(&Poly::zero(), &names), "<mn>0</mn>");
        assert_eq!(
            rational(&Rational::new(-3, 4).expect("nonzero")),
            "<mrow><mo>−</mo><mfrac><mn>3</mn><mn>4</mn></mfrac></mrow>"
        );
    }
}
