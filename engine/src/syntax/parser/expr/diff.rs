//! Derivatives: `∂(e)/∂x`, `∂R/∂q`, `d(e)/d(x)` and `jacobian(e, q)`, parsed as one atom.
//!
//! The numerator is a bracketed expression or one name; the denominator `∂x` (or `∂(x)`) one
//! name. Everything else a reader could take two ways is an error here, never a guess: `∂R(q)/∂q`
//! (is the application inside?), `∂²f/∂x²` (second derivatives nest: `∂(∂(f)/∂x)/∂x`),
//! `∂f/∂x²`, `∂(f)/∂(x)²`, `d(f)/d(x)^2` and `∂f/∂xᵀ` (a power of the derivative, or of x?),
//! `∂/∂x f`.
//!
//! `jacobian(f, q)` takes any expression for q (`jacobian(f, ⟨x y⟩)`); lowering checks that its
//! entries are distinct symbols.
//!
//! `d(e)/d(x)` is read only in exactly that shape, with both brackets, and only where the file
//! defines no function `d`: before this reading existed the shape was always an error (a product
//! side by side after `/`), so no file that parsed before means something else now. Whether `d`
//! is also a symbol of the file is checked in lowering, where the names are known.

use super::super::super::ast::{DiffNotation, ExprKind, Ident};
use super::super::super::lexer::{Bracket, Tok};
use super::{Node, PResult, Parser, syntax};
use crate::diag::Span;

impl Parser<'_> {
    /// At `∂`: `∂(e)/∂x` or `∂NAME/∂x`.
    pub(super) fn partial(&mut self) -> PResult<Node> {
        let start = self.bump().span;
        if let Some(Tok::Super(_)) = self.peek_kind() {
            let d = syntax(self.here(), "a higher derivative is written as derivatives of derivatives")
                .with_label("an order written on ∂")
                .with_note("write `∂(∂(f)/∂x)/∂y` for ∂²f/∂x∂y");
            return Err(self.fail(d));
        }
        let numerator = match self.peek_kind() {
            Some(Tok::Open(Bracket::Paren)) => self.diff_bracketed("the expression to differentiate")?,
            Some(Tok::Name(_)) => {
                let span = self.here();
                let ident = Ident { name: self.bump_text(), span };
                if self.peek().is_some_and(|t| t.kind == Tok::Open(Bracket::Paren) && !t.space_before) {
                    let d = syntax(span.to(self.here()), "bracket the expression to differentiate")
                        .with_label("an application after ∂")
                        .with_note(format!("write `∂({}(…))/∂x`", ident.name));
                    return Err(self.fail(d));
                }
                Self::leaf(ExprKind::Name(ident), span)
            }
            Some(Tok::Slash) => {
                let d = syntax(start.to(self.here()), "`∂/∂x` before an expression is not read")
                    .with_label("an operator with no expression")
                    .with_note("write `∂(f)/∂x`");
                return Err(self.fail(d));
            }
            _ => return Err(self.expected("`(expression)` or a name after `∂`")),
        };
        if self.eat(&Tok::Slash).is_none() {
            return Err(self.expected("`/∂x` (the symbol to differentiate by)"));
        }
        if self.eat(&Tok::Partial).is_none() {
            return Err(self.expected("`∂` and the symbol to differentiate by"));
        }
        let wrt = self.diff_wrt()?;
        self.diff_node(numerator, wrt, DiffNotation::Partial, start)
    }

    /// Whether the tokens here are `d(…)/d(NAME)`, the brackets matched: the ASCII derivative.
    /// A scan of the tokens only (no state changes); it stops at the statement's end.
    pub(super) fn ascii_derivative_here(&self) -> bool {
        let is_d = |t: Option<&super::super::super::lexer::Token>| matches!(t.map(|t| &t.kind), Some(Tok::Name(n)) if n == "d");
        let open =
            |k: usize| self.nth(k).is_some_and(|t| t.kind == Tok::Open(Bracket::Paren) && !t.space_before);
        if !is_d(self.nth(0)) || !open(1) {
            return false;
        }
        let mut depth = 0usize;
        let mut k = 1;
        loop {
            match self.nth(k).map(|t| &t.kind) {
                None => return false,
                Some(Tok::Open(Bracket::Paren)) => depth += 1,
                Some(Tok::Close(Bracket::Paren)) => {
                    depth -= 1;
                    if depth == 0 {
                        break;
                    }
                }
                Some(_) => {}
            }
            k += 1;
        }
        matches!(self.nth(k + 1).map(|t| &t.kind), Some(Tok::Slash))
            && is_d(self.nth(k + 2))
            && open(k + 3)
            && matches!(self.nth(k + 4).map(|t| &t.kind), Some(Tok::Name(_)))
            && matches!(self.nth(k + 5).map(|t| &t.kind), Some(Tok::Close(Bracket::Paren)))
    }

    /// At `d` when [`Parser::ascii_derivative_here`]: `d(e)/d(x)`.
    pub(super) fn ascii_derivative(&mut self) -> PResult<Node> {
        let start = self.bump().span;
        let numerator = self.diff_bracketed("the expression to differentiate")?;
        let slash = self.eat(&Tok::Slash);
        let d = self.eat(&Tok::Name("d".into()));
        debug_assert!(slash.is_some() && d.is_some(), "checked by ascii_derivative_here");
        let wrt = self.diff_wrt()?;
        self.diff_node(numerator, wrt, DiffNotation::Ascii, start)
    }

    /// `jacobian(e, q)`: the call's arguments, already parsed.
    pub(super) fn jacobian(&mut self, mut args: Vec<Node>, span: Span) -> PResult<Node> {
        let [_, _] = args.as_slice() else {
            let d = syntax(span, format!("`jacobian` takes two arguments, not {}", args.len()))
                .with_label("wrong number of arguments")
                .with_note("write `jacobian(f, q)`: f differentiated by the components of q");
            return Err(self.fail(d));
        };
        let wrt = args.pop().unwrap_or_else(|| unreachable!());
        let f = args.pop().unwrap_or_else(|| unreachable!());
        let depth = f.depth.max(wrt.depth);
        self.node(ExprKind::Diff { expr: f.e, wrt: wrt.e, notation: DiffNotation::Jacobian }, span, depth)
    }

    /// `(e)`, kept as a bracket so the document renders it as written.
    fn diff_bracketed(&mut self, what: &str) -> PResult<Node> {
        let Some(open) = self.eat(&Tok::Open(Bracket::Paren)) else {
            return Err(self.expected(&format!("`(` and {what}")));
        };
        let (mut items, span) = self.paren_list(open)?;
        if items.len() != 1 {
            let d = syntax(span, format!("expected one expression in these brackets, found {}", items.len()))
                .with_label(what.to_string());
            return Err(self.fail(d));
        }
        let inner = items.pop().unwrap_or_else(|| unreachable!());
        let depth = inner.depth;
        self.node(ExprKind::Paren(inner.e), span, depth)
    }

    /// The name after the second `∂` or `d`: `x` or `(x)`, with nothing attached after it.
    fn diff_wrt(&mut self) -> PResult<Node> {
        let bracketed = self.eat(&Tok::Open(Bracket::Paren));
        let Some(Tok::Name(_)) = self.peek_kind() else {
            return Err(self.expected("the name to differentiate by"));
        };
        let span = self.here();
        let ident = Ident { name: self.bump_text(), span };
        if let Some(open) = bracketed {
            if self.eat(&Tok::Close(Bracket::Paren)).is_none() {
                return Err(self.unclosed_here(open, "`)` after the name"));
            }
        }
        if let Some(t) = self.peek() {
            let attached = !t.space_before
                && matches!(t.kind, Tok::Super(_) | Tok::Caret | Tok::Transpose | Tok::Overline);
            // `∂(f)/∂(x)²` as much as `∂f/∂x²`: a reader takes either for the second derivative.
            if attached {
                let d = syntax(span.to(t.span), "a power or transpose written on the name differentiated by")
                    .with_label("of the derivative, or of the name?")
                    .with_note(format!(
                        "write `(∂f/∂{0})²` for a power of the derivative; one differentiates by a name, \
                         not by `{0}²`",
                        ident.name
                    ));
                return Err(self.fail(d));
            }
        }
        Ok(Self::leaf(ExprKind::Name(ident), span))
    }

    fn diff_node(&mut self, f: Node, wrt: Node, notation: DiffNotation, start: Span) -> PResult<Node> {
        let span = start.to(self.prev_span());
        let depth = f.depth;
        self.node(ExprKind::Diff { expr: f.e, wrt: wrt.e, notation }, span, depth)
    }
}
