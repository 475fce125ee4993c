//! Expressions. Precedence, lowest first:
//!
//! ```text
//! 0  + −                       left-associative
//! 1  • · ⋅ . dot               left-associative
//! 2  × cross                   2 operands: ×; 3 or more: a chain (the grouping is not written)
//! 3  ∘ ⊗ * /                   left-associative
//!    prefix − +                −a b is −(a b)
//!    juxtaposition             2 q0 (…), left-associative
//!    postfix ² ⁻¹ ᵀ ̄ ^n ^T       at most one power (`x^2^3` is an error, not (x²)³)
//!    atoms: number, name, builtin(args), (e), (e, e…), <…>, ⟨…⟩, […], |e|
//! ```
//!
//! What the printed form leaves open is an error, never a choice: a second power, two numbers
//! side by side (`2 3`), a product side by side after `/` (`a/b c`; but `1/2 x` is read as
//! (1/2)·x, with a warning), bars that pair up two ways
//! (`|a|b|c|`), a keyword call after an operand without its two arguments (`a cross(b)`).
//!
//! The four binary levels are read flat, `operand (op operand)*`, and then grouped level by level
//! ([`Parser::group`]) instead of by one function per level: the result is the same tree, but
//! each bracket level costs four stack frames fewer, which matters because brackets may nest up
//! to `max_nesting` deep.
//!
//! Inside `< >`, `⟨ ⟩` and `[ ]` ("entry mode") whitespace separates entries, so the loops stop
//! where an entry ends (see [`Parser::entry_ends_before`]). Every node carries the depth of its
//! tree, so that no input builds a tree deep enough to overflow whoever walks it later.

use super::super::ast::{BinOp, Expr, ExprKind, Ident};
use super::super::lexer::{Bracket, Kw, Tok, Token, exponent_too_large};
use super::{Fail, PResult, Parser, syntax};
use crate::diag::Span;

mod diagnose;
pub(crate) use diagnose::SPACE_NOTE;
use diagnose::is_juxtaposition;
mod diff;
mod trig;
use trig::TRIG;

/// Functions that are called as `name(args)` when the `(` follows directly.
const BUILTINS: &[&str] = &[
    "conj",
    "vec",
    "scalar",
    "dot",
    "cross",
    "skew",
    "transpose",
    "norm2",
    "inv",
    "outer",
    "trace",
    "det",
    "col",
    "quat",
    "jacobian",
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Entry {
    /// Ordinary expression: whitespace means nothing.
    No,
    /// Directly inside `< >` or `⟨ ⟩`.
    Vector,
    /// Directly inside `[ ]`: a line break also separates rows.
    Matrix,
}

#[derive(Clone, Copy, Debug)]
pub(super) struct Ctx {
    entry: Entry,
    /// Directly inside `| |`: a `|` closes rather than starting a juxtaposed `|…|`.
    in_abs: bool,
}

impl Ctx {
    const TOP: Ctx = Ctx { entry: Entry::No, in_abs: false };
}

/// What is empty in a vector or matrix literal.
enum Empty {
    /// `<>`, `[]`.
    Brackets(Span),
    /// `[a;]`: the span of the `;`.
    RowAfter(Span),
    /// `<,a>`, `[a;;b]`: at the current token.
    Before,
}

/// An expression (boxed, so moving it around the parser is cheap) and the depth of its tree.
pub(super) struct Node {
    e: Box<Expr>,
    depth: usize,
}

/// The binding strength of a binary operator (higher binds tighter).
fn precedence(op: BinOp) -> u8 {
    match op {
        BinOp::Add | BinOp::Sub => 0,
        BinOp::Dot => 1,
        BinOp::Cross => 2,
        BinOp::Compose | BinOp::Otimes | BinOp::Star | BinOp::Div => 3,
        // Juxtaposition binds tighter still; it is parsed with the operands, never grouped here.
        BinOp::Juxt => u8::MAX,
    }
}

/// Binary operators with their spans, in the order written.
type Ops = Vec<(BinOp, Span)>;

fn unbox(nodes: Vec<Node>) -> Vec<Expr> {
    nodes.into_iter().map(|n| *n.e).collect()
}

fn max_depth<'n>(nodes: impl IntoIterator<Item = &'n Node>) -> usize {
    nodes.into_iter().map(|n| n.depth).max().unwrap_or(0)
}

impl Parser<'_> {
    /// A whole expression outside any bracket.
    pub(super) fn expr_top(&mut self) -> PResult<Expr> {
        Ok(*self.expr(Ctx::TOP)?.e)
    }

    /// Builds a node one level above `child_depth`, refusing trees deeper than `max_nesting`.
    fn node(&mut self, kind: ExprKind, span: Span, child_depth: usize) -> PResult<Node> {
        let depth = child_depth + 1;
        if depth > self.limits.max_nesting {
            return Err(self.too_deep(span));
        }
        Ok(Node { e: Box::new(Expr { kind, span }), depth })
    }

    /// Numbers and names have depth 0, so `((b))` is two levels deep.
    fn leaf(kind: ExprKind, span: Span) -> Node {
        Node { e: Box::new(Expr { kind, span }), depth: 0 }
    }

    fn binary(&mut self, op: BinOp, op_span: Span, lhs: Node, rhs: Node) -> PResult<Node> {
        let span = lhs.e.span.to(rhs.e.span);
        let depth = lhs.depth.max(rhs.depth);
        self.node(ExprKind::Binary { op, op_span, lhs: lhs.e, rhs: rhs.e }, span, depth)
    }

    /// In entry mode, does the current token start a new entry (or row) rather than continue the
    /// current one? `operator`: the token is being considered as a binary operator.
    fn entry_ends_before(&self, ctx: Ctx, operator: bool) -> bool {
        let Some(t) = self.peek() else { return true };
        match ctx.entry {
            Entry::No => false,
            // A line break inside `[ ]` separates rows.
            Entry::Matrix if t.line_start => true,
            // MATLAB's rule: `[a -b]` is two entries, `[a - b]` and `[a-b]` one.
            _ if operator => matches!(t.kind, Tok::Plus | Tok::Minus) && t.space_before && !t.space_after,
            _ => false,
        }
    }

    /// Can `t` begin an operand of a juxtaposition (or a new entry)? Operators, closers, `,`,
    /// `=`, and `dot`/`cross` (operators in this position) cannot.
    fn begins_operand(t: &Token, ctx: Ctx) -> bool {
        match t.kind {
            Tok::Num(_) | Tok::Name(_) | Tok::Open(_) | Tok::Partial => true,
            Tok::Bar => !ctx.in_abs,
            _ => false,
        }
    }

    /// `dot(` or `cross(` with the `(` right after the keyword: a call, wherever it stands, so
    /// `2 cross(u, v)` is 2 · cross(u, v) (never the cross product of 2 and a tuple).
    fn keyword_call_here(&self) -> bool {
        matches!(self.peek_kind(), Some(Tok::Kw(Kw::Dot | Kw::Cross)))
            && self.nth(1).is_some_and(|n| n.kind == Tok::Open(Bracket::Paren) && !n.space_before)
    }

    /// Can the current token begin an operand (see [`Parser::begins_operand`])?
    fn operand_here(&self, ctx: Ctx) -> bool {
        self.peek().is_some_and(|t| Self::begins_operand(t, ctx)) || self.keyword_call_here()
    }

    /// The binary operator at the current token, if it continues the expression.
    fn binary_op(&self, ctx: Ctx) -> Option<BinOp> {
        if self.keyword_call_here() {
            return None;
        }
        let op = match self.peek_kind()? {
            Tok::Plus => BinOp::Add,
            Tok::Minus => BinOp::Sub,
            Tok::DotOp | Tok::Kw(Kw::Dot) => BinOp::Dot,
            Tok::CrossOp | Tok::Kw(Kw::Cross) => BinOp::Cross,
            Tok::Compose => BinOp::Compose,
            Tok::Otimes => BinOp::Otimes,
            Tok::Star => BinOp::Star,
            Tok::Slash => BinOp::Div,
            _ => return None,
        };
        (!self.entry_ends_before(ctx, true)).then_some(op)
    }

    /// `operand (op operand)*`, grouped by precedence, tightest first.
    fn expr(&mut self, ctx: Ctx) -> PResult<Node> {
        let mut items = vec![self.operand(ctx)?];
        let mut ops = Vec::new();
        while let Some(op) = self.binary_op(ctx) {
            ops.push((op, self.bump().span));
            items.push(self.operand(ctx)?);
        }
        for level in (0..=3).rev() {
            if ops.is_empty() {
                break;
            }
            (items, ops) = self.group(items, ops, level)?;
        }
        Ok(items.pop().unwrap_or_else(|| unreachable!("one more operand than operators")))
    }

    /// Joins the runs of operands around the operators of precedence `level`; `items[i]` and
    /// `items[i + 1]` are the operands of `ops[i]`. Returns the shorter lists that remain.
    fn group(&mut self, items: Vec<Node>, ops: Ops, level: u8) -> PResult<(Vec<Node>, Ops)> {
        let mut out_items = Vec::new();
        let mut out_ops = Vec::new();
        let mut items = items.into_iter();
        let mut run = vec![items.next().unwrap_or_else(|| unreachable!())];
        let mut run_ops = Vec::new();
        for ((op, span), rhs) in ops.into_iter().zip(items) {
            if precedence(op) == level {
                run_ops.push((op, span));
                run.push(rhs);
            } else {
                out_items.push(self.join(std::mem::take(&mut run), std::mem::take(&mut run_ops))?);
                out_ops.push((op, span));
                run.push(rhs);
            }
        }
        out_items.push(self.join(run, run_ops)?);
        Ok((out_items, out_ops))
    }

    /// `a op b op c` at one precedence level: left-associative, except that three or more `×`
    /// are kept as an [`ExprKind::CrossChain`] for the checker to judge.
    fn join(&mut self, run: Vec<Node>, ops: Ops) -> PResult<Node> {
        if ops.len() >= 2 && ops[0].0 == BinOp::Cross {
            let span = run[0].e.span.to(run[run.len() - 1].e.span);
            let depth = max_depth(&run);
            let kind = ExprKind::CrossChain {
                items: unbox(run),
                op_spans: ops.into_iter().map(|(_, s)| s).collect(),
            };
            return self.node(kind, span, depth);
        }
        let mut run = run.into_iter();
        let mut lhs = run.next().unwrap_or_else(|| unreachable!());
        for ((op, span), rhs) in ops.into_iter().zip(run) {
            if op == BinOp::Div && is_juxtaposition(&rhs.e) {
                lhs = self.numeric_fraction(lhs, span, rhs)?;
                continue;
            }
            lhs = self.binary(op, span, lhs, rhs)?;
        }
        Ok(lhs)
    }

    /// Prefix signs, then operands side by side (juxtaposition). The signs are read in a loop,
    /// not by recursion, so a line of 100 000 `−` is harmless.
    fn operand(&mut self, ctx: Ctx) -> PResult<Node> {
        let mut minus = Vec::new();
        while let Some(Tok::Minus | Tok::Plus) = self.peek_kind() {
            let t = self.bump();
            // A prefix `+` changes nothing and is dropped.
            if t.kind == Tok::Minus {
                minus.push(t.span);
            }
            if minus.len() > self.limits.max_nesting {
                return Err(self.too_deep(t.span));
            }
        }
        let mut e = self.postfix(ctx)?;
        // The last factor, if it is a number as written (maybe with an exponent): `2 3` is refused.
        let ends_in_number = |n: &Node| match &n.e.kind {
            ExprKind::Num(_) => Some(n.e.span),
            ExprKind::Pow { base, .. } if matches!(base.kind, ExprKind::Num(_)) => Some(n.e.span),
            _ => None,
        };
        let mut last_number = ends_in_number(&e);
        // `|a|b|c|`: an `|…|` factor, factors written against it, and another `|…|` against them.
        let is_abs = |n: &Node| matches!(n.e.kind, ExprKind::Abs(_));
        let mut abs_run: Option<(Span, bool)> = is_abs(&e).then_some((e.e.span, false));
        // `2 q0 (…)`; in entry mode never across whitespace, which separates entries there.
        while let Some(t) = self.peek() {
            if !self.operand_here(ctx) || (ctx.entry != Entry::No && t.space_before) {
                break;
            }
            if let (Some(prev), Tok::Num(_)) = (last_number, &t.kind) {
                return Err(self.numbers_side_by_side(prev));
            }
            let at = t.span.start as usize;
            let attached = !t.space_before;
            let keyword_call = self.keyword_call_here();
            let rhs = self.postfix(ctx)?;
            abs_run = match (abs_run, attached, is_abs(&rhs)) {
                (Some((start, true)), true, true) => return Err(self.ambiguous_bars(start.to(rhs.e.span))),
                (Some((start, _)), true, false) => Some((start, true)),
                (_, _, true) => Some((rhs.e.span, false)),
                _ => None,
            };
            if keyword_call {
                self.keyword_call_after_operand(&e, &rhs)?;
            }
            last_number = ends_in_number(&rhs);
            e = self.binary(BinOp::Juxt, Span::new(at, at), e, rhs)?;
        }
        for &sign in minus.iter().rev() {
            let span = sign.to(e.e.span);
            let depth = e.depth;
            e = self.node(ExprKind::Neg(e.e), span, depth)?;
        }
        Ok(e)
    }

    /// An atom and its postfixes: `q̄ᵀ`, `q²`, `q⁻¹`. At most one power: `x^2^3`, `x²³`-with-a-gap
    /// (`x² ³`), `x^2²` are errors, since mathematics reads a stack of powers from the top down
    /// and the text does not say which is meant.
    fn postfix(&mut self, ctx: Ctx) -> PResult<Node> {
        let mut e = self.atom()?;
        // The exponent of the power already applied to this atom, if any.
        let mut powered: Option<(Span, i64)> = None;
        while !self.entry_ends_before(ctx, false) {
            let is_power = match self.peek_kind() {
                Some(Tok::Super(_)) => true,
                Some(Tok::Caret) => !matches!(self.nth(1).map(|n| &n.kind), Some(Tok::Name(n)) if n == "T"),
                _ => false,
            };
            if let (true, Some((first, first_exp))) = (is_power, powered) {
                return Err(self.stacked_power(first, first_exp));
            }
            let Some(t) = self.peek() else { break };
            let span = e.e.span.to(t.span);
            e = match t.kind {
                Tok::Super(exp) => {
                    self.bump();
                    let node = self.pow(e, exp, span)?;
                    powered = Some((self.toks[self.pos - 1].span, exp));
                    node
                }
                Tok::Transpose => {
                    self.bump();
                    self.node(ExprKind::Transpose(e.e), span, e.depth)?
                }
                Tok::Overline => {
                    // Only directly on a name or a closing bracket: `q̄`, `(p q)̄`.
                    let prev = &self.toks[self.pos - 1].kind;
                    if *prev == Tok::Overline && !t.space_before {
                        return Err(self.double_overline());
                    }
                    if t.space_before || !matches!(prev, Tok::Name(_) | Tok::Close(_) | Tok::Bar) {
                        return Err(self.misplaced_overline());
                    }
                    self.bump();
                    self.node(ExprKind::Conj(e.e), span, e.depth)?
                }
                Tok::Open(Bracket::Square) if self.index_here() => self.index(e)?,
                Tok::Caret => {
                    self.bump();
                    let node = self.caret(e)?;
                    if let ExprKind::Pow { exp, exp_span, .. } = &node.e.kind {
                        powered = Some((*exp_span, *exp));
                    }
                    node
                }
                _ => break,
            };
        }
        Ok(e)
    }

    /// `[1,2]` or `[2]` attached to a name, a closing bracket or a postfix: an entry, not a
    /// product with a literal (`v [2]`, with a space, is the product 2·v).
    fn index_here(&self) -> bool {
        let Some(open) = self.peek() else { return false };
        let prev = &self.toks[self.pos - 1].kind;
        if open.space_before || !matches!(prev, Tok::Name(_) | Tok::Close(_) | Tok::Transpose | Tok::Overline)
        {
            return false;
        }
        let integer = |t: Option<&Token>| matches!(t.map(|t| &t.kind), Some(Tok::Num(d)) if d.bytes().all(|b| b.is_ascii_digit()));
        let close = |t: Option<&Token>| matches!(t.map(|t| &t.kind), Some(Tok::Close(Bracket::Square)));
        let comma = |t: Option<&Token>| matches!(t.map(|t| &t.kind), Some(Tok::Comma));
        integer(self.nth(1))
            && (close(self.nth(2)) || (comma(self.nth(2)) && integer(self.nth(3)) && close(self.nth(4))))
    }

    /// The entry `base[i]` or `base[i,j]` ([`Self::index_here`] said so).
    fn index(&mut self, base: Node) -> PResult<Node> {
        let open = self.bump().span;
        let mut index = Vec::new();
        let close = loop {
            let t = self.bump();
            if let Tok::Num(d) = &t.kind {
                let Ok(i) = d.parse::<u32>() else {
                    let d =
                        syntax(t.span, format!("the index `{d}` is too large")).with_label("no such entry");
                    return Err(self.fail(d));
                };
                index.push(i);
            }
            if t.kind == Tok::Close(Bracket::Square) {
                break t.span;
            }
        };
        let index_span = open.to(close);
        let span = base.e.span.to(close);
        self.node(ExprKind::Index { base: base.e, index, index_span }, span, base.depth)
    }

    /// `span` runs from the base to the end of the exponent.
    fn pow(&mut self, base: Node, exp: i64, span: Span) -> PResult<Node> {
        let exp_span = Span { start: self.toks[self.pos - 1].span.start, ..span };
        self.node(ExprKind::Pow { base: base.e, exp, exp_span }, span, base.depth)
    }

    /// After `^`: an integer, `-`integer, `(`integer`)`, `(-`integer`)` or `T`.
    fn caret(&mut self, base: Node) -> PResult<Node> {
        if matches!(self.peek_kind(), Some(Tok::Name(n)) if n == "T") {
            let span = base.e.span.to(self.bump().span);
            return self.node(ExprKind::Transpose(base.e), span, base.depth);
        }
        let start = self.here();
        let paren = self.eat(&Tok::Open(Bracket::Paren)).is_some();
        let negative = self.eat(&Tok::Minus).is_some();
        let Some(Tok::Num(digits)) = self.peek_kind() else {
            return Err(self.expected("an integer exponent or `T` after `^`"));
        };
        let mut signed = if negative { format!("-{digits}") } else { digits.clone() };
        let num_span = self.bump().span;
        let mut end = num_span;
        if paren {
            match self.eat(&Tok::Close(Bracket::Paren)) {
                Some(close) => end = close,
                None => return Err(self.expected("`)` after the exponent")),
            }
        }
        if signed.contains('.') {
            return Err(self.fractional_exponent(num_span, std::mem::take(&mut signed)));
        }
        let exp_span = start.to(end);
        let Ok(exp) = signed.parse::<i64>() else {
            return Err(self.fail(exponent_too_large(exp_span)));
        };
        let span = base.e.span.to(exp_span);
        self.node(ExprKind::Pow { base: base.e, exp, exp_span }, span, base.depth)
    }

    fn atom(&mut self) -> PResult<Node> {
        let Some(t) = self.peek() else { return Err(self.expected_operand()) };
        // `conj(q)` is a call only with the `(` right after the name; `conj (q)` is juxtaposition.
        let call = self.nth(1).is_some_and(|n| n.kind == Tok::Open(Bracket::Paren) && !n.space_before);
        let span = t.span;
        match &t.kind {
            Tok::Num(_) => {
                let kind = ExprKind::Num(self.bump_text());
                Ok(Self::leaf(kind, span))
            }
            Tok::Name(n) if TRIG.contains(&n.as_str()) => self.trig(),
            Tok::Partial => self.partial(),
            Tok::Name(n)
                if n == "d" && call && !self.functions.contains(n) && self.ascii_derivative_here() =>
            {
                self.ascii_derivative()
            }
            Tok::Name(n) if call && (BUILTINS.contains(&n.as_str()) || self.functions.contains(n)) => {
                let func = Ident { name: n.clone(), span };
                self.call(func)
            }
            // In operand position `dot(` and `cross(` are calls (elsewhere they are operators).
            Tok::Kw(kw @ (Kw::Dot | Kw::Cross)) if call => {
                let func = Ident { name: kw.as_str().to_string(), span };
                self.call(func)
            }
            Tok::Name(_) => {
                let ident = Ident { name: self.bump_text(), span };
                Ok(Self::leaf(ExprKind::Name(ident), span))
            }
            Tok::Kw(kw) if !matches!(kw, Kw::Dot | Kw::Cross) => {
                let kw = *kw;
                Err(self.keyword_as_name(kw))
            }
            Tok::Open(Bracket::Paren) => self.paren(),
            Tok::Open(b @ (Bracket::Angle | Bracket::Math)) => {
                let b = *b;
                self.vector(b)
            }
            Tok::Open(Bracket::Square) => self.matrix(),
            Tok::Bar => self.abs(),
            _ => Err(self.expected_operand()),
        }
    }

    /// Comma-separated expressions up to the `)` matching `open` (already consumed).
    fn paren_list(&mut self, open: Span) -> PResult<(Vec<Node>, Span)> {
        self.enter(open)?;
        let mut items = Vec::new();
        if !self.is(&Tok::Close(Bracket::Paren)) {
            items.push(self.expr(Ctx::TOP)?);
            while self.eat(&Tok::Comma).is_some() {
                items.push(self.expr(Ctx::TOP)?);
            }
        }
        let Some(close) = self.eat(&Tok::Close(Bracket::Paren)) else {
            return Err(self.unclosed_here(open, "`,` or `)`"));
        };
        self.leave();
        Ok((items, open.to(close)))
    }

    fn call(&mut self, func: Ident) -> PResult<Node> {
        let start = self.bump().span;
        let open = self.bump().span;
        let (args, span) = self.paren_list(open)?;
        if func.name == "jacobian" {
            return self.jacobian(args, start.to(span));
        }
        let depth = max_depth(&args);
        self.node(ExprKind::Call { func, args: unbox(args) }, start.to(span), depth)
    }

    /// `(e)` or `(e, e, …)`.
    fn paren(&mut self) -> PResult<Node> {
        let open = self.bump().span;
        let (mut items, span) = self.paren_list(open)?;
        let depth = max_depth(&items);
        match items.len() {
            0 => {
                Err(self.fail(syntax(span, "empty parentheses: expected an expression between `(` and `)`")))
            }
            1 => {
                let inner = items.pop().unwrap_or_else(|| unreachable!());
                self.node(ExprKind::Paren(inner.e), span, depth)
            }
            _ => self.node(ExprKind::Tuple(unbox(items)), span, depth),
        }
    }

    fn abs(&mut self) -> PResult<Node> {
        let open = self.bump().span;
        self.enter(open)?;
        let inner = self.expr(Ctx { entry: Entry::No, in_abs: true })?;
        let Some(close) = self.eat(&Tok::Bar) else {
            return Err(self.unclosed_here(open, "`|` to close the `|`"));
        };
        self.leave();
        let depth = inner.depth;
        self.node(ExprKind::Abs(inner.e), open.to(close), depth)
    }

    fn vector(&mut self, b: Bracket) -> PResult<Node> {
        let open = self.bump().span;
        let (mut rows, span) = self.entries(open, b)?;
        let items = rows.pop().unwrap_or_default();
        let depth = max_depth(&items);
        self.node(ExprKind::VecLit(unbox(items)), span, depth)
    }

    fn matrix(&mut self) -> PResult<Node> {
        let open = self.bump().span;
        // Rows of different lengths can be blocks (`[s −𝐯ᵀ; 𝐯 M]`): their sizes are checked when
        // the entries' kinds are known, in lowering.
        let (rows, span) = self.entries(open, Bracket::Square)?;
        let depth = max_depth(rows.iter().flatten());
        let rows = rows.into_iter().map(unbox).collect();
        self.node(ExprKind::MatLit(rows), span, depth)
    }

    /// The entries up to the closing bracket `b` (the opener is consumed): separated by `,` or
    /// by whitespace, and in `[ ]` grouped into rows by `;` or line breaks. A vector is one row.
    fn entries(&mut self, open: Span, b: Bracket) -> PResult<(Vec<Vec<Node>>, Span)> {
        self.enter(open)?;
        let matrix = b == Bracket::Square;
        let ctx = Ctx { entry: if matrix { Entry::Matrix } else { Entry::Vector }, in_abs: false };
        let mut rows: Vec<Vec<Node>> = Vec::new();
        let mut row: Vec<Node> = Vec::new();
        loop {
            // At the start of an entry.
            if let Some(close) = self.eat(&Tok::Close(b)) {
                if row.is_empty() {
                    let empty = if rows.is_empty() {
                        Empty::Brackets(open.to(close))
                    } else {
                        // `[a;]`: the row after the `;` (just before the `]`) is empty.
                        Empty::RowAfter(self.toks[self.pos - 2].span)
                    };
                    return Err(self.empty_entries(empty, matrix));
                }
                rows.push(row);
                self.leave();
                return Ok((rows, open.to(close)));
            }
            if matches!(self.peek_kind(), Some(Tok::Comma | Tok::Semi)) {
                return Err(self.empty_entries(Empty::Before, matrix));
            }
            row.push(self.expr(ctx)?);

            // After an entry: a separator, the end, or (after whitespace) the next entry.
            let Some(t) = self.peek() else { return Err(self.expected_operand()) };
            match t.kind {
                Tok::Comma => {
                    self.bump();
                    if matches!(self.peek_kind(), Some(Tok::Close(_) | Tok::Comma | Tok::Semi)) {
                        let what = if matrix { "an entry after `,`" } else { "a component after `,`" };
                        return Err(self.expected(what));
                    }
                }
                Tok::Close(k) if k == b => {}
                Tok::Semi if matrix => {
                    self.bump();
                    rows.push(std::mem::take(&mut row));
                }
                // `[a b\n + c d]`: a new row `+c d`, or `b + c` continued? Not guessed.
                Tok::Plus | Tok::Minus if matrix && t.line_start && t.space_after => {
                    return Err(self.sign_starts_row());
                }
                _ if matrix && t.line_start => rows.push(std::mem::take(&mut row)),
                Tok::Plus | Tok::Minus if t.space_before => {}
                _ if t.space_before && self.operand_here(ctx) => {}
                _ => return Err(self.bad_separator(b)),
            }
        }
    }
}
