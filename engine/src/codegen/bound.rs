//! A proven bound on the rounding error of a straight-line program without division, by forward
//! error analysis: every operation's floating-point result is its exact result times (1 + δ)
//! with |δ| ≤ u (the standard model: round to nearest, no underflow or overflow), the inputs are
//! exact and lie in the box |xᵢ| ≤ 1. For each node, exactly over the rationals,
//!
//! ```text
//! M ≥ |y| (interval magnitude)      E ≥ |ŷ − y| (ŷ the computed value, y the exact one)
//! a ± b:  M = Ma + Mb,   E = Ea + Eb + u (Ma + Ea + Mb + Eb)
//! a · b:  M = Ma Mb,     E = Ma Eb + (Mb + Eb) Ea + u (Ma + Ea)(Mb + Eb)
//! −a:     M = Ma,        E = Ea
//! c:      M = |c|,       E = 0 if c is a float of 24 bits, else u |c|
//! ```
//!
//! so E is a polynomial in u with nonnegative coefficients and E(u)/u grows with u: the bound
//! computed at u = 2⁻²⁴ (f32) holds for f64 too. Higher-order terms are included, not dropped.

use crate::algebra::Rational;
use crate::codegen::slp::{SNode, Slp};

/// The unit roundoff of f32, at which the bounds are computed (they hold for f64 too).
pub const F32_U_LOG2: u32 = 24;

/// Per output, the bound on its absolute error in units of u over the box |xᵢ| ≤ 1, rounded up
/// to two decimals; `None` if the program divides (no bound over the box).
pub fn absolute_error_in_u(slp: &Slp) -> Option<Vec<f64>> {
    let u = Rational::new(1, 1i64 << F32_U_LOG2)?;
    let one = Rational::from(1);
    let mut m: Vec<Rational> = Vec::with_capacity(slp.nodes().len());
    let mut e: Vec<Rational> = Vec::with_capacity(slp.nodes().len());
    for n in slp.nodes() {
        let (mi, ei) = match n {
            SNode::Input(_) => (one.clone(), Rational::from(0)),
            SNode::Const(c) => {
                let exact = is_small_float(c);
                (c.abs(), if exact { Rational::from(0) } else { u.clone() * c.abs() })
            }
            SNode::Add(a, b) | SNode::Sub(a, b) => {
                let (ma, ea, mb, eb) =
                    (&m[a.0 as usize], &e[a.0 as usize], &m[b.0 as usize], &e[b.0 as usize]);
                let mag = ma.clone() + mb;
                let err = ea.clone() + eb + u.clone() * (ma.clone() + ea + mb + eb);
                (mag, err)
            }
            SNode::Mul(a, b) => {
                let (ma, ea, mb, eb) =
                    (&m[a.0 as usize], &e[a.0 as usize], &m[b.0 as usize], &e[b.0 as usize]);
                let mag = ma.clone() * mb;
                let err = ma.clone() * eb
                    + (mb.clone() + eb) * ea
                    + u.clone() * ((ma.clone() + ea) * (mb.clone() + eb));
                (mag, err)
            }
            SNode::Neg(a) => (m[a.0 as usize].clone(), e[a.0 as usize].clone()),
            SNode::Div(..) => return None,
        };
        m.push(mi);
        e.push(ei);
    }
    let per_u = |x: &Rational| {
        let k = (x.clone() * Rational::from(1i64 << F32_U_LOG2)).to_f64();
        // Rounded up, with a margin for the conversion to f64.
        ((k * 100.0) * (1.0 + 1e-12)).ceil() / 100.0
    };
    Some(slp.outputs.iter().map(|o| per_u(&e[o.0 as usize])).collect())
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
        // E = u + u (1 + u + 1) = 3u + u²: 3.00000006 u, rounded up.
        assert_eq!(b, [3.01, 0.0]);
        let d = p.add(SNode::Div(s, z));
        p.outputs = vec![d];
        assert_eq!(absolute_error_in_u(&p), None);
    }
}
