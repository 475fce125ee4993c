//! The small language the checker evaluates: what `read` accepts of a Rust function body, with
//! the span of every construct for errors.

use proc_macro2::Span;

use crate::algebra::Rational;

/// A block: `let` bindings, then the value (the tail expression or a final `return`).
pub(crate) struct Block {
    pub lets: Vec<Let>,
    pub tail: Expr,
}

pub(crate) struct Let {
    pub pat: Pat,
    pub init: Expr,
}

/// A `let` pattern: a name, `_`, a tuple or an array of patterns.
pub(crate) enum Pat {
    Name(String),
    Wild,
    Tuple(Vec<Pat>, Span),
    Array(Vec<Pat>, Span),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
}

/// The glam constructors read: `Vec3::new(x, y, z)` (and `vec3`), `Quat::from_xyzw(x, y, z, w)`,
/// `Mat3::from_cols(c0, c1, c2)` (columns).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Ctor {
    Vec3,
    Quat,
    Mat3Cols,
}

/// Methods read (only on the values where they mean one thing).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Method {
    /// `a.mul_add(b, c)` = a·b + c (scalars).
    MulAdd,
    /// `a.add(b)`, `a.sub(b)`, `a.mul(b)`, `a.div(b)`: the operator traits' methods.
    Op(BinOp),
    /// `a.neg()`.
    Neg,
    /// `v.dot(w)` (glam vectors).
    Dot,
    /// `v.cross(w)` (glam vectors).
    Cross,
}

pub(crate) struct Expr {
    pub kind: Kind,
    pub span: Span,
}

pub(crate) enum Kind {
    Num(Rational),
    Var(String),
    Bin(BinOp, Box<Expr>, Box<Expr>),
    Neg(Box<Expr>),
    Tuple(Vec<Expr>),
    Array(Vec<Expr>),
    /// `a[i]` or `t.i` with a literal `i`.
    Index(Box<Expr>, usize),
    /// `.x`, `.y`, `.z`, `.w` of a glam vector or quaternion.
    Field(Box<Expr>, char),
    Method(Box<Expr>, Method, Vec<Expr>),
    /// `a.powi(n)` with a literal `n`.
    Powi(Box<Expr>, i32),
    Ctor(Ctor, Vec<Expr>),
    /// `if c { … } else { … }`: the comparisons' operands (evaluated, so they must be readable;
    /// the branch taken is not decided: every branch is checked), then both blocks.
    If(Vec<Expr>, Box<Block>, Box<Block>),
    Block(Box<Block>),
    /// A call of a function of the same file (`versor check`), read from its body: its
    /// parameters' patterns, its body and the arguments. It sees only its parameters.
    Call(Vec<Pat>, Box<Block>, Vec<Expr>),
}
