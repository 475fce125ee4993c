//! Derivatives: `∂(f)/∂x`, `d(f)/d(x)`, `jacobian(f, q)`.
//!
//! A derivative is taken of the value as written — a polynomial or rational function of the
//! file's symbols, every symbol independent of the others — exactly, by the quotient rule
//! ([`crate::value::Value::derive`]); its side conditions are those of `f`, since a rational
//! function is differentiable wherever it is defined. Hypotheses never enter: two expressions
//! equal under `assume …` may have different derivatives, and a claim about a derivative is a
//! claim about the derivative of what is written.
//!
//! What one may differentiate by:
//! - a scalar symbol `x` (or a name whose value is one): the result has the shape of `f`;
//! - an angle θ: the chain rule through its atoms c = cos(θ/D), s = sin(θ/D),
//!   d/dθ = (1/D)(c ∂/∂s − s ∂/∂c), which maps the built-in c² + s² − 1 to 0, so derivatives of
//!   expressions equal for every angle are equal;
//! - a vector or quaternion whose entries are distinct symbols (`q = (q0, ⟨q1 q2 q3⟩)`): the
//!   Jacobian, column j the derivative by entry j — a row for a scalar `f`, an n×m matrix for a
//!   vector or quaternion `f` (entries in the order the value lists them, scalar first). The
//!   Jacobian of a matrix by a vector is no matrix: it is an error, which suggests differentiating
//!   by one component.
//!
//! A function body holds no derivative ([`super::func::refused_in_body`]): the body is lowered
//! with the arguments in place of the parameters, so a derivative there would be of the
//! substituted body, not of the function.

use super::{L, Lowering};
use crate::algebra::{Monomial, Poly, Rational, Var};
use crate::diag::{Diagnostic, Span};
use crate::syntax::ast::{DiffNotation, Expr, ExprKind};
use crate::typed::{Id, Op};
use crate::value::Shape;

/// What a derivative is taken by.
enum By {
    /// A derivation of the values' variables, the shape kept.
    One(Vec<(Var, Poly)>),
    /// The components of a vector or quaternion, each a variable.
    Components(Vec<Var>),
}

impl Lowering<'_> {
    pub(super) fn diff(&mut self, f: &Expr, wrt: &Expr, notation: DiffNotation, span: Span) -> L {
        if notation == DiffNotation::Ascii && self.names_d() {
            let d = Diagnostic::error(
                "name",
                span,
                "`d(…)/d(…)` reads as a derivative, but `d` is also a name of this file",
            )
            .with_label("a derivative, or products with d?")
            .with_note("write the derivative as `∂(…)/∂x`, or rename `d`");
            self.diags.push(d);
            return None;
        }
        let by = self.by(wrt)?;
        let fid = self.expr(f)?;
        let shape = self.shape(fid);
        match by {
            By::One(d) => Some(self.node(Op::Derive(fid, d), shape, span)),
            By::Components(vars) => self.jacobian(fid, shape, &vars, f, wrt, span),
        }
    }

    /// Whether `d` means something here other than the derivative. (No function body holds a
    /// derivative, so no parameter can be named `d` here.)
    fn names_d(&self) -> bool {
        self.env.names.contains_key("d") || self.env.angles.contains_key("d")
    }

    fn by(&mut self, wrt: &Expr) -> Option<By> {
        let span = wrt.span;
        // The name for messages: as written when `wrt` is an expression (`jacobian(f, ⟨x y⟩)`).
        let name = match &wrt.kind {
            ExprKind::Name(id) => id.name.clone(),
            _ => self.text(span).to_string(),
        };
        let name = name.as_str();
        if matches!(wrt.kind, ExprKind::Name(_)) {
            if let Some(angle) = self.env.angles.get(name) {
                // d/dθ = (1/D)(c ∂/∂s − s ∂/∂c) for c = cos(θ/D), s = sin(θ/D).
                let inv = Rational::new(1, i64::from(angle.denom)).unwrap_or_else(Rational::one);
                let (c, s) = (angle.cos.0, angle.sin.0);
                let d = vec![
                    (c, Poly::term(Monomial::var(s), -inv.clone())),
                    (s, Poly::term(Monomial::var(c), inv)),
                ];
                return Some(By::One(d));
            }
        }
        let id = match &wrt.kind {
            ExprKind::Name(_) => self.name(name, span)?,
            _ => self.expr(wrt)?,
        };
        let not_symbols = |me: &mut Self, why: &str| -> Option<By> {
            let d = Diagnostic::error("type", span, format!("cannot differentiate by `{name}`: {why}"))
                .with_label("not a symbol")
                .with_note(
                    "one differentiates by a symbol, an angle, or a vector or quaternion whose entries \
                     are distinct symbols",
                );
            me.diags.push(d);
            None
        };
        let shape = self.shape(id);
        if !matches!(shape, Shape::Scalar | Shape::Vector(_) | Shape::Quaternion) {
            return not_symbols(self, &format!("it is {}", shape.article()));
        }
        let value = match self.prog.eval(id, self.limits.bounds()) {
            Ok(v) => v,
            Err(_) => return not_symbols(self, "its value could not be computed"),
        };
        let mut vars: Vec<Var> = Vec::with_capacity(value.num.len());
        for (k, p) in value.num.iter().enumerate() {
            let var = match p.terms() {
                [(m, c)] if c.is_one() && value.has_unit_den() && m.degree() == 1 => {
                    m.vars().next().map(|(v, _)| v)
                }
                _ => None,
            };
            let Some(var) = var else {
                let what = if shape == Shape::Scalar {
                    "it".to_string()
                } else {
                    // "its scalar part", "its component 2", "its vector component 1".
                    format!("its {}", shape.entry_name(k).trim_start_matches("the "))
                };
                return not_symbols(self, &format!("{what} is not a symbol"));
            };
            if vars.contains(&var) {
                let v = self.env.var_name(var).to_string();
                return not_symbols(self, &format!("the symbol `{v}` is two of its entries"));
            }
            vars.push(var);
        }
        Some(if shape == Shape::Scalar {
            By::One(vec![(vars[0], Poly::one())])
        } else {
            By::Components(vars)
        })
    }

    /// The Jacobian of `f` (node `fid`) by the variables `vars`, column by column.
    fn jacobian(&mut self, fid: Id, shape: Shape, vars: &[Var], f: &Expr, wrt: &Expr, span: Span) -> L {
        let rows = match shape {
            Shape::Scalar => 1,
            Shape::Vector(n) => n as usize,
            Shape::Quaternion => 4,
            Shape::Row(_) | Shape::Matrix(..) => {
                let d = Diagnostic::error(
                    "type",
                    span,
                    format!(
                        "the Jacobian of {} by the {} entries of `{}` is not a matrix",
                        shape.article(),
                        vars.len(),
                        self.text(wrt.span)
                    ),
                )
                .with_label(format!("{} differentiated by a vector", shape.article()))
                .with_secondary(f.span, shape.article())
                .with_note("differentiate by one entry at a time (`∂(R)/∂q0`), or by a vector of a vector");
                self.diags.push(d);
                return None;
            }
        };
        if !self.within_entries(rows as u64 * vars.len() as u64, span, "this Jacobian") {
            return None;
        }
        let columns: Vec<Id> =
            vars.iter().map(|&v| self.node(Op::Derive(fid, vec![(v, Poly::one())]), shape, span)).collect();
        let out = Shape::of_dims(rows, vars.len());
        if shape == Shape::Scalar {
            return Some(self.node(Op::MakeMat(columns), out, span));
        }
        let mut entries = Vec::with_capacity(rows * vars.len());
        for i in 0..rows {
            for &c in &columns {
                entries.push(self.node(Op::Component(c, i as u32), Shape::Scalar, span));
            }
        }
        Some(self.node(Op::MakeMat(entries), out, span))
    }
}
