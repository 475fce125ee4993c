//! The re-checker's derivatives, written again from the language's definition
//! (docs/language.md, "Derivatives") without the engine's lowering or algebra.
//!
//! `∂(f)/∂x` of the value of `f` as written, by name: every name is an independent variable. By a
//! symbol, entry by entry; by an angle θ with atoms c = cos(θ/D), s = sin(θ/D), the chain rule
//! (1/D)(c ∂/∂s − s ∂/∂c); by a vector or quaternion whose entries are distinct symbols, the
//! Jacobian (a row for a scalar, an n × m matrix for a vector or quaternion of n entries), and
//! nothing else. The quotient rule keeps the value's denominator (squared), so the derivative
//! needs no divisor beyond those `f` recorded.

use num_bigint::BigInt;
use num_rational::BigRational;

use super::eval::{Eval, Kind, Lookup, Val};
use super::npoly::{Monomial, NPoly, Q, Sym};
use crate::syntax::ast::{DiffNotation, Expr, ExprKind};

type R<T> = Result<T, String>;

/// `∂p/∂x` for the name `x`.
fn partial(p: &NPoly, x: Sym) -> NPoly {
    let mut terms = Vec::new();
    for (m, c) in p.terms() {
        let Some(&(_, e)) = m.factors().iter().find(|(s, _)| *s == x) else { continue };
        let rest = m.factors().iter().filter_map(|&(s, k)| match (s == x, k) {
            (true, 1) => None,
            (true, k) => Some((s, k - 1)),
            (false, k) => Some((s, k)),
        });
        terms.push((Monomial::from_factors(rest), c.mul(&Q::int(i64::from(e)))));
    }
    NPoly::from_terms(terms)
}

/// A derivation `Σ cₖ ∂/∂xₖ` applied to `p`.
fn derive_poly(p: &NPoly, d: &[(Sym, NPoly)]) -> NPoly {
    d.iter().fold(NPoly::zero(), |acc, (x, c)| acc.add(&c.mul(&partial(p, *x))))
}

/// The derivation applied to every entry of `v`, by the quotient rule.
fn derive(v: &Val, d: &[(Sym, NPoly)]) -> Val {
    let dden = derive_poly(&v.den, d);
    if dden.is_zero() {
        return v.with(v.kind, v.num.iter().map(|n| derive_poly(n, d)).collect());
    }
    let num = v.num.iter().map(|n| derive_poly(n, d).mul(&v.den).sub(&n.mul(&dden))).collect();
    Val { kind: v.kind, num, den: v.den.mul(&v.den) }
}

impl Eval<'_> {
    pub(super) fn diff(&mut self, f: &Expr, wrt: &Expr, notation: DiffNotation) -> R<Val> {
        // In a function body the parameters are already the arguments: the derivative would be
        // of the substituted body, not of the function. (Every parameter binds a name, so the
        // locals are empty exactly outside a body.)
        if !self.locals.is_empty() {
            return Err("a derivative in a function body".into());
        }
        if notation == DiffNotation::Ascii
            && (self.names.lookup("d").is_ok() || self.names.angle("d").is_some())
        {
            return Err("`d(…)/d(…)` where `d` is a name of the file".into());
        }
        let value = self.expr(f)?;
        self.guard(&value, &value)?;
        let name = match &wrt.kind {
            ExprKind::Name(id) => Some(id.name.as_str()),
            _ => None,
        };
        if let Some(name) = name {
            if let Some(denom) = self.names.angle(name) {
                let (c, s) = super::trig::atoms(name, &denom);
                let inv = Q::from_big(BigRational::new(BigInt::from(1), denom));
                let d = [
                    (Sym::of(&c), NPoly::var(&s).scale_q(&inv.neg())),
                    (Sym::of(&s), NPoly::var(&c).scale_q(&inv)),
                ];
                return Ok(derive(&value, &d));
            }
        }
        let by_value = match name {
            Some(name) => match self.names.lookup(name)? {
                Lookup::Symbol => Val::scalar(NPoly::var(name)),
                Lookup::Value(ev) => ev.value.clone(),
            },
            None => self.expr(wrt)?,
        };
        let name = name.unwrap_or("the second argument");
        if !matches!(by_value.kind, Kind::Scalar | Kind::Vector(_) | Kind::Quaternion) {
            return Err(format!("a derivative by `{name}`, a {:?}", by_value.kind));
        }
        let mut syms: Vec<Sym> = Vec::new();
        for p in &by_value.num {
            let sym = match (p.terms().collect::<Vec<_>>().as_slice(), by_value.den.as_constant_q()) {
                ([(m, c)], Some(one)) if one.is_one() && c.is_one() => match m.factors() {
                    [(s, 1)] => Some(*s),
                    _ => None,
                },
                _ => None,
            };
            let Some(sym) = sym.filter(|s| !syms.contains(s)) else {
                return Err(format!("a derivative by `{name}`, whose entries are not distinct symbols"));
            };
            syms.push(sym);
        }
        if by_value.kind == Kind::Scalar {
            return Ok(derive(&value, &[(syms[0], NPoly::one())]));
        }
        let rows = match value.kind {
            Kind::Scalar => 1,
            Kind::Vector(n) => n,
            Kind::Quaternion => 4,
            k => return Err(format!("the Jacobian of a {k:?} by a vector")),
        };
        let columns: Vec<Val> = syms.iter().map(|&x| derive(&value, &[(x, NPoly::one())])).collect();
        // Column j over its own denominator: bring every column to the common one, den(f)².
        // (All columns share den(f)² or den(f), by the quotient rule; put them over den(f)².)
        let common =
            if value.den.as_constant_q().is_some() { value.den.clone() } else { value.den.mul(&value.den) };
        let mut num = vec![NPoly::zero(); rows * syms.len()];
        for (j, col) in columns.iter().enumerate() {
            let lift = if col.den == common { NPoly::one() } else { value.den.clone() };
            for i in 0..rows {
                num[i * syms.len() + j] = col.num[i].mul(&lift);
            }
        }
        Ok(Val { kind: Kind::array(rows, syms.len()), num, den: common })
    }
}
