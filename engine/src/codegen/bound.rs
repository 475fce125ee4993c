//! Proven bounds on the rounding error of a generated kernel, by forward error analysis: every
//! operation's floating-point result is its exact result times (1 + δ) with |δ| ≤ u (the
//! standard model: round to nearest, no underflow or overflow; IEEE `+ − × / √` are correctly
//! rounded), the inputs are exact and lie in a stated domain. For each node, exactly over the
//! rationals, an interval [lo, hi] holding its exact value y over the domain (interval
//! arithmetic, M = max |y| its magnitude, m = min |y|) and a bound E ≥ |ŷ − y| on the error of
//! the computed value ŷ:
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
//! (u = 2⁻⁵³) too. Higher-order terms are included, not dropped. Long rationals are rounded
//! outward (intervals outward, errors up) to multiples of 2⁻⁹⁶, which keeps every step a bound.

use num_bigint::BigInt;
use num_rational::BigRational;

use crate::algebra::{Poly, Rational, Var};
use crate::codegen::slp::{NodeId, SNode, Slp};

/// The unit roundoff of f32, at which the bounds are computed (they hold for f64 too).
pub const F32_U_LOG2: u32 = 24;

/// u = 2⁻²⁴.
pub fn f32_u() -> Rational {
    Rational::new(1, 1i64 << F32_U_LOG2).expect("2^-24")
}

/// Bits after the binary point kept by outward rounding.
const KEEP_BITS: usize = 96;

/// `x` rounded to a multiple of 2⁻⁹⁶, up (`up`) or down; unchanged when it is short.
fn round(x: Rational, up: bool) -> Rational {
    if x.bits() <= 2 * KEEP_BITS as u64 {
        return x;
    }
    let (n, d) = x.numer_denom();
    let scaled: BigInt = n << KEEP_BITS;
    let (q, r) = (&scaled / &d, &scaled % &d);
    // BigInt division truncates towards zero.
    let exact = r == BigInt::from(0);
    let q = match (exact, scaled < BigInt::from(0), up) {
        (true, _, _) => q,
        (false, false, true) => q + 1,
        (false, true, false) => q - 1,
        (false, _, _) => q,
    };
    Rational::from_big(BigRational::new(q, BigInt::from(1) << KEEP_BITS))
}

fn up(x: Rational) -> Rational {
    round(x, true)
}

fn down(x: Rational) -> Rational {
    round(x, false)
}

/// The exact rational value of a finite f64.
fn of_f64(f: f64) -> Rational {
    if f == 0.0 || !f.is_finite() {
        return Rational::zero();
    }
    let bits = f.to_bits();
    let sign = if bits >> 63 == 1 { -1 } else { 1 };
    let exp = ((bits >> 52) & 0x7ff) as i64;
    let frac = bits & ((1u64 << 52) - 1);
    let (mant, e) = if exp == 0 { (frac, -1074) } else { (frac | (1u64 << 52), exp - 1075) };
    let mut r = Rational::from(sign * mant as i64);
    let two = Rational::from(2);
    let half = Rational::new(1, 2).expect("1/2");
    for _ in 0..e.unsigned_abs() {
        r = if e > 0 { &r * &two } else { &r * &half };
    }
    r
}

/// A rational r ≥ 0 with r² ≤ x (x ≥ 0), close to √x.
pub fn sqrt_down(x: &Rational) -> Rational {
    if !x.is_positive() {
        return Rational::zero();
    }
    if let Some(r) = x.is_square() {
        return r;
    }
    let mut f = x.to_f64().sqrt();
    loop {
        let r = of_f64(f);
        if &(&r * &r) <= x {
            return r;
        }
        f *= 1.0 - 1e-15;
    }
}

/// A rational r ≥ 0 with r² ≥ x (x ≥ 0), close to √x.
pub fn sqrt_up(x: &Rational) -> Rational {
    if !x.is_positive() {
        return Rational::zero();
    }
    if let Some(r) = x.is_square() {
        return r;
    }
    let mut f = x.to_f64().sqrt();
    loop {
        let r = of_f64(f);
        if &(&r * &r) >= x {
            return r;
        }
        f *= 1.0 + 1e-15;
    }
}

/// A closed interval of exact values, lo ≤ hi.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Interval {
    pub lo: Rational,
    pub hi: Rational,
}

impl Interval {
    pub fn new(lo: Rational, hi: Rational) -> Interval {
        Interval { lo, hi }
    }

    /// [−m, m].
    pub fn symmetric(m: Rational) -> Interval {
        Interval { lo: -&m, hi: m }
    }

    pub fn point(c: Rational) -> Interval {
        Interval { lo: c.clone(), hi: c }
    }

    /// The largest |y|.
    pub fn mag(&self) -> Rational {
        self.lo.abs().max(self.hi.abs())
    }

    /// The least |y|: 0 when the interval contains 0.
    pub fn mig(&self) -> Rational {
        if self.lo.is_positive() {
            self.lo.clone()
        } else if self.hi.is_negative() {
            -&self.hi
        } else {
            Rational::zero()
        }
    }

    fn add(&self, o: &Interval) -> Interval {
        Interval::new(down(&self.lo + &o.lo), up(&self.hi + &o.hi))
    }

    fn sub(&self, o: &Interval) -> Interval {
        Interval::new(down(&self.lo - &o.hi), up(&self.hi - &o.lo))
    }

    fn neg(&self) -> Interval {
        Interval::new(-&self.hi, -&self.lo)
    }

    fn mul(&self, o: &Interval) -> Interval {
        let p = [&self.lo * &o.lo, &self.lo * &o.hi, &self.hi * &o.lo, &self.hi * &o.hi];
        let lo = p.iter().min().expect("four").clone();
        let hi = p.iter().max().expect("four").clone();
        Interval::new(down(lo), up(hi))
    }

    fn square(&self) -> Interval {
        let (m, g) = (self.mag(), self.mig());
        Interval::new(down(&g * &g), up(&m * &m))
    }

    /// 1 / y, when 0 is not in the interval.
    fn recip(&self) -> Option<Interval> {
        if self.mig().is_zero() {
            return None;
        }
        Some(Interval::new(down(self.hi.recip()?), up(self.lo.recip()?)))
    }

    /// The part of the interval inside `o` (the domain states `o`); `self` if they do not meet.
    pub fn meet(&self, o: &Interval) -> Interval {
        let lo = (&self.lo).max(&o.lo).clone();
        let hi = (&self.hi).min(&o.hi).clone();
        if lo <= hi { Interval::new(lo, hi) } else { self.clone() }
    }
}

/// What the analysis knows of one value: where its exact value lies, and how far the computed
/// one may be from it, absolutely and, where known, relative to the exact value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Val {
    pub range: Interval,
    /// |ŷ − y| ≤ err.
    pub err: Rational,
    /// |ŷ − y| ≤ rel · |y| (products, quotients, roots and sums of like signs keep one).
    pub rel: Option<Rational>,
}

impl Val {
    /// The best absolute error bound: err, or rel · M.
    fn abs_err(&self) -> Rational {
        match &self.rel {
            Some(r) => (r * &self.range.mag()).min(self.err.clone()),
            None => self.err.clone(),
        }
    }

    /// Whether the exact value has one sign over the domain (0 allowed).
    fn one_sign(&self) -> bool {
        !self.range.lo.is_negative() || !self.range.hi.is_positive()
    }
}

/// E = P + u (M + P): the propagated error P and the rounding of a result of magnitude ≤ M + P.
fn rounded(range: Interval, p: Rational, rel: Option<Rational>, u: &Rational) -> Val {
    let err = up(&p + &(u * &(&range.mag() + &p)));
    let mut v = Val { range, err, rel: rel.map(up) };
    v.err = v.abs_err();
    v
}

/// (1 + a)(1 + b)(1 + u) − 1: the relative error of a product of values with relative errors a
/// and b, rounded once.
fn rel_product(a: &Rational, b: &Rational, u: &Rational) -> Rational {
    let one = Rational::one();
    &(&(&(&one + a) * &(&one + b)) * &(&one + u)) - &one
}

pub fn input(range: Interval) -> Val {
    Val { range, err: Rational::zero(), rel: Some(Rational::zero()) }
}

pub fn constant(c: &Rational, u: &Rational) -> Val {
    let (err, rel) =
        if is_small_float(c) { (Rational::zero(), Rational::zero()) } else { (u * &c.abs(), u.clone()) };
    Val { range: Interval::point(c.clone()), err, rel: Some(rel) }
}

pub fn neg(a: &Val) -> Val {
    Val { range: a.range.neg(), err: a.err.clone(), rel: a.rel.clone() }
}

/// a + b (`minus`: a − b). Of two values of like sign (after the sign of b is flipped for a
/// difference), the relative error is at most the larger one's, rounded once.
fn sum(a: &Val, b: &Val, minus: bool, u: &Rational) -> Val {
    let range = if minus { a.range.sub(&b.range) } else { a.range.add(&b.range) };
    let b_range = if minus { b.range.neg() } else { b.range.clone() };
    let like = a.one_sign()
        && b.one_sign()
        && ((!a.range.lo.is_negative() && !b_range.lo.is_negative())
            || (!a.range.hi.is_positive() && !b_range.hi.is_positive()));
    let rel = match (&a.rel, &b.rel, like) {
        (Some(ra), Some(rb), true) => Some(rel_product(ra.max(rb), &Rational::zero(), u)),
        _ => None,
    };
    rounded(range, &a.abs_err() + &b.abs_err(), rel, u)
}

pub fn add(a: &Val, b: &Val, u: &Rational) -> Val {
    sum(a, b, false, u)
}

pub fn sub(a: &Val, b: &Val, u: &Rational) -> Val {
    sum(a, b, true, u)
}

/// a · b; `square` when both operands are the same node.
pub fn mul(a: &Val, b: &Val, square: bool, u: &Rational) -> Val {
    let range = if square { a.range.square() } else { a.range.mul(&b.range) };
    let (ea, eb) = (a.abs_err(), b.abs_err());
    let p = &(&(&a.range.mag() * &eb) + &(&b.range.mag() * &ea)) + &(&ea * &eb);
    let rel = match (&a.rel, &b.rel) {
        (Some(ra), Some(rb)) => Some(rel_product(ra, rb, u)),
        _ => None,
    };
    rounded(range, p, rel, u)
}

/// a / b, if the divisor's least magnitude exceeds its error.
pub fn div(a: &Val, b: &Val, u: &Rational) -> Result<Val, String> {
    let mb = b.range.mig();
    let (ea, eb) = (a.abs_err(), b.abs_err());
    let gap = down(&mb - &eb);
    if !gap.is_positive() {
        return Err(format!(
            "a divisor's magnitude is not bounded away from its error over the domain (least |b| = {}, error ≤ {})",
            mb.to_f64(),
            eb.to_f64()
        ));
    }
    let recip = b.range.recip().ok_or("a divisor may vanish")?;
    let range = a.range.mul(&recip);
    let p = &ea.checked_div(&gap).expect("gap > 0")
        + &(&a.range.mag() * &eb).checked_div(&(&mb * &gap)).expect("mb, gap > 0");
    // (1 + ra)(1 + u) / (1 − rb) − 1, for rb < 1.
    let one = Rational::one();
    let rel = match (&a.rel, &b.rel) {
        (Some(ra), Some(rb)) if rb < &one => {
            let grown = &(&one + ra) * &(&one + u);
            Some(&grown.checked_div(&(&one - rb)).expect("rb < 1") - &one)
        }
        _ => None,
    };
    Ok(rounded(range, up(p), rel, u))
}

/// √a, if the operand's least value exceeds its error.
pub fn sqrt(a: &Val, u: &Rational) -> Result<Val, String> {
    let lo = &a.range.lo;
    let ea = a.abs_err();
    let gap = down(lo - &ea);
    if !gap.is_positive() && !(ea.is_zero() && !lo.is_negative()) {
        return Err(format!(
            "a square root's operand is not bounded away from 0 by more than its error (least value {}, error ≤ {})",
            lo.to_f64(),
            ea.to_f64()
        ));
    }
    let range = Interval::new(sqrt_down(lo), sqrt_up(&a.range.hi));
    let p = if ea.is_zero() {
        Rational::zero()
    } else {
        ea.checked_div(&(&sqrt_down(&gap) + &sqrt_down(lo))).expect("positive")
    };
    // √(1 + r) − 1 ≤ r/2 and 1 − √(1 − r) ≤ r for 0 ≤ r ≤ 1: the relative error at most r, rounded once.
    let rel = a.rel.as_ref().filter(|r| r <= &&Rational::one()).map(|r| rel_product(r, &Rational::zero(), u));
    Ok(rounded(range, up(p), rel, u))
}

/// Every node of `slp`, inputs in the given intervals; `known` narrows a node's interval where
/// the domain states more than interval arithmetic finds (intersected with it).
pub fn analyse(
    slp: &Slp,
    inputs: &[Interval],
    known: &dyn Fn(NodeId) -> Option<Interval>,
    u: &Rational,
) -> Result<Vec<Val>, String> {
    let live = slp.live();
    let mut v: Vec<Val> = Vec::with_capacity(slp.nodes().len());
    for (i, n) in slp.nodes().iter().enumerate() {
        if !live[i] {
            // Not computed: a placeholder no live node reads.
            v.push(input(Interval::point(Rational::zero())));
            continue;
        }
        let g = |id: &NodeId| &v[id.0 as usize];
        let mut x = match n {
            SNode::Input(k) => input(inputs[*k].clone()),
            SNode::Const(c) => constant(c, u),
            SNode::Add(a, b) => add(g(a), g(b), u),
            SNode::Sub(a, b) => sub(g(a), g(b), u),
            SNode::Mul(a, b) => mul(g(a), g(b), a == b, u),
            SNode::Div(a, b) => div(g(a), g(b), u)?,
            SNode::Neg(a) => neg(g(a)),
        };
        if let Some(k) = known(NodeId(i as u32)) {
            x.range = x.range.meet(&k);
        }
        v.push(x);
    }
    Ok(v)
}

/// An error bound in units of u = 2⁻²⁴, rounded up to two decimals.
pub fn in_u(e: &Rational) -> f64 {
    let k = (e * &Rational::from(1i64 << F32_U_LOG2)).to_f64();
    // Rounded up, with a margin for the conversion to f64.
    ((k * 100.0) * (1.0 + 1e-12)).ceil() / 100.0
}

/// Per output, the bound on its absolute error in units of u over the box |xᵢ| ≤ 1; `None` if a
/// divisor's magnitude has no positive lower bound over the box (then no bound holds there).
pub fn absolute_error_in_u(slp: &Slp) -> Option<Vec<f64>> {
    let u = f32_u();
    let inputs = vec![Interval::symmetric(Rational::one()); slp.inputs.len()];
    let v = analyse(slp, &inputs, &|_| None, &u).ok()?;
    Some(slp.outputs.iter().map(|o| in_u(&v[o.0 as usize].err)).collect())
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
    let facts: Vec<Option<Fact>> = values.iter().map(|(n, d)| fact(n, d, n2, &q_vars)).collect();
    const SHELLS: i64 = 8;
    let mut worst = vec![Rational::zero(); slp.outputs.len()];
    for k in 0..SHELLS {
        let a = Rational::new(SHELLS + k, 2 * SHELLS).expect("a");
        let b = Rational::new(SHELLS + k + 1, 2 * SHELLS).expect("b");
        let ranges: Vec<Interval> = (0..slp.inputs.len())
            .map(|i| Interval::symmetric(if q.contains(&i) { b.clone() } else { Rational::one() }))
            .collect();
        let known = |id: NodeId| facts[id.0 as usize].as_ref().map(|f| f.range(&a, &b));
        let v = analyse(slp, &ranges, &known, &u)?;
        for (w, o) in worst.iter_mut().zip(&slp.outputs) {
            let e = &v[o.0 as usize].err;
            if e > w {
                *w = e.clone();
            }
        }
    }
    let scale_invariant = degrees(slp, q).is_some_and(|d| slp.outputs.iter().all(|o| d[o.0 as usize] == 0));
    Ok(NormalisedBound { bounds: worst.iter().map(in_u).collect(), shells: SHELLS as usize, scale_invariant })
}

/// What the shell tells of a node whose exact value is N / D with N homogeneous of degree 0, 1
/// or 2 in q alone and D a constant or a constant times |q|².
struct Fact {
    /// N = c |q|² exactly (c ≠ 0): the value is c [a², b²] (D constant) or c / D's constant.
    multiple: Option<Rational>,
    /// |N| ≤ g |q|^degree: Gershgorin's bound on the form's matrix (degree 2), the coefficient
    /// vector's norm rounded up (degree 1), or |N| (degree 0).
    g: Rational,
    degree: u32,
    /// D = den_c, or D = den_c |q|² when `over_norm`.
    den_c: Rational,
    over_norm: bool,
}

impl Fact {
    /// The node's interval over a² ≤ |q|² ≤ b².
    fn range(&self, a: &Rational, b: &Rational) -> Interval {
        let (a2, b2) = (a * a, b * b);
        if let Some(c) = &self.multiple {
            let c = c.checked_div(&self.den_c).expect("nonzero");
            let (x, y) = if self.over_norm { (c.clone(), c) } else { (&c * &a2, &c * &b2) };
            return Interval::new(x.clone().min(y.clone()), x.max(y));
        }
        // |N| ≤ g |q|^k, |q| ≤ b; over |q|², |q|^(k−2) ≤ b^(k−2) for k ≥ 2, a^(k−2) below.
        let g = self.g.checked_div(&self.den_c.abs()).expect("nonzero");
        let m = match (self.over_norm, self.degree) {
            (false, k) => &g * &b.pow(k),
            (true, 2) => g,
            (true, 1) => g.checked_div(a).expect("a > 0"),
            (true, _) => g.checked_div(&a2).expect("a > 0"),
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
            (n2.scale(&c) == *n).then_some(c)
        }
        _ => None,
    };
    let g = match degree {
        0 => n.as_constant().unwrap_or_default().abs(),
        1 => sqrt_up(&n.terms().iter().fold(Rational::zero(), |acc, (_, c)| &acc + &(c * c))),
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
    Some(Fact { multiple, g, degree, den_c, over_norm })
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
    /// The least exact pivot of a branch the comparisons can pick (a lower bound), as f64
    /// rounded down.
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
    let inputs = vec![Interval::symmetric(Rational::one()); slp.inputs.len()];
    let v = analyse(slp, &inputs, &|_| None, &u)?;
    let at = |k: usize, j: usize| &v[slp.outputs[4 * k + j].0 as usize];
    let e_max = (0..4).map(|k| at(k, k).err.clone()).max().expect("four");
    let quarter = total.checked_div(&Rational::from(4)).expect("4");
    let half = constant(&Rational::new(1, 2).expect("1/2"), &u);
    let mut worst = vec![Rational::zero(); 4];
    let mut least: Option<Rational> = None;
    for k in 0..4 {
        let t = at(k, k);
        let floor = down(&(&quarter - &t.err) - &e_max);
        let pivot =
            Val { range: t.range.meet(&Interval::new(floor.clone(), t.range.hi.clone())), ..t.clone() };
        least = Some(least.map_or(floor.clone(), |l: Rational| l.min(floor)));
        let root = sqrt(&pivot, &u)?;
        let scale = div(&half, &root, &u)?;
        for (j, w) in worst.iter_mut().enumerate() {
            let c = if j == k { mul(&root, &half, false, &u) } else { mul(at(k, j), &scale, false, &u) };
            if c.err > *w {
                *w = c.err;
            }
        }
    }
    let least = least.expect("four branches");
    // Rounded down for display.
    let least_pivot = (least.to_f64() * 1e6).floor() / 1e6;
    Ok(PivotBound { bounds: worst.iter().map(in_u).collect(), least_pivot, pivot_error: in_u(&e_max) })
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

    #[test]
    fn rational_square_roots_bracket() {
        for x in [Rational::from(2), Rational::new(1, 3).unwrap(), Rational::new(9, 4).unwrap()] {
            let (lo, hi) = (sqrt_down(&x), sqrt_up(&x));
            assert!(&(&lo * &lo) <= &x && &(&hi * &hi) >= &x, "{x}");
            assert!((hi.to_f64() - lo.to_f64()) <= 1e-14 * x.to_f64().sqrt(), "{x}");
        }
        assert_eq!(sqrt_down(&Rational::new(9, 4).unwrap()), Rational::new(3, 2).unwrap());
    }

    #[test]
    fn outward_rounding_keeps_the_bound() {
        let x = Rational::new(1, 3).unwrap().pow(200);
        assert!(up(x.clone()) >= x && down(x.clone()) <= x);
        assert!(up(x.clone()) > down(x.clone()));
        let y = -Rational::new(2, 7).unwrap().pow(90);
        assert!(up(y.clone()) >= y && down(y.clone()) <= y);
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
        let u = f32_u();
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
        for k in 0..2 {
            assert!(
                worst[k] > b.bounds[k] / 10.0,
                "entry {k}: the worst found, {} u, is below a tenth of {} u",
                worst[k],
                b.bounds[k]
            );
        }
    }

    /// A deliberately too-small bound (a tenth of the proven one) is caught by a search over the
    /// box: some input's error exceeds it.
    #[test]
    fn a_too_small_bound_is_caught() {
        let (p, vars, n2) = normalised_program();
        let b = normalised_error_in_u(&p, &vars, &[0, 1, 2, 3], &n2).unwrap();
        let too_small: Vec<f64> = b.bounds.iter().map(|x| x / 10.0).collect();
        let u = f32_u();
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
        for k in 0..4 {
            for j in 0..4 {
                o.push(if j == k { outs[k] } else { diff });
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
