//! Typed expressions: a flat, hash-consed DAG of operations whose shapes are known.
//!
//! Children are [`Id`]s into one `Vec` (egg's `RecExpr` shape), so a subexpression written twice,
//! or a definition used by twenty claims, is one node and is expanded once. Ids are created
//! children-first, so ascending id order is a topological order: evaluation is a loop, never a
//! recursion whose depth the input controls.
//!
//! ```text
//! q ∘ x' ∘ q̄     #0 Sym(q0) … #3 Sym(q3)   #4 MakeVec[#1 #2 #3]   #5 MakeQuat(#0, #4)
//!                #10 MakeQuat(x'…)          #11 Hamilton(#5, #10)   #12 Conj(#5)
//!                #13 Hamilton(#11, #12)
//! ```

use rustc_hash::FxHashMap as HashMap;
use std::rc::Rc;

use crate::algebra::{LimitExceeded, Poly, Rational, Var};
use crate::diag::Span;
use crate::value::{Bounds, Shape, Value};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub u32);

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Op {
    Const(Rational),
    Sym(Var),
    /// The quaternion unit 1, i, j or k.
    Unit(u8),
    /// The n×n identity matrix.
    Identity(u32),
    Add(Id, Id),
    Sub(Id, Id),
    Neg(Id),
    /// Scalar (first) times anything.
    Scale(Id, Id),
    /// Anything divided by a scalar.
    Div(Id, Id),
    Hamilton(Id, Id),
    Dot(Id, Id),
    Cross(Id, Id),
    /// Matrix/vector/row products of compatible shapes.
    MatMul(Id, Id),
    Pow(Id, u32),
    Inverse(Id),
    Conj(Id),
    VecPart(Id),
    ScalarPart(Id),
    /// Entry `k` (0-based, row-major) of a vector, row vector, matrix or quaternion.
    Component(Id, u32),
    MakeQuat(Id, Id),
    /// A vector from its scalar components.
    MakeVec(Vec<Id>),
    /// A matrix, row or column from its scalar entries, row-major; the shape is the node's.
    MakeMat(Vec<Id>),
    /// A matrix from blocks (scalars, vectors, rows, matrices), rows of blocks whose heights agree
    /// and whose widths add up to the same total (checked when lowered); the shape is the node's.
    Block(Vec<Vec<Id>>),
    /// A quaternion as the 4-vector of its components, scalar first (`col(q)`).
    Column(Id),
    Transpose(Id),
    Skew(Id),
    Norm2(Id),
    Trace(Id),
    Det(Id),
    /// The derivation `Σ cₖ ∂/∂vₖ` of a value, entry by entry (same shape): a partial derivative
    /// by one variable (c = 1), or by an angle through its atoms. Jacobians are built from these
    /// and [`Op::Component`] / [`Op::MakeMat`] when lowered.
    Derive(Id, Vec<(Var, Poly)>),
    /// The matrix of the linear map `vars ↦ expr` (the coefficients of `expr` in `vars`).
    LinearMap {
        expr: Id,
        vars: [Var; 3],
    },
}

#[derive(Clone, Debug)]
pub struct Node {
    pub op: Op,
    pub shape: Shape,
    /// Where the node was first written (for errors found while evaluating).
    pub span: Span,
}

/// Why evaluating a node failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EvalError {
    Limit {
        span: Span,
        what: LimitExceeded,
    },
    /// `let R such that 𝐱 = R 𝐯` where 𝐱 is not linear in 𝐯.
    NotLinear {
        span: Span,
        entry: usize,
        detail: String,
    },
}

#[derive(Default)]
pub struct Program {
    nodes: Vec<Node>,
    index: HashMap<Op, Id>,
    memo: Vec<Option<Result<Rc<Value>, EvalError>>>,
}

impl Program {
    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.0 as usize]
    }

    pub fn shape(&self, id: Id) -> Shape {
        self.node(id).shape
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Adds a node, or returns the existing one for the same operation.
    pub fn add(&mut self, op: Op, shape: Shape, span: Span) -> Id {
        if let Some(&id) = self.index.get(&op) {
            return id;
        }
        let id = Id(self.nodes.len() as u32);
        self.index.insert(op.clone(), id);
        self.nodes.push(Node { op, shape, span });
        id
    }

    /// The value of a node, evaluating what it needs in topological (ascending id) order.
    pub fn eval(&mut self, root: Id, bounds: Bounds) -> Result<Rc<Value>, EvalError> {
        self.memo.resize(self.nodes.len(), None);
        if let Some(done) = &self.memo[root.0 as usize] {
            return done.clone();
        }
        // Mark what the root needs and is not known yet, without recursion.
        let mut needed = vec![false; root.0 as usize + 1];
        let mut stack = vec![root];
        while let Some(id) = stack.pop() {
            let i = id.0 as usize;
            if needed[i] || self.memo[i].is_some() {
                continue;
            }
            needed[i] = true;
            for_each_child(&self.nodes[i].op, |c| stack.push(c));
        }
        for (i, &need) in needed.iter().enumerate() {
            if need {
                let result = self.eval_node(i, bounds);
                self.memo[i] = Some(result);
            }
        }
        self.memo[root.0 as usize].clone().expect("root was evaluated")
    }

    /// Every divisor that the values of `roots` rely on, however deep (inside definitions too):
    /// for `a / s` the numerator of `s`, for `s⁻¹` the numerator of `s`, for `q⁻¹` that of
    /// `|q|²`. Each value's denominator is a product of these, so where none vanishes every
    /// value is defined. Returned with the node whose value is divided by, in id order.
    pub fn divisors(&mut self, roots: &[Id], bounds: Bounds) -> Result<Vec<(Id, Poly)>, EvalError> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<Id> = roots.to_vec();
        let mut found: Vec<Id> = Vec::new();
        while let Some(id) = stack.pop() {
            let i = id.0 as usize;
            if std::mem::replace(&mut seen[i], true) {
                continue;
            }
            match &self.nodes[i].op {
                Op::Div(_, s) => found.push(*s),
                Op::Inverse(a) => found.push(*a),
                _ => {}
            }
            for_each_child(&self.nodes[i].op, |c| stack.push(c));
        }
        found.sort();
        found.dedup();
        let mut out = Vec::with_capacity(found.len());
        for id in found {
            let v = self.eval(id, bounds)?;
            let d = if v.shape == Shape::Scalar {
                v.num[0].clone()
            } else {
                // |q|² of the numerators: the denominator's square is nonzero already.
                let mut s = Poly::zero();
                for p in &v.num {
                    let sq = crate::value::mul(p, p, bounds)
                        .map_err(|what| EvalError::Limit { span: self.nodes[id.0 as usize].span, what })?;
                    s = s.add(&sq);
                }
                s
            };
            if !out.iter().any(|(_, p)| *p == d) {
                out.push((id, d));
            }
        }
        Ok(out)
    }

    fn get(&self, id: Id) -> Result<Rc<Value>, EvalError> {
        self.memo[id.0 as usize].clone().expect("children are evaluated before parents")
    }

    fn eval_node(&self, i: usize, bd: Bounds) -> Result<Rc<Value>, EvalError> {
        let node = &self.nodes[i];
        let span = node.span;
        let lim = |what| EvalError::Limit { span, what };
        let v = |id: Id| self.get(id);
        let value = match &node.op {
            Op::Const(c) => Value::constant(c.clone()),
            Op::Sym(var) => Value::scalar(Poly::var(*var)),
            Op::Unit(axis) => Value::quaternion_unit(*axis as usize),
            Op::Identity(n) => Value::identity(*n as usize),
            Op::Add(a, b) => v(*a)?.add(&*v(*b)?, bd).map_err(lim)?,
            Op::Sub(a, b) => v(*a)?.sub(&*v(*b)?, bd).map_err(lim)?,
            Op::Neg(a) => v(*a)?.neg(),
            Op::Scale(s, a) => v(*a)?.scale(&*v(*s)?, bd).map_err(lim)?,
            Op::Div(a, s) => v(*a)?.div(&*v(*s)?, bd).map_err(lim)?,
            Op::Hamilton(a, b) => Value::hamilton(&*v(*a)?, &*v(*b)?, bd).map_err(lim)?,
            Op::Dot(a, b) => Value::dot(&*v(*a)?, &*v(*b)?, bd).map_err(lim)?,
            Op::Cross(a, b) => Value::cross(&*v(*a)?, &*v(*b)?, bd).map_err(lim)?,
            Op::MatMul(a, b) => Value::matmul(&*v(*a)?, &*v(*b)?, bd).map_err(lim)?,
            Op::Pow(a, e) => v(*a)?.pow(*e, bd).map_err(lim)?,
            Op::Inverse(a) => v(*a)?.inverse(bd).map_err(lim)?,
            Op::Conj(a) => v(*a)?.conj(),
            Op::VecPart(a) => v(*a)?.vector_part(),
            Op::ScalarPart(a) => v(*a)?.scalar_part(),
            Op::Component(a, k) => v(*a)?.component(*k as usize),
            Op::MakeQuat(s, w) => assemble(Shape::Quaternion, &[v(*s)?, v(*w)?], bd).map_err(lim)?,
            Op::MakeVec(ids) | Op::MakeMat(ids) => {
                let parts = ids.iter().map(|&c| v(c)).collect::<Result<Vec<_>, _>>()?;
                assemble(node.shape, &parts, bd).map_err(lim)?
            }
            Op::Block(rows) => {
                let rows = rows
                    .iter()
                    .map(|r| r.iter().map(|&c| v(c)).collect::<Result<Vec<_>, _>>())
                    .collect::<Result<Vec<_>, _>>()?;
                block(node.shape, &rows, bd).map_err(lim)?
            }
            Op::Column(a) => v(*a)?.column(),
            Op::Transpose(a) => v(*a)?.transpose(),
            Op::Skew(a) => v(*a)?.skew(),
            Op::Norm2(a) => v(*a)?.norm2(bd).map_err(lim)?,
            Op::Trace(a) => v(*a)?.trace(),
            Op::Det(a) => v(*a)?.det(bd).map_err(lim)?,
            Op::LinearMap { expr, vars } => linear_map(&*v(*expr)?, vars, span)?,
            Op::Derive(a, d) => v(*a)?.derive(d, bd).map_err(lim)?,
        };
        Ok(Rc::new(value))
    }
}

/// Calls `f` on each child of `op`, in order: the one list of a node's children (evaluation,
/// divisors, the structural code generator).
pub fn for_each_child(op: &Op, mut f: impl FnMut(Id)) {
    match op {
        Op::Const(_) | Op::Sym(_) | Op::Unit(_) | Op::Identity(_) => {}
        Op::Neg(a)
        | Op::Pow(a, _)
        | Op::Inverse(a)
        | Op::Conj(a)
        | Op::VecPart(a)
        | Op::ScalarPart(a)
        | Op::Component(a, _)
        | Op::Transpose(a)
        | Op::Skew(a)
        | Op::Norm2(a)
        | Op::Trace(a)
        | Op::Det(a)
        | Op::Column(a)
        | Op::LinearMap { expr: a, .. }
        | Op::Derive(a, _) => f(*a),
        Op::Add(a, b)
        | Op::Sub(a, b)
        | Op::Scale(a, b)
        | Op::Div(a, b)
        | Op::Hamilton(a, b)
        | Op::Dot(a, b)
        | Op::Cross(a, b)
        | Op::MatMul(a, b)
        | Op::MakeQuat(a, b) => {
            f(*a);
            f(*b)
        }
        Op::MakeVec(ids) | Op::MakeMat(ids) => ids.iter().copied().for_each(f),
        Op::Block(rows) => rows.iter().flatten().copied().for_each(f),
    }
}

/// Concatenates the entries of the parts over one common denominator: the product of the
/// distinct denominators, each part multiplied by the others' (almost always all are 1).
fn assemble(shape: Shape, parts: &[Rc<Value>], bd: Bounds) -> Result<Value, LimitExceeded> {
    let mut distinct: Vec<&Poly> = Vec::new();
    for p in parts {
        if !distinct.contains(&&p.den) {
            distinct.push(&p.den);
        }
    }
    let product = |skip: Option<&Poly>| -> Result<Poly, LimitExceeded> {
        let mut d = Poly::one();
        for q in distinct.iter().filter(|q| Some(**q) != skip) {
            d = crate::value::mul(&d, q, bd)?;
        }
        Ok(d)
    };
    let mut num = Vec::with_capacity(shape.len());
    for p in parts {
        let cofactor = product(Some(&p.den))?;
        for n in &p.num {
            num.push(crate::value::mul(n, &cofactor, bd)?);
        }
    }
    Ok(Value { shape, num, den: product(None)? })
}

/// A matrix of `shape` from rows of blocks: each block's entries go to its place, over one
/// common denominator (the blocks' sizes were checked when the node was lowered).
fn block(shape: Shape, rows: &[Vec<Rc<Value>>], bd: Bounds) -> Result<Value, LimitExceeded> {
    let parts: Vec<Rc<Value>> = rows.iter().flatten().cloned().collect();
    let flat = assemble(shape, &parts, bd)?;
    let cols = shape.dims().map_or(1, |d| d.1);
    let mut num = vec![Poly::zero(); shape.len()];
    let (mut k, mut top) = (0, 0);
    for row in rows {
        let mut left = 0;
        let mut height = 1;
        for part in row {
            let (h, w) = part.shape.dims().unwrap_or((1, 1));
            for i in 0..h {
                for j in 0..w {
                    num[(top + i) * cols + left + j] = flat.num[k].clone();
                    k += 1;
                }
            }
            left += w;
            height = h;
        }
        top += height;
    }
    Ok(Value { shape, num, den: flat.den })
}

fn linear_map(value: &Value, vars: &[Var; 3], span: Span) -> Result<Value, EvalError> {
    // `⟨a b c⟩ / a` has numerators linear in the vector but is not linear: the denominator must
    // be free of its variables.
    if value.den.vars().iter().any(|w| vars.contains(w)) {
        return Err(EvalError::NotLinear {
            span,
            entry: 0,
            detail: "it divides by an expression in the variables".to_string(),
        });
    }
    let mut num = Vec::with_capacity(9);
    for (entry, p) in value.num.iter().enumerate() {
        let mut rest = p.clone();
        for &v in vars {
            match rest.linear_in(v) {
                Some((coeff, r)) => {
                    if coeff.vars().iter().any(|w| vars.contains(w)) {
                        return Err(EvalError::NotLinear {
                            span,
                            entry,
                            detail: "it has a product of two of the variables".to_string(),
                        });
                    }
                    num.push(coeff);
                    rest = r;
                }
                None => {
                    return Err(EvalError::NotLinear {
                        span,
                        entry,
                        detail: "it has a square or higher power of one of the variables".to_string(),
                    });
                }
            }
        }
        if !rest.is_zero() {
            return Err(EvalError::NotLinear {
                span,
                entry,
                detail: "it has terms free of the variables (the map is not homogeneous)".to_string(),
            });
        }
    }
    Ok(Value { shape: Shape::MAT3, num, den: value.den.clone() })
}
