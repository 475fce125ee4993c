//! Values of any fixed shape: vector literals `⟨a b c d⟩` of any length n ≥ 2, matrix literals
//! `[a b; c d]` of any consistent size (one row is a row vector, one column a vector), block
//! matrices `[s −𝐯ᵀ; 𝐯 (s I + skew(𝐯))]`, the identity `Iₙ` (`I` alone is 3×3), and the size
//! checks of products. Every size is bounded by `max_entries` before anything is built, and a
//! mismatch is an error that names both shapes.

use super::{L, Lowering};
use crate::diag::{Diagnostic, Span};
use crate::limits::Limits;
use crate::syntax::ast::Expr;
use crate::typed::{Id, Op};
use crate::value::Shape;

/// The size of the identity a name stands for: `I` is 3×3, `Iₙ` (canonical `In`, `n` ≥ 2 with
/// no leading zero) is n×n. `I0`, `I1` and `I01` are reserved too (an error where used), so no
/// `I` followed by digits is ever an ordinary name.
pub fn identity_size(name: &str) -> Option<Result<u64, String>> {
    if name == "I" {
        return Some(Ok(3));
    }
    let digits = name.strip_prefix('I')?;
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    // Too many digits for a u64 is too large for any limit: the size check reports it.
    let n = digits.parse::<u64>().unwrap_or(u64::MAX);
    Some(match n {
        n if n >= 2 && !digits.starts_with('0') => Ok(n),
        _ => Err(format!(
            "`{name}` is reserved for the identity matrix Iₙ, which needs n ≥ 2 written without a leading 0"
        )),
    })
}

impl Lowering<'_> {
    /// An error `limit` unless a value of `entries` entries is within `max_entries`.
    pub(super) fn within_entries(&mut self, entries: u64, span: Span, what: &str) -> bool {
        if entries <= self.limits.max_entries as u64 {
            return true;
        }
        self.diags.push(
            Diagnostic::error(
                "limit",
                span,
                format!(
                    "{what} would have {entries} entries, more than the limit `max_entries` = {}",
                    self.limits.max_entries
                ),
            )
            .with_label("too many entries")
            .with_note(Limits::how_to_raise("max_entries")),
        );
        false
    }

    pub(super) fn identity(&mut self, name: &str, span: Span) -> L {
        match identity_size(name)? {
            Ok(n) => {
                if !self.within_entries(n.saturating_mul(n), span, &format!("the identity `{name}`")) {
                    return None;
                }
                let n = n as usize;
                Some(self.node(Op::Identity(n as u32), Shape::of_dims(n, n), span))
            }
            Err(msg) => self.err("name", span, msg, "reserved name"),
        }
    }

    /// `⟨a b c …⟩`: a vector of n ≥ 2 scalar components.
    pub(super) fn vector_literal(&mut self, items: &[Expr], span: Span) -> L {
        if items.len() < 2 {
            let d = Diagnostic::error(
                "type",
                span,
                "a vector has two or more components, this one has 1 (a value of one component is a scalar)",
            )
            .with_label("1 component")
            .with_note(
                "inside ⟨ ⟩ a space separates components, but `a - b` with spaces on both sides is one \
                 subtraction: write `⟨-a -b -c⟩` for three components",
            );
            self.diags.push(d);
            return None;
        }
        if !self.within_entries(items.len() as u64, span, "this vector") {
            return None;
        }
        let ids = self.scalars(items, "a vector component")?;
        let n = ids.len() as u32;
        Some(self.node(Op::MakeVec(ids), Shape::Vector(n), span))
    }

    /// `[a b; c d]`, `[a b c]` (a row vector), `[a; b; c]` (a vector), or blocks
    /// `[s −𝐯ᵀ; 𝐯 M]`: the entries of a row of blocks have one height, and every row of blocks
    /// has the same width.
    pub(super) fn matrix_literal(&mut self, rows: &[Vec<Expr>], span: Span) -> L {
        let total: u64 = rows.iter().map(|r| r.len() as u64).sum();
        if !self.within_entries(total, span, "this matrix") {
            return None;
        }
        let mut ids: Vec<Vec<Id>> = Vec::with_capacity(rows.len());
        let mut ok = true;
        for row in rows {
            let mut out = Vec::with_capacity(row.len());
            for e in row {
                match self.expr(e) {
                    Some(id) if self.shape(id) == Shape::Quaternion => {
                        let d = self.describe(e, id);
                        let msg = format!("a matrix entry is a scalar, vector, row vector or matrix; {d}");
                        self.diags.push(
                            Diagnostic::error("type", e.span, msg)
                                .with_label("a quaternion is not a 4-vector")
                                .with_note(COL_NOTE),
                        );
                        ok = false;
                    }
                    Some(id) => out.push(id),
                    None => ok = false,
                }
            }
            ids.push(out);
        }
        if !ok {
            return None;
        }
        if ids.iter().flatten().all(|&id| self.shape(id) == Shape::Scalar) {
            return self.scalar_matrix(rows, ids, span);
        }
        self.block_matrix(rows, ids, span)
    }

    fn scalar_matrix(&mut self, rows: &[Vec<Expr>], ids: Vec<Vec<Id>>, span: Span) -> L {
        if let Some(bad) = rows.iter().position(|r| r.len() != rows[0].len()) {
            let entries = |n: usize| if n == 1 { "1 entry".to_string() } else { format!("{n} entries") };
            let row_span = |r: &[Expr]| r[0].span.to(r[r.len() - 1].span);
            let d = Diagnostic::error(
                "type",
                row_span(&rows[bad]),
                format!(
                    "the rows of this matrix have different lengths: this row has {}, the first has {}",
                    entries(rows[bad].len()),
                    entries(rows[0].len())
                ),
            )
            .with_label("row of a different length")
            .with_secondary(row_span(&rows[0]), "first row")
            .with_note(crate::syntax::SPACE_NOTE);
            self.diags.push(d);
            return None;
        }
        let shape = Shape::of_dims(rows.len(), rows[0].len());
        let flat: Vec<Id> = ids.into_iter().flatten().collect();
        if shape == Shape::Scalar {
            return Some(flat[0]);
        }
        Some(self.node(Op::MakeMat(flat), shape, span))
    }

    fn block_matrix(&mut self, rows: &[Vec<Expr>], ids: Vec<Vec<Id>>, span: Span) -> L {
        let dims = |l: &Self, id: Id| l.shape(id).dims().unwrap_or((1, 1));
        let mut height = 0usize;
        let mut width: Option<(usize, Span)> = None;
        for (row, row_ids) in rows.iter().zip(&ids) {
            let (h, first) = (dims(self, row_ids[0]), &row[0]);
            let mut w = 0;
            for (e, &id) in row.iter().zip(row_ids) {
                let (eh, ew) = dims(self, id);
                if eh != h.0 {
                    let (d0, d1) = (self.describe(first, row_ids[0]), self.describe(e, id));
                    let d = Diagnostic::error(
                        "type",
                        e.span,
                        format!(
                            "the blocks of one row of a matrix need one height: {d1} ({eh} row{}), but {d0} ({} row{})",
                            plural(eh),
                            h.0,
                            plural(h.0)
                        ),
                    )
                    .with_label(format!("{eh} row{}", plural(eh)))
                    .with_secondary(first.span, format!("{} row{}", h.0, plural(h.0)));
                    self.diags.push(d);
                    return None;
                }
                w += ew;
            }
            let row_span = row[0].span.to(row[row.len() - 1].span);
            match width {
                None => width = Some((w, row_span)),
                Some((w0, first_span)) if w0 != w => {
                    let d = Diagnostic::error(
                        "type",
                        row_span,
                        format!("the rows of blocks of this matrix have different widths: this one is {w} columns wide, the first {w0}"),
                    )
                    .with_label(format!("{w} columns"))
                    .with_secondary(first_span, format!("{w0} columns"))
                    .with_note(crate::syntax::SPACE_NOTE);
                    self.diags.push(d);
                    return None;
                }
                Some(_) => {}
            }
            height += h.0;
        }
        let w = width.map_or(1, |(w, _)| w);
        if !self.within_entries((height as u64).saturating_mul(w as u64), span, "this block matrix") {
            return None;
        }
        Some(self.node(Op::Block(ids), Shape::of_dims(height, w), span))
    }
}

/// `R(1,2)`: a name with a bracketed list of integers attached, which texts use for an entry.
pub fn looks_like_entry(lhs: &Expr, rhs: &Expr) -> bool {
    use crate::syntax::ast::ExprKind;
    let integer = |e: &Expr| matches!(&e.kind, ExprKind::Num(t) if t.bytes().all(|b| b.is_ascii_digit()));
    matches!(lhs.kind, ExprKind::Name(_))
        && rhs.span.start == lhs.span.end
        && matches!(&rhs.kind, ExprKind::Tuple(items) if items.iter().all(integer))
}

impl Lowering<'_> {
    /// `R(1,2)` is not an entry in this language: say what it reads as and what it is not.
    pub(super) fn entry_written_as_call(&mut self, lhs: &Expr, rhs: &Expr, span: Span) -> L {
        let d = Diagnostic::error(
            "type",
            span,
            format!(
                "`{}` reads as `{}` times the pair {}, not as an entry: a name followed by `(…)` is a product",
                self.text(span),
                self.text(lhs.span),
                self.text(rhs.span)
            ),
        )
        .with_label("not an entry")
        .with_note(format!(
            "an entry is written with square brackets: `{}[{}]`",
            self.text(lhs.span),
            self.text(rhs.span).trim_matches(['(', ')'])
        ));
        self.diags.push(d);
        None
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

/// How a quaternion becomes a 4-vector: explicitly, never by itself.
pub const COL_NOTE: &str = "a quaternion is not a 4-vector: write col(q) for its column, (q0, q1, q2, q3) scalar first unless the file says `convention … scalar-last`, and quat(v) back";
