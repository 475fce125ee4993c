//! The lexer and parser of the derivation language, case by case.
//!
//! Each case is one line: `check(input, tree)` parses `input`, insists on no diagnostics and
//! compares the tree printed as an S-expression; `check_err(input, message, "line:col")` insists
//! on a diagnostic whose message contains `message` and that starts at `line:col`.
//!
//! The S-expressions: `(claim a b)`, `(let PAT e…)`, `(let-such-that R lhs rhs)`,
//! `(assume a b)`, `(symbols a b)`, `(prose "…")`, `(erratum (printed S) (reading S) "…")`;
//! a label prints as `[A.38] ` before its statement. Expressions: numbers and names as they are,
//! `(add a b)`, `(sub …)`, `(juxt …)`, `(star …)`, `(compose …)`, `(dot …)`, `(cross …)`,
//! `(div …)`, `(cross-chain a b c)`, `(neg e)`, `(paren e)`, `(tuple a b)`, `(vec a b c)`,
//! `(mat (a b) (c d))`, `(call f a b)`, `(pow e n)`, `(T e)` (transpose), `(bar e)`
//! (conjugate), `(abs e)`, `(index e 1 2)`. Patterns: `p`, `(quat s v)`, `(vecpat a b c)`;
//! a function definition is `(fn R (p…) body)`.

use std::time::{Duration, Instant};

use versor_engine::Limits;
use versor_engine::diag::Diagnostic;
use versor_engine::syntax::ast::*;
use versor_engine::syntax::parse;

// ---- the S-expression printer ----------------------------------------------------------------

fn sx(e: &Expr) -> String {
    let list = |head: &str, items: &[&Expr]| {
        let mut s = format!("({head}");
        for i in items {
            s.push(' ');
            s.push_str(&sx(i));
        }
        s.push(')');
        s
    };
    match &e.kind {
        ExprKind::Num(n) => n.clone(),
        ExprKind::Name(id) => id.name.clone(),
        ExprKind::Paren(x) => list("paren", &[x]),
        ExprKind::Neg(x) => list("neg", &[x]),
        ExprKind::Binary { op, lhs, rhs, .. } => {
            let head = match op {
                BinOp::Add => "add",
                BinOp::Sub => "sub",
                BinOp::Juxt => "juxt",
                BinOp::Star => "star",
                BinOp::Compose => "compose",
                BinOp::Otimes => "otimes",
                BinOp::Dot => "dot",
                BinOp::Cross => "cross",
                BinOp::Div => "div",
            };
            list(head, &[lhs, rhs])
        }
        ExprKind::CrossChain { items, .. } => list("cross-chain", &items.iter().collect::<Vec<_>>()),
        ExprKind::Call { func, args } => {
            let mut s = format!("(call {}", func.name);
            for a in args {
                s.push(' ');
                s.push_str(&sx(a));
            }
            s + ")"
        }
        ExprKind::Tuple(items) => list("tuple", &items.iter().collect::<Vec<_>>()),
        ExprKind::VecLit(items) => list("vec", &items.iter().collect::<Vec<_>>()),
        ExprKind::MatLit(rows) => {
            let rows: Vec<String> = rows
                .iter()
                .map(|r| format!("({})", r.iter().map(sx).collect::<Vec<_>>().join(" ")))
                .collect();
            format!("(mat {})", rows.join(" "))
        }
        ExprKind::Pow { base, exp, .. } => format!("(pow {} {exp})", sx(base)),
        ExprKind::Transpose(x) => list("T", &[x]),
        ExprKind::Conj(x) => list("bar", &[x]),
        ExprKind::Abs(x) => list("abs", &[x]),
        ExprKind::Diff { expr, wrt, notation } => format!("(d{notation:?} {} {})", sx(expr), sx(wrt)),
        ExprKind::Index { base, index, .. } => {
            let i: Vec<String> = index.iter().map(u32::to_string).collect();
            format!("(index {} {})", sx(base), i.join(" "))
        }
    }
}

fn sx_pattern(p: &Pattern) -> String {
    match p {
        Pattern::Name(id) => id.name.clone(),
        Pattern::Quat { scalar, vector, .. } => {
            format!("(quat {} {})", sx_pattern(scalar), sx_pattern(vector))
        }
        Pattern::Vector { items, .. } => {
            let items: Vec<String> = items.iter().map(sx_pattern).collect();
            format!("(vecpat {})", items.join(" "))
        }
    }
}

fn sx_stmt(s: &Stmt) -> String {
    let exprs = |es: &[Expr]| es.iter().map(sx).collect::<Vec<_>>().join(" ");
    let body = match &s.kind {
        StmtKind::Prose(t) => format!("(prose {t:?})"),
        StmtKind::Symbols(ids) => {
            let names: Vec<&str> = ids.iter().map(|i| i.name.as_str()).collect();
            format!("(symbols {})", names.join(" "))
        }
        StmtKind::Let { pattern, chain } => format!("(let {} {})", sx_pattern(pattern), exprs(chain)),
        StmtKind::LetSuchThat { name, lhs, rhs } => {
            format!("(let-such-that {} {} {})", name.name, sx(lhs), sx(rhs))
        }
        StmtKind::Assume { lhs, rhs } => format!("(assume {} {})", sx(lhs), sx(rhs)),
        StmtKind::Claim(chain) => format!("(claim {})", exprs(chain)),
        StmtKind::Function { name, params, body } => {
            let ps: Vec<String> = params.iter().map(sx_pattern).collect();
            format!("(fn {} ({}) {})", name.name, ps.join(" "), sx(body))
        }
        StmtKind::Convention(c) => {
            let words: Vec<String> = [c.product.map(|p| format!("{p:?}")), c.order.map(|o| format!("{o:?}"))]
                .into_iter()
                .flatten()
                .collect();
            format!("(convention {})", words.join(" "))
        }
        StmtKind::Erratum(e) => {
            let printed = e.printed.as_ref().map_or("none".to_string(), sx_stmt);
            format!("(erratum (printed {printed}) (reading {}) {:?})", sx_stmt(&e.reading), e.reason)
        }
    };
    match &s.label {
        Some(l) => format!("[{}] {body}", l.text),
        None => body,
    }
}

fn sx_file(f: &File) -> String {
    f.stmts.iter().map(sx_stmt).collect::<Vec<_>>().join("\n")
}

// ---- helpers -----------------------------------------------------------------------------------

fn show(src: &str, diags: &[Diagnostic]) -> String {
    versor_engine::diag::render("test.vsr", src, diags)
}

/// Parses with the default limits and insists on no diagnostics.
fn parse_ok(src: &str) -> File {
    let (file, diags) = parse(src, &Limits::default());
    assert!(diags.is_empty(), "unexpected diagnostics for {src:?}:\n{}", show(src, &diags));
    file
}

#[track_caller]
fn check(src: &str, expected: &str) {
    assert_eq!(sx_file(&parse_ok(src)), expected, "input: {src:?}");
}

fn at(src: &str, d: &Diagnostic) -> String {
    let (line, col) = d.span.line_col(src);
    format!("{line}:{col}")
}

/// Insists on a diagnostic containing `message` at `line:col` (and returns it).
#[track_caller]
fn check_err(src: &str, message: &str, expected_at: &str) -> Diagnostic {
    let (_, diags) = parse(src, &Limits::default());
    let found = diags.iter().find(|d| d.message.contains(message));
    let Some(d) = found else {
        panic!("no diagnostic containing {message:?} for {src:?}; got:\n{}", show(src, &diags));
    };
    assert_eq!(at(src, d), expected_at, "position of {:?} in {src:?}", d.message);
    assert!(d.is_error());
    d.clone()
}

/// Insists on exactly one diagnostic, a `limit` one naming `limit` with the how-to-raise note.
#[track_caller]
fn check_limit(src: &str, limits: &Limits, limit: &str) {
    let started = Instant::now();
    let (file, diags) = parse(src, limits);
    assert!(started.elapsed() < Duration::from_secs(10), "too slow: {:?}", started.elapsed());
    assert_eq!(diags.len(), 1, "{}", show(src, &diags));
    let d = &diags[0];
    assert_eq!(d.code, "limit");
    assert!(d.message.contains(limit), "{}", d.message);
    assert!(d.notes.contains(&Limits::how_to_raise(limit)), "{:?}", d.notes);
    assert!(file.stmts.is_empty());
}

fn claim(src: &str) -> Vec<Expr> {
    match parse_ok(src).stmts.remove(0).kind {
        StmtKind::Claim(chain) => chain,
        k => panic!("not a claim: {k:?}"),
    }
}

fn text(src: &str, span: versor_engine::Span) -> &str {
    &src[span.range()]
}

// ---- tokens: names and numbers --------------------------------------------------------------

#[test]
fn names_are_canonical() {
    check("q₀ = q_0 = q0", "(claim q0 q0 q0)");
    check("x′₁ = x'_1 = x_1' = x'1 = x′_1", "(claim x'1 x'1 x'1 x'1 x'1)");
    check("x'' = x′′", "(claim x'' x'')");
    // Primes on both sides of a subscript all go before it.
    check("x'₁′ = x''1 = x′_12′′", "(claim x''1 x''1 x'''12)");
    check("**x**' = 𝐱' = 𝐱′", "(claim 𝐱' 𝐱' 𝐱')");
    check("**q** = 𝐪", "(claim 𝐪 𝐪)");
    check("**Q**₀ = 𝐐0", "(claim 𝐐0 𝐐0)");
    check("θ = α₂", "(claim θ α2)");
    check("such_that = dot' = dot1", "(claim such_that dot' dot1)");
    check("x12 = x_12 = x₁₂", "(claim x12 x12 x12)");
}

#[test]
fn a_subscript_ends_a_name() {
    check("q0q3 = 2q1q2", "(claim (juxt q0 q3) (juxt (juxt 2 q1) q2))");
    check("q0𝐱' = xy = θx", "(claim (juxt q0 𝐱') xy θx)");
    // Bold and plain letters do not mix in one name: `R𝐱'` is R times 𝐱'.
    check("R𝐱' = 𝐪x = **ab** = 𝐚𝐛", "(claim (juxt R 𝐱') (juxt 𝐪 x) 𝐚𝐛 𝐚𝐛)");
}

#[test]
fn numbers() {
    check("a = 2 = 0.5 = 10.25", "(claim a 2 0.5 10.25)");
    // A `.` not followed by a digit is the dot product.
    check("a = 2.b", "(claim a (dot 2 b))");
}

#[test]
fn comments_and_blank_lines() {
    check("# a comment\n\na = b # another\n\n   \n# last", "(claim a b)");
    check("a = b\r\nc = d\r\n", "(claim a b)\n(claim c d)");
}

// ---- operators and precedence ---------------------------------------------------------------

#[test]
fn operator_spellings() {
    check(
        "a • b = a · b = a ⋅ b = a . b = a.b = a dot b",
        &format!("(claim {})", ["(dot a b)"; 6].join(" ")),
    );
    check("a × b = a cross b", "(claim (cross a b) (cross a b))");
    check("a − b = a - b", "(claim (sub a b) (sub a b))");
    check("a + b = a ∘ b", "(claim (add a b) (compose a b))");
    check("a * b = a / b", "(claim (star a b) (div a b))");
    check("−a = -a", "(claim (neg a) (neg a))");
}

#[test]
fn precedence_ladder() {
    check("a + b • c = a • b × c", "(claim (add a (dot b c)) (dot a (cross b c)))");
    check("a × b ∘ c = a ∘ -b", "(claim (cross a (compose b c)) (compose a (neg b)))");
    check("-a ∘ b = -a b", "(claim (compose (neg a) b) (neg (juxt a b)))");
    check("a - b - c = a / b * c", "(claim (sub (sub a b) c) (star (div a b) c))");
    check("a • b • c = a b c", "(claim (dot (dot a b) c) (juxt (juxt a b) c))");
    check("a * -b = -2²", "(claim (star a (neg b)) (neg (pow 2 2)))");
    check("+a = - - a = --a", "(claim a (neg (neg a)) (neg (neg a)))");
    check("a -b = a−b", "(claim (sub a b) (sub a b))");
}

#[test]
fn precedence_of_the_target_terms() {
    check("q0 𝐱' • 𝐪 + 𝐪 × 𝐱' • 𝐪 = 0", "(claim (add (dot (juxt q0 𝐱') 𝐪) (dot (cross 𝐪 𝐱') 𝐪)) 0)");
    check("x = 2q0(𝐪 × 𝐱')", "(claim x (juxt (juxt 2 q0) (paren (cross 𝐪 𝐱'))))");
}

#[test]
fn cross_chains() {
    check("a × b × c = 0", "(claim (cross-chain a b c) 0)");
    check("a × b × c × d = a cross b × c", "(claim (cross-chain a b c d) (cross-chain a b c))");
    check("(a × b) × c = a × (b × c)", "(claim (cross (paren (cross a b)) c) (cross a (paren (cross b c))))");
    check("a × −b × c = 0", "(claim (cross-chain a (neg b) c) 0)");
    check(
        "a × b ∘ c × d = a • b × c × d",
        "(claim (cross-chain a (compose b c) d) (dot a (cross-chain b c d)))",
    );
}

// ---- postfix ---------------------------------------------------------------------------------

#[test]
fn powers_and_transposes() {
    check("q² = q^2 = q^(2)", "(claim (pow q 2) (pow q 2) (pow q 2))");
    check("q⁻¹ = q^-1 = q^−1 = q^(−1) = q^(-1)", &format!("(claim {})", ["(pow q -1)"; 5].join(" ")));
    check("q²³ = q^23", "(claim (pow q 23) (pow q 23))");
    check("Rᵀ = R^T", "(claim (T R) (T R))");
    // Superscript digits in one run are one exponent.
    check("x²³ = x^23", "(claim (pow x 23) (pow x 23))");
    check("q0² = x'² = |q|²", "(claim (pow q0 2) (pow x' 2) (pow (abs q) 2))");
    check("(a b)ᵀ = [a b]^T", "(claim (T (paren (juxt a b))) (T (mat (a b))))");
}

#[test]
fn conjugate_bars() {
    // U+0304 (macron) and U+0305 (overline), after a name or a closing bracket.
    check("q\u{304} = q\u{305}", "(claim (bar q) (bar q))");
    check("p ∘ q̄ = (p q)\u{305}", "(claim (compose p (bar q)) (bar (paren (juxt p q))))");
    check("q̄ᵀ = q0̄ = 𝐪̄²", "(claim (T (bar q)) (bar q0) (pow (bar 𝐪) 2))");
}

#[test]
fn builtin_calls() {
    check("conj(q) = vec(q) = scalar(q)", "(claim (call conj q) (call vec q) (call scalar q))");
    check("dot(a, b) = cross(a, b)", "(claim (call dot a b) (call cross a b))");
    check(
        "skew(v) = transpose(R) = norm2(q) = inv(q)",
        "(claim (call skew v) (call transpose R) (call norm2 q) (call inv q))",
    );
    check("outer(a, b) = trace(R) + det(R)", "(claim (call outer a b) (add (call trace R) (call det R)))");
    // Only builtin names, and only with the `(` right after the name.
    check("q0(q) = conj (q)", "(claim (juxt q0 (paren q)) (juxt conj (paren q)))");
    check("2conj(q) = -dot(a, b)", "(claim (juxt 2 (call conj q)) (neg (call dot a b)))");
    // With a space after them `dot` and `cross` are infix; with the `(` attached, calls.
    check("a dot (b) = a cross (b)", "(claim (dot a (paren b)) (cross a (paren b)))");
}

// ---- brackets ----------------------------------------------------------------------------------

#[test]
fn parens_and_tuples() {
    check("(a) = (a, b) = (a, b, c)", "(claim (paren a) (tuple a b) (tuple a b c))");
    check("((a)) = ((a, b), c)", "(claim (paren (paren a)) (tuple (tuple a b) c))");
}

#[test]
fn vectors() {
    check("<a b c> = ⟨a, b, c⟩ = <a,b,c> = ⟨a b, c⟩", &format!("(claim {})", ["(vec a b c)"; 4].join(" ")));
    check("<a> = ⟨2q0q3 q1⟩", "(claim (vec a) (vec (juxt (juxt 2 q0) q3) q1))");
    check("<(a b) c> = <a(b) (c)>", "(claim (vec (paren (juxt a b)) c) (vec (juxt a (paren b)) (paren c)))");
    check("<a\n  b> = v", "(claim (vec a b) v)");
}

#[test]
fn matlab_entry_rule() {
    check("v = <-q1 -q2 -q3>", "(claim v (vec (neg q1) (neg q2) (neg q3)))");
    check("v = <-q1 - q2 - q3>", "(claim v (vec (sub (sub (neg q1) q2) q3)))");
    check("v = <−q1 −q2 −q3>", "(claim v (vec (neg q1) (neg q2) (neg q3)))");
    check("m = [a - b  c]", "(claim m (mat ((sub a b) c)))");
    check("m = [a -b] = [a-b] = [a- b]", "(claim m (mat (a (neg b))) (mat ((sub a b))) (mat ((sub a b))))");
    check("m = [a +b] = [a + b]", "(claim m (mat (a b)) (mat ((add a b))))");
    check("m = [2q0q3 q1] = [2 q0]", "(claim m (mat ((juxt (juxt 2 q0) q3) q1)) (mat (2 q0)))");
    check("m = [a ×b] = [a× b]", "(claim m (mat ((cross a b))) (mat ((cross a b))))");
    check("m = [a, -b] = [(a -b)]", "(claim m (mat (a (neg b))) (mat ((paren (sub a b)))))");
    check("v = <|a| |b|> = <|a||b|>", "(claim v (vec (abs a) (abs b)) (vec (juxt (abs a) (abs b))))");
}

#[test]
fn matrices_and_rows() {
    check("m = [a b; c d] = [a, b; c, d]", "(claim m (mat (a b) (c d)) (mat (a b) (c d)))");
    check("m = [a b\n     c d]", "(claim m (mat (a b) (c d)))");
    check("m = [a b;\n     c d]", "(claim m (mat (a b) (c d)))");
    check("m = [\n  a b\n\n  c d\n]", "(claim m (mat (a b) (c d)))");
    // A line ending in an operator continues the entry; a bracket inside restores the old rules.
    check("m = [a +\n b]", "(claim m (mat ((add a b))))");
    check("m = [(a\n b) c]", "(claim m (mat ((paren (juxt a b)) c)))");
    check("m = [<a\n b> c]", "(claim m (mat ((vec a b) c)))");
}

#[test]
fn absolute_values() {
    check("|a| = |a + |b||", "(claim (abs a) (abs (add a (abs b))))");
    check("|a||b| = 2|q|²", "(claim (juxt (abs a) (abs b)) (juxt 2 (pow (abs q) 2)))");
    check("|(a |b|)| = x", "(claim (abs (paren (juxt a (abs b)))) x)");
}

// ---- statements ------------------------------------------------------------------------------

#[test]
fn labels_and_parenthesised_expressions() {
    check("(A.38) a = b", "[A.38] (claim a b)");
    check("(A.38u) a = b\n(K.1) c = d", "[A.38u] (claim a b)\n[K.1] (claim c d)");
    check("(Eq2.10'b) a = b", "[Eq2.10'b] (claim a b)");
    // Not labels: no space after, no digits after the dot, not at the start of the line.
    check("(A.38)a = b", "(claim (juxt (paren (dot A 38)) a) b)");
    check("(a.b) = c", "(claim (paren (dot a b)) c)");
    check("(a + b) = c", "(claim (paren (add a b)) c)");
    check("x = (A.1) y", "(claim x (juxt (paren (dot A 1)) y))");
    let src = "  (A.38)   a = b";
    let stmt = &parse_ok(src).stmts[0];
    let label = stmt.label.as_ref().unwrap();
    assert_eq!(text(src, label.span), "(A.38)");
    assert_eq!(text(src, stmt.span), "(A.38)   a = b");
}

#[test]
fn label_with_comment_right_after() {
    check_err("(A.1)# note\n", "expected a statement after the label `(A.1)`, found end of line", "1:6");
    check_err("(A.1)\na = b", "expected a statement after the label", "1:6");
}

#[test]
fn claims() {
    check("a = b = c = d", "(claim a b c d)");
    check_err("a + b", "a statement needs `=`: write a claim `a = b`, or `let name = …`", "1:1");
}

#[test]
fn prose() {
    check("> free text, with (brackets and # hashes", "(prose \"free text, with (brackets and # hashes\")");
    check(">  two spaces\n>no space\n>", "(prose \" two spaces\")\n(prose \"no space\")\n(prose \"\")");
    check("> a @ \"b\na = b", "(prose \"a @ \\\"b\")\n(claim a b)");
    check_err("(A.1) > text", "a label cannot be put on prose", "1:1");
}

#[test]
fn symbols() {
    check("symbols q0 q1 q2 q3", "(symbols q0 q1 q2 q3)");
    check("symbol x\nsymbols a, b", "(symbols x)\n(symbols a b)");
    check_err("symbols", "expected a name after `symbols`, found end of line", "1:8");
    check_err("symbols a let", "`let` is a keyword and cannot be used as a name", "1:11");
    check_err("symbols a + b", "expected a name, found `+`", "1:11");
}

#[test]
fn lets() {
    check("let p = q ∘ x'", "(let p (compose q x'))");
    check("(A.12) let p = q ∘ x' = (q0 x'0, 𝐪)", "[A.12] (let p (compose q x') (tuple (juxt q0 x'0) 𝐪))");
    check("let (p0, 𝐩) = p", "(let (quat p0 𝐩) p)");
    check("let ((a, b), c) = x", "(let (quat (quat a b) c) x)");
    check("let <a b c> = v\nlet ⟨a, b, c⟩ = v", "(let (vecpat a b c) v)\n(let (vecpat a b c) v)");
    check("let <a b> = v", "(let (vecpat a b) v)");
    check("let R such that q ∘ x = R 𝐱", "(let-such-that R (compose q x) (juxt R 𝐱))");
    check_err("let = b", "expected a name", "1:5");
    check_err("let such = b", "`such` is a keyword", "1:5");
    check_err("let p q = b", "expected `=` or `such that` after the name, found `q`", "1:7");
    check_err("let (a, b) such that x = y", "defines a single name", "1:5");
    check_err("let R such that a = b = c", "takes exactly one `=`", "1:23");
    check_err("let (a b) = x", "expected `,` in the quaternion pattern", "1:8");
    check_err(
        "let (a, b, c) = x",
        "a quaternion pattern `(s, 𝐯)` has exactly two parts: expected `)`, found `,`",
        "1:10",
    );
    check_err("let R\n  such that a = b", "expected a statement, found `such`", "2:3");
    check_err("let <q0q1> = x", "separated by spaces or commas", "1:8");
    check_err("let <> = x", "empty vector pattern", "1:5");
}

#[test]
fn assumptions() {
    check("(H.1) assume 𝐪 • 𝐪 = 1 - q0²", "[H.1] (assume (dot 𝐪 𝐪) (sub 1 (pow q0 2)))");
    check_err("assume a = b = c", "`assume` takes exactly one `=`", "1:14");
    check_err("assume a", "expected `=` in `assume lhs = rhs`, found end of line", "1:9");
}

#[test]
fn keywords_are_reserved() {
    check_err("a = let", "`let` is a keyword and cannot be used as a name", "1:5");
    check_err("a = b such", "found `such`", "1:7");
    check_err("a = dot", "expected an expression after `=`, found `dot`", "1:5");
}

// ---- statement ends ----------------------------------------------------------------------------

#[test]
fn continuation_lines() {
    check("a = b +\n    c", "(claim a (add b c))");
    for op in ["+", "-", "−", "*", "∘", "•", "·", "⋅", ".", "×", "/", "dot", "cross", "="] {
        let src = format!("a = b {op}\n  c");
        let (f, diags) = parse(&src, &Limits::default());
        assert!(diags.is_empty() && f.stmts.len() == 1, "{op}: {}", show(&src, &diags));
    }
    check("a = b + # comment\n  c", "(claim a (add b c))");
    check("a = b\n  = c\n\n  = d", "(claim a b c d)");
    check("let p = (a,\n  b)", "(let p (tuple a b))");
    check("a = b\nc = d", "(claim a b)\n(claim c d)");
}

#[test]
fn continued_comma_is_reported() {
    check_err("a = b,\n c = d", "found `,`", "1:6");
}

#[test]
fn brackets_span_lines() {
    check("a = (b\n + c)", "(claim a (paren (add b c)))");
    // A blank line inside brackets is whitespace when the bracket closes before the next stop.
    check("a = (b\n\n + c)", "(claim a (paren (add b c)))");
    // A `>` at the start of a line can close a vector.
    check("v = <a b\n>", "(claim v (vec a b))");
}

// ---- errata ----------------------------------------------------------------------------------

const A21: &str =
    "(A.21) printed x0(−𝐪) = 0\n       reading x'0 (−𝐪) = 0\n       erratum \"x₀ is printed for x′₀\"\n";

#[test]
fn erratum_block() {
    check(
        A21,
        "[A.21] (erratum (printed (claim (juxt x0 (paren (neg 𝐪))) 0)) \
         (reading [A.21] (claim (juxt x'0 (paren (neg 𝐪))) 0)) \"x₀ is printed for x′₀\")",
    );
}

#[test]
fn erratum_spans() {
    let f = parse_ok(A21);
    let stmt = &f.stmts[0];
    let StmtKind::Erratum(e) = &stmt.kind else { panic!() };
    assert_eq!(e.printed_text, "x0(−𝐪) = 0");
    assert_eq!(text(A21, e.printed_span), "x0(−𝐪) = 0");
    assert_eq!(text(A21, e.reason_span), "\"x₀ is printed for x′₀\"");
    assert_eq!(text(A21, stmt.span), A21.trim_end());
    assert_eq!(text(A21, e.reading.span), "x'0 (−𝐪) = 0");
    // The printed statement's spans are offsets into the whole file.
    let printed = e.printed.as_ref().unwrap();
    assert_eq!(text(A21, printed.span), "x0(−𝐪) = 0");
    let StmtKind::Claim(chain) = &printed.kind else { panic!() };
    assert_eq!(text(A21, chain[0].span), "x0(−𝐪)");
    assert!(e.printed_diagnostics.is_empty());
}

#[test]
fn erratum_with_unbalanced_printed_form() {
    let src = "(A.23) printed (a + b × c) × (−d) = (a × −d) + b × c × −d)\n\
               reading (a + b × c) × (−d) = (a × −d) + (b × c) × −d\n\
               erratum \"one `(` is missing\"";
    let f = parse_ok(src);
    let StmtKind::Erratum(e) = &f.stmts[0].kind else { panic!() };
    assert_eq!(e.printed_diagnostics.len(), 1, "{}", show(src, &e.printed_diagnostics));
    let d = &e.printed_diagnostics[0];
    assert!(d.message.contains("unmatched `)`: this has one more `)` than `(`"), "{}", d.message);
    let last = src.lines().next().unwrap().rfind(')').unwrap();
    assert_eq!(d.span.range(), last..last + 1);
    // The statement could still be built, without the extra `)`.
    assert_eq!(
        sx_stmt(e.printed.as_ref().unwrap()),
        "(claim (cross (paren (add a (cross b c))) (paren (neg d))) \
         (add (paren (cross a (neg d))) (cross-chain b c (neg d))))"
    );
    assert_eq!(
        sx_stmt(&e.reading),
        "[A.23] (claim (cross (paren (add a (cross b c))) (paren (neg d))) \
         (add (paren (cross a (neg d))) (cross (paren (cross b c)) (neg d))))"
    );
}

#[test]
fn erratum_printed_forms_that_do_not_parse() {
    let src = "(A.2) printed a @ b = # comment\nreading a = b\nerratum \"typo\"";
    let f = parse_ok(src);
    let StmtKind::Erratum(e) = &f.stmts[0].kind else { panic!() };
    assert_eq!(e.printed_text, "a @ b =");
    assert!(e.printed.is_none());
    let msgs: Vec<&str> = e.printed_diagnostics.iter().map(|d| d.message.as_str()).collect();
    assert!(msgs.contains(&"unexpected character `@`"), "{msgs:?}");
    assert_eq!(at(src, &e.printed_diagnostics[0]), "1:17");

    let src = "printed > a\nreading a = b\nerratum \"x\"";
    let StmtKind::Erratum(e) = &parse_ok(src).stmts[0].kind else { panic!() };
    assert!(e.printed.is_none() && e.printed_diagnostics[0].message.contains("not prose"));
}

#[test]
fn erratum_reading_spans_lines_and_escapes() {
    check(
        "printed a = b\nreading a = b +\n  c\nerratum \"say \\\"c\\\" \\\\ too\"",
        "(erratum (printed (claim a b)) (reading (claim a (add b c))) \"say \\\"c\\\" \\\\ too\")",
    );
    check(
        "printed let p = q\nreading let p = q'\nerratum \"prime\"",
        "(erratum (printed (let p q)) (reading (let p q')) \"prime\")",
    );
}

#[test]
fn erratum_errors() {
    check_err(
        "(A.1) printed a = b\n(A.2) c = d",
        "expected a `reading` line after the `printed` line",
        "1:1",
    );
    check_err("printed a = b\nreading a = c\n", "expected an `erratum \"…\"` line", "1:1");
    check_err("reading a = b", "`reading` must follow a `printed` line", "1:1");
    check_err("erratum \"x\"", "`erratum` must follow a `printed` line", "1:1");
    check_err(
        "printed a = b\nreading a = c\nerratum x",
        "expected a string `\"…\"` after `erratum`, found `x`",
        "3:9",
    );
    check_err("printed a = b\nreading a = c\nerratum \"x", "unterminated string", "3:9");
    check_err("printed a = b\nreading a = c\nerratum \"\\n\"", "unknown escape `\\n`", "3:10");
    check_err("printed\nreading a = c\nerratum \"x\"", "expected the printed form after `printed`", "1:1");
    // The block is dropped but the next statement is not.
    let (f, diags) = parse("(A.1) printed a = b\n(A.2) c = d", &Limits::default());
    assert_eq!(diags.len(), 1);
    assert_eq!(sx_file(&f), "[A.2] (claim c d)");
}

// ---- errors ------------------------------------------------------------------------------------

#[test]
fn error_messages_say_what_was_expected_and_found() {
    check_err("a = b +", "expected an expression after `+`, found end of line", "1:8");
    check_err("a = b +  # c", "expected an expression after `+`, found end of line", "1:8");
    check_err("a = × b", "expected an expression after `=`, found `×`", "1:5");
    check_err("= b", "expected an expression, found `=`", "1:1");
    check_err("a = (b = c)", "expected `,` or `)`, found `=`", "1:8");
    check_err("a = q^x", "expected an integer exponent or `T` after `^`, found `x`", "1:7");
    check_err("a = q^2.5", "an exponent must be an integer, found `2.5`", "1:7");
    check_err("a = 2\u{305}", "a combining overline must directly follow a name", "1:6");
    check_err("a = q \u{305}", "a combining overline must directly follow a name", "1:7");
    check_err("a = \"s\"", "expected an expression after `=`, found `\"s\"`", "1:5");
    check_err("a = |b", "expected `|` to close the `|`, found end of line", "1:7");
    check_err("a = ()", "empty parentheses", "1:5");
    check_err("a = b ²'", "unexpected character `'`", "1:8");
    check_err("a = ⁻x", "expected superscript digits after `⁻`", "1:5");
}

#[test]
fn bracket_errors() {
    let d = check_err("a = b)", "unmatched `)`: this has one more `)` than `(`", "1:6");
    assert_eq!(d.span.range(), 5..6);
    let d = check_err("a = (b + c", "unclosed `(`", "1:5");
    assert_eq!(d.secondary.len(), 1, "the secondary label says where it should close");
    assert_eq!(d.secondary[0].0.start, 10);
    check_err("a = (b]", "mismatched `]`: expected `)` to close the `(`", "1:7");
    check_err("a = [(b]", "unclosed `(`", "1:6");
    check_err("a = b >", "unmatched `>`", "1:7");
}

#[test]
fn unexpected_characters() {
    check_err("a = b @ c", "unexpected character `@`", "1:7");
    check_err("a = b ≤ c", "unexpected character `≤` (U+2264)", "1:7");
    check_err("a = b_", "unexpected character `_`", "1:6");
}

#[test]
fn entry_errors() {
    check_err("a = <b; c>", "a vector needs its components separated by spaces or commas", "1:7");
    check_err("a = <>", "empty vector", "1:5");
    check_err("a = []", "empty matrix", "1:5");
    check_err("a = <b,,c>", "expected a component after `,`, found `,`", "1:8");
    check_err("a = <,c>", "empty entry", "1:6");
    check_err("a = <b,>", "expected a component after `,`, found `>`", "1:8");
    check_err("a = [b;;c]", "empty row", "1:8");
    check_err("a = [b;]", "empty row", "1:7");
    // `[b c; d]` parses: rows of different lengths can be blocks, checked when lowered.
    check_err("a = <b = c>", "expected `,`, a space or `>` after a vector component, found `=`", "1:8");
}

#[test]
fn many_errors_in_one_file() {
    let src = "(A.1) a = b +\n(A.2) c = d\n(A.3) e = (f\n(A.4) g = h\nx @ y = z\n(A.5) i = j)\nk";
    let (f, diags) = parse(src, &Limits::default());
    assert_eq!(sx_file(&f), "[A.2] (claim c d)\n[A.4] (claim g h)");
    let got: Vec<String> = diags.iter().map(|d| format!("{} {}", at(src, d), d.message)).collect();
    assert_eq!(
        got,
        [
            "1:14 expected an expression after `+`, found end of line",
            "3:11 unclosed `(`",
            "5:3 unexpected character `@`",
            "6:12 unmatched `)`: this has one more `)` than `(`",
            "7:1 a statement needs `=`: write a claim `a = b`, or `let name = …`",
        ]
    );
    assert!(diags.iter().all(|d| d.code == "syntax"));
}

#[test]
fn recovery_inside_unclosed_brackets() {
    // An unclosed bracket stops at a line starting with a label, a keyword or `>`, or at a blank line.
    let cases = [
        ("a = (b\n(A.2) c = d", "[A.2] (claim c d)"),
        ("a = [b\nlet c = d", "(let c d)"),
        ("a = (b\n> prose", "(prose \"prose\")"),
        ("a = [b\n> prose", "(prose \"prose\")"),
        ("a = (b\n\nc = d", "(claim c d)"),
        ("a = ⟨b c\n\nc = d\n\ne = f", "(claim c d)\n(claim e f)"),
    ];
    for (src, expected) in cases {
        let (f, diags) = parse(src, &Limits::default());
        assert_eq!(sx_file(&f), expected, "{src:?}");
        assert_eq!(diags.len(), 1, "{}", show(src, &diags));
        assert!(diags[0].message.starts_with("unclosed"), "{}", diags[0].message);
    }
}

#[test]
fn rendered_diagnostics() {
    let src = "a = (b + c\n";
    let (_, diags) = parse(src, &Limits::default());
    let out = show(src, &diags);
    assert!(out.contains("error[syntax]: unclosed `(`"), "{out}");
    assert!(out.contains("test.vsr:1:5"), "{out}");
}

// ---- what is checked is what is printed ---------------------------------------------------------

/// Insists on a warning with `code` whose message contains `message` at `line:col`, and that the
/// file still parses to `tree`.
#[track_caller]
fn check_warning(src: &str, code: &str, message: &str, expected_at: &str, tree: &str) -> Diagnostic {
    let (file, diags) = parse(src, &Limits::default());
    let found = diags.iter().find(|d| d.code == code && d.message.contains(message));
    let Some(d) = found else {
        panic!("no {code} warning containing {message:?} for {src:?}; got:\n{}", show(src, &diags));
    };
    assert!(!d.is_error(), "{}", show(src, &diags));
    assert!(diags.iter().all(|d| !d.is_error()), "{}", show(src, &diags));
    assert_eq!(at(src, d), expected_at, "position of {:?} in {src:?}", d.message);
    assert_eq!(sx_file(&file), tree, "input: {src:?}");
    d.clone()
}

#[test]
fn stacked_powers_need_brackets() {
    // Mathematics reads 2^3^2 as 2^(3^2) = 512; left to right it was 64. Neither is guessed.
    for (src, col) in [
        ("a = 2^3^2", "1:8"),
        ("a = x²^3", "1:7"),
        ("a = x^2²", "1:8"),
        ("a = x² ³", "1:8"),
        ("a = x^(2)^(3)", "1:10"),
        ("a = x^-1^2", "1:9"),
        ("a = x⁻¹²^2", "1:9"),
        ("a = x²ᵀ³", "1:8"),
        ("a = q̄²^2", "1:8"),
    ] {
        let (f, _) = parse(src, &Limits::default());
        assert!(f.stmts.is_empty(), "{src}: {}", sx_file(&f));
        check_err(src, "stacked powers need brackets", col);
    }
    let d = check_err("(C.1) 2^3^2 = 64", "stacked powers need brackets", "1:10");
    assert_eq!(d.secondary.len(), 1, "the first exponent is pointed at");
    assert!(
        d.notes[0].contains("`(x^3)^2`") && d.notes[0].contains("x^6") && d.notes[0].contains("`x^9`"),
        "{:?}",
        d.notes
    );
    // Brackets say it, and one power with postfixes around it is fine.
    check("a = (2^3)^2 = 2^(9)", "(claim a (pow (paren (pow 2 3)) 2) (pow 2 9))");
    check(
        "a = (x²)³ = x²ᵀ = R^T^2 = q̄⁻¹",
        "(claim a (pow (paren (pow x 2)) 3) (T (pow x 2)) (pow (T R) 2) (pow (bar q) -1))",
    );
}

#[test]
fn a_line_starting_with_an_operator_continues_the_statement() {
    // `+ 1` on the next line was dropped, and the shortened claim held.
    check("(C.1) a^2 = a^2\n      + 1", "[C.1] (claim (pow a 2) (add (pow a 2) 1))");
    for op in ["+", "-", "−", "*", "∘", "•", "·", ".", "×", "/", "dot", "cross"] {
        let src = format!("(C.1) a = b\n  {op} c\n(C.2) d = e");
        let (f, diags) = parse(&src, &Limits::default());
        assert!(diags.is_empty(), "{op}: {}", show(&src, &diags));
        assert_eq!(f.stmts.len(), 2, "{op}: {}", sx_file(&f));
        let StmtKind::Claim(chain) = &f.stmts[0].kind else { panic!() };
        assert_eq!(text(&src, chain[1].span).split_whitespace().collect::<Vec<_>>(), ["b", op, "c"], "{op}");
    }
    check("a = b\n  − c\n  = d", "(claim a (sub b c) d)");
    check("let p = q\n  ∘ r", "(let p (compose q r))");
    check("assume a = b\n  + c", "(assume a (add b c))");
    check(
        "printed a = b\nreading a = b\n  + c\nerratum \"c\"",
        "(erratum (printed (claim a b)) (reading (claim a (add b c))) \"c\")",
    );
    // Nothing to continue: a printed form is one line; prose and the start of the file are not
    // statements (but a sign there begins a claim).
    check_err(
        "printed a = b\n  + c\nreading a = b\nerratum \"x\"",
        "this line starts with `+`, so it continues the statement above, but the line above is a `printed` line",
        "2:3",
    );
    check_err("× b = c", "but there is no statement above", "1:1");
    check_err("> prose\n∘ b = c", "but the line above is prose", "2:1");
    check("> prose\n−b = c", "(prose \"prose\")\n(claim (neg b) c)");
    check("−b = c", "(claim (neg b) c)");
    // A call of `dot`/`cross` at the start of a line begins a new claim.
    check("a = b\ncross(u, v) = w", "(claim a b)\n(claim (call cross u v) w)");
    // A leading sign on a line that is a claim of its own: continuation or new claim? An error.
    let d = check_err(
        "(C.1) a = b\n- c = d",
        "continues the statement above, but it also reads as a claim",
        "2:1",
    );
    assert_eq!(d.secondary.len(), 1);
    check_err("a = b\n+ c = d", "but it also reads as a claim of its own", "2:1");
    // …unless the line above ends in an operator, or the `=` is inside brackets.
    check("a = b +\n- c", "(claim a (add b (neg c)))");
}

#[test]
fn duplicate_labels_are_errors() {
    let src = "(A.5) a = a\n(A.6) b = b\n(A.5) c = d";
    let d = check_err(src, "the label `(A.5)` is used twice", "3:1");
    assert_eq!(d.secondary.len(), 1);
    assert_eq!(at(src, &Diagnostic { span: d.secondary[0].0, ..d.clone() }), "1:1");
    // The second statement is left out, the first kept.
    let (f, _) = parse(src, &Limits::default());
    assert_eq!(sx_file(&f), "[A.5] (claim a a)\n[A.6] (claim b b)");
    // Erratum blocks carry their label.
    let src = "(A.1) a = b\n(A.1) printed x = y\nreading x = x\nerratum \"typo\"";
    check_err(src, "the label `(A.1)` is used twice", "2:1");
    let src = "(A.1) printed x = y\nreading x = x\nerratum \"typo\"\n(A.1) let z = x";
    check_err(src, "the label `(A.1)` is used twice", "4:1");
    // A first statement that did not parse still holds its label.
    check_err("(A.1) a = +\n(A.1) a = a", "the label `(A.1)` is used twice", "2:1");
    check(
        "(A.1) a = a\n(A.1x) a = a\n(B.1) a = a",
        "[A.1] (claim a a)\n[A.1x] (claim a a)\n[B.1] (claim a a)",
    );
}

#[test]
fn look_alike_letters_are_warned_about() {
    // (`cos` itself is the cosine, a reserved name: see docs/language.md, "Angles".)
    let d = check_warning(
        "symbols cost\n(C.1) cоst = cost",
        "confusable",
        "U+043E CYRILLIC SMALL LETTER O (`о`), which looks like Latin `o`",
        "2:7",
        "(symbols cost)\n[C.1] (claim cоst cost)",
    );
    assert!(d.message.contains("`cоst` and `cost` are different names"), "{}", d.message);
    // Each Cyrillic look-alike, among Latin letters or alone, and Greek omicron.
    for c in ['а', 'е', 'р', 'с', 'у', 'х', 'і', 'ј', 'ѕ', 'о'] {
        for name in [format!("q{c}"), c.to_string()] {
            let src = format!("a = {name}");
            let (_, diags) = parse(&src, &Limits::default());
            assert_eq!(diags.len(), 1, "{name}: {}", show(&src, &diags));
            assert_eq!(
                (diags[0].code, diags[0].severity),
                ("confusable", versor_engine::diag::Severity::Warning)
            );
        }
    }
    check_warning("a = ο", "confusable", "GREEK SMALL LETTER OMICRON", "1:5", "(claim a ο)");
    check_warning("a = ρx", "confusable", "GREEK SMALL LETTER RHO", "1:5", "(claim a ρx)");
    check_warning("a = xʹ", "confusable", "MODIFIER LETTER PRIME", "1:5", "(claim a xʹ)");
    check_warning("a = 𝑥", "confusable", "looks like Latin `x`", "1:5", "(claim a 𝑥)");
    check_warning("a = xˊ", "confusable", "MODIFIER LETTER ACUTE ACCENT", "1:5", "(claim a xˊ)");
    // A precomposed `ā` is a letter, not the conjugate `a̅` it looks like.
    check_warning("a = ā", "confusable", "looks like the conjugate `a\u{304}`", "1:5", "(claim a ā)");
    check("a = a\u{304}", "(claim a (bar a))");
    // Once per name, not at every use.
    let (_, diags) = parse("a = хy + хy + хy", &Limits::default());
    assert_eq!(diags.len(), 1);
    // Greek letters as math symbols are fine, and so are bold vectors.
    check(
        "a = θ + ω + φ + α + ν + ρ + θx + 𝐪 + Δ",
        "(claim a (add (add (add (add (add (add (add (add θ ω) φ) α) ν) ρ) θx) 𝐪) Δ))",
    );
    // Prose is not read.
    check("> the Cyrillic о", "(prose \"the Cyrillic о\")");
    // The skeleton maps look-alikes to Latin, for comparing declared names.
    use versor_engine::syntax::skeleton;
    assert_eq!(skeleton("cоs"), "cos");
    assert_eq!(skeleton("хр"), "xp");
    assert_eq!(skeleton("𝐪"), "𝐪");
    assert_ne!(skeleton("q"), skeleton("𝐪"));
    assert_eq!(skeleton("xᵢ"), skeleton("x_i"));
}

#[test]
fn a_byte_order_mark_is_skipped() {
    let src = "\u{feff}(A.1) a = b\nc = d";
    check(src, "[A.1] (claim a b)\n(claim c d)");
    let f = parse_ok(src);
    assert_eq!(text(src, f.stmts[0].label.as_ref().unwrap().span), "(A.1)");
    assert_eq!(f.stmts[0].label.as_ref().unwrap().span.start, 3, "spans are offsets into the original");
    check("\u{feff}a = b", "(claim a b)");
    // Positions do not count it as a column; the renderer does not show it.
    let src = "\u{feff}a = +";
    check_err(src, "expected an expression after `+`", "1:6");
    let (_, diags) = parse(src, &Limits::default());
    let out = show(src, &diags);
    assert!(out.contains("test.vsr:1:6") && !out.contains('\u{feff}') && !out.contains("feff"), "{out}");
    // Anywhere else it is an invisible character, an error.
    check_err(
        "a = b\u{feff}",
        "invisible character U+FEFF ZERO WIDTH NO-BREAK SPACE (byte-order mark) is not allowed",
        "1:6",
    );
}

#[test]
fn juxtaposition_before_a_keyword_call() {
    // `2 cross(u, v)` read as 2 × (u, v), the cross product of 2 and a quaternion.
    check("a = 2 cross(u, v)", "(claim a (juxt 2 (call cross u v)))");
    check(
        "a = 2cross(u, v) = -dot(u, v) x",
        "(claim a (juxt 2 (call cross u v)) (neg (juxt (call dot u v) x)))",
    );
    check("a = x dot(u, v)", "(claim a (juxt x (call dot u v)))");
    check("v = <2 cross(u, v) w>", "(claim v (vec 2 (call cross u v) w))");
    check("v = <2cross(u, v) w>", "(claim v (vec (juxt 2 (call cross u v)) w))");
    // With one argument it was surely meant as the operator: say so.
    let d = check_err(
        "a = u cross(v)",
        "`cross(` right after an operand is a call of `cross` times that operand",
        "1:7",
    );
    assert!(d.notes[0].contains("`a × (b)`"), "{:?}", d.notes);
    check_err("a = u dot(v)", "this call has 1 argument", "1:7");
}

#[test]
fn control_and_bidi_characters_are_errors() {
    for (c, name, kind) in [
        ('\u{0}', "U+0000 NULL", "control"),
        ('\u{7}', "U+0007 BELL", "control"),
        ('\u{1b}', "U+001B ESCAPE", "control"),
        ('\u{b}', "U+000B LINE TABULATION", "control"),
        ('\u{85}', "U+0085 NEXT LINE", "control"),
        ('\u{9b}', "U+009B", "control"),
        ('\u{202a}', "U+202A LEFT-TO-RIGHT EMBEDDING", "control"),
        ('\u{202e}', "U+202E RIGHT-TO-LEFT OVERRIDE", "control"),
        ('\u{2066}', "U+2066 LEFT-TO-RIGHT ISOLATE", "control"),
        ('\u{2069}', "U+2069 POP DIRECTIONAL ISOLATE", "control"),
        ('\u{200b}', "U+200B ZERO WIDTH SPACE", "invisible"),
        ('\u{2062}', "U+2062 INVISIBLE TIMES", "invisible"),
        ('\u{2028}', "U+2028 LINE SEPARATOR", "invisible"),
    ] {
        let msg = format!("{kind} character {name}");
        // In a statement, a comment, a string, prose and a printed line: always located.
        for (src, col) in [
            (format!("a = b{c} + c"), "1:6"),
            (format!("a = b # note {c} x"), "1:14"),
            (format!("> prose {c}"), "1:9"),
            (format!("(A.1) printed a {c}= b\nreading a = b\nerratum \"x\""), "1:17"),
            (format!("printed a = b\nreading a = b\nerratum \"x{c}\""), "3:11"),
        ] {
            let (f, diags) = parse(&src, &Limits::default());
            let d = check_err(&src, &msg, col);
            assert!(d.message.ends_with("is not allowed"), "{}", d.message);
            assert_eq!(d.code, "control");
            assert!(f.stmts.is_empty(), "{src:?}: {}", sx_file(&f));
            // The renderer never prints it raw.
            let out = show(&src, &diags);
            assert!(!out.contains(c), "{src:?}: raw in\n{out}");
            assert!(out.contains(&format!("\\u{{{:x}}}", c as u32)), "{out}");
        }
    }
    // A run of them is one error; tab, line feed and CR LF are fine; a lone CR is not.
    let (_, diags) = parse("a = b\u{202e}\u{202e}\u{202e}", &Limits::default());
    assert_eq!(diags.len(), 1);
    assert!(diags[0].message.contains("nor are the 2 characters after it"), "{}", diags[0].message);
    check("a\t= b\r\nc = d", "(claim a b)\n(claim c d)");
    // Also right after a backslash in a string (not an "unknown escape" quoting it raw).
    let d = check_err(
        "printed a = b\nreading a = b\nerratum \"\\\u{202e}\"",
        "U+202E RIGHT-TO-LEFT OVERRIDE",
        "3:11",
    );
    assert!(!d.message.contains('\u{202e}'));
    check_err("a = b\rc = d", "U+000D CARRIAGE RETURN (not followed by a line feed)", "1:6");
}

#[test]
fn the_renderer_escapes_what_it_prints() {
    use versor_engine::Span;
    // Even a diagnostic made elsewhere, on a line with raw controls, in its message and labels.
    let src = "x = 1\n(A.1) a\u{202e} = b\u{0}c\u{1b}[31m\n";
    let b = src.find("b\u{0}").unwrap();
    let d = Diagnostic::error("name", Span::new(b, b + 1), "unknown name `b\u{202e}`")
        .with_label("here\u{7}")
        .with_secondary(Span::new(6, 11), "label")
        .with_note("note\u{2066}");
    let out = versor_engine::diag::render("f\u{202e}.versor", src, &[d]);
    for c in ['\u{202e}', '\u{0}', '\u{1b}', '\u{7}', '\u{2066}'] {
        assert!(!out.contains(c), "raw U+{:04X} in\n{out}", c as u32);
    }
    assert!(out.contains("a\\u{202e} = b\\u{0}c\\u{1b}[31m"), "{out}");
    assert!(out.contains("f\\u{202e}.versor:2:"), "{out}");
    // The caret is still under `b` (moved by the escape before it).
    let line = out.lines().find(|l| l.contains("a\\u{202e} = b")).unwrap();
    let caret = out.lines().find(|l| l.contains('^')).unwrap();
    assert_eq!(caret.find('^'), line.find(" b").map(|i| i + 1), "{out}");
    assert_eq!(versor_engine::diag::escape_text("a\r\nb\rc"), "a\r\nb\\u{d}c");
}

// ---- limits ------------------------------------------------------------------------------------

#[test]
fn deep_nesting_is_a_limit_not_a_crash() {
    let limits = Limits::default();
    let n = 100_000;
    check_limit(&"(".repeat(n), &limits, "max_nesting");
    check_limit(&format!("a = {}b", "(".repeat(n)), &limits, "max_nesting");
    check_limit(&format!("a = {}b{}", "(".repeat(n), ")".repeat(n)), &limits, "max_nesting");
    check_limit(&format!("a = {}b", "-".repeat(n)), &limits, "max_nesting");
    check_limit(&format!("a = {}b", "−".repeat(n)), &limits, "max_nesting");
    check_limit(&format!("a = {}b", "[".repeat(n)), &limits, "max_nesting");
    check_limit(&format!("a = {}b", "<".repeat(n)), &limits, "max_nesting");
    check_limit(&format!("a = {}b", "|".repeat(n)), &limits, "max_nesting");
    check_limit(&format!("a = {}b", "-[".repeat(n)), &limits, "max_nesting");
    check_limit(&format!("let {} = b", "(".repeat(n)), &limits, "max_nesting");
    check_limit(&format!("a = b{}", "^T".repeat(n)), &limits, "max_nesting");
    check_limit(&format!("a = b{}", "^T\u{305}".repeat(n)), &limits, "max_nesting");
    check_limit(&format!("a = b{}", "ᵀ".repeat(n)), &limits, "max_nesting");
    // Long flat chains build deep trees too.
    check_limit(&format!("a = b{}", " + b".repeat(n)), &limits, "max_nesting");
    check_limit(&format!("a = b{}", " b".repeat(n)), &limits, "max_nesting");
    // …but an unbracketed × chain is flat: it is the checker's business (`max_readings`).
    let chain = claim(&format!("a = b{}", " × b".repeat(n)));
    assert!(matches!(&chain[1].kind, ExprKind::CrossChain { items, .. } if items.len() == n + 1));
}

#[test]
fn nesting_right_at_the_limit_parses() {
    // 128 levels of every kind of bracket, on the test thread's ordinary stack.
    let kinds = [("(", ")"), ("[", "]"), ("<", ">"), ("⟨", "⟩"), ("|", "|"), ("conj(", ")"), ("(a, ", ")")];
    let (mut open, mut close) = (String::new(), String::new());
    for i in 0..Limits::default().max_nesting {
        let (o, c) = kinds[i % kinds.len()];
        open.push_str(o);
        close.insert_str(0, c);
    }
    let src = format!("x = {open}b{close}");
    let (f, diags) = parse(&src, &Limits::default());
    assert!(diags.is_empty(), "{}", show(&src, &diags));
    assert_eq!(f.stmts.len(), 1);
}

#[test]
fn nesting_limit_is_exact() {
    let limits = Limits { max_nesting: 3, ..Limits::default() };
    let (f, diags) = parse("a = (((b)))", &limits);
    assert!(diags.is_empty() && f.stmts.len() == 1);
    check_limit("a = ((((b))))", &limits, "max_nesting");
    check_limit("a = ---b + c", &limits, "max_nesting");
    check_limit("a = b + b + b + b + b", &limits, "max_nesting");
    // Statements after the one over the limit are still parsed.
    let (f, diags) = parse("a = ((((b))))\nc = d", &limits);
    assert_eq!((diags.len(), sx_file(&f).as_str()), (1, "(claim c d)"));
}

#[test]
fn many_unclosed_brackets_stay_fast() {
    let src = "a = (b\n\n".repeat(20_000);
    let started = Instant::now();
    let (f, diags) = parse(&src, &Limits::default());
    assert!(started.elapsed() < Duration::from_secs(10), "{:?}", started.elapsed());
    assert_eq!((f.stmts.len(), diags.len()), (0, 20_000));
}

#[test]
fn number_and_exponent_limits() {
    let limits = Limits::default();
    let ok = format!("a = {}", "9".repeat(60));
    assert_eq!(parse(&ok, &limits).1, vec![]);
    check_limit(&format!("a = {}", "9".repeat(61)), &limits, "max_number_digits");
    check_limit(&format!("a = {}.5", "9".repeat(60)), &limits, "max_number_digits");
    check_limit("a = x^99999999999999999999", &limits, "max_exponent");
    check_limit("a = x^(-99999999999999999999)", &limits, "max_exponent");
    check_limit("a = x⁹⁹⁹⁹⁹⁹⁹⁹⁹⁹⁹⁹⁹⁹⁹⁹⁹⁹⁹⁹", &limits, "max_exponent");
    check(
        "a = x^9223372036854775807 = x^-9223372036854775808",
        "(claim a (pow x 9223372036854775807) (pow x -9223372036854775808))",
    );
}

// ---- spans -------------------------------------------------------------------------------------

#[test]
fn binary_spans() {
    let src = "a = q0 + 𝐪 × 𝐱'";
    let chain = claim(src);
    let ExprKind::Binary { op: BinOp::Add, op_span, rhs, .. } = &chain[1].kind else { panic!() };
    assert_eq!(text(src, chain[1].span), "q0 + 𝐪 × 𝐱'");
    assert_eq!(text(src, *op_span), "+");
    let ExprKind::Binary { op: BinOp::Cross, op_span, .. } = &rhs.kind else { panic!() };
    assert_eq!(text(src, *op_span), "×");
    assert_eq!(text(src, rhs.span), "𝐪 × 𝐱'");
}

#[test]
fn juxtaposition_has_an_empty_operator_span() {
    let src = "a = 2 q0(x)";
    let chain = claim(src);
    let ExprKind::Binary { op: BinOp::Juxt, op_span, lhs, rhs } = &chain[1].kind else { panic!() };
    assert_eq!(op_span.start, op_span.end);
    assert_eq!(op_span.start, rhs.span.start);
    assert_eq!(text(src, rhs.span), "(x)");
    assert_eq!(text(src, lhs.span), "2 q0");
}

#[test]
fn other_spans() {
    let src = "a = −q̄² × [b c] × ⟨d⟩ × |e|ᵀ";
    let chain = claim(src);
    let ExprKind::CrossChain { items, op_spans } = &chain[1].kind else { panic!() };
    let texts: Vec<&str> = items.iter().map(|e| text(src, e.span)).collect();
    assert_eq!(texts, ["−q̄²", "[b c]", "⟨d⟩", "|e|ᵀ"]);
    assert!(op_spans.iter().all(|s| text(src, *s) == "×"));
    let ExprKind::Neg(pow) = &items[0].kind else { panic!() };
    let ExprKind::Pow { base, exp_span, .. } = &pow.kind else { panic!() };
    assert_eq!((text(src, base.span), text(src, *exp_span)), ("q̄", "²"));
    let src = "a = x^(−12)";
    let ExprKind::Pow { exp_span, .. } = &claim(src)[1].kind else { panic!() };
    assert_eq!(text(src, *exp_span), "(−12)");
    let src = "let (p0, <a b>) = x";
    let StmtKind::Let { pattern, .. } = &parse_ok(src).stmts[0].kind else { panic!() };
    assert_eq!(text(src, pattern.span()), "(p0, <a b>)");
}

// ---- real lines of the target input --------------------------------------------------------

#[test]
fn target_line_a24() {
    check(
        "(A.24) p ∘ q̄ = (−q0(𝐪 • 𝐱') + q0𝐱' • 𝐪 + 𝐪 × 𝐱' • 𝐪, q0(q0𝐱' + 𝐪 × 𝐱') + (q0𝐱' × −𝐪) + (𝐪 × 𝐱' × −𝐪) + 𝐪(𝐪 • 𝐱'))",
        "[A.24] (claim (compose p (bar q)) (tuple \
         (add (add (neg (juxt q0 (paren (dot 𝐪 𝐱')))) (dot (juxt q0 𝐱') 𝐪)) (dot (cross 𝐪 𝐱') 𝐪)) \
         (add (add (add (juxt q0 (paren (add (juxt q0 𝐱') (cross 𝐪 𝐱')))) (paren (cross (juxt q0 𝐱') (neg 𝐪)))) \
         (paren (cross-chain 𝐪 𝐱' (neg 𝐪)))) (juxt 𝐪 (paren (dot 𝐪 𝐱'))))))",
    );
}

#[test]
fn target_matrix_a38() {
    let src = "(A.38) R = [q0² + q1² − q2² − q3²   −2q0q3 + 2q1q2   2q0q2 + 2q1q3;\n\
               \x20           2q0q3 + 2q1q2   q0² − q1² + q2² − q3²   −2q0q1 + 2q2q3;\n\
               \x20           −2q0q2 + 2q1q3   2q0q1 + 2q2q3   q0² − q1² − q2² + q3²]";
    let sq = |q: &str| format!("(pow {q} 2)");
    let two = |a: &str, b: &str| format!("(juxt (juxt 2 {a}) {b})");
    let sum4 = |o1: &str, o2: &str, o3: &str| {
        format!("({o3} ({o2} ({o1} {} {}) {}) {})", sq("q0"), sq("q1"), sq("q2"), sq("q3"))
    };
    let row1 = format!(
        "({} (add (neg {}) {}) (add {} {}))",
        sum4("add", "sub", "sub"),
        two("q0", "q3"),
        two("q1", "q2"),
        two("q0", "q2"),
        two("q1", "q3")
    );
    let row2 = format!(
        "((add {} {}) {} (add (neg {}) {}))",
        two("q0", "q3"),
        two("q1", "q2"),
        sum4("sub", "add", "sub"),
        two("q0", "q1"),
        two("q2", "q3")
    );
    let row3 = format!(
        "((add (neg {}) {}) (add {} {}) {})",
        two("q0", "q2"),
        two("q1", "q3"),
        two("q0", "q1"),
        two("q2", "q3"),
        sum4("sub", "sub", "add")
    );
    check(src, &format!("[A.38] (claim R (mat {row1} {row2} {row3}))"));
}

// ---- robustness ------------------------------------------------------------------------------

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2000))]

    /// Whatever the input: no panic, and every span is inside the text on character boundaries.
    #[test]
    fn never_panics_and_spans_are_in_bounds(
        src in "([a-z0-9 ()\\[\\]<>⟨⟩|+−*×•∘/^=,;.'′\"#²⁻ᵀ𝐪_\u{304}\n\r\t\u{0}\u{202e}\u{2066}\u{feff}\u{200b}\u{85}оаⁿā-]|\\(A\\.1\\) |printed |reading |erratum |let |> |cross\\(|dot\\(){0,40}"
    ) {
        let (file, diags) = parse(&src, &Limits::default());
        let ok = |s: versor_engine::Span| {
            s.start <= s.end && (s.end as usize) <= src.len()
                && src.is_char_boundary(s.start as usize) && src.is_char_boundary(s.end as usize)
        };
        for d in &diags {
            proptest::prop_assert!(ok(d.span), "{:?} in {:?}", d, src);
            for (s, _) in &d.secondary {
                proptest::prop_assert!(ok(*s), "{:?} in {:?}", d, src);
            }
        }
        for s in &file.stmts {
            proptest::prop_assert!(ok(s.span), "{:?} in {:?}", s, src);
        }
        // Whatever the input, the rendered diagnostics never hold a control or invisible
        // character raw (a carriage return only before a line feed).
        let out = show(&src, &diags);
        let raw = out.char_indices().find(|&(i, c)| {
            versor_engine::diag::must_escape(c) && !(c == '\r' && out.as_bytes().get(i + 1) == Some(&b'\n'))
        });
        proptest::prop_assert!(raw.is_none(), "raw {:?} in the rendering of {:?}:\n{}", raw, src, out);
        // A control or invisible character anywhere (but a BOM at the start) is an error.
        let body = src.strip_prefix('\u{feff}').unwrap_or(&src);
        if body.char_indices().any(|(i, c)| {
            c != '\t' && c != '\n' && versor_engine::diag::must_escape(c)
                && !(c == '\r' && body.as_bytes().get(i + 1) == Some(&b'\n'))
        }) {
            proptest::prop_assert!(diags.iter().any(|d| d.code == "control"), "{:?}", src);
        }
    }
}

#[test]
fn other_ways_text_was_read_differently() {
    // `2 3` was 6.
    check_err("(C.1) 6 = 2 3", "two numbers side by side", "1:13");
    check_err("a = 2² 3", "two numbers side by side", "1:8");
    check_err("a = x 2.5 3", "two numbers side by side", "1:11");
    check(
        "a = 2 x 3 = 2(3) = x^2 3 = <1 2 3>",
        "(claim a (juxt (juxt 2 x) 3) (juxt 2 (paren 3)) (juxt (pow x 2) 3) (vec 1 2 3))",
    );
    // Two combining bars display as one; `q̄̄` was silently q.
    check_err("a = q\u{304}\u{304}", "two combining bars in a row", "1:7");
    check_err("a = q\u{305}\u{304}", "two combining bars in a row", "1:7");
    check("a = (q\u{304})\u{304}", "(claim a (bar (paren (bar q))))");
    // Superscript letters print as exponents but were letters of a name: `xⁿ` one name.
    check_err("a = xⁿ", "superscript letter `ⁿ` (U+207F) cannot be read", "1:6");
    check_err("a = 2ᵃ", "superscript letter `ᵃ`", "1:6");
    check("a = xᵀ", "(claim a (T x))");
    // A matrix line starting with a spaced sign: a new row or the entry above continued?
    check_err("m = [a b\n + c d]", "a matrix row starts with `+` and a space", "2:2");
    check_err("m = [a b\n  - c d]", "a matrix row starts with `-` and a space", "2:3");
    check("m = [a b\n  −c d]", "(claim m (mat (a b) ((neg c) d)))");
    // An operator at the end of a line before a label, a keyword or prose is an error, not a
    // statement that silently ends early.
    check_err("(A.1) a = b +\n(A.2) c = d", "expected an expression after `+`, found end of line", "1:14");
    check_err("a = b ×\nlet c = d", "expected an expression after `×`, found end of line", "1:8");
    check_err("a = b −\n> prose", "expected an expression after `−`, found end of line", "1:8");
    // …or before a blank line: `a = b +`, blank, `c = d` was read as `a = b + c = d`.
    check_err("a = b +\n\nc = d", "expected an expression after `+`, found end of line", "1:8");
    let (f, _) = parse("a = b +\n\nc = d", &Limits::default());
    assert_eq!(sx_file(&f), "(claim c d)");
    check("a = b +\n  c", "(claim a (add b c))");
    // `1/2 x` was 1/(2x); printed, (1/2)·x is the usual reading of numbers before factors: read
    // so, with a warning. With a name on either side of the `/` it stays an error.
    for (src, tree) in [
        ("a = 1/2 x", "(claim a (juxt (div 1 2) x))"),
        ("a = 3/4 x y", "(claim a (juxt (juxt (div 3 4) x) y))"),
        ("a = b + 1/2 x (y)", "(claim a (add b (juxt (juxt (div 1 2) x) (paren y))))"),
    ] {
        let (f, diags) = parse(src, &Limits::default());
        assert_eq!(sx_file(&f), tree, "{src}");
        assert!(
            matches!(&diags[..], [d] if !d.is_error() && d.code == "fraction" && d.message.contains("is read as")),
            "{src}: {}",
            show(src, &diags)
        );
    }
    check_err("a = 1/b x", "a product side by side after `/`", "1:7");
    check_err("a = 1/x 2", "a product side by side after `/`", "1:7");
    check_err("a = 1/−2 x", "a product side by side after `/`", "1:7");
    // A vulgar fraction is one number: `½ x` is (1/2)·x with no warning, `2 ½` two numbers.
    check("a = ½ x = ⅔", "(claim a (juxt 1/2 x) 2/3)");
    check_err("a = 2 ½", "two numbers side by side", "1:7");
    // `⊗` is an operator of the ∘ level; `convention` a statement of its own.
    check("a = p ⊗ q ∘ r + s", "(claim a (add (compose (otimes p q) r) s))");
    check("convention jpl\nconvention Hamilton", "(convention Jpl)\n(convention Hamilton)");
    // An order after the product, or alone; `scalar-last` lexes as `scalar`, `-`, `last`.
    check(
        "convention jpl scalar-last\nconvention Hamilton scalar first\nconvention scalar-last",
        "(convention Jpl ScalarLast)\n(convention Hamilton ScalarFirst)\n(convention ScalarLast)",
    );
    // A bad word is located and the message lists what is accepted.
    check_err("convention jpl scalar-middle", "expected `scalar-first` or `scalar-last`", "1:23");
    check_err("convention scalar", "expected `scalar-first` or `scalar-last`", "1:18");
    check_err(
        "convention passive",
        "`hamilton` or `jpl` (the product) or `scalar-first` or `scalar-last`",
        "1:12",
    );
    check_err("convention scalar-last jpl", "the end of the statement", "1:24");
    check_err("a = a / 2b", "a product side by side after `/`", "1:9");
    check_err("a = a / -b c", "a product side by side after `/`", "1:9");
    check(
        "a = (1/2) x = 1/(2 x) = x/2 = 2 x/y = a/b² = a/b/c",
        "(claim a (juxt (paren (div 1 2)) x) (div 1 (paren (juxt 2 x))) (div x 2) (div (juxt 2 x) y) (div a (pow b 2)) (div (div a b) c))",
    );
    // `|a|b|c|` pairs its bars one of two ways.
    check_err("a = |a|b|c|", "these bars can be read two ways", "1:5");
    check_err("a = 2|a|b|c|", "these bars can be read two ways", "1:6");
    check_err("a = |a|(b)|c|", "these bars can be read two ways", "1:5");
    check(
        "a = |a||b| = |a| b |c| = |a| (b) |c| = |a + |b||",
        "(claim a (juxt (abs a) (abs b)) (juxt (juxt (abs a) b) (abs c)) (juxt (juxt (abs a) (paren b)) (abs c)) (abs (add a (abs b))))",
    );
    // Trailing tokens after a complete expression are errors.
    check_err("a = b \"c\"", "expected `=` or the end of the statement, found `\"c\"`", "1:7");
    check_err("assume a = b c)", "unmatched `)`", "1:15");
    check_err("a = b ²'", "unexpected character `'`", "1:8");
    check_err("a = (b)'", "unexpected character `'`", "1:8");
    let d = check_err("a = b’", "unexpected character `’` (U+2019)", "1:6");
    assert!(d.notes[0].contains("a prime is `'` or `′`"), "{:?}", d.notes);
    for (src, note) in [
        ("a = b – c", "a dash is not a minus"),
        ("a = b ⨯ c", "the cross product is `×`"),
        ("a = b ∙ c", "the dot product is `•`"),
        ("a = 〈b c〉", "a vector opens with `⟨`"),
    ] {
        let (_, diags) = parse(src, &Limits::default());
        assert!(
            diags.iter().any(|d| d.is_error() && d.notes.iter().any(|n| n.contains(note))),
            "{}",
            show(src, &diags)
        );
    }
    let d = check_err("a = x″", "unexpected character `″` (U+2033)", "1:6");
    assert!(d.notes[0].contains("two primes"), "{:?}", d.notes);
}

#[test]
fn hostile_inputs_stay_fast() {
    let n = 50_000;
    for src in [
        format!("a = b{}", "\n+ b".repeat(n)),
        format!("a = b{}", "\n- b = c".repeat(n)),
        "(A.1) a = a\n".repeat(n),
        format!("a = b # {}", "\u{202e}".repeat(n)),
        format!("a = b{}", "\u{202e}x".repeat(n)),
        format!("\"{}", "\u{202e}".repeat(n)),
        (0..n).map(|i| format!("a{i}о = b\n")).collect::<String>(),
        format!("a = {}", "|a|b".repeat(n)),
        format!("a = {}", "2^2".repeat(n)),
        format!("m = [a{}]", "\n + b".repeat(n)),
    ] {
        let started = Instant::now();
        let (_, diags) = parse(&src, &Limits::default());
        let head: String = src.chars().take(12).collect();
        assert!(started.elapsed() < Duration::from_secs(10), "{:?} for {head:?}…", started.elapsed());
        let out = show(&src, &diags[..diags.len().min(3)]);
        assert!(!out.contains('\u{202e}'));
    }
}

#[test]
fn functions_are_defined_and_applied_where_the_file_defines_them() {
    check("let R(q) = q q", "(let-fn)".replace("(let-fn)", "(fn R (q) (juxt q q))").as_str());
    check("let f(a, (s, v)) = a s", "(fn f (a (quat s v)) (juxt a s))");
    // `R(p)` is an application only where `let R(` defines R; otherwise a product as before.
    check("let R(q) = q\nR(p) = x0(p)", "(fn R (q) q)\n(claim (call R p) (juxt x0 (paren p)))");
    // An application binds its postfixes: R(p)ᵀ is the transpose of the application.
    check("let R(q) = q\nR(p)ᵀ = a", "(fn R (q) q)\n(claim (T (call R p)) a)");
    // With a space it is not an application (the lowering says so).
    check("let R(q) = q\nR (p) = a", "(fn R (q) q)\n(claim (juxt R (paren p)) a)");
    check_err("let R(q) = q = q", "a function definition has one right side", "1:14");
    check_err("let R(q = q", "expected `,` or `)` after a parameter", "1:9");
    check_err("let R() = q", "expected a name", "1:7");
}

#[test]
fn entries_are_attached_integer_brackets() {
    check("R[1,2] = a", "(claim (index R 1 2) a)");
    check("v[2] = a", "(claim (index v 2) a)");
    check("(R S)[3,1] = a", "(claim (index (paren (juxt R S)) 3 1) a)");
    check("Rᵀ[1,2]² = a", "(claim (pow (index (T R) 1 2) 2) a)");
    // With a space, or with anything but integers, it is a product with a literal as before.
    check("v [2] = a", "(claim (juxt v (mat (2))) a)");
    check("v[a] = a", "(claim (juxt v (mat (a))) a)");
    check("[R[1,1] R[1,2]] = a", "(claim (mat ((index R 1 1) (index R 1 2))) a)");
    check_err("R[99999999999,1] = a", "the index `99999999999` is too large", "1:3");
}
