//! The re-checker's evaluator: syntax tree → exact values, written again from the language's
//! definition without the engine's lowering, typed DAG or value code.
//!
//! A value is one of five kinds (scalar, vector, row, quaternion scalar first, 3×3 matrix
//! row-major) whose entries are `num[i] / den`: polynomials in the real symbols over one common
//! denominator. Every division and inverse records its divisor (the numerator of the scalar
//! divided by; for a quaternion inverse the numerator of |q|²): a value is only meant where every
//! divisor is nonzero, and the verdicts are about those real points only. Anything that cannot be
//! evaluated — a kind mismatch, an unknown name, a malformed literal — is an `Err` with a message,
//! never a panic.

use std::rc::Rc;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::Zero;

pub use super::func::FnSite;
use super::npoly::NPoly;
pub use super::val::{Kind, Val};
use super::val::{assemble, cross, det, dot, hamilton, jpl, matmul};
use crate::syntax::ast::{BinOp, Convention, Expr, ExprKind, Order};

/// A value and the divisors it was computed with (each must be nonzero where it is meant).
#[derive(Clone, Debug)]
pub struct Evaluated {
    pub value: Val,
    pub divisors: Vec<NPoly>,
}

/// What a name (not a builtin constant) stands for.
pub enum Lookup {
    Symbol,
    Value(Rc<Evaluated>),
}

/// Resolves names: the re-checker's context implements it over the file's symbols and `let`s.
pub trait Names {
    fn lookup(&self, name: &str) -> Result<Lookup, String>;
    /// What `⊗` means: the file's `convention` statement, if it has one.
    fn convention(&self) -> Option<Convention>;
    /// The order of a quaternion's 4-vector (`col`, `quat`): the file's `convention` statement's,
    /// else scalar first.
    fn order(&self) -> Order;
    /// The finest denominator D of `name` if it is an angle (see [`super::trig`]).
    fn angle(&self, _name: &str) -> Option<num_bigint::BigInt> {
        None
    }
    /// The file's function `name` (`let R(q) = …`), if it defines one; `Err` if it defines it
    /// in a way that cannot be used (twice).
    fn function(&self, _name: &str) -> Option<Result<FnSite<'_>, String>> {
        None
    }
}

type R<T> = Result<T, String>;

/// The work one evaluation may do, in products of two entries' sizes (in terms): a bound, so
/// that no input can make the re-check run for minutes (`(a + b + c)^64`); beyond it evaluation
/// is an error. The whole annex needs a small fraction of it.
pub const MAX_WORK: usize = 1 << 20;

/// The largest entry of a value, in terms (at least 1).
fn size(v: &Val) -> usize {
    v.num.iter().chain([&v.den]).map(NPoly::len).max().unwrap_or(0).max(1)
}

/// A number as written: digits, optionally a point and more digits; exact.
pub fn parse_number(text: &str) -> Option<BigRational> {
    // A vulgar fraction (`½`) reaches here spelt `1/2`.
    if let Some((n, d)) = text.split_once('/') {
        let (n, d) = (parse_number(n)?, parse_number(d)?);
        return (!d.is_zero()).then(|| n / d);
    }
    let (int, frac) = text.split_once('.').unwrap_or((text, ""));
    let digits = |t: &str| t.bytes().all(|b| b.is_ascii_digit());
    if int.is_empty() || !digits(int) || !digits(frac) || (text.contains('.') && frac.is_empty()) {
        return None;
    }
    let n: BigInt = format!("{int}{frac}").parse().ok()?;
    let d = num_traits::pow(BigInt::from(10), frac.len());
    Some(BigRational::new(n, d))
}

/// All groupings of operands `lo..hi` as nested pairs, left-nested first (the engine's order).
#[derive(Clone, Debug)]
pub enum Group {
    Leaf(usize),
    Pair(Box<Group>, Box<Group>),
}

pub fn groupings(lo: usize, hi: usize) -> Vec<Group> {
    if hi - lo == 1 {
        return vec![Group::Leaf(lo)];
    }
    let mut out = Vec::new();
    for split in (lo + 1..hi).rev() {
        for l in groupings(lo, split) {
            for r in groupings(split, hi) {
                out.push(Group::Pair(Box::new(l.clone()), Box::new(r)));
            }
        }
    }
    out
}

/// The number of unbracketed `×` chains in `e`, nested ones included.
pub fn count_chains(e: &Expr) -> usize {
    let mut n = usize::from(matches!(e.kind, ExprKind::CrossChain { .. }));
    e.for_each_child(|c| n += count_chains(c));
    n
}

/// Whether `e` is a literal zero (`0`, `0.0`, in any parentheses): compared with a non-scalar
/// side it is the zero of that kind.
pub fn is_zero_literal(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Paren(x) => is_zero_literal(x),
        ExprKind::Num(t) => parse_number(t).is_some_and(|n| n.is_zero()),
        _ => false,
    }
}

/// The builtin functions and their arities.
const FUNCTIONS: &[(&str, usize)] = &[
    ("conj", 1),
    ("vec", 1),
    ("scalar", 1),
    ("dot", 2),
    ("cross", 2),
    ("skew", 1),
    ("transpose", 1),
    ("norm2", 1),
    ("inv", 1),
    ("outer", 2),
    ("trace", 1),
    ("det", 1),
    ("col", 1),
    ("quat", 1),
    // Parsed as a derivative, never called: listed so that the name stays reserved.
    ("jacobian", 2),
];

/// Names that are builtin (constants and functions): never a symbol or a definition.
pub fn is_reserved(name: &str) -> bool {
    matches!(name, "i" | "j" | "k")
        || super::shape::identity(name).is_some()
        || FUNCTIONS.iter().any(|f| f.0 == name)
        || super::trig::is_trig(name)
}

/// One evaluation: the groupings to use for the chains met, and the divisors met so far.
pub struct Eval<'n> {
    pub(super) names: &'n dyn Names,
    /// `None`: an unbracketed chain is an error (definitions, hypotheses, function bodies).
    pub(super) picks: Option<&'n [usize]>,
    next_pick: usize,
    pub divisors: Vec<NPoly>,
    /// What is left of [`MAX_WORK`].
    work: usize,
    /// The parameters of the function body being evaluated (empty outside one).
    pub(super) locals: rustc_hash::FxHashMap<String, Val>,
    /// Syntax nodes of function bodies expanded so far ([`super::func::MAX_EXPANSION`]).
    pub(super) expanded: usize,
}

impl<'n> Eval<'n> {
    pub fn new(names: &'n dyn Names, picks: Option<&'n [usize]>) -> Eval<'n> {
        Eval {
            names,
            picks,
            next_pick: 0,
            divisors: Vec::new(),
            work: MAX_WORK,
            locals: Default::default(),
            expanded: 0,
        }
    }

    /// Charges the product of `a` and `b` to the work left, refusing it beyond [`MAX_WORK`].
    pub(super) fn guard(&mut self, a: &Val, b: &Val) -> R<()> {
        let cost = size(a).saturating_mul(size(b));
        self.work = self.work.checked_sub(cost).ok_or_else(|| {
            format!(
                "too large to expand: this needs more than {MAX_WORK} term products ({} × {} terms here)",
                size(a),
                size(b)
            )
        })?;
        Ok(())
    }

    pub(super) fn divisor(&mut self, d: NPoly) {
        if !self.divisors.contains(&d) {
            self.divisors.push(d);
        }
    }

    pub fn expr(&mut self, e: &Expr) -> R<Val> {
        match &e.kind {
            ExprKind::Num(t) => parse_number(t)
                .map(|c| Val::scalar(NPoly::constant(c)))
                .ok_or_else(|| format!("`{t}` is not a number")),
            ExprKind::Name(id) => self.name(&id.name),
            ExprKind::Paren(a) => self.expr(a),
            ExprKind::Neg(a) => Ok(self.expr(a)?.neg()),
            ExprKind::Binary { op, lhs, rhs, .. } => {
                let l = self.expr(lhs)?;
                let r = self.expr(rhs)?;
                self.binary(*op, l, r)
            }
            ExprKind::CrossChain { items, .. } => {
                let Some(picks) = self.picks else {
                    return Err(
                        "an unbracketed × chain where no grouping is given (a definition or hypothesis)"
                            .into(),
                    );
                };
                let Some(&pick) = picks.get(self.next_pick) else {
                    return Err(format!(
                        "no grouping given for unbracketed × chain number {}",
                        self.next_pick + 1
                    ));
                };
                self.next_pick += 1;
                let vals = items.iter().map(|x| self.expr(x)).collect::<R<Vec<_>>>()?;
                let all = groupings(0, items.len());
                let g = all.get(pick).ok_or_else(|| {
                    format!("grouping {pick} of a {}-operand chain does not exist", items.len())
                })?;
                grouped(g, &vals)
            }
            ExprKind::Call { func, args } => match self.names.function(&func.name) {
                Some(site) => self.apply(site?, &func.name, args, e),
                None => self.call(&func.name, args),
            },
            ExprKind::Index { base, index, .. } => self.index(base, index),
            ExprKind::Tuple(items) => {
                let [s, v] = items.as_slice() else {
                    return Err(format!("a quaternion is (scalar, vector), not a {}-tuple", items.len()));
                };
                let (s, v) = (self.expr(s)?, self.expr(v)?);
                if (s.kind, v.kind) != (Kind::Scalar, Kind::Vector(3)) {
                    return Err(format!(
                        "a quaternion is (scalar, vector), not ({:?}, {:?})",
                        s.kind, v.kind
                    ));
                }
                Ok(assemble(Kind::Quaternion, &[s, v]))
            }
            ExprKind::VecLit(items) => self.vector_literal(items),
            ExprKind::MatLit(rows) => self.matrix_literal(rows),
            ExprKind::Pow { base, exp, .. } => self.pow(base, *exp),
            ExprKind::Transpose(a) => {
                let v = self.expr(a)?;
                match v.kind {
                    Kind::Matrix(..) | Kind::Vector(_) | Kind::Row(_) => Ok(v.transpose()),
                    k => Err(format!("ᵀ of a {k:?}")),
                }
            }
            ExprKind::Conj(a) => {
                let v = self.expr(a)?;
                match v.kind {
                    Kind::Quaternion => Ok(v.conj()),
                    Kind::Scalar => Ok(v),
                    k => Err(format!("the bar conjugates a quaternion, not a {k:?}")),
                }
            }
            ExprKind::Abs(_) => Err("|…| is only meaningful to an even power".into()),
            ExprKind::Diff { expr, wrt, notation } => self.diff(expr, wrt, *notation),
        }
    }

    fn name(&mut self, name: &str) -> R<Val> {
        if let Some(v) = self.local(name) {
            return Ok(v);
        }
        match name {
            "i" => return Ok(Val::unit(1)),
            "j" => return Ok(Val::unit(2)),
            "k" => return Ok(Val::unit(3)),
            _ => {}
        }
        if let Some(n) = super::shape::identity(name) {
            return Ok(Val::identity(n?));
        }
        // `R12`: a name the file declares, or else the entry (1,2) of a matrix `R`; never both.
        match (self.value_of(name), self.subscript_entry(name)) {
            (Ok(_), Some(_)) => Err(format!("`{name}` is both a declared name and an entry of a matrix")),
            (Ok(v), None) | (Err(_), Some(v)) => Ok(v),
            (Err(e), None) => Err(e),
        }
    }

    /// The value of a symbol or definition (not a builtin), recording its divisors.
    pub(super) fn value_of(&mut self, name: &str) -> R<Val> {
        match self.names.lookup(name)? {
            Lookup::Symbol => Ok(Val::scalar(NPoly::var(name))),
            Lookup::Value(ev) => {
                for d in &ev.divisors {
                    self.divisor(d.clone());
                }
                Ok(ev.value.clone())
            }
        }
    }

    fn binary(&mut self, op: BinOp, l: Val, r: Val) -> R<Val> {
        use Kind::*;
        let (lk, rk) = (l.kind, r.kind);
        self.guard(&l, &r)?;
        match op {
            BinOp::Add | BinOp::Sub => {
                let sign = if op == BinOp::Add { 1 } else { -1 };
                let lift = |v: Val| {
                    if v.kind == Scalar { assemble(Quaternion, &[v, Val::zero(Vector(3))]) } else { v }
                };
                if matches!((lk, rk), (Scalar, Quaternion) | (Quaternion, Scalar)) {
                    return Ok(lift(l).add(&lift(r), sign));
                }
                if lk != rk {
                    return Err(format!("cannot add or subtract a {lk:?} and a {rk:?}"));
                }
                Ok(l.add(&r, sign))
            }
            // ⊗ takes quaternions (a scalar is (s, 0) there), multiplied by the file's convention.
            BinOp::Otimes => match (self.names.convention(), lk, rk) {
                (None, _, _) => Err("⊗ with no `convention` statement in the file".into()),
                (Some(c), Scalar | Quaternion, Scalar | Quaternion) => {
                    let (l, r) = (l.into_quaternion(), r.into_quaternion());
                    match c {
                        Convention::Hamilton => Ok(hamilton(&l, &r)),
                        // JPL: the scalar and the symmetric terms as Hamilton's, the cross term negated.
                        Convention::Jpl => Ok(jpl(&l, &r)),
                    }
                }
                _ => Err(format!("⊗ of a {lk:?} and a {rk:?}")),
            },
            BinOp::Juxt | BinOp::Star | BinOp::Compose => match (lk, rk) {
                (Quaternion, Quaternion) => Ok(hamilton(&l, &r)),
                // ∘ takes quaternions; a scalar is (s, 0) there.
                (Scalar | Quaternion, Scalar | Quaternion) if op == BinOp::Compose => {
                    Ok(hamilton(&l.into_quaternion(), &r.into_quaternion()))
                }
                _ if op == BinOp::Compose => Err(format!("∘ of a {lk:?} and a {rk:?}")),
                (Scalar, _) => Ok(r.scale(&l)),
                (_, Scalar) => Ok(l.scale(&r)),
                _ => {
                    let size = |k: Kind| k.dims().map_or(1, |d| d.0.max(d.1));
                    if size(lk).saturating_mul(size(rk)) > super::shape::MAX_ENTRIES {
                        return Err(format!("the product of a {lk:?} and a {rk:?} is too large"));
                    }
                    matmul(&l, &r).ok_or_else(|| format!("no product of a {lk:?} and a {rk:?}"))
                }
            },
            BinOp::Dot if matches!((lk, rk), (Vector(m), Vector(n)) if m == n) => Ok(dot(&l, &r)),
            BinOp::Cross if (lk, rk) == (Vector(3), Vector(3)) => Ok(cross(&l, &r)),
            BinOp::Dot | BinOp::Cross => Err(format!("{} of a {lk:?} and a {rk:?}", op.symbol())),
            BinOp::Div => {
                if rk != Scalar || matches!(lk, Row(_)) {
                    return Err(format!("cannot divide a {lk:?} by a {rk:?}"));
                }
                self.divisor(r.num[0].clone());
                let num = l.num.iter().map(|p| p.mul(&r.den)).collect();
                Ok(Val { kind: lk, num, den: l.den.mul(&r.num[0]) })
            }
        }
    }

    /// `x⁻¹` of a scalar (`d/n`) or a quaternion (`q̄·d / |q|²`), recording the divisor.
    fn inverse(&mut self, v: &Val) -> R<Val> {
        match v.kind {
            Kind::Scalar => {
                self.divisor(v.num[0].clone());
                Ok(Val { kind: Kind::Scalar, num: vec![v.den.clone()], den: v.num[0].clone() })
            }
            Kind::Quaternion => {
                self.guard(v, v)?;
                let n2 = v.norm2().num.remove(0);
                self.divisor(n2.clone());
                let num = v.conj().num.iter().map(|p| p.mul(&v.den)).collect();
                Ok(Val { kind: Kind::Quaternion, num, den: n2 })
            }
            k => Err(format!("no inverse of a {k:?}")),
        }
    }

    fn pow(&mut self, base: &Expr, exp: i64) -> R<Val> {
        if exp.unsigned_abs() > 64 {
            return Err(format!("exponent {exp} is too large"));
        }
        if let ExprKind::Abs(inner) = &base.kind {
            if exp < 0 || exp % 2 != 0 {
                return Err("a norm needs an even, non-negative power".into());
            }
            let v = self.expr(inner)?;
            if matches!(v.kind, Kind::Matrix(..)) {
                return Err("|…| of a matrix".into());
            }
            self.guard(&v, &v)?;
            return self.power(&v.norm2(), (exp / 2) as u32);
        }
        let v = self.expr(base)?;
        if !matches!(v.kind, Kind::Scalar | Kind::Quaternion)
            && !matches!(v.kind, Kind::Matrix(r, c) if r == c)
        {
            return Err(format!("no power of a {:?}", v.kind));
        }
        if exp >= 0 {
            return self.power(&v, exp as u32);
        }
        let inv = self.inverse(&v)?;
        self.power(&inv, exp.unsigned_abs() as u32)
    }

    /// A non-negative power of a scalar, quaternion or matrix by repeated products.
    fn power(&mut self, v: &Val, e: u32) -> R<Val> {
        let mut acc = match v.kind {
            Kind::Scalar => Val::scalar(NPoly::one()),
            Kind::Quaternion => Val::unit(0),
            k => Val::identity(k.dims().map_or(1, |d| d.0)),
        };
        for _ in 0..e {
            self.guard(&acc, v)?;
            acc = match v.kind {
                Kind::Scalar => acc.scale(v),
                Kind::Quaternion => hamilton(&acc, v),
                _ => matmul(&acc, v).ok_or("a power of a matrix")?,
            };
        }
        Ok(acc)
    }

    fn call(&mut self, func: &str, args: &[Expr]) -> R<Val> {
        if super::trig::is_trig(func) {
            let (value, divisor) = super::trig::call(self.names, func, args)?;
            if let Some(d) = divisor {
                self.divisor(d);
            }
            return Ok(value);
        }
        let Some(&(_, arity)) = FUNCTIONS.iter().find(|f| f.0 == func) else {
            return Err(format!("unknown function `{func}`"));
        };
        if args.len() != arity {
            return Err(format!("`{func}` takes {arity} arguments, not {}", args.len()));
        }
        let mut vals = args.iter().map(|a| self.expr(a)).collect::<R<Vec<_>>>()?;
        if matches!(func, "conj" | "vec" | "scalar") {
            vals[0] = vals[0].clone().into_quaternion();
        }
        use Kind::*;
        let kinds: Vec<Kind> = vals.iter().map(|v| v.kind).collect();
        let a = &vals[0];
        let b = vals.get(1).unwrap_or(a);
        self.guard(a, b)?;
        if func == "det" {
            self.guard(&a.norm2(), a)?;
        }
        Ok(match (func, kinds.as_slice()) {
            ("conj", [Quaternion]) => a.conj(),
            ("vec", [Quaternion]) => a.with(Vector(3), a.num[1..].to_vec()),
            ("scalar", [Quaternion]) => a.with(Scalar, vec![a.num[0].clone()]),
            ("dot", [Vector(m), Vector(n)]) if m == n => dot(a, &vals[1]),
            ("cross", [Vector(3), Vector(3)]) => cross(a, &vals[1]),
            ("skew", [Vector(3)]) => {
                let (x, y, z, o) = (&a.num[0], &a.num[1], &a.num[2], NPoly::zero());
                a.with(
                    Matrix(3, 3),
                    vec![o.clone(), z.neg(), y.clone(), z.clone(), o.clone(), x.neg(), y.neg(), x.clone(), o],
                )
            }
            ("transpose", [Matrix(..) | Vector(_) | Row(_)]) => a.transpose(),
            ("norm2", [Scalar | Vector(_) | Quaternion | Row(_)]) => a.norm2(),
            ("inv", [Scalar | Quaternion]) => self.inverse(a)?,
            ("outer", [Vector(m), Vector(n)])
                if m.checked_mul(*n).is_some_and(|e| e <= super::shape::MAX_ENTRIES) =>
            {
                matmul(a, &vals[1].transpose()).ok_or("outer product")?
            }
            ("trace", [Matrix(r, c)]) if r == c => {
                a.with(Scalar, vec![(0..*r).fold(NPoly::zero(), |t, i| t.add(&a.num[i * r + i]))])
            }
            ("det", [Matrix(3, 3)]) => det(a),
            // A quaternion's entries are (s, v1, v2, v3); its 4-vector puts s first or last.
            ("col", [Quaternion]) => match self.names.order() {
                Order::ScalarFirst => a.with(Vector(4), a.num.clone()),
                Order::ScalarLast => a.with(Vector(4), [1, 2, 3, 0].map(|k| a.num[k].clone()).to_vec()),
            },
            ("quat", [Vector(4)]) => match self.names.order() {
                Order::ScalarFirst => a.with(Quaternion, a.num.clone()),
                Order::ScalarLast => a.with(Quaternion, [3, 0, 1, 2].map(|k| a.num[k].clone()).to_vec()),
            },
            _ => return Err(format!("`{func}` does not take {kinds:?}")),
        })
    }
}

fn grouped(g: &Group, vals: &[Val]) -> R<Val> {
    match g {
        Group::Leaf(i) => Ok(vals[*i].clone()),
        Group::Pair(a, b) => {
            let (a, b) = (grouped(a, vals)?, grouped(b, vals)?);
            if (a.kind, b.kind) != (Kind::Vector(3), Kind::Vector(3)) {
                return Err(format!("× of a {:?} and a {:?}", a.kind, b.kind));
            }
            Ok(cross(&a, &b))
        }
    }
}
