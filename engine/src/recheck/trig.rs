//! The re-checker's reading of `cos`, `sin` and `tan`, written again from the language's
//! definition (docs/language.md, "Angles") without the engine's lowering.
//!
//! A symbol that is the argument of one of them anywhere in the file (printed forms of errata
//! included) is an angle; its argument is read as a rational multiple `q·θ` of the angle. With
//! `D` the least common multiple of the denominators of the angle's multiples, the angle is the
//! pair of names `cos(θ/D)`, `sin(θ/D)` (`cos θ`, `sin θ` for D = 1) bound by the built-in
//! hypothesis `cos²(θ/D) + sin²(θ/D) = 1`, and `cos(mθ/D) + i sin(mθ/D)` is computed here as the
//! m-fold product of `cos(θ/D) + i sin(θ/D)` with itself. An angle used anywhere else is an error.

use std::collections::HashMap;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive};

use super::eval::{Kind, Names, Val, parse_number};
use super::npoly::NPoly;
use crate::syntax::ast::{self, BinOp, Expr, ExprKind};

/// The multiples beyond which the re-check refuses to expand (work stays bounded).
const MAX_MULTIPLE: u64 = 1024;

pub fn is_trig(name: &str) -> bool {
    matches!(name, "cos" | "sin" | "tan")
}

/// `e` as a multiple `q·θ` of one name: the name and q. Only names, brackets, negation, a
/// positive integer or fraction in front and a division by one.
fn linear(e: &Expr) -> Result<(&str, BigRational), String> {
    // A positive factor: an integer, a vulgar fraction (`1/2` as the lexer spells `½`), or an
    // integer over an integer (`1/2 θ`).
    fn positive(x: &Expr) -> Result<BigRational, String> {
        match &x.kind {
            ExprKind::Paren(inner) => positive(inner),
            ExprKind::Num(t) if !t.contains('.') && t.len() <= 6 => {
                let n = parse_number(t).ok_or("not a number")?;
                if n.is_positive() { Ok(n) } else { Err("a zero factor".into()) }
            }
            ExprKind::Binary { op: BinOp::Div, lhs, rhs, .. }
                if matches!((&lhs.kind, &rhs.kind), (ExprKind::Num(_), ExprKind::Num(_))) =>
            {
                Ok(positive(lhs)? / positive(rhs)?)
            }
            _ => Err("an angle's multiple must be written with integers or fractions".into()),
        }
    }
    match &e.kind {
        ExprKind::Name(id) => Ok((&id.name, BigRational::one())),
        ExprKind::Paren(x) => linear(x),
        ExprKind::Neg(x) => linear(x).map(|(n, q)| (n, -q)),
        ExprKind::Binary { op: BinOp::Div, lhs, rhs, .. } => {
            let k = positive(rhs)?;
            linear(lhs).map(|(n, q)| (n, q / k))
        }
        ExprKind::Binary { op: BinOp::Juxt | BinOp::Star, lhs, rhs, .. } => {
            let k = positive(lhs)?;
            linear(rhs).map(|(n, q)| (n, q * k))
        }
        _ => Err("the argument of cos, sin or tan is not a rational multiple of one angle".into()),
    }
}

fn lcm(a: &BigInt, b: &BigInt) -> BigInt {
    let g = num_integer::Integer::gcd(a, b);
    a / g * b
}

/// The angles of `file` among `symbols`, each with its finest denominator D.
pub fn angles(file: &ast::File, symbols: &rustc_hash::FxHashSet<String>) -> HashMap<String, BigInt> {
    let mut out: HashMap<String, BigInt> = HashMap::new();
    let mut exprs: Vec<&Expr> = Vec::new();
    let mut stmts: Vec<&ast::Stmt> = Vec::new();
    for s in &file.stmts {
        match &s.kind {
            ast::StmtKind::Erratum(e) => {
                stmts.push(&e.reading);
                stmts.extend(e.printed.as_ref());
            }
            _ => stmts.push(s),
        }
    }
    for s in stmts {
        match &s.kind {
            ast::StmtKind::Let { chain, .. } | ast::StmtKind::Claim(chain) => exprs.extend(chain),
            ast::StmtKind::LetSuchThat { lhs, rhs, .. } | ast::StmtKind::Assume { lhs, rhs } => {
                exprs.extend([lhs, rhs])
            }
            _ => {}
        }
    }
    while let Some(e) = exprs.pop() {
        if let ExprKind::Call { func, args } = &e.kind {
            if let ([arg], true) = (args.as_slice(), is_trig(&func.name)) {
                if let Ok((name, q)) = linear(arg) {
                    if symbols.contains(name) {
                        let d = out.entry(name.to_string()).or_insert_with(BigInt::one);
                        *d = lcm(d, q.denom());
                    }
                }
            }
        }
        match &e.kind {
            ExprKind::Num(_) | ExprKind::Name(_) => {}
            ExprKind::Paren(a)
            | ExprKind::Neg(a)
            | ExprKind::Pow { base: a, .. }
            | ExprKind::Transpose(a)
            | ExprKind::Conj(a)
            | ExprKind::Index { base: a, .. }
            | ExprKind::Abs(a) => exprs.push(a),
            ExprKind::Binary { lhs, rhs, .. } | ExprKind::Diff { expr: lhs, wrt: rhs, .. } => {
                exprs.extend([&**lhs, &**rhs])
            }
            ExprKind::CrossChain { items: xs, .. }
            | ExprKind::Call { args: xs, .. }
            | ExprKind::Tuple(xs)
            | ExprKind::VecLit(xs) => exprs.extend(xs),
            ExprKind::MatLit(rows) => exprs.extend(rows.iter().flatten()),
        }
    }
    out
}

/// The names of an angle's cos and sin of θ/D.
pub fn atoms(angle: &str, d: &BigInt) -> (String, String) {
    if d.is_one() {
        (format!("cos {angle}"), format!("sin {angle}"))
    } else {
        (format!("cos({angle}/{d})"), format!("sin({angle}/{d})"))
    }
}

/// The label of an angle's built-in hypothesis, as the engine's verdicts name it.
pub fn label(angle: &str, d: &BigInt) -> String {
    if d.is_one() {
        format!("cos²{angle} + sin²{angle} = 1")
    } else {
        format!("cos²({angle}/{d}) + sin²({angle}/{d}) = 1")
    }
}

/// The generator `cos² + sin² − 1` of an angle's built-in hypothesis.
pub fn generator(angle: &str, d: &BigInt) -> NPoly {
    let (c, s) = atoms(angle, d);
    let (c, s) = (NPoly::var(&c), NPoly::var(&s));
    c.mul(&c).add(&s.mul(&s)).sub(&NPoly::one())
}

/// The value of `func(args)`, and the divisor it needs (the cosine, for `tan`).
pub fn call(names: &dyn Names, func: &str, args: &[Expr]) -> Result<(Val, Option<NPoly>), String> {
    let [arg] = args else { return Err(format!("`{func}` takes one argument")) };
    let (name, q) = linear(arg)?;
    let d = names.angle(name).ok_or_else(|| format!("`{name}` is not an angle symbol"))?;
    let m = q * BigRational::from_integer(d.clone());
    if !m.is_integer() {
        return Err(format!("{name} is not a multiple of its finest fraction 1/{d}"));
    }
    let m = m.to_integer();
    let steps = m.abs().to_u64().filter(|&k| k <= MAX_MULTIPLE).ok_or("too large a multiple")?;
    let (c, s) = atoms(name, &d);
    let (c, s) = (NPoly::var(&c), NPoly::var(&s));
    // (re + i im) ← (re + i im)(c + i s), |m| times.
    let (mut re, mut im) = (NPoly::one(), NPoly::zero());
    for _ in 0..steps {
        (re, im) = (re.mul(&c).sub(&im.mul(&s)), re.mul(&s).add(&im.mul(&c)));
    }
    if m.is_negative() {
        im = im.neg();
    }
    let scalar = |p: NPoly| Val { kind: Kind::Scalar, num: vec![p], den: NPoly::one() };
    Ok(match func {
        "cos" => (scalar(re), None),
        "sin" => (scalar(im), None),
        "tan" => {
            if re.is_zero() {
                return Err("tan of an angle whose cosine is the zero polynomial".into());
            }
            (Val { kind: Kind::Scalar, num: vec![im], den: re.clone() }, Some(re))
        }
        _ => return Err(format!("`{func}` is not a trigonometric function")),
    })
}
