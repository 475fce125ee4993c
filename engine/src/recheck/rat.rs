//! The re-checker's exact rationals: `n/d` in machine integers while they fit, a `BigRational`
//! when they do not. Written for the re-checker alone (nothing shared with the engine's
//! `algebra::rational`).
//!
//! The form is canonical, so the derived equality is equality of values: `Small { n, d }` has
//! `d ≥ 1`, `gcd(|n|, d) = 1` and `n ≠ i64::MIN` (so `−n` always fits); `Big` holds exactly the
//! values that have no such small form. Small operands are combined in `i128`, where the products
//! and sums of two `i64` cannot overflow, then reduced and demoted when they fit; anything else
//! goes through `BigRational`.

use std::fmt;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, ToPrimitive};

/// An exact rational number (see the module documentation for the canonical form).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Q(Repr);

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Repr {
    Small { n: i64, d: i64 },
    Big(Box<BigRational>),
}

fn gcd(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

impl Q {
    pub fn zero() -> Q {
        Q(Repr::Small { n: 0, d: 1 })
    }

    pub fn one() -> Q {
        Q(Repr::Small { n: 1, d: 1 })
    }

    /// The integer `n` (`i64::MIN` included).
    pub fn int(n: i64) -> Q {
        Q::ratio(i128::from(n), 1)
    }

    /// `n / d` reduced, for `d > 0`.
    fn ratio(n: i128, d: i128) -> Q {
        debug_assert!(d > 0);
        if d == 1 {
            return match i64::try_from(n) {
                Ok(n) if n != i64::MIN => Q(Repr::Small { n, d: 1 }),
                _ => Q(Repr::Big(Box::new(BigRational::from_integer(BigInt::from(n))))),
            };
        }
        let g = gcd(n.unsigned_abs(), d.unsigned_abs());
        // `g` divides `d > 0`, so it is at least 1 and fits `i128`.
        let (n, d) = (n / g as i128, d / g as i128);
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) if n != i64::MIN => Q(Repr::Small { n, d }),
            _ => Q(Repr::Big(Box::new(BigRational::new(BigInt::from(n), BigInt::from(d))))),
        }
    }

    /// Any `BigRational` (reduced by construction), demoted when it fits.
    pub fn from_big(r: BigRational) -> Q {
        match (r.numer().to_i64(), r.denom().to_i64()) {
            (Some(n), Some(d)) if n != i64::MIN => Q(Repr::Small { n, d }),
            _ => Q(Repr::Big(Box::new(r))),
        }
    }

    pub fn to_big(&self) -> BigRational {
        match &self.0 {
            Repr::Small { n, d } => BigRational::new_raw(BigInt::from(*n), BigInt::from(*d)),
            Repr::Big(r) => (**r).clone(),
        }
    }

    /// `(n, d)` when the value has the small form.
    pub fn small(&self) -> Option<(i64, i64)> {
        match self.0 {
            Repr::Small { n, d } => Some((n, d)),
            Repr::Big(_) => None,
        }
    }

    pub fn is_zero(&self) -> bool {
        matches!(self.0, Repr::Small { n: 0, .. })
    }

    pub fn is_one(&self) -> bool {
        matches!(self.0, Repr::Small { n: 1, d: 1 })
    }

    pub fn is_negative(&self) -> bool {
        match &self.0 {
            Repr::Small { n, .. } => *n < 0,
            Repr::Big(r) => r.is_negative(),
        }
    }

    pub fn abs(&self) -> Q {
        if self.is_negative() { self.neg() } else { self.clone() }
    }

    pub fn neg(&self) -> Q {
        match &self.0 {
            // `n ≠ i64::MIN`, so `−n` fits and keeps the form canonical.
            Repr::Small { n, d } => Q(Repr::Small { n: -n, d: *d }),
            Repr::Big(r) => Q::from_big(-(**r).clone()),
        }
    }

    pub fn add(&self, o: &Q) -> Q {
        match (&self.0, &o.0) {
            (Repr::Small { n: a, d: 1 }, Repr::Small { n: c, d: 1 }) => {
                Q::ratio(i128::from(*a) + i128::from(*c), 1)
            }
            (Repr::Small { n: a, d: b }, Repr::Small { n: c, d }) => {
                let (a, b, c, d) = (i128::from(*a), i128::from(*b), i128::from(*c), i128::from(*d));
                // |a·d|, |c·b| < 2¹²⁶: neither the products nor their sum overflow.
                Q::ratio(a * d + c * b, b * d)
            }
            _ => Q::from_big(self.to_big() + o.to_big()),
        }
    }

    pub fn sub(&self, o: &Q) -> Q {
        self.add(&o.neg())
    }

    pub fn mul(&self, o: &Q) -> Q {
        match (&self.0, &o.0) {
            (Repr::Small { n: a, d: b }, Repr::Small { n: c, d }) => {
                Q::ratio(i128::from(*a) * i128::from(*c), i128::from(*b) * i128::from(*d))
            }
            _ => Q::from_big(self.to_big() * o.to_big()),
        }
    }

    /// `self / o`, `None` when `o` is zero.
    pub fn div(&self, o: &Q) -> Option<Q> {
        if o.is_zero() {
            return None;
        }
        Some(Q::from_big(self.to_big() / o.to_big()))
    }
}

impl fmt::Display for Q {
    /// As `BigRational` shows it: `n` for an integer, else `n/d`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Repr::Small { n, d: 1 } => write!(f, "{n}"),
            Repr::Small { n, d } => write!(f, "{n}/{d}"),
            Repr::Big(r) => write!(f, "{r}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_traits::{One, Signed, Zero};

    fn big(n: i128, d: i128) -> BigRational {
        BigRational::new(BigInt::from(n), BigInt::from(d))
    }

    #[test]
    fn agrees_with_bigrational_across_the_overflow_boundary() {
        let edges: Vec<i128> = vec![
            0,
            1,
            -1,
            2,
            3,
            -7,
            i128::from(i64::MAX),
            i128::from(i64::MAX) - 1,
            i128::from(i64::MIN),
            i128::from(i64::MIN) + 1,
            1 << 40,
            -(1 << 62),
            (1 << 63) + 5,
        ];
        let mut values = Vec::new();
        for &n in &edges {
            for &d in &[1i128, 2, 3, 6, i128::from(i64::MAX), 1 << 62, (1 << 64) + 1] {
                values.push(big(n, d));
            }
        }
        for x in &values {
            let qx = Q::from_big(x.clone());
            assert_eq!(qx.to_big(), *x);
            assert_eq!(qx.to_string(), x.to_string());
            assert_eq!(qx.neg().to_big(), -x.clone());
            assert_eq!(qx.is_negative(), x.is_negative());
            assert_eq!(qx.is_zero(), x.is_zero());
            assert_eq!(qx.is_one(), x.is_one());
            for y in &values {
                let qy = Q::from_big(y.clone());
                // Canonical: equal values, equal representations, whichever way they were built.
                assert_eq!(qx.add(&qy), Q::from_big(x + y));
                assert_eq!(qx.sub(&qy), Q::from_big(x - y));
                assert_eq!(qx.mul(&qy), Q::from_big(x * y));
                assert_eq!(qx.add(&qy).to_big(), x + y);
                assert_eq!(qx.mul(&qy).to_big(), x * y);
                if !y.is_zero() {
                    assert_eq!(qx.div(&qy).unwrap().to_big(), x / y);
                }
                assert_eq!(qx == qy, x == y);
            }
        }
        assert_eq!(Q::int(i64::MIN).to_big(), big(i128::from(i64::MIN), 1));
        assert!(Q::int(5).div(&Q::zero()).is_none());
    }
}
