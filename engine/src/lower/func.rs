//! The file's functions, `let R(q) = …`, expanded at each application `R(p)`.
//!
//! An application lowers its arguments where it stands, binds them to the parameters (names, or
//! patterns that take a quaternion or a vector apart, as after `let`) and lowers the body with
//! only those bindings in its local scope: the body sees the parameters, the file's symbols and
//! the definitions made before the function, never the caller's parameters. A function may be
//! applied only after its definition (so no function applies itself, directly or through
//! another), every application is checked against the arity and the patterns, and the syntax
//! nodes expanded in one expression are bounded by `max_expansion`. Divisions in the body are
//! recorded at each application, so their side conditions count wherever it is used.

use std::rc::Rc;

use rustc_hash::FxHashMap as HashMap;

use super::{L, Lowering, promote};
use crate::diag::{Diagnostic, Span};
use crate::limits::Limits;
use crate::syntax::ast::{Expr, ExprKind, Pattern};
use crate::typed::{Id, Op};
use crate::value::Shape;

/// A function of the file, as written.
#[derive(Debug)]
pub struct Function {
    pub name: String,
    pub params: Vec<Pattern>,
    pub body: Expr,
    /// The whole `let` statement: applications must come after its end.
    pub span: Span,
    /// Syntax nodes of the body: what one application costs of `max_expansion`.
    pub size: usize,
}

/// The syntax nodes of `e`.
pub fn size(e: &Expr) -> usize {
    let mut n = 0usize;
    super::visit(e, &mut |_| n += 1);
    n
}

/// The local scope of a function body being expanded.
#[derive(Default)]
pub struct Scope {
    pub names: HashMap<String, Id>,
    /// The function whose body this is: its statement's span.
    pub function: Option<(String, Span)>,
}

impl Lowering<'_> {
    /// `R(a, b)`: `f` applied to `args`, the whole application at `span`.
    pub(super) fn apply(&mut self, f: &Rc<Function>, args: &[Expr], span: Span) -> L {
        if span.start < f.span.end {
            let inside = span.start >= f.span.start;
            let msg = if inside {
                format!("`{}` applies itself: a function cannot be recursive", f.name)
            } else {
                format!("`{}` is applied before its definition", f.name)
            };
            let d = Diagnostic::error("name", span, msg)
                .with_label(if inside { "recursive application" } else { "applied here" })
                .with_secondary(f.span, "defined here")
                .with_note("a function may be applied only after the statement that defines it");
            self.diags.push(d);
            return None;
        }
        if args.len() != f.params.len() {
            let n = f.params.len();
            let d = Diagnostic::error(
                "type",
                span,
                format!(
                    "`{}` takes {n} argument{}, not {}: `{}`",
                    f.name,
                    if n == 1 { "" } else { "s" },
                    args.len(),
                    self.text(span)
                ),
            )
            .with_label("wrong number of arguments")
            .with_secondary(f.span, "defined here");
            self.diags.push(d);
            return None;
        }
        // The application the user wrote, around any in function bodies: where a limit is reported.
        let top = self.call_site.is_none();
        if top {
            self.call_site = Some(span);
        }
        let id = self.expand(f, args, span);
        if top {
            self.call_site = None;
        }
        id
    }

    fn expand(&mut self, f: &Rc<Function>, args: &[Expr], span: Span) -> L {
        let written = self.call_site.unwrap_or(span);
        self.expanded = self.expanded.saturating_add(f.size);
        if self.expanded > self.limits.max_expansion {
            if std::mem::replace(&mut self.over_expansion, true) {
                return None;
            }
            self.diags.push(
                Diagnostic::error(
                    "limit",
                    written,
                    format!(
                        "applying `{}` here expands more than the limit `max_expansion` = {} syntax nodes of \
                         function bodies in this expression",
                        f.name, self.limits.max_expansion
                    ),
                )
                .with_label("too large an expansion")
                .with_note(Limits::how_to_raise("max_expansion")),
            );
            return None;
        }
        let ids: Vec<L> = args.iter().map(|a| self.expr(a)).collect();
        let ids: Vec<Id> = ids.into_iter().collect::<Option<_>>()?;
        let mut scope = Scope { names: HashMap::default(), function: Some((f.name.clone(), f.span)) };
        let mut ok = true;
        for ((p, &id), a) in f.params.iter().zip(&ids).zip(args) {
            ok &= self.bind_param(p, id, a, f, span, &mut scope);
        }
        if !ok {
            return None;
        }
        let outer = std::mem::replace(&mut self.scope, scope);
        let before = self.diags.len();
        let divisors_before = self.divisors.len();
        let id = self.expr(&f.body);
        self.scope = outer;
        // A division in the body is reported at the application (the replay shows it as the
        // polynomial it is there, not as the body's text).
        for d in &mut self.divisors[divisors_before..] {
            d.0 = written;
        }
        // An error in the body says which application met it.
        let call = format!("in `{}`", self.text(span));
        for d in &mut self.diags[before..] {
            if !d.notes.iter().any(|n| n.starts_with("in `")) {
                d.notes.push(call.clone());
            }
        }
        id
    }

    /// Binds a parameter pattern to an argument's node; false (with an error) when the argument
    /// does not fit the pattern.
    fn bind_param(
        &mut self,
        p: &Pattern,
        id: Id,
        arg: &Expr,
        f: &Function,
        call: Span,
        scope: &mut Scope,
    ) -> bool {
        match p {
            Pattern::Name(n) => {
                scope.names.insert(n.name.clone(), id);
                true
            }
            Pattern::Quat { scalar, vector, span } => {
                // A scalar is the quaternion (s, 0) wherever a quaternion is expected.
                let id = promote::as_quaternion(self.prog, id, arg.span);
                if self.shape(id) != Shape::Quaternion {
                    return self.param_mismatch(arg, id, f, *span, "a quaternion (s, 𝐯)", call);
                }
                let s = self.node(Op::ScalarPart(id), Shape::Scalar, arg.span);
                let v = self.node(Op::VecPart(id), Shape::VEC3, arg.span);
                self.bind_param(scalar, s, arg, f, call, scope)
                    && self.bind_param(vector, v, arg, f, call, scope)
            }
            Pattern::Vector { items, span } => {
                if self.shape(id) != Shape::Vector(items.len() as u32) {
                    let what = format!("a vector of {} components", items.len());
                    return self.param_mismatch(arg, id, f, *span, &what, call);
                }
                let mut ok = true;
                for (k, it) in items.iter().enumerate() {
                    let c = self.node(Op::Component(id, k as u32), Shape::Scalar, arg.span);
                    ok &= self.bind_param(it, c, arg, f, call, scope);
                }
                ok
            }
        }
    }

    fn param_mismatch(
        &mut self,
        arg: &Expr,
        id: Id,
        f: &Function,
        param: Span,
        what: &str,
        call: Span,
    ) -> bool {
        let d = Diagnostic::error(
            "type",
            arg.span,
            format!(
                "`{}` takes apart this argument as {what}, but {}: `{}`",
                f.name,
                self.describe(arg, id),
                self.text(call)
            ),
        )
        .with_label("argument does not fit the parameter")
        .with_secondary(param, "the parameter");
        self.diags.push(d);
        false
    }

    /// A name in a function body that is a definition made after the function: an error (the
    /// body may use only what is defined before it). `Some(())` when it reported one.
    pub(super) fn later_definition(&mut self, name: &str, span: Span) -> Option<()> {
        let (fname, fspan) = self.scope.function.as_ref()?;
        let &at = self.env.let_at.get(name)?;
        if at < fspan.start {
            return None;
        }
        let d = Diagnostic::error(
            "name",
            span,
            format!("the body of `{fname}` uses `{name}`, which is defined after the function"),
        )
        .with_label("defined later")
        .with_note("a function's body may use the symbols and the definitions made before it");
        self.diags.push(d);
        Some(())
    }

    /// A function's name used as a value, without its argument list.
    pub(super) fn function_as_value(&mut self, name: &str, span: Span) -> L {
        let d = Diagnostic::error(
            "type",
            span,
            format!("`{name}` is a function: apply it to arguments, `{name}(…)`"),
        )
        .with_label("not a value")
        .with_note("the `(` goes right after the name, with no space");
        self.diags.push(d);
        None
    }
}

/// Whether `e` holds an unbracketed × chain, a call of `cos`, `sin` or `tan`, or a derivative:
/// none may be in a function body (a chain's grouping would be picked once for every
/// application; an angle must be a declared symbol, not a parameter; a derivative would be of
/// the body with its arguments substituted, not of the function).
pub fn refused_in_body(e: &Expr) -> Option<(Span, &'static str)> {
    let mut found = None;
    super::visit(e, &mut |x| {
        if found.is_some() {
            return;
        }
        match &x.kind {
            ExprKind::CrossChain { .. } => {
                found = Some((x.span, "an unbracketed × chain: bracket it, (a × b) × c or a × (b × c)"))
            }
            ExprKind::Call { func, .. } if super::trig::is_trig(&func.name) => {
                found = Some((x.span, "cos, sin or tan: angles are not supported in function bodies"))
            }
            // The body is expanded with the arguments in place of the parameters, so a derivative
            // there would be taken after substituting: `let g(t) = ∂(t y)/∂t` would give
            // g(y) = ∂(y y)/∂y = 2y, where g(t) = y.
            ExprKind::Diff { .. } => {
                found = Some((
                    x.span,
                    "a derivative: it would be taken after the arguments are substituted (differentiate \
                     the application instead, `∂(g(t))/∂t`)",
                ))
            }
            _ => {}
        }
    });
    found
}
