//! The real quadratic fields Q(√d), for counterexamples at irrational real points.
//!
//! A claim can be false at real points of its hypotheses and yet at no rational one: with
//! `c² + s² = 1` and `c = s` (gimbal lock) every point has c = s = ±√2/2. The sampler then works
//! in Q(√d) for one positive integer d that is not a square: every coordinate is a + b√d with a,
//! b rational, and a + b√d = 0 exactly when a = b = 0 (√d is irrational), so hypotheses and
//! divisors are still checked exactly and the point is real.

use super::{Monomial, Poly, Rational, Var};
use num_bigint::BigInt;
use num_traits::{Signed, Zero};
use std::fmt;

/// An element a + b√d of a [`Field`] (the field gives d).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Real {
    pub a: Rational,
    pub b: Rational,
}

impl Real {
    pub fn rational(a: Rational) -> Real {
        Real { a, b: Rational::zero() }
    }

    pub fn zero() -> Real {
        Real::rational(Rational::zero())
    }

    pub fn is_zero(&self) -> bool {
        self.a.is_zero() && self.b.is_zero()
    }

    /// The value when it is rational.
    pub fn as_rational(&self) -> Option<&Rational> {
        self.b.is_zero().then_some(&self.a)
    }
}

/// Q, or Q(√d) for an integer d > 1 that is not a square.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Field {
    d: Option<Rational>,
}

impl Field {
    /// The rationals.
    pub fn rational() -> Field {
        Field { d: None }
    }

    /// Q(√d); `None` unless d is an integer > 1 that is not a square (else a + b√d = 0 would
    /// not mean a = b = 0, or the point would not be real).
    pub fn with_sqrt(d: Rational) -> Option<Field> {
        let ok = d.is_integer() && d > Rational::one() && d.is_square().is_none();
        ok.then_some(Field { d: Some(d) })
    }

    /// d, for Q(√d).
    pub fn radicand(&self) -> Option<&Rational> {
        self.d.as_ref()
    }

    pub fn add(&self, x: &Real, y: &Real) -> Real {
        Real { a: &x.a + &y.a, b: &x.b + &y.b }
    }

    pub fn sub(&self, x: &Real, y: &Real) -> Real {
        Real { a: &x.a - &y.a, b: &x.b - &y.b }
    }

    pub fn neg(&self, x: &Real) -> Real {
        Real { a: -&x.a, b: -&x.b }
    }

    pub fn mul(&self, x: &Real, y: &Real) -> Real {
        let mut a = &x.a * &y.a;
        if let Some(d) = &self.d {
            a += &(&(&x.b * &y.b) * d);
        }
        Real { a, b: &(&x.a * &y.b) + &(&x.b * &y.a) }
    }

    pub fn pow(&self, x: &Real, mut e: u32) -> Real {
        let mut acc = Real::rational(Rational::one());
        let mut base = x.clone();
        while e > 0 {
            if e & 1 == 1 {
                acc = self.mul(&acc, &base);
            }
            base = self.mul(&base, &base);
            e >>= 1;
        }
        acc
    }

    /// 1/x: (a − b√d)/(a² − d·b²); the norm vanishes only at 0 because d is not a square.
    pub fn recip(&self, x: &Real) -> Option<Real> {
        let d = self.d.clone().unwrap_or_else(Rational::zero);
        let norm = &(&x.a * &x.a) - &(&(&x.b * &x.b) * &d);
        Some(Real { a: x.a.checked_div(&norm)?, b: (-&x.b).checked_div(&norm)? })
    }

    pub fn div(&self, x: &Real, y: &Real) -> Option<Real> {
        Some(self.mul(x, &self.recip(y)?))
    }

    /// A square root of `x` in this field, when there is one that this module can find: x
    /// rational and a square, or (in Q(√d)) x/d a rational square.
    pub fn sqrt(&self, x: &Real) -> Option<Real> {
        let a = x.as_rational()?;
        if let Some(r) = a.is_square() {
            return Some(Real::rational(r));
        }
        let d = self.d.as_ref()?;
        let r = a.checked_div(d)?.is_square()?;
        Some(Real { a: Rational::zero(), b: r })
    }

    /// The field in which a positive rational `x` that is not a square has its root, with the
    /// root: √(n/m) = s·√d / m for n·m = s²·d, small square factors taken out of d.
    pub fn adjoin_sqrt(x: &Rational) -> Option<(Field, Real)> {
        if !x.is_positive() || x.is_square().is_some() {
            return None;
        }
        let (n, m) = x.numer_denom();
        let (s, d) = split_square(&n * &m);
        let field = Field::with_sqrt(Rational::from_big(num_rational::BigRational::from_integer(d)))?;
        let s = Rational::from_big(num_rational::BigRational::new(s, m));
        Some((field, Real { a: Rational::zero(), b: s }))
    }

    /// The value of `p` at `point` (`point[i]` is the value of `Var(i)`; variables past its end
    /// count as 0, as in [`Poly::eval`]).
    pub fn eval(&self, p: &Poly, point: &[Real]) -> Real {
        let mut sum = Real::zero();
        'terms: for (m, c) in p.terms() {
            let mut t = Real::rational(c.clone());
            for (v, e) in m.vars() {
                match point.get(usize::from(v.0)) {
                    Some(x) => t = self.mul(&t, &self.pow(x, u32::from(e))),
                    None => continue 'terms,
                }
            }
            sum = self.add(&sum, &t);
        }
        sum
    }

    /// The polynomial `x` as a polynomial in the extra variable `r` that stands for √d.
    pub fn embed(&self, x: &Real, r: Var) -> Poly {
        Poly::constant(x.a.clone()).add(&Poly::term(Monomial::var(r), x.b.clone()))
    }

    /// `p` with every `r^e` replaced by d^⌊e/2⌋·r^(e mod 2): the canonical form in Q(√d)[…].
    pub fn reduce(&self, p: &Poly, r: Var) -> Poly {
        let Some(d) = self.d.as_ref().filter(|_| p.degree_in(r) > 1) else {
            return p.clone();
        };
        let terms = p
            .terms()
            .iter()
            .map(|(m, c)| {
                let e = m.exp(r);
                let m2 = m.with_exp(r, e % 2);
                (m2, c * &d.pow(u32::from(e / 2)))
            })
            .collect();
        Poly::from_terms(terms)
    }

    /// `p` with `v` replaced by the polynomial `q` (over Q[…, r]), reduced; `None` when the
    /// result would pass `max_terms` terms (the sampler then gives up this attempt).
    pub fn substitute(&self, p: &Poly, v: Var, q: &Poly, r: Var, max_terms: usize) -> Option<Poly> {
        let top = p.degree_in(v);
        if top == 0 {
            return Some(p.clone());
        }
        let mut powers = vec![Poly::one()];
        for _ in 0..top {
            let next = powers.last()?.checked_mul(q, 255, max_terms).ok()?;
            powers.push(self.reduce(&next, r));
        }
        let mut out = Poly::zero();
        for (m, c) in p.terms() {
            let e = usize::from(m.exp(v));
            let rest = Poly::term(m.with_exp(v, 0), c.clone());
            out = out.add(&rest.checked_mul(&powers[e], 255, max_terms).ok()?);
            if out.len() > max_terms {
                return None;
            }
        }
        Some(self.reduce(&out, r))
    }

    /// The element a polynomial in `r` alone (after [`Field::reduce`]) stands for.
    pub fn as_element(&self, p: &Poly, r: Var) -> Option<Real> {
        let (b, a) = p.linear_in(r)?;
        Some(Real { a: a.as_constant()?, b: b.as_constant()? })
    }

    /// The value shown to a reader, with this field's d.
    pub fn number(&self, x: &Real) -> Number {
        Number { a: x.a.clone(), b: x.b.clone(), d: self.d.clone().filter(|_| !x.b.is_zero()) }
    }
}

/// n = s²·d with the squares of the primes below 1000 taken out of d (d need not be
/// square-free: that would need a factorisation; it only has to be a non-square, which the
/// caller knows).
fn split_square(mut n: BigInt) -> (BigInt, BigInt) {
    let mut s = BigInt::from(1);
    for p in 2u32..1000 {
        let p2 = BigInt::from(p * p);
        if p2 > n.abs() {
            break;
        }
        while (&n % &p2).is_zero() {
            n /= &p2;
            s *= p;
        }
    }
    (s, n)
}

/// A real number a + b√d as reported (d is `None` for a rational).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Number {
    pub a: Rational,
    pub b: Rational,
    pub d: Option<Rational>,
}

impl Number {
    pub fn is_zero(&self) -> bool {
        self.a.is_zero() && self.b.is_zero()
    }

    pub fn as_rational(&self) -> Option<&Rational> {
        self.b.is_zero().then_some(&self.a)
    }
}

impl From<Rational> for Number {
    fn from(a: Rational) -> Number {
        Number { a, b: Rational::zero(), d: None }
    }
}

impl fmt::Display for Number {
    /// `3/2`, `√2/2`, `1/2 − √3/2`, `−2√5/3`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Some(d) = self.d.as_ref().filter(|_| !self.b.is_zero()) else {
            return write!(f, "{}", self.a);
        };
        let (num, den) = self.b.abs().numer_denom();
        let one = BigInt::from(1);
        let mut surd = if num == one { format!("√{d}") } else { format!("{num}√{d}") };
        if den != one {
            surd = format!("{surd}/{den}");
        }
        match (self.a.is_zero(), self.b.is_negative()) {
            (true, false) => write!(f, "{surd}"),
            (true, true) => write!(f, "−{surd}"),
            (false, false) => write!(f, "{} + {surd}", self.a),
            (false, true) => write!(f, "{} − {surd}", self.a),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> Rational {
        Rational::new(n, d).unwrap()
    }

    #[test]
    fn arithmetic_in_q_sqrt_2() {
        let f = Field::with_sqrt(q(2, 1)).unwrap();
        let r = Real { a: Rational::zero(), b: q(1, 2) }; // √2/2
        assert_eq!(f.mul(&r, &r), Real::rational(q(1, 2)));
        let x = Real { a: q(1, 1), b: q(1, 1) }; // 1 + √2
        let inv = f.recip(&x).unwrap(); // √2 − 1
        assert_eq!(f.mul(&x, &inv), Real::rational(q(1, 1)));
        assert_eq!(inv, Real { a: q(-1, 1), b: q(1, 1) });
        assert_eq!(f.pow(&x, 2), Real { a: q(3, 1), b: q(2, 1) });
    }

    #[test]
    fn only_non_squares_above_one_make_a_field() {
        assert!(Field::with_sqrt(q(4, 1)).is_none());
        assert!(Field::with_sqrt(q(1, 1)).is_none());
        assert!(Field::with_sqrt(q(-2, 1)).is_none());
        assert!(Field::with_sqrt(q(3, 2)).is_none());
        assert!(Field::with_sqrt(q(12, 1)).is_some());
    }

    #[test]
    fn adjoined_roots_square_back() {
        for x in [q(1, 2), q(12, 1), q(8, 9), q(5, 3)] {
            let (f, r) = Field::adjoin_sqrt(&x).unwrap();
            assert_eq!(f.mul(&r, &r), Real::rational(x.clone()), "√{x}");
        }
        assert_eq!(Field::adjoin_sqrt(&q(1, 2)).unwrap().0.radicand(), Some(&q(2, 1)));
        assert!(Field::adjoin_sqrt(&q(4, 9)).is_none(), "a square needs no extension");
        assert!(Field::adjoin_sqrt(&q(-2, 1)).is_none(), "no real root");
    }

    #[test]
    fn square_roots_inside_the_field() {
        let f = Field::with_sqrt(q(2, 1)).unwrap();
        assert_eq!(f.sqrt(&Real::rational(q(9, 4))), Some(Real::rational(q(3, 2))));
        let r = f.sqrt(&Real::rational(q(8, 1))).unwrap(); // 2√2
        assert_eq!(f.mul(&r, &r), Real::rational(q(8, 1)));
        assert_eq!(f.sqrt(&Real::rational(q(3, 1))), None);
    }

    #[test]
    fn numbers_print_as_a_reader_writes_them() {
        let n = |a, b, d: Option<i64>| Number { a, b, d: d.map(|d| q(d, 1)) };
        assert_eq!(n(Rational::zero(), q(1, 2), Some(2)).to_string(), "√2/2");
        assert_eq!(n(q(1, 2), q(-1, 2), Some(3)).to_string(), "1/2 − √3/2");
        assert_eq!(n(Rational::zero(), q(-2, 3), Some(5)).to_string(), "−2√5/3");
        assert_eq!(n(q(3, 2), Rational::zero(), None).to_string(), "3/2");
    }

    #[test]
    fn evaluation_and_the_r_encoding_agree() {
        let f = Field::with_sqrt(q(3, 1)).unwrap();
        let (x, r) = (Var(0), Var(1));
        // p = x² − 2x + 5 at x = 1 + √3: (4 + 2√3) − (2 + 2√3) + 5 = 7.
        let p =
            Poly::var(x).mul(&Poly::var(x)).sub(&Poly::var(x).scale(&q(2, 1))).add(&Poly::constant(q(5, 1)));
        let at = Real { a: q(1, 1), b: q(1, 1) };
        assert_eq!(f.eval(&p, std::slice::from_ref(&at)), Real::rational(q(7, 1)));
        let v = f.embed(&at, r);
        let composed = f.substitute(&p, x, &v, r, 100).unwrap();
        assert_eq!(f.as_element(&composed, r), Some(Real::rational(q(7, 1))));
    }
}
