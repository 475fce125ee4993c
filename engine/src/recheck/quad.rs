//! Exact arithmetic in Q or Q(√d), for re-checking counterexamples at irrational real points.
//!
//! Written apart from the engine's own field (the re-checker shares no code with it): an element
//! is a + b√d with a, b rational. The radicand is validated here — an integer > 1 that is not a
//! square — because only then is a + b√d = 0 equivalent to a = b = 0 and the point real.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

/// a + b√d (d from the [`Field`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Elem {
    pub a: BigRational,
    pub b: BigRational,
}

impl Elem {
    pub fn rational(a: BigRational) -> Elem {
        Elem { a, b: BigRational::zero() }
    }

    pub fn is_zero(&self) -> bool {
        self.a.is_zero() && self.b.is_zero()
    }
}

/// Q (no radicand) or Q(√d).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Field {
    d: BigRational,
}

impl Field {
    pub fn rational() -> Field {
        Field { d: BigRational::zero() }
    }

    /// Q(√d); an error unless d is an integer > 1 whose integer square root does not square to it.
    pub fn new(d: Option<&BigRational>) -> Result<Field, String> {
        let Some(d) = d else { return Ok(Field::rational()) };
        if !d.is_integer() || *d <= BigRational::one() {
            return Err(format!("the radicand {d} is not an integer greater than 1"));
        }
        let n: BigInt = d.to_integer();
        let root = n.sqrt();
        if &root * &root == n {
            return Err(format!("the radicand {d} is a square, so √{d} is rational"));
        }
        Ok(Field { d: d.clone() })
    }

    pub fn add(&self, x: &Elem, y: &Elem) -> Elem {
        Elem { a: &x.a + &y.a, b: &x.b + &y.b }
    }

    pub fn mul(&self, x: &Elem, y: &Elem) -> Elem {
        Elem { a: &x.a * &y.a + &x.b * &y.b * &self.d, b: &x.a * &y.b + &x.b * &y.a }
    }

    pub fn pow(&self, x: &Elem, e: u32) -> Elem {
        (0..e).fold(Elem::rational(BigRational::one()), |acc, _| self.mul(&acc, x))
    }

    /// 1/x, `None` at 0.
    pub fn recip(&self, x: &Elem) -> Option<Elem> {
        let norm = &x.a * &x.a - &x.b * &x.b * &self.d;
        if norm.is_zero() {
            return None;
        }
        Some(Elem { a: &x.a / &norm, b: -&x.b / &norm })
    }

    /// How a value reads: `3/2`, `1/2 + 1/2·√3`.
    pub fn show(&self, x: &Elem) -> String {
        if x.b.is_zero() {
            return x.a.to_string();
        }
        let surd = format!("{}·√{}", x.b.abs(), self.d);
        let sign = if x.b.is_negative() { "−" } else { "+" };
        if x.a.is_zero() {
            format!("{}{surd}", if x.b.is_negative() { "−" } else { "" })
        } else {
            format!("{} {sign} {surd}", x.a)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn radicands_must_be_non_square_integers_above_one() {
        assert!(Field::new(Some(&q(2, 1))).is_ok());
        for bad in [q(4, 1), q(1, 1), q(0, 1), q(-3, 1), q(3, 2)] {
            assert!(Field::new(Some(&bad)).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_half_root_of_two_squares_to_a_half() {
        let f = Field::new(Some(&q(2, 1))).unwrap();
        let x = Elem { a: q(0, 1), b: q(1, 2) };
        assert_eq!(f.mul(&x, &x), Elem::rational(q(1, 2)));
        let y = Elem { a: q(1, 1), b: q(1, 1) };
        assert_eq!(f.mul(&y, &f.recip(&y).unwrap()), Elem::rational(q(1, 1)));
        assert_eq!(f.show(&Elem { a: q(1, 2), b: q(-1, 2) }), "1/2 − 1/2·√2");
    }
}
