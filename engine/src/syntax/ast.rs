//! The syntax tree of a derivation file: what was written, with spans, before any name is
//! resolved or any type is known.
//!
//! Parsing never fails as a whole (rust-analyzer's rule): [`super::parse`] returns a [`File`] and
//! a list of diagnostics; a statement that could not be parsed is left out of `stmts` and its
//! error is in the list, so one typo does not hide the verdicts of the other equations.
//!
//! ```text
//! (A.12) let p = q ∘ x' = (q0 x'0 − 𝐪 • 𝐱', q0 𝐱' + x'0 𝐪 + 𝐪 × 𝐱')
//! ^^^^^^ label   ^ pattern  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^  chain of 2 expressions
//! ```

use crate::diag::{Diagnostic, Span};

/// A whole derivation file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct File {
    pub stmts: Vec<Stmt>,
}

/// An equation label as printed, e.g. `A.38` for `(A.38)` (the parentheses are not kept).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Label {
    pub text: String,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Stmt {
    pub label: Option<Label>,
    pub kind: StmtKind,
    /// From the label (or first token) to the end of the statement.
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum StmtKind {
    /// `> free text`: prose kept for the rendered document (the `> ` is stripped).
    Prose(String),
    /// `symbols q0 q1 q2 q3`: real scalar indeterminates.
    Symbols(Vec<Ident>),
    /// `let PATTERN = e1 = e2 = …`: binds the pattern to `chain[0]`, and claims every further
    /// link `chain[i] = chain[i+1]` (the chain has at least one expression).
    Let { pattern: Pattern, chain: Vec<Expr> },
    /// `let R such that lhs = R v`: defines the matrix `R` as the coefficients of `lhs`, which must
    /// be linear in the components of `v`.
    LetSuchThat { name: Ident, lhs: Expr, rhs: Expr },
    /// `assume e1 = e2`: a hypothesis, named by the statement's label.
    Assume { lhs: Expr, rhs: Expr },
    /// `e1 = e2 = …` (at least two expressions): every link is a claim.
    Claim(Vec<Expr>),
    /// `let R(q) = body`, `let f(a, b) = body`: a function of its parameters (patterns, as after
    /// `let`), expanded at each application `R(p)` ([`ExprKind::Call`]). Inside the body a
    /// parameter's names mean the argument, hiding any symbol or definition of the same name.
    Function { name: Ident, params: Vec<Pattern>, body: Expr },
    /// `convention hamilton`, `convention jpl scalar-last`, `convention scalar-last`, …: what `⊗`
    /// means in this file, the order of a quaternion's 4-vector form, or both.
    Convention(Conventions),
    /// An equation whose printed form is defective:
    ///
    /// ```text
    /// (A.21) printed x0(−𝐪) = 0
    ///        reading x'0 (−𝐪) = 0
    ///        erratum "x₀ is printed for x′₀"
    /// ```
    Erratum(Box<Erratum>),
}

/// The quaternion product a file writes as `⊗`. Texts disagree: Solà's ⊗ is Hamilton's product,
/// Trawny and Roumeliotis' (the JPL convention) is the product with the cross term negated,
/// q ⊗ p = p ∘ q in Hamilton's terms. `∘` is Hamilton's product in every file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Convention {
    Hamilton,
    Jpl,
}

impl Convention {
    /// The text report's status column.
    pub fn short(self) -> &'static str {
        match self {
            Convention::Hamilton => "⊗ = Hamilton product",
            Convention::Jpl => "⊗ = JPL product",
        }
    }

    /// How reports name it.
    pub fn describe(self) -> &'static str {
        match self {
            Convention::Hamilton => "⊗ is Hamilton's product (q ⊗ p = q ∘ p)",
            Convention::Jpl => "⊗ is the JPL product (q ⊗ p = p ∘ q, the cross term negated)",
        }
    }
}

/// The order of a quaternion written as a 4-vector. Texts disagree: Solà writes
/// q = [qw qx qy qz]ᵀ (scalar first), Trawny and Roumeliotis q̄ = [q1 q2 q3 q4]ᵀ = [𝐪; q4] (scalar
/// last). It governs `col(q)` (quaternion → 4-vector) and `quat(v)` (4-vector → quaternion) only:
/// a quaternion `(s, 𝐯)` is written, and stored, scalar first in every file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Order {
    #[default]
    ScalarFirst,
    ScalarLast,
}

impl Order {
    /// How the statement spells it.
    pub fn keyword(self) -> &'static str {
        match self {
            Order::ScalarFirst => "scalar-first",
            Order::ScalarLast => "scalar-last",
        }
    }

    /// How reports name it.
    pub fn describe(self) -> &'static str {
        match self {
            Order::ScalarFirst => "a quaternion's 4-vector col(q) is (s, 𝐪), scalar first",
            Order::ScalarLast => "a quaternion's 4-vector col(q) is (𝐪, s), scalar last",
        }
    }
}

/// A file's `convention` statement: the product `⊗` stands for and the order of the 4-vector
/// form, each if stated (at least one is).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Conventions {
    pub product: Option<Convention>,
    pub order: Option<Order>,
}

impl Conventions {
    /// The order in force: the stated one, else scalar first.
    pub fn order(self) -> Order {
        self.order.unwrap_or_default()
    }

    /// The text report's status column.
    pub fn short(self) -> String {
        let order = self.order.map(|o| if o == Order::ScalarLast { "scalar last" } else { "scalar first" });
        match (self.product, order) {
            (Some(p), Some(o)) => format!("{}, {o}", p.short()),
            (Some(p), None) => p.short().to_string(),
            (None, Some(o)) => format!("4-vectors {o}"),
            (None, None) => String::new(),
        }
    }

    /// How reports name it.
    pub fn describe(self) -> String {
        let parts: Vec<&str> = [self.product.map(Convention::describe), self.order.map(Order::describe)]
            .into_iter()
            .flatten()
            .collect();
        parts.join("; ")
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Erratum {
    /// The printed form, exactly as written after `printed` up to the end of that line.
    pub printed_text: String,
    pub printed_span: Span,
    /// The printed form parsed as a statement, when it parses at all.
    pub printed: Option<Stmt>,
    /// What parsing the printed form reported (spans are into the whole file). These are evidence
    /// for the erratum, not errors of the file.
    pub printed_diagnostics: Vec<Diagnostic>,
    /// The corrected statement that is checked (never itself an erratum).
    pub reading: Stmt,
    /// One line saying what is wrong with the printed form.
    pub reason: String,
    pub reason_span: Span,
}

/// A name as written. `name` is canonical, so `q₀`, `q_0` and `q0` are the same name, and so are
/// `x′₁`, `x'_1` and `x'1`, and `𝐪` and `**q**`:
/// letters, then primes as `'`, then subscript digits as ASCII digits.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Pattern {
    /// `p`
    Name(Ident),
    /// `(p0, 𝐩)`: a quaternion split into scalar and vector part.
    Quat { scalar: Box<Pattern>, vector: Box<Pattern>, span: Span },
    /// `<p1 p2 p3>`: a vector split into its components.
    Vector { items: Vec<Pattern>, span: Span },
}

impl Pattern {
    pub fn span(&self) -> Span {
        match self {
            Pattern::Name(id) => id.span,
            Pattern::Quat { span, .. } | Pattern::Vector { span, .. } => *span,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

impl Expr {
    /// Calls `f` on each direct sub-expression, left to right: the one list of an expression's
    /// children, which the walks over the tree (lowering, replay, re-checker) all use.
    pub fn for_each_child<'a>(&'a self, mut f: impl FnMut(&'a Expr)) {
        match &self.kind {
            ExprKind::Num(_) | ExprKind::Name(_) => {}
            ExprKind::Paren(a)
            | ExprKind::Neg(a)
            | ExprKind::Pow { base: a, .. }
            | ExprKind::Transpose(a)
            | ExprKind::Conj(a)
            | ExprKind::Index { base: a, .. }
            | ExprKind::Abs(a) => f(a),
            ExprKind::Binary { lhs, rhs, .. } | ExprKind::Diff { expr: lhs, wrt: rhs, .. } => {
                f(lhs);
                f(rhs)
            }
            ExprKind::CrossChain { items: xs, .. }
            | ExprKind::Call { args: xs, .. }
            | ExprKind::Tuple(xs)
            | ExprKind::VecLit(xs) => xs.iter().for_each(f),
            ExprKind::MatLit(rows) => rows.iter().flatten().for_each(f),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// A number as written: digits with an optional fraction, `2`, `0.5` (exact, never a float),
    /// or a vulgar fraction spelt `n/d` (`½` is `1/2`).
    Num(String),
    /// A name: a symbol, a definition, a builtin constant (`i`, `j`, `k`, `I`).
    Name(Ident),
    /// `(e)`: kept so the printed form can be rendered as written.
    Paren(Box<Expr>),
    /// `−e` (also `-e`).
    Neg(Box<Expr>),
    Binary {
        op: BinOp,
        op_span: Span,
        lhs: Box<Expr>,
        rhs: Box<Expr>,
    },
    /// `a × b × c …` with no brackets: three or more operands of ×, whose grouping the text
    /// does not say (× is not associative). `op_spans[i]` is the × between `items[i]` and
    /// `items[i+1]`.
    CrossChain {
        items: Vec<Expr>,
        op_spans: Vec<Span>,
    },
    /// `f(a, b)`: a call of a builtin function (`conj`, `vec`, `dot`, …) or an application of
    /// a function the file defines (`let R(q) = …`).
    Call {
        func: Ident,
        args: Vec<Expr>,
    },
    /// `(s, v)`: a quaternion from a scalar and a vector.
    Tuple(Vec<Expr>),
    /// `⟨a b c⟩` or `<a, b, c>`.
    VecLit(Vec<Expr>),
    /// `[a b c; d e f; g h i]`: rows of entries.
    MatLit(Vec<Vec<Expr>>),
    /// `e^n`, `e²`, `e⁻¹`, `e^-1`: an integer exponent as written.
    Pow {
        base: Box<Expr>,
        exp: i64,
        exp_span: Span,
    },
    /// `eᵀ` or `e^T`.
    Transpose(Box<Expr>),
    /// `q̄` (combining overline or macron after a name or closing bracket).
    Conj(Box<Expr>),
    /// `|e|`: only meaningful raised to an even power (`|q|²`).
    Abs(Box<Expr>),
    /// `∂(e)/∂x`, `∂R/∂q`, `d(e)/d(x)` or `jacobian(e, q)`: the derivative of `e` with respect
    /// to `wrt`: a [`ExprKind::Name`] for `∂` and `d` (kept as an expression so that every walk
    /// over names sees it), any expression for `jacobian`. What it may be — a scalar symbol, an
    /// angle, a vector or quaternion of distinct symbols — is decided in lowering.
    Diff {
        expr: Box<Expr>,
        wrt: Box<Expr>,
        notation: DiffNotation,
    },
    /// `R[1,2]`, `v[2]`: an entry, 1-based as texts print it (row, column for a matrix).
    /// `index_span` covers the brackets.
    Index {
        base: Box<Expr>,
        index: Vec<u32>,
        index_span: Span,
    },
}

/// How a derivative is written (the meaning is the same; the document renders it as written).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DiffNotation {
    /// `∂(e)/∂x`, `∂R/∂q`
    Partial,
    /// `d(e)/d(x)`
    Ascii,
    /// `jacobian(e, q)`
    Jacobian,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    Add,
    Sub,
    /// Juxtaposition: `2 q0`, `R 𝐱'`, `q1 i`.
    Juxt,
    /// `*`: the ASCII product (Hamilton product of quaternions, else like juxtaposition).
    Star,
    /// `∘`: the Hamilton product of two quaternions.
    Compose,
    /// `⊗`: the quaternion product of the file's `convention` (Hamilton or JPL).
    Otimes,
    /// `•`, `·`, `.`, `dot`.
    Dot,
    /// `×`, `cross` (two operands; longer unbracketed chains are [`ExprKind::CrossChain`]).
    Cross,
    /// `/`: division by a scalar.
    Div,
}

impl BinOp {
    /// The operator as printed in Unicode (juxtaposition prints as a thin space).
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "−",
            BinOp::Juxt => " ",
            BinOp::Star => "*",
            BinOp::Compose => "∘",
            BinOp::Otimes => "⊗",
            BinOp::Dot => "•",
            BinOp::Cross => "×",
            BinOp::Div => "/",
        }
    }
}
