//! Typed expression, as written → straight-line program, without expanding it.
//!
//! Expansion into monomials loses the structure a derivation states on purpose:
//! `𝐯 + q0 𝐭 + 𝐪 × 𝐭` with `𝐭 = 2 (𝐪 × 𝐯)` costs 30 operations as written and more than 40
//! once expanded. The kernel generator translates both ways and keeps the cheaper program; either
//! one is re-checked exactly against the verified entries before it is emitted.
//!
//! Constants are folded as the program is built (`0 · x`, `1 · x`, `x + 0`, `2 · x` → `x + x`),
//! so literal matrices with zeros and units cost nothing.

use std::collections::HashMap;

use super::slp::{NodeId, SNode, Slp};
use crate::algebra::{Rational, Var};
use crate::typed::{Id, Op, Program};
use crate::value::Shape;

struct Builder {
    slp: Slp,
}

impl Builder {
    fn constant_of(&self, a: NodeId) -> Option<Rational> {
        match self.slp.node(a) {
            SNode::Const(c) => Some(c.clone()),
            _ => None,
        }
    }

    fn c(&mut self, v: i64) -> NodeId {
        self.slp.constant(Rational::from_i64(v))
    }

    fn add(&mut self, a: NodeId, b: NodeId) -> NodeId {
        match (self.constant_of(a), self.constant_of(b)) {
            (Some(x), Some(y)) => self.slp.constant(&x + &y),
            (Some(x), _) if x.is_zero() => b,
            (_, Some(y)) if y.is_zero() => a,
            _ => match self.slp.node(b).clone() {
                // a + (−b) is a − b.
                SNode::Neg(nb) => self.slp.add(SNode::Sub(a, nb)),
                _ => match self.slp.node(a).clone() {
                    SNode::Neg(na) => self.slp.add(SNode::Sub(b, na)),
                    _ => self.slp.add(SNode::Add(a, b)),
                },
            },
        }
    }

    fn sub(&mut self, a: NodeId, b: NodeId) -> NodeId {
        match (self.constant_of(a), self.constant_of(b)) {
            (Some(x), Some(y)) => self.slp.constant(&x - &y),
            (_, Some(y)) if y.is_zero() => a,
            (Some(x), _) if x.is_zero() => self.neg(b),
            _ => match self.slp.node(b).clone() {
                SNode::Neg(nb) => self.add(a, nb),
                _ => self.slp.add(SNode::Sub(a, b)),
            },
        }
    }

    fn neg(&mut self, a: NodeId) -> NodeId {
        if let Some(x) = self.constant_of(a) {
            return self.slp.constant(-&x);
        }
        match self.slp.node(a).clone() {
            SNode::Neg(x) => x,
            SNode::Sub(x, y) => self.slp.add(SNode::Sub(y, x)),
            _ => self.slp.add(SNode::Neg(a)),
        }
    }

    fn mul(&mut self, a: NodeId, b: NodeId) -> NodeId {
        let (ca, cb) = (self.constant_of(a), self.constant_of(b));
        if let (Some(x), Some(y)) = (&ca, &cb) {
            return self.slp.constant(x * y);
        }
        for (c, other) in [(ca, b), (cb, a)] {
            let Some(c) = c else { continue };
            if c.is_zero() {
                return self.c(0);
            }
            if c.is_one() {
                return other;
            }
            if c == Rational::from_i64(-1) {
                return self.neg(other);
            }
            if c == Rational::from_i64(2) {
                return self.slp.add(SNode::Add(other, other));
            }
        }
        // (−x)·y is −(x·y): the product is shared with x·y, and the sign often folds into a
        // subtraction later.
        for (x, y) in [(a, b), (b, a)] {
            if let SNode::Neg(nx) = self.slp.node(x).clone() {
                let p = self.mul(nx, y);
                return self.neg(p);
            }
        }
        self.slp.add(SNode::Mul(a, b))
    }

    fn sum(&mut self, terms: &[NodeId]) -> NodeId {
        let mut acc = terms[0];
        for &t in &terms[1..] {
            acc = self.add(acc, t);
        }
        acc
    }
}

/// The program computing `root` as written, with `inputs[k]` the variable of input `k`; `None`
/// if the expression uses an operation this translation does not cover (division, inverse,
/// implicit matrices), in which case only the expanded form is used.
pub fn translate(prog: &Program, root: Id, inputs: &[(Var, String)]) -> Option<Slp> {
    translate_all(prog, &[root], inputs)
}

/// One program computing every root as written, their outputs one after another; subexpressions
/// that the roots share (a value and its Jacobian written over the same `𝐪 × v`) are computed
/// once.
pub fn translate_all(prog: &Program, roots: &[Id], inputs: &[(Var, String)]) -> Option<Slp> {
    let index: HashMap<Var, usize> = inputs.iter().enumerate().map(|(k, (v, _))| (*v, k)).collect();
    let mut b = Builder { slp: Slp::new(inputs.iter().map(|(_, n)| n.clone()).collect()) };
    // Reachable nodes, evaluated in ascending id order (children first).
    let mut reach = roots.to_vec();
    let mut seen = std::collections::HashSet::new();
    let mut i = 0;
    while i < reach.len() {
        let id = reach[i];
        i += 1;
        if !seen.insert(id) {
            continue;
        }
        children(&prog.node(id).op, &mut reach);
    }
    let mut ids: Vec<Id> = seen.into_iter().collect();
    ids.sort();
    let mut val: HashMap<Id, Vec<NodeId>> = HashMap::new();
    for id in ids {
        let e = node(&mut b, prog, id, &index, &val)?;
        val.insert(id, e);
    }
    let mut slp = b.slp;
    for root in roots {
        slp.outputs.extend(val.get(root)?.iter().copied());
    }
    Some(slp)
}

/// The program's entries of node `id`, its children's already in `val`; `None` for an operation
/// with no program as written.
fn node(
    b: &mut Builder,
    prog: &Program,
    id: Id,
    index: &HashMap<Var, usize>,
    val: &HashMap<Id, Vec<NodeId>>,
) -> Option<Vec<NodeId>> {
    let node = prog.node(id);
    let g = |x: &Id| val.get(x).cloned();
    Some(match &node.op {
        Op::Const(c) => vec![b.slp.constant(c.clone())],
        Op::Sym(v) => vec![b.slp.input(*index.get(v)?)],
        Op::Unit(axis) => (0..4).map(|k| b.c(i64::from(k == *axis))).collect(),
        Op::Identity(n) => {
            let n = *n as usize;
            (0..n * n).map(|k| b.c(i64::from(k % (n + 1) == 0))).collect()
        }
        Op::Add(x, y) => g(x)?.into_iter().zip(g(y)?).map(|(p, q)| b.add(p, q)).collect(),
        Op::Sub(x, y) => g(x)?.into_iter().zip(g(y)?).map(|(p, q)| b.sub(p, q)).collect(),
        Op::Neg(x) => g(x)?.into_iter().map(|p| b.neg(p)).collect(),
        Op::Scale(s, x) => {
            let s = g(s)?[0];
            g(x)?.into_iter().map(|p| b.mul(s, p)).collect()
        }
        Op::Hamilton(x, y) => hamilton(b, &g(x)?, &g(y)?),
        Op::Dot(x, y) => {
            let (p, q) = (g(x)?, g(y)?);
            let t: Vec<NodeId> = (0..p.len()).map(|k| b.mul(p[k], q[k])).collect();
            vec![b.sum(&t)]
        }
        Op::Cross(x, y) => {
            let (p, q) = (g(x)?, g(y)?);
            [(1, 2), (2, 0), (0, 1)]
                .into_iter()
                .map(|(i, j)| {
                    let l = b.mul(p[i], q[j]);
                    let r = b.mul(p[j], q[i]);
                    b.sub(l, r)
                })
                .collect()
        }
        Op::MatMul(x, y) => {
            let dims = |s: Shape| s.dims().unwrap_or((1, 1));
            let ((ar, ac), (_, bc)) = (dims(prog.shape(*x)), dims(prog.shape(*y)));
            let (p, q) = (g(x)?, g(y)?);
            let mut out = Vec::with_capacity(ar * bc);
            for r in 0..ar {
                for c in 0..bc {
                    let t: Vec<NodeId> = (0..ac).map(|k| b.mul(p[r * ac + k], q[k * bc + c])).collect();
                    out.push(b.sum(&t));
                }
            }
            out
        }
        Op::Conj(x) => {
            let p = g(x)?;
            let mut out = vec![p[0]];
            out.extend(p[1..].iter().map(|&e| b.neg(e)));
            out
        }
        Op::VecPart(x) => g(x)?[1..].to_vec(),
        Op::ScalarPart(x) => vec![g(x)?[0]],
        Op::Component(x, k) => vec![g(x)?[*k as usize]],
        Op::MakeQuat(s, v) => {
            let mut out = g(s)?;
            out.extend(g(v)?);
            out
        }
        Op::MakeVec(xs) | Op::MakeMat(xs) => xs.iter().map(|x| g(x).map(|v| v[0])).collect::<Option<_>>()?,
        Op::Column(x) => g(x)?,
        Op::Transpose(x) => {
            let p = g(x)?;
            match prog.shape(*x) {
                Shape::Matrix(r, c) => {
                    let (r, c) = (r as usize, c as usize);
                    (0..r * c).map(|k| p[(k % r) * c + k / r]).collect()
                }
                _ => p,
            }
        }
        Op::Skew(x) => {
            let p = g(x)?;
            let z = b.c(0);
            let (nx, ny, nz) = (b.neg(p[0]), b.neg(p[1]), b.neg(p[2]));
            vec![z, nz, p[1], p[2], z, nx, ny, p[0], z]
        }
        Op::Norm2(x) => {
            let p = g(x)?;
            let t: Vec<NodeId> = p.iter().map(|&e| b.mul(e, e)).collect();
            vec![b.sum(&t)]
        }
        Op::Trace(x) => {
            let p = g(x)?;
            let n = prog.shape(*x).dims().map_or(1, |d| d.0);
            let diagonal: Vec<NodeId> = (0..n).map(|i| p[i * (n + 1)]).collect();
            vec![b.sum(&diagonal)]
        }
        Op::Pow(x, e) => {
            if prog.shape(*x) != Shape::Scalar || *e == 0 {
                return None;
            }
            let p = g(x)?[0];
            let mut acc = p;
            for _ in 1..*e {
                acc = b.mul(acc, p);
            }
            vec![acc]
        }
        Op::Block(rows) => block(prog, node.shape, rows, val)?,
        Op::Div(..) | Op::Inverse(_) | Op::Det(_) | Op::LinearMap { .. } | Op::Derive(..) => {
            return None;
        }
    })
}

/// The Hamilton product of two quaternions' entries.
fn hamilton(b: &mut Builder, p: &[NodeId], q: &[NodeId]) -> Vec<NodeId> {
    let m = |b: &mut Builder, i: usize, j: usize| b.mul(p[i], q[j]);
    let (a00, a11, a22, a33) = (m(b, 0, 0), m(b, 1, 1), m(b, 2, 2), m(b, 3, 3));
    let s = b.sum(&[a00]);
    let s = b.sub(s, a11);
    let s = b.sub(s, a22);
    let w = b.sub(s, a33);
    let mut out = vec![w];
    // (i, j, k, l): p0 q_i + p_i q0 + p_j q_k − p_k q_j for the vector part.
    for (i, j, k) in [(1, 2, 3), (2, 3, 1), (3, 1, 2)] {
        let t1 = m(b, 0, i);
        let t2 = m(b, i, 0);
        let t3 = m(b, j, k);
        let t4 = m(b, k, j);
        let s = b.add(t1, t2);
        let s = b.add(s, t3);
        out.push(b.sub(s, t4));
    }
    out
}

/// A block matrix of `shape` from its blocks' entries.
fn block(
    prog: &Program,
    shape: Shape,
    rows: &[Vec<Id>],
    val: &HashMap<Id, Vec<NodeId>>,
) -> Option<Vec<NodeId>> {
    // Each block's entries go to its place, row-major (as `typed::block` lays them).
    let (_, cols) = shape.dims()?;
    let mut out: Vec<Option<NodeId>> = vec![None; shape.len()];
    let mut top = 0;
    for row in rows {
        let (mut left, mut height) = (0, 1);
        for part in row {
            let (h, w) = prog.shape(*part).dims()?;
            let vals = val.get(part)?;
            for i in 0..h {
                for j in 0..w {
                    *out.get_mut((top + i) * cols + left + j)? = Some(vals[i * w + j]);
                }
            }
            left += w;
            height = h;
        }
        top += height;
    }
    out.into_iter().collect::<Option<Vec<_>>>()
}

fn children(op: &Op, out: &mut Vec<Id>) {
    crate::typed::for_each_child(op, |c| out.push(c));
}
