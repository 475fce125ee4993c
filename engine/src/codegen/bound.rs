//! Proven bounds on the rounding error of a generated kernel, by forward error analysis: every
//! operation's floating-point result is its exact result times (1 + δ) with |δ| ≤ u (the
//! standard model: round to nearest, no underflow or overflow; IEEE `+ − × / √` are correctly
//! rounded), the inputs are exact and lie in a stated domain. For each node, an interval
//! [lo, hi] holding its exact value y over the domain (interval arithmetic, M = max |y| its
//! magnitude, m = min |y|), a bound E ≥ |ŷ − y| on the error of the computed value ŷ, and where
//! one holds (products, quotients, roots, sums of like sign) a bound R ≥ |ŷ − y| / |y|, which
//! gives E ≤ R M:
//!
//! ```text
//! a ± b:  E = P + u (M + P),  P = Ea + Eb
//! a · b:  E = P + u (M + P),  P = Ma Eb + Mb Ea + Ea Eb        (a · a: the interval of a square)
//! a / b:  E = P + u (M + P),  P = Ea / (mb − Eb) + Ma Eb / (mb (mb − Eb)),   needs mb > Eb
//! √a:     E = P + u (M + P),  P = Ea / (√(lo_a − Ea) + √lo_a),             needs lo_a > Ea
//! −a:     E = Ea
//! c:      E = 0 if c is a float of 24 bits, else u |c|
//! ```
//!
//! (|ŷ| ≤ M + P bounds the rounded operation's result; for a / b, |b̂| ≥ mb − Eb > 0, so the
//! computed divisor is not zero either, and for √a the computed operand is positive.) A divisor
//! needs a lower bound on its magnitude over the domain and a square root one on its operand:
//! they come from interval arithmetic, or from what the domain states (the squared norm of the
//! normalised form lies in a shell; the pivot of Shepperd's method is the largest of four that
//! sum to 4), never from sampling. Without one the analysis refuses, and no bound is stated.
//!
//! Every E is a function of u built from sums, products and quotients by positive quantities
//! that fall as u grows, so E(u)/u grows with u: a bound computed at u = 2⁻²⁴ (f32) holds for f64
//! (u = 2⁻⁵³) too. Higher-order terms are included, not dropped.
//!
//! The analysis itself runs in f64 with directed rounding: every endpoint and every error is the
//! round-to-nearest result moved one step outward (up for errors and upper ends, down for lower
//! ends) unless an error-free transformation (two-sum, or a fused multiply-add for ×, / and √)
//! shows it exact, so each computed number bounds the exact real it stands for. Constants of the
//! program are exact rationals, bracketed by the neighbouring f64s when they are not one. (Exact
//! rationals gave the same bounds to two decimals and cost 60× more inside the macro at
//! opt-level 0.)

use crate::algebra::{Poly, Rational, Var};
use crate::codegen::slp::{NodeId, SNode, Slp};

/// The unit roundoff of f32, at which the bounds are computed (they hold for f64 too).
pub const F32_U_LOG2: u32 = 24;

/// u = 2⁻²⁴ (exact in f64).
pub fn f32_u() -> f64 {
    1.0 / (1u64 << F32_U_LOG2) as f64
}

/// The least f64 above `x` (finite `x`); `x` itself for +∞.
pub fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        return x;
    }
    if x == 0.0 {
        return f64::from_bits(1);
    }
    let b = x.to_bits();
    f64::from_bits(if x > 0.0 { b + 1 } else { b - 1 })
}

/// The greatest f64 below `x`.
pub fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

// Directed operations on f64: the round-to-nearest result r and the sign of the exact
// remainder (from an error-free transformation: two-sum, or a fused multiply-add, which std
// computes correctly rounded) say on which side of r the exact result lies; one step to that
// side brackets it, and an exact result stays as it is.
fn toward(r: f64, excess: f64, up: bool) -> f64 {
    match (excess > 0.0, excess < 0.0, up) {
        (true, _, true) => next_up(r),
        (_, true, false) => next_down(r),
        _ => r,
    }
}
/// a + b − (a + b rounded), exactly (Knuth's two-sum).
fn sum_excess(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}
fn add_up(a: f64, b: f64) -> f64 {
    let (s, e) = sum_excess(a, b);
    toward(s, e, true)
}
fn add_dn(a: f64, b: f64) -> f64 {
    let (s, e) = sum_excess(a, b);
    toward(s, e, false)
}
fn sub_up(a: f64, b: f64) -> f64 {
    add_up(a, -b)
}
fn sub_dn(a: f64, b: f64) -> f64 {
    add_dn(a, -b)
}
fn mul_up(a: f64, b: f64) -> f64 {
    let p = a * b;
    toward(p, a.mul_add(b, -p), true)
}
fn mul_dn(a: f64, b: f64) -> f64 {
    let p = a * b;
    toward(p, a.mul_add(b, -p), false)
}
/// The sign of a/b − q, from the exact remainder a − q b.
fn div_excess(a: f64, b: f64) -> (f64, f64) {
    let q = a / b;
    let r = (-q).mul_add(b, a);
    (q, if b > 0.0 { r } else { -r })
}
fn div_up(a: f64, b: f64) -> f64 {
    let (q, e) = div_excess(a, b);
    toward(q, e, true)
}
fn div_dn(a: f64, b: f64) -> f64 {
    let (q, e) = div_excess(a, b);
    toward(q, e, false)
}
/// A value ≥ √x (x ≥ 0).
pub fn sqrt_up(x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let s = x.sqrt();
    toward(s, (-s).mul_add(s, x), true)
}
/// A value ≤ √x, ≥ 0.
pub fn sqrt_dn(x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let s = x.sqrt();
    toward(s, (-s).mul_add(s, x), false).max(0.0)
}
/// f64 bounds [lo, hi] of an exact rational.
fn bracket(c: &Rational) -> (f64, f64) {
    let f = c.to_f64();
    if of_f64_is(c, f) { (f, f) } else { (next_down(f), next_up(f)) }
}
/// Whether the f64 `f` is exactly `c`.
fn of_f64_is(c: &Rational, f: f64) -> bool {
    is_small_float(c) && c.to_f64() == f
}

/// A closed interval of exact values, lo ≤ hi, with f64 endpoints rounded outward.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    pub fn new(lo: f64, hi: f64) -> Interval {
        Interval { lo, hi }
    }

    /// [−m, m].
    pub fn symmetric(m: f64) -> Interval {
        Interval { lo: -m, hi: m }
    }

    /// The largest |y|.
    pub fn mag(&self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// The least |y|: 0 when the interval contains 0.
    pub fn mig(&self) -> f64 {
        if self.lo > 0.0 {
            self.lo
        } else if self.hi < 0.0 {
            -self.hi
        } else {
            0.0
        }
    }

    fn add(&self, o: &Interval) -> Interval {
        Interval::new(add_dn(self.lo, o.lo), add_up(self.hi, o.hi))
    }

    fn sub(&self, o: &Interval) -> Interval {
        Interval::new(sub_dn(self.lo, o.hi), sub_up(self.hi, o.lo))
    }

    fn neg(&self) -> Interval {
        Interval::new(-self.hi, -self.lo)
    }

    fn mul(&self, o: &Interval) -> Interval {
        let pairs = [(self.lo, o.lo), (self.lo, o.hi), (self.hi, o.lo), (self.hi, o.hi)];
        let lo = pairs.iter().map(|&(a, b)| mul_dn(a, b)).fold(f64::INFINITY, f64::min);
        let hi = pairs.iter().map(|&(a, b)| mul_up(a, b)).fold(f64::NEG_INFINITY, f64::max);
        Interval::new(lo, hi)
    }

    fn square(&self) -> Interval {
        let (m, g) = (self.mag(), self.mig());
        Interval::new(mul_dn(g, g).max(0.0), mul_up(m, m))
    }

    /// 1 / y, when 0 is not in the interval.
    fn recip(&self) -> Option<Interval> {
        if self.mig() <= 0.0 {
            return None;
        }
        Some(Interval::new(div_dn(1.0, self.hi), div_up(1.0, self.lo)))
    }

    /// The part of the interval inside `o` (the domain states `o`); `self` if they do not meet.
    pub fn meet(&self, o: &Interval) -> Interval {
        let (lo, hi) = (self.lo.max(o.lo), self.hi.min(o.hi));
        if lo <= hi { Interval::new(lo, hi) } else { *self }
    }
}

/// What the analysis knows of one value: where its exact value lies, and how far the computed
/// one may be from it, absolutely and, where known, relative to the exact value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Val {
    pub range: Interval,
    /// |ŷ − y| ≤ err.
    pub err: f64,
    /// |ŷ − y| ≤ rel · |y| (products, quotients, roots and sums of like signs keep one).
    pub rel: Option<f64>,
}

impl Val {
    /// Whether the exact value has one sign over the domain (0 allowed).
    fn one_sign(&self) -> bool {
        self.range.lo >= 0.0 || self.range.hi <= 0.0
    }
}

/// E = P + u (M + P): the propagated error P and the rounding of a result of magnitude ≤ M + P;
/// or rel · M when that is smaller.
fn rounded(range: Interval, p: f64, rel: Option<f64>, u: f64) -> Val {
    let mut err = add_up(p, mul_up(u, add_up(range.mag(), p)));
    if let Some(r) = rel {
        err = err.min(mul_up(r, range.mag()));
    }
    Val { range, err, rel }
}

/// (1 + a)(1 + b)(1 + u) − 1 = a + b + ab + u (1 + a)(1 + b): the relative error of a product
/// of values with relative errors a and b, rounded once.
fn rel_product(a: f64, b: f64, u: f64) -> f64 {
    let ab = add_up(add_up(a, b), mul_up(a, b));
    add_up(ab, mul_up(u, add_up(1.0, ab)))
}

pub fn input(range: Interval) -> Val {
    Val { range, err: 0.0, rel: Some(0.0) }
}

pub fn constant(c: &Rational, u: f64) -> Val {
    let (lo, hi) = bracket(c);
    let range = Interval::new(lo, hi);
    if is_small_float(c) {
        Val { range, err: 0.0, rel: Some(0.0) }
    } else {
        Val { range, err: mul_up(u, range.mag()), rel: Some(u) }
    }
}

pub fn neg(a: &Val) -> Val {
    Val { range: a.range.neg(), ..*a }
}

/// a + b (`minus`: a − b). Of two values of like sign (after the sign of b is flipped for a
/// difference), the relative error is at most the larger one's, rounded once.
fn sum(a: &Val, b: &Val, minus: bool, u: f64) -> Val {
    let range = if minus { a.range.sub(&b.range) } else { a.range.add(&b.range) };
    let b_range = if minus { b.range.neg() } else { b.range };
    let like = a.one_sign()
        && b.one_sign()
        && ((a.range.lo >= 0.0 && b_range.lo >= 0.0) || (a.range.hi <= 0.0 && b_range.hi <= 0.0));
    let rel = match (a.rel, b.rel, like) {
        (Some(ra), Some(rb), true) => Some(rel_product(ra.max(rb), 0.0, u)),
        _ => None,
    };
    rounded(range, add_up(a.err, b.err), rel, u)
}

pub fn add(a: &Val, b: &Val, u: f64) -> Val {
    sum(a, b, false, u)
}

pub fn sub(a: &Val, b: &Val, u: f64) -> Val {
    sum(a, b, true, u)
}

/// a · b; `square` when both operands are the same node.
pub fn mul(a: &Val, b: &Val, square: bool, u: f64) -> Val {
    let range = if square { a.range.square() } else { a.range.mul(&b.range) };
    let p = add_up(add_up(mul_up(a.range.mag(), b.err), mul_up(b.range.mag(), a.err)), mul_up(a.err, b.err));
    let rel = match (a.rel, b.rel) {
        (Some(ra), Some(rb)) => Some(rel_product(ra, rb, u)),
        _ => None,
    };
    rounded(range, p, rel, u)
}

/// a / b, if the divisor's least magnitude exceeds its error.
pub fn div(a: &Val, b: &Val, u: f64) -> Result<Val, String> {
    let mb = b.range.mig();
    let gap = sub_dn(mb, b.err);
    if gap <= 0.0 {
        return Err(format!(
            "a divisor's magnitude is not bounded away from its error over the domain (least |b| = {mb}, error ≤ {})",
            b.err
        ));
    }
    let recip = b.range.recip().ok_or("a divisor may vanish")?;
    let range = a.range.mul(&recip);
    let p = add_up(div_up(a.err, gap), div_up(mul_up(a.range.mag(), b.err), mul_dn(mb, gap)));
    // (1 + ra)(1 + u) / (1 − rb) − 1 = (ra + rb + u + ra u) / (1 − rb), for rb < 1.
    let rel = match (a.rel, b.rel) {
        (Some(ra), Some(rb)) if rb < 0.5 => {
            let num = add_up(add_up(ra, rb), mul_up(u, add_up(1.0, ra)));
            Some(div_up(num, sub_dn(1.0, rb)))
        }
        _ => None,
    };
    Ok(rounded(range, p, rel, u))
}

/// √a, if the operand's least value exceeds its error.
pub fn sqrt(a: &Val, u: f64) -> Result<Val, String> {
    let lo = a.range.lo;
    let gap = sub_dn(lo, a.err);
    if !(gap > 0.0 || (a.err == 0.0 && lo >= 0.0)) {
        return Err(format!(
            "a square root's operand is not bounded away from 0 by more than its error (least value {lo}, error ≤ {})",
            a.err
        ));
    }
    let range = Interval::new(sqrt_dn(lo), sqrt_up(a.range.hi));
    let p = if a.err == 0.0 { 0.0 } else { div_up(a.err, add_dn(sqrt_dn(gap), sqrt_dn(lo))) };
    // √(1 + r) − 1 ≤ r/2 and 1 − √(1 − r) ≤ r for 0 ≤ r ≤ 1: the relative error at most r,
    // rounded once.
    let rel = a.rel.filter(|r| *r <= 1.0).map(|r| rel_product(r, 0.0, u));
    Ok(rounded(range, p, rel, u))
}

/// Every node of `slp`, inputs in the given intervals; `known` narrows a node's interval where
/// the domain states more than interval arithmetic finds (intersected with it).
pub fn analyse(
    slp: &Slp,
    inputs: &[Interval],
    known: &dyn Fn(NodeId) -> Option<Interval>,
    u: f64,
) -> Result<Vec<Val>, String> {
    let live = slp.live();
    let mut v: Vec<Val> = Vec::with_capacity(slp.nodes().len());
    for (i, n) in slp.nodes().iter().enumerate() {
        if !live[i] {
            // Not computed: a placeholder no live node reads.
            v.push(input(Interval::new(0.0, 0.0)));
            continue;
        }
        let g = |id: &NodeId| &v[id.0 as usize];
        let mut x = match n {
            SNode::Input(k) => input(inputs[*k]),
            SNode::Const(c) => constant(c, u),
            SNode::Add(a, b) => add(g(a), g(b), u),
            SNode::Sub(a, b) => sub(g(a), g(b), u),
            SNode::Mul(a, b) => mul(g(a), g(b), a == b, u),
            SNode::Div(a, b) => div(g(a), g(b), u)?,
            SNode::Neg(a) => neg(g(a)),
        };
        if let Some(k) = known(NodeId(i as u32)) {
            x.range = x.range.meet(&k);
            if let Some(r) = x.rel {
                x.err = x.err.min(mul_up(r, x.range.mag()));
            }
        }
        if !(x.err.is_finite() && x.range.lo.is_finite() && x.range.hi.is_finite()) {
            return Err("a magnitude or an error overflows".to_string());
        }
        v.push(x);
    }
    Ok(v)
}

/// An error bound in units of u = 2⁻²⁴, rounded up to two decimals.
pub fn in_u(e: f64) -> f64 {
    // e · 2²⁴ is exact; the margin covers the rounding of the product by 100.
    let k = e * (1u64 << F32_U_LOG2) as f64;
    ((k * 100.0) * (1.0 + 1e-12)).ceil() / 100.0
}

/// Per output, the bound on its absolute error in units of u over the box |xᵢ| ≤ 1; `None` if a
/// divisor's magnitude has no positive lower bound over the box (then no bound holds there).
pub fn absolute_error_in_u(slp: &Slp) -> Option<Vec<f64>> {
    let u = f32_u();
    let inputs = vec![Interval::symmetric(1.0); slp.inputs.len()];
    let v = analyse(slp, &inputs, &|_| None, u).ok()?;
    Some(slp.outputs.iter().map(|o| in_u(v[o.0 as usize].err)).collect())
}

/// The bound of a program that divides by the squared norm of a quaternion input.
#[derive(Clone, Debug, PartialEq)]
pub struct NormalisedBound {
    /// Per output, in units of u.
    pub bounds: Vec<f64>,
    /// The shells 1/4 ≤ |q|² ≤ 1 was cut into.
    pub shells: usize,
    /// Every node is homogeneous in q and every output of degree 0: scaling q by a power of two
    /// changes no rounding error of the outputs, so the bound holds for every q ≠ 0.
    pub scale_invariant: bool,
}

/// The bound of a program whose inputs `q` (indices) are a quaternion, every other input in
/// [−1, 1], over the shell 1/4 ≤ |q|² ≤ 1 (which lies in the box |qᵢ| ≤ 1), cut into thin
/// shells a² ≤ |q|² ≤ b², where |qᵢ| ≤ b and every node whose exact value is c |q|² (`n2`, a
/// constant c ≠ 0) lies in c [a², b²]: that is the divisor's lower bound.
pub fn normalised_error_in_u(
    slp: &Slp,
    inputs: &[(Var, String)],
    q: &[usize],
    n2: &Poly,
) -> Result<NormalisedBound, String> {
    let u = f32_u();
    let values = crate::codegen::verify::values(slp, inputs);
    let q_vars: Vec<Var> = q.iter().map(|&i| inputs[i].0).collect();
    let live = slp.live();
    let facts: Vec<Option<Fact>> =
        values.iter().zip(&live).map(|((n, d), &l)| if l { fact(n, d, n2, &q_vars) } else { None }).collect();
    const SHELLS: u32 = 8;
    let mut worst = vec![0.0f64; slp.outputs.len()];
    for k in 0..SHELLS {
        // a = (8 + k)/16 and b = (9 + k)/16 are exact in f64, and so are their squares.
        let a = f64::from(SHELLS + k) / f64::from(2 * SHELLS);
        let b = f64::from(SHELLS + k + 1) / f64::from(2 * SHELLS);
        let ranges: Vec<Interval> = (0..slp.inputs.len())
            .map(|i| Interval::symmetric(if q.contains(&i) { b } else { 1.0 }))
            .collect();
        let known = |id: NodeId| facts[id.0 as usize].as_ref().map(|f| f.range(a, b));
        let v = analyse(slp, &ranges, &known, u)?;
        for (w, o) in worst.iter_mut().zip(&slp.outputs) {
            *w = w.max(v[o.0 as usize].err);
        }
    }
    let scale_invariant = degrees(slp, q).is_some_and(|d| slp.outputs.iter().all(|o| d[o.0 as usize] == 0));
    Ok(NormalisedBound {
        bounds: worst.into_iter().map(in_u).collect(),
        shells: SHELLS as usize,
        scale_invariant,
    })
}

/// What the shell tells of a node whose exact value is N / D with N homogeneous of degree 0, 1
/// or 2 in q alone and D a constant or a constant times |q|².
struct Fact {
    /// N = c |q|² exactly (c ≠ 0): bounds on c / D's constant.
    multiple: Option<(f64, f64)>,
    /// |N| / |D's constant| ≤ g |q|^degree: Gershgorin's bound on the form's matrix (degree 2),
    /// the coefficient vector's norm (degree 1), or |N| (degree 0), all rounded up.
    g: f64,
    degree: u32,
    /// D = its constant times |q|².
    over_norm: bool,
}

impl Fact {
    /// The node's interval over a² ≤ |q|² ≤ b² (a, b, a², b² exact).
    fn range(&self, a: f64, b: f64) -> Interval {
        let (a2, b2) = (a * a, b * b);
        if let Some((lo, hi)) = self.multiple {
            if self.over_norm {
                return Interval::new(lo, hi);
            }
            let ends = [mul_dn(lo, a2), mul_dn(lo, b2), mul_dn(hi, a2), mul_dn(hi, b2)];
            let ends_up = [mul_up(lo, a2), mul_up(lo, b2), mul_up(hi, a2), mul_up(hi, b2)];
            return Interval::new(
                ends.into_iter().fold(f64::INFINITY, f64::min),
                ends_up.into_iter().fold(f64::NEG_INFINITY, f64::max),
            );
        }
        // |N| ≤ g |q|^k with |q| ≤ b; over |q|², |q|^(k−2) ≤ b^(k−2) for k ≥ 2, ≤ a^(k−2) below.
        let g = self.g;
        let m = match (self.over_norm, self.degree) {
            (false, 0) => g,
            (false, 1) => mul_up(g, b),
            (false, _) => mul_up(g, b2),
            (true, 2) => g,
            (true, 1) => div_up(g, a),
            (true, _) => div_up(g, a2),
        };
        Interval::symmetric(m)
    }
}

fn fact(n: &Poly, d: &Poly, n2: &Poly, q: &[Var]) -> Option<Fact> {
    let (den_c, over_norm) = match d.as_constant() {
        Some(c) => (c, false),
        None => {
            let (lm, cm) = d.leading()?;
            let (ln, cn) = n2.leading()?;
            if lm != ln {
                return None;
            }
            let c = cm.checked_div(cn)?;
            if n2.scale(&c) != *d {
                return None;
            }
            (c, true)
        }
    };
    if den_c.is_zero() || n.vars().iter().any(|v| !q.contains(v)) {
        return None;
    }
    let degree = n.total_degree();
    if n.terms().iter().any(|(m, _)| m.degree() != degree) || degree > 2 {
        return None;
    }
    let multiple = match (n2.leading(), n.leading()) {
        (Some((ln, cn)), Some((lm, cm))) if ln == lm => {
            let c = cm.checked_div(cn)?;
            (n2.scale(&c) == *n).then(|| bracket(&c.checked_div(&den_c).expect("nonzero")))
        }
        _ => None,
    };
    let g = match degree {
        0 => n.as_constant().unwrap_or_default().abs(),
        1 => n.terms().iter().fold(Rational::zero(), |acc, (_, c)| &acc + &(c * c)),
        _ => {
            // The symmetric matrix A of N = qᵀ A q; |N| ≤ ρ(|A|) |q|² ≤ (max row sum of |A|) |q|².
            let mut rows = vec![Rational::zero(); q.len()];
            let half = Rational::new(1, 2).expect("1/2");
            for (m, c) in n.terms() {
                let vs: Vec<(Var, u8)> = m.vars().collect();
                let idx = |v: Var| q.iter().position(|x| *x == v).expect("a q variable");
                match vs.as_slice() {
                    [(v, 2)] => rows[idx(*v)] += &c.abs(),
                    [(v, 1), (w, 1)] => {
                        let h = &c.abs() * &half;
                        rows[idx(*v)] += &h;
                        rows[idx(*w)] += &h;
                    }
                    _ => return None,
                }
            }
            rows.into_iter().max().unwrap_or_default()
        }
    };
    // Degree 1: g is the squared norm of the coefficients so far.
    let g = g.checked_div(&den_c.abs()).expect("nonzero");
    let g = if degree == 1 { sqrt_up(bracket(&g).1) } else { bracket(&g).1 };
    // Degree 1 divided by |den_c| before the root: √(Σc²)/|den_c| = √(Σc²/den_c²).
    let g = if degree == 1 { div_up(g, sqrt_dn(bracket(&den_c.abs()).0)) } else { g };
    Some(Fact { multiple, g, degree, over_norm })
}

/// Each node's degree of homogeneity in the inputs `q`, or `None` if some sum mixes degrees.
fn degrees(slp: &Slp, q: &[usize]) -> Option<Vec<i32>> {
    let mut d: Vec<i32> = Vec::with_capacity(slp.nodes().len());
    for n in slp.nodes() {
        let g = |id: &NodeId| d[id.0 as usize];
        let x = match n {
            SNode::Input(i) => i32::from(q.contains(i)),
            SNode::Const(_) => 0,
            SNode::Add(a, b) | SNode::Sub(a, b) => {
                if g(a) != g(b) {
                    return None;
                }
                g(a)
            }
            SNode::Mul(a, b) => g(a) + g(b),
            SNode::Div(a, b) => g(a) - g(b),
            SNode::Neg(a) => g(a),
        };
        d.push(x);
    }
    Some(d)
}

/// The bound of Shepperd's pivoting kernel.
#[derive(Clone, Debug, PartialEq)]
pub struct PivotBound {
    /// Per component of the result, over all four branches, in units of u.
    pub bounds: Vec<f64>,
    /// The least exact pivot of a branch the comparisons can pick (a lower bound), rounded down
    /// to six decimals.
    pub least_pivot: f64,
    /// The largest error of a computed pivot, in units of u.
    pub pivot_error: f64,
}

/// The bound of the pivoting kernel over the box |xᵢ| ≤ 1: `slp` has 16 outputs, entry j of
/// branch k at 4k + j, the pivots t_k at 4k + k, and the exact pivots sum to `total` for every
/// input. Branch k runs when its computed pivot is the largest (ties to the lower k), then
/// returns its entries times 1/2 / √t_k and, for entry k, √t_k · 1/2.
///
/// The comparisons are not analysed; what they guarantee is: t̂_k ≥ t̂_j for every j, so the
/// exact t_k ≥ t_j − E_j − E_k, and some exact t_j ≥ total/4, so t_k ≥ total/4 − E_k − max E_j.
/// That is the pivot's lower bound, and it bounds the square root and the division.
pub fn pivot_error_in_u(slp: &Slp, total: &Rational) -> Result<PivotBound, String> {
    let u = f32_u();
    if slp.outputs.len() != 16 {
        return Err("a pivoting program has 16 outputs".to_string());
    }
    let inputs = vec![Interval::symmetric(1.0); slp.inputs.len()];
    let v = analyse(slp, &inputs, &|_| None, u)?;
    let at = |k: usize, j: usize| &v[slp.outputs[4 * k + j].0 as usize];
    let e_max = (0..4).map(|k| at(k, k).err).fold(0.0, f64::max);
    let quarter = bracket(&total.checked_div(&Rational::from(4)).expect("4")).0;
    let half = constant(&Rational::new(1, 2).expect("1/2"), u);
    let mut worst = [0.0f64; 4];
    let mut least = f64::INFINITY;
    for k in 0..4 {
        let t = at(k, k);
        let floor = sub_dn(sub_dn(quarter, t.err), e_max);
        let pivot = Val { range: t.range.meet(&Interval::new(floor, t.range.hi)), ..*t };
        least = least.min(floor);
        let root = sqrt(&pivot, u)?;
        let scale = div(&half, &root, u)?;
        for (j, w) in worst.iter_mut().enumerate() {
            let c = if j == k { mul(&root, &half, false, u) } else { mul(at(k, j), &scale, false, u) };
            *w = w.max(c.err);
        }
    }
    let least_pivot = (least * 1e6).floor() / 1e6;
    Ok(PivotBound { bounds: worst.into_iter().map(in_u).collect(), least_pivot, pivot_error: in_u(e_max) })
}

/// Whether `c` is exactly a float with a 24-bit significand (and so exact in f32 and f64).
fn is_small_float(c: &Rational) -> bool {
    let f = c.to_f64();
    if !f.is_finite() || f.abs() >= (1u64 << 24) as f64 {
        return false;
    }
    (0..=24).any(|k| {
        let scaled = f * (1u64 << k) as f64;
        scaled.fract() == 0.0
            && scaled.abs() < (1u64 << 24) as f64
            && Rational::new(scaled as i64, 1i64 << k).is_some_and(|r| &r == c)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_of_small_programs() {
        // x·y + z: the product rounds once (≤ u), the sum of magnitudes ≤ 2 once more.
        let mut p = Slp::new(vec!["x".into(), "y".into(), "z".into()]);
        let (x, y, z) = (p.input(0), p.input(1), p.input(2));
        let xy = p.add(SNode::Mul(x, y));
        let s = p.add(SNode::Add(xy, z));
        p.outputs = vec![s, x];
        let b = absolute_error_in_u(&p).unwrap();
        // E = u + u (2 + u) = 3u + u²: 3.00000006 u, rounded up.
        assert_eq!(b, [3.01, 0.0]);
        // Over the box the divisor z may vanish: no bound.
        let d = p.add(SNode::Div(s, z));
        p.outputs = vec![d];
        assert_eq!(absolute_error_in_u(&p), None);
        // x·x is a square: [0, 1], so 1 + x·x lies in [1, 2] and may divide.
        let xx = p.add(SNode::Mul(x, x));
        let one = p.constant(Rational::one());
        let den = p.add(SNode::Add(one, xx));
        let q = p.add(SNode::Div(y, den));
        p.outputs = vec![q];
        // Relative errors: x² ≤ u, 1 + x² (like signs) ≤ 2u + u², y / (1 + x²) ≤ 3u + O(u²), and
        // |y / (1 + x²)| ≤ 1.
        assert_eq!(absolute_error_in_u(&p).unwrap(), [3.01]);
    }

    /// The exact rational value of a finite f64.
    fn of_f64(f: f64) -> Rational {
        if f == 0.0 {
            return Rational::zero();
        }
        let bits = f.to_bits();
        let sign = if bits >> 63 == 1 { -1 } else { 1 };
        let exp = ((bits >> 52) & 0x7ff) as i64;
        let frac = bits & ((1u64 << 52) - 1);
        let (mant, e) = if exp == 0 { (frac, -1074) } else { (frac | (1u64 << 52), exp - 1075) };
        let p = Rational::from(2).pow(e.unsigned_abs() as u32);
        let m = Rational::from(sign * mant as i64);
        if e >= 0 { &m * &p } else { m.checked_div(&p).expect("2^k") }
    }

    #[test]
    fn directed_operations_bracket_the_exact_result() {
        let (a, b) = (0.1f64, 3.0f64);
        for (lo, hi, exact) in [
            (add_dn(a, b), add_up(a, b), &of_f64(a) + &of_f64(b)),
            (mul_dn(a, b), mul_up(a, b), &of_f64(a) * &of_f64(b)),
            (div_dn(a, b), div_up(a, b), of_f64(a).checked_div(&of_f64(b)).unwrap()),
        ] {
            assert!(of_f64(lo) <= exact && exact <= of_f64(hi) && lo < hi);
        }
        let (lo, hi) = (sqrt_dn(2.0), sqrt_up(2.0));
        let two = Rational::from(2);
        assert!(&of_f64(lo) * &of_f64(lo) <= two && &of_f64(hi) * &of_f64(hi) >= two);
        assert_eq!(next_up(0.0), f64::from_bits(1));
        assert_eq!(next_down(1.0), 1.0 - f64::EPSILON / 2.0);
        let third = Rational::new(1, 3).unwrap();
        let (lo, hi) = bracket(&third);
        assert!(of_f64(lo) < third && third < of_f64(hi));
        assert_eq!(bracket(&Rational::new(1, 2).unwrap()), (0.5, 0.5));
    }

    /// f32 evaluation of a program (the operations in node order, one rounding each).
    fn eval_f32(p: &Slp, x: &[f32]) -> Vec<f32> {
        let mut v: Vec<f32> = Vec::new();
        for n in p.nodes() {
            let g = |id: &NodeId| v[id.0 as usize];
            let y = match n {
                SNode::Input(i) => x[*i],
                SNode::Const(c) => c.to_f64() as f32,
                SNode::Add(a, b) => g(a) + g(b),
                SNode::Sub(a, b) => g(a) - g(b),
                SNode::Mul(a, b) => g(a) * g(b),
                SNode::Div(a, b) => g(a) / g(b),
                SNode::Neg(a) => -g(a),
            };
            v.push(y);
        }
        p.outputs.iter().map(|o| v[o.0 as usize]).collect()
    }

    /// A program that divides by |q|², as the normalised form does: 1 − 2 (q2² + q3²)/|q|² and
    /// 2 (q1 q2 − q0 q3)/|q|².
    fn normalised_program() -> (Slp, Vec<(Var, String)>, Poly) {
        let names: Vec<String> = (0..4).map(|i| format!("q{i}")).collect();
        let mut p = Slp::new(names.clone());
        let q: Vec<NodeId> = (0..4).map(|i| p.input(i)).collect();
        let sq: Vec<NodeId> = q.iter().map(|&x| p.add(SNode::Mul(x, x))).collect();
        let s01 = p.add(SNode::Add(sq[0], sq[1]));
        let s012 = p.add(SNode::Add(sq[2], s01));
        let n = p.add(SNode::Add(sq[3], s012));
        let two = p.constant(Rational::from(2));
        let s = p.add(SNode::Div(two, n));
        let (q2s, q3s, q1s) =
            (p.add(SNode::Mul(q[2], s)), p.add(SNode::Mul(q[3], s)), p.add(SNode::Mul(q[1], s)));
        let a = p.add(SNode::Mul(q[2], q2s));
        let b = p.add(SNode::Mul(q[3], q3s));
        let one = p.constant(Rational::one());
        let d0 = p.add(SNode::Sub(one, a));
        let d = p.add(SNode::Sub(d0, b));
        let x = p.add(SNode::Mul(q[2], q1s));
        let y = p.add(SNode::Mul(q[0], q3s));
        let o = p.add(SNode::Sub(x, y));
        p.outputs = vec![d, o];
        let vars: Vec<(Var, String)> =
            names.into_iter().enumerate().map(|(i, n)| (Var(i as u16), n)).collect();
        let n2 = (0..4)
            .fold(Poly::zero(), |acc, i| acc.add(&Poly::var(Var(i as u16)).mul(&Poly::var(Var(i as u16)))));
        (p, vars, n2)
    }

    /// The bound holds on a search for the worst case, and that worst case is more than a tenth
    /// of the bound: a bound ten times too small would fail here, so the check can fail.
    #[test]
    fn searched_worst_case_lies_within_the_bound_and_above_a_tenth() {
        let (p, vars, n2) = normalised_program();
        let b = normalised_error_in_u(&p, &vars, &[0, 1, 2, 3], &n2).unwrap();
        assert!(b.scale_invariant);
        assert!(absolute_error_in_u(&p).is_none(), "over the box the divisor may vanish");
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut worst = [0.0f64; 2];
        for i in 0..4000 {
            // Any scale: the bound is for every q ≠ 0.
            let scale = [1.0f32, 0.01, 37.0, 1e-3][i % 4];
            let x: Vec<f32> = (0..4).map(|_| next() as f32 * scale).collect();
            if x.iter().all(|&c| c == 0.0) {
                continue;
            }
            let got = eval_f32(&p, &x);
            let exact = p.eval(&x.iter().map(|&c| of_f64(f64::from(c))).collect::<Vec<_>>()).unwrap();
            for k in 0..2 {
                let err = (&of_f64(f64::from(got[k])) - &exact[k]).abs();
                let in_units = (&err * &Rational::from(1i64 << F32_U_LOG2)).to_f64();
                assert!(in_units <= b.bounds[k], "entry {k}: {in_units} u > {} u at {x:?}", b.bounds[k]);
                worst[k] = worst[k].max(in_units);
            }
        }
        eprintln!("normalised program: bounds {:?} u, worst found {worst:?} u", b.bounds);
        for (k, (w, bound)) in worst.iter().zip(&b.bounds).enumerate() {
            assert!(*w > bound / 10.0, "entry {k}: the worst found, {w} u, is below a tenth of {bound} u");
        }
    }

    /// A deliberately too-small bound (a tenth of the proven one) is caught by a search over the
    /// box: some input's error exceeds it.
    #[test]
    fn a_too_small_bound_is_caught() {
        let (p, vars, n2) = normalised_program();
        let b = normalised_error_in_u(&p, &vars, &[0, 1, 2, 3], &n2).unwrap();
        let too_small: Vec<f64> = b.bounds.iter().map(|x| x / 10.0).collect();
        let mut caught = false;
        let mut seed = 0x1234_5678_9abc_def1u64;
        for _ in 0..4000 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let mut s = seed;
            let x: Vec<f32> = (0..4)
                .map(|_| {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    ((s >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
                })
                .collect();
            let got = eval_f32(&p, &x);
            let Some(exact) = p.eval(&x.iter().map(|&c| of_f64(f64::from(c))).collect::<Vec<_>>()) else {
                continue;
            };
            for k in 0..2 {
                let err = (&(&of_f64(f64::from(got[k])) - &exact[k]).abs()
                    * &Rational::from(1i64 << F32_U_LOG2))
                    .to_f64();
                caught |= err > too_small[k];
            }
        }
        assert!(caught, "a bound a tenth of the proven one was never exceeded");
    }

    #[test]
    fn pivot_bound_of_shepperd_shape() {
        // Inputs r11 r22 r33 r32 r23: t0 = 1 + r11 + r22 + r33 and the others, entries (r32 − r23).
        let names: Vec<String> = ["a", "b", "c", "d", "e"].iter().map(|s| s.to_string()).collect();
        let mut p = Slp::new(names);
        let (a, b, c, d, e) = (p.input(0), p.input(1), p.input(2), p.input(3), p.input(4));
        let one = p.constant(Rational::one());
        let mut outs = Vec::new();
        let signs = [[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]];
        let diff = p.add(SNode::Sub(d, e));
        for s in signs {
            let mut t = one;
            for (x, sg) in [a, b, c].into_iter().zip(s) {
                t = p.add(if sg > 0 { SNode::Add(t, x) } else { SNode::Sub(t, x) });
            }
            outs.push(t);
        }
        let mut o = Vec::new();
        for (k, &t) in outs.iter().enumerate() {
            for j in 0..4 {
                o.push(if j == k { t } else { diff });
            }
        }
        p.outputs = o;
        let b = pivot_error_in_u(&p, &Rational::from(4)).unwrap();
        // Pivots err ≤ u (1 + 1) + u (2 + …) + u (3 + …) + … ≈ 9u; the least pivot is 1 − 2·9u.
        assert!(b.pivot_error > 8.0 && b.pivot_error < 10.0, "{b:?}");
        assert!(b.least_pivot > 0.99999 && b.least_pivot < 1.0, "{b:?}");
        assert!(b.bounds.iter().all(|x| *x > 1.0 && *x < 40.0), "{b:?}");
    }
}
