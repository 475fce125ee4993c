//! What the text of an expression leaves open, and how each case is reported: the errors of
//! [`super`] (out of line and `#[cold]`, so that the recursive parsing functions keep small
//! stack frames), and the one reading taken with a warning, `1/2 x` as (1/2)·x.

use super::super::super::ast::{BinOp, Expr, ExprKind};
use super::super::super::lexer::{Bracket, Tok};
use super::{Empty, Fail, Node, PResult, Parser, syntax};
use crate::diag::{Diagnostic, Span};

impl Parser<'_> {
    /// "expected an expression after `+`, found end of line".
    #[cold]
    #[inline(never)]
    pub(super) fn expected_operand(&mut self) -> Fail {
        let what = match self.prev_text() {
            Some(prev) => format!("an expression after {prev}"),
            None => "an expression".to_string(),
        };
        self.expected(&what)
    }

    /// Expected `what` (the closer of `open`, or a separator) but found something else.
    #[cold]
    #[inline(never)]
    pub(super) fn unclosed_here(&mut self, open: Span, what: &str) -> Fail {
        if matches!(self.peek_kind(), Some(Tok::Error(_))) {
            return Fail;
        }
        let found = self.describe(self.peek());
        let d = syntax(self.here(), format!("expected {what}, found {found}"))
            .with_label(format!("expected {what}"))
            .with_secondary(open, "to close this");
        self.fail(d)
    }

    /// `a cross(b)`: a keyword call right after an operand is a product with the call; with
    /// other than two arguments it was surely meant as the infix operator, so say so.
    pub(super) fn keyword_call_after_operand(&mut self, lhs: &Node, call: &Node) -> PResult<()> {
        let ExprKind::Call { func, args } = &call.e.kind else { return Ok(()) };
        if args.len() == 2 {
            return Ok(());
        }
        let (name, symbol) = if func.name == "dot" { ("dot", "•") } else { ("cross", "×") };
        let d = syntax(
            func.span,
            format!(
                "`{name}(` right after an operand is a call of `{name}` times that operand, \
                 and this call has {} argument{}",
                args.len(),
                if args.len() == 1 { "" } else { "s" }
            ),
        )
        .with_label(format!("`{name}(…)` with the `(` attached is a call"))
        .with_secondary(lhs.e.span, "multiplied by this")
        .with_note(format!(
            "for the product write `a {symbol} (b)` or `a {name} (b)` (with a space); for the call, \
             `{name}(a, b)`"
        ));
        Err(self.fail(d))
    }

    /// A second exponent on a power (`2^3^2`, `x²^3`, `x^2²`): which is taken first is not written.
    #[cold]
    #[inline(never)]
    pub(super) fn stacked_power(&mut self, first: Span, first_exp: i64) -> Fail {
        let second = self.here();
        // The second exponent as written, when it is one (for the suggestion).
        let second_exp = match self.peek_kind() {
            Some(Tok::Super(n)) => Some(*n),
            _ => {
                let mut i = self.pos + 1;
                let paren = self.toks.get(i).is_some_and(|t| t.kind == Tok::Open(Bracket::Paren));
                i += usize::from(paren);
                let negative = self.toks.get(i).is_some_and(|t| t.kind == Tok::Minus);
                i += usize::from(negative);
                match self.toks.get(i).map(|t| &t.kind) {
                    Some(Tok::Num(d)) => d.parse::<i64>().ok().map(|n| if negative { -n } else { n }),
                    _ => None,
                }
            }
        };
        let mut d =
            syntax(second, "stacked powers need brackets: the text does not say which power is taken first")
                .with_label("a second exponent")
                .with_secondary(first, "first exponent");
        d = match second_exp {
            Some(b) => {
                let product = first_exp.checked_mul(b).map_or("…".to_string(), |n| n.to_string());
                let tower = u32::try_from(b)
                    .ok()
                    .and_then(|b| first_exp.checked_pow(b))
                    .map_or("…".to_string(), |n| n.to_string());
                d.with_note(format!(
                    "write `(x^{first_exp})^{b}` for the power of a power (x^{product}), or the single exponent \
                     `x^{tower}` for x^({first_exp}^{b}) as mathematics reads `x^{first_exp}^{b}`"
                ))
            }
            None => d.with_note("write `(x^a)^b` for the power of a power, or a single integer exponent"),
        };
        self.fail(d)
    }

    #[cold]
    #[inline(never)]
    pub(super) fn sign_starts_row(&mut self) -> Fail {
        let sign = self.describe(self.peek());
        let d = syntax(
            self.here(),
            format!("a matrix row starts with {sign} and a space: a new row, or the entry above continued?"),
        )
        .with_label("new row or continuation?")
        .with_note(
            "a line break in [ ] starts a new row: for a negative first entry write the sign \
                 without a space (`−c`); to continue the entry above, end its line with the operator",
        );
        self.fail(d)
    }

    /// `n/m x …` with numbers n and m: read as (n/m)·x…, the way texts print a coefficient,
    /// with a warning, since 1/(m x) is the other reading. Anything else side by side after `/`
    /// (`a/b c`, `1/b c`) is an error.
    pub(super) fn numeric_fraction(&mut self, lhs: Node, slash: Span, rhs: Node) -> PResult<Node> {
        let numeric = matches!(lhs.e.kind, ExprKind::Num(_))
            && matches!(&rhs.e.kind, ExprKind::Binary { op: BinOp::Juxt, .. })
            && matches!(leftmost_factor(&rhs.e).kind, ExprKind::Num(_));
        if !numeric {
            return Err(self.juxtaposed_divisor(slash, &rhs));
        }
        if rhs.depth + 1 > self.limits.max_nesting {
            return Err(self.too_deep(rhs.e.span));
        }
        let whole = lhs.e.span.to(rhs.e.span);
        let (mut e, depth) = (rhs.e, rhs.depth + 1);
        let m_span = leftmost_factor(&e).span;
        divide_leftmost(&mut e, lhs.e, slash);
        let fraction_span = leftmost_factor(&e).span;
        let fraction = &self.src[fraction_span.range()];
        let warning = Diagnostic::warning(
            "fraction",
            whole,
            format!("`{fraction} …` is read as ({fraction})·…, the number times what follows"),
        )
        .with_label("a coefficient, then its factors")
        .with_secondary(m_span, "the fraction ends here")
        .with_note("write `½ x` or `(1/2) x` to say so, or `1/(2 x)` for the other reading");
        self.diags.push(warning);
        Ok(Node { e, depth })
    }

    /// `a/b c`: printed, (a/b)·c and a/(b c) are both usual readings.
    #[cold]
    #[inline(never)]
    pub(super) fn juxtaposed_divisor(&mut self, slash: Span, rhs: &Node) -> Fail {
        let d =
            syntax(rhs.e.span, "a product side by side after `/`: is `a/b c` (a/b)·c or a/(b c)? Bracket it")
                .with_label("divided by all of this, or only by its first factor?")
                .with_secondary(slash, "this `/`")
                .with_note("write `(a/b) c` or `a/(b c)`");
        self.fail(d)
    }

    /// `|a|b|c|`: |a|·b·|c| or |a·|b|·c|? The bars do not say.
    #[cold]
    #[inline(never)]
    pub(super) fn ambiguous_bars(&mut self, span: Span) -> Fail {
        let d = syntax(span, "these bars can be read two ways: `|a|b|c|` is |a| b |c| or |a |b| c|")
            .with_label("which bars pair up is not written")
            .with_note("space or bracket it: `|a| b |c|`, `(|a| b) |c|` or `|(a |b| c)|`");
        self.fail(d)
    }

    /// `q̄̄`: two combining bars on one letter usually display as one.
    #[cold]
    #[inline(never)]
    pub(super) fn double_overline(&mut self) -> Fail {
        let d = syntax(self.here(), "two combining bars in a row: they display as one bar")
            .with_label("a second bar")
            .with_secondary(self.toks[self.pos - 1].span, "the first bar")
            .with_note("for the conjugate of a conjugate write `conj(q̄)` or `(q̄)̄`");
        self.fail(d)
    }

    /// `2 3`: two numbers side by side would be multiplied, but read like one number.
    #[cold]
    #[inline(never)]
    pub(super) fn numbers_side_by_side(&mut self, prev: Span) -> Fail {
        let d = syntax(self.here(), "two numbers side by side")
            .with_label("a second number")
            .with_secondary(prev, "right after this number")
            .with_note("for a product write `2 · 3` as `2*3` or `(2)(3)`; for one number, no space");
        self.fail(d)
    }

    #[cold]
    #[inline(never)]
    pub(super) fn misplaced_overline(&mut self) -> Fail {
        let d = syntax(self.here(), "a combining overline must directly follow a name or a closing bracket")
            .with_label("nothing to put the bar on")
            .with_note("write `q̄` (the letter, then U+0305 or U+0304), or `conj(…)`");
        self.fail(d)
    }

    #[cold]
    #[inline(never)]
    pub(super) fn fractional_exponent(&mut self, span: Span, digits: String) -> Fail {
        let d = syntax(
            span,
            format!("an exponent must be an integer, found `{}`", digits.trim_start_matches('-')),
        )
        .with_label("not an integer");
        self.fail(d)
    }

    #[cold]
    #[inline(never)]
    pub(super) fn empty_entries(&mut self, empty: Empty, matrix: bool) -> Fail {
        let (what, whats) = if matrix { ("matrix", "an entry") } else { ("vector", "a component") };
        let d = match empty {
            Empty::Brackets(span) => {
                syntax(span, format!("empty {what}: expected {whats} between the brackets"))
            }
            Empty::RowAfter(semi) => syntax(semi, "empty row: expected an entry after `;`"),
            Empty::Before if self.is(&Tok::Semi) => {
                syntax(self.here(), "empty row: expected an entry before `;`")
            }
            Empty::Before => {
                let found = self.describe(self.peek());
                syntax(self.here(), format!("empty entry: expected {whats} before {found}"))
            }
        };
        self.fail(d.with_label("nothing here"))
    }

    #[cold]
    #[inline(never)]
    pub(super) fn bad_separator(&mut self, b: Bracket) -> Fail {
        if self.is(&Tok::Semi) {
            let d =
                syntax(self.here(), "a vector needs its components separated by spaces or commas, not `;`")
                    .with_label("use `,` or a space")
                    .with_note("rows separated by `;` are for matrices `[a b; c d]`");
            return self.fail(d);
        }
        let close = b.close_str();
        let what = if b == Bracket::Square {
            format!("`,`, `;`, a space or `{close}` after a matrix entry")
        } else {
            format!("`,`, a space or `{close}` after a vector component")
        };
        self.expected(&what)
    }
}

/// A product written side by side (maybe under prefix signs): `2 x`, `−2 x`.
/// Replaces the first factor m of the juxtaposition `e` by `n/m` (recursing down the left side,
/// whose depth the parser has bounded); every node on the way now starts at n.
pub(super) fn divide_leftmost(e: &mut Expr, n: Box<Expr>, slash: Span) {
    e.span = n.span.to(e.span);
    if let ExprKind::Binary { op: BinOp::Juxt, lhs, .. } = &mut e.kind {
        return divide_leftmost(lhs, n, slash);
    }
    let m = std::mem::replace(e, Expr { kind: ExprKind::Num(String::new()), span: e.span });
    let span = e.span;
    *e = Expr { kind: ExprKind::Binary { op: BinOp::Div, op_span: slash, lhs: n, rhs: Box::new(m) }, span };
}

/// The first factor of a juxtaposition (`2` of `2 x y`; a fraction `1/2` of `1/2 x` once read).
pub(super) fn leftmost_factor(e: &Expr) -> &Expr {
    let mut e = e;
    while let ExprKind::Binary { op: BinOp::Juxt, lhs, .. } = &e.kind {
        e = lhs;
    }
    e
}

pub(super) fn is_juxtaposition(e: &Expr) -> bool {
    let mut e = e;
    while let ExprKind::Neg(inner) = &e.kind {
        e = inner;
    }
    matches!(e.kind, ExprKind::Binary { op: BinOp::Juxt, .. })
}

/// Why a matrix or vector has more entries than meant.
pub(crate) const SPACE_NOTE: &str = "inside [ ] and ⟨ ⟩ a space separates entries: write products \
                                     without spaces (`2q1q2`) or in parentheses (`(2 x y)`)";
