//! A naive exact polynomial over ℚ keyed by symbol *names*, for the independent re-checker.
//!
//! Nothing here is shared with the engine's `algebra` module: a monomial is a sorted list of
//! `(name, exponent)` pairs (exponents ≥ 1, names distinct), a polynomial is a map from monomials
//! to nonzero rational coefficients. Every operation rebuilds that canonical form, so two
//! polynomials are equal exactly when their maps are equal, and "is zero" is "the map is empty".
//! It is slow and obviously correct; the symbols stand for real numbers.

use std::collections::{BTreeMap, HashMap};
use std::fmt;
use std::rc::Rc;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

/// A monomial: `(name, exponent)` pairs sorted by name, every exponent ≥ 1 (the empty list is 1).
pub type Monomial = Vec<(Rc<str>, u32)>;

/// An exact polynomial in named real symbols. Canonical: no zero coefficient is stored.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct NPoly {
    terms: BTreeMap<Monomial, BigRational>,
}

/// The product of two monomials: exponents of equal names add.
fn mono_mul(a: &Monomial, b: &Monomial) -> Monomial {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].0.cmp(&b[j].0) {
            std::cmp::Ordering::Less => {
                out.push(a[i].clone());
                i += 1;
            }
            std::cmp::Ordering::Greater => {
                out.push(b[j].clone());
                j += 1;
            }
            std::cmp::Ordering::Equal => {
                out.push((a[i].0.clone(), a[i].1 + b[j].1));
                i += 1;
                j += 1;
            }
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}

impl NPoly {
    pub fn zero() -> NPoly {
        NPoly::default()
    }

    pub fn one() -> NPoly {
        NPoly::constant(BigRational::one())
    }

    pub fn constant(c: BigRational) -> NPoly {
        let mut p = NPoly::zero();
        p.add_term(Vec::new(), c);
        p
    }

    pub fn integer(n: i64) -> NPoly {
        NPoly::constant(BigRational::from_integer(BigInt::from(n)))
    }

    /// The symbol `name` itself.
    pub fn var(name: &str) -> NPoly {
        let mut p = NPoly::zero();
        p.add_term(vec![(Rc::from(name), 1)], BigRational::one());
        p
    }

    /// `c · m` for a monomial given as a list of `(name, exponent)` in any order.
    pub fn term(c: BigRational, factors: &[(&str, u32)]) -> NPoly {
        let mut p = NPoly::one();
        for &(name, e) in factors {
            p = p.mul(&NPoly::var(name).pow(e));
        }
        p.scale(&c)
    }

    /// `c · m` for a canonical monomial (sorted names, exponents ≥ 1).
    pub fn from_term(m: Monomial, c: BigRational) -> NPoly {
        debug_assert!(m.windows(2).all(|w| w[0].0 < w[1].0) && m.iter().all(|t| t.1 > 0));
        let mut p = NPoly::zero();
        p.add_term(m, c);
        p
    }

    /// Adds `c · m` in place, keeping the form canonical.
    fn add_term(&mut self, m: Monomial, c: BigRational) {
        if c.is_zero() {
            return;
        }
        match self.terms.entry(m) {
            std::collections::btree_map::Entry::Vacant(v) => {
                v.insert(c);
            }
            std::collections::btree_map::Entry::Occupied(mut o) => {
                *o.get_mut() += c;
                if o.get().is_zero() {
                    o.remove();
                }
            }
        }
    }

    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The constant value, if the polynomial has no symbol.
    pub fn as_constant(&self) -> Option<BigRational> {
        match self.terms.len() {
            0 => Some(BigRational::zero()),
            1 => self.terms.get(&Vec::new()).cloned(),
            _ => None,
        }
    }

    /// The terms, monomials in ascending order.
    pub fn terms(&self) -> impl Iterator<Item = (&Monomial, &BigRational)> {
        self.terms.iter()
    }

    /// The number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Every symbol name that occurs.
    pub fn names(&self) -> Vec<Rc<str>> {
        let mut out: Vec<Rc<str>> = self.terms.keys().flatten().map(|(n, _)| n.clone()).collect();
        out.sort();
        out.dedup();
        out
    }

    pub fn add(&self, other: &NPoly) -> NPoly {
        let mut out = self.clone();
        for (m, c) in &other.terms {
            out.add_term(m.clone(), c.clone());
        }
        out
    }

    pub fn neg(&self) -> NPoly {
        NPoly { terms: self.terms.iter().map(|(m, c)| (m.clone(), -c)).collect() }
    }

    pub fn sub(&self, other: &NPoly) -> NPoly {
        self.add(&other.neg())
    }

    pub fn scale(&self, c: &BigRational) -> NPoly {
        if c.is_zero() {
            return NPoly::zero();
        }
        if c.is_one() {
            return self.clone();
        }
        NPoly { terms: self.terms.iter().map(|(m, k)| (m.clone(), k * c)).collect() }
    }

    pub fn mul(&self, other: &NPoly) -> NPoly {
        // A constant factor (most denominators are 1) only scales.
        if let Some(c) = other.as_constant() {
            return self.scale(&c);
        }
        if let Some(c) = self.as_constant() {
            return other.scale(&c);
        }
        let mut out = NPoly::zero();
        for (ma, ca) in &self.terms {
            for (mb, cb) in &other.terms {
                out.add_term(mono_mul(ma, mb), ca * cb);
            }
        }
        out
    }

    /// `self^e` (`self^0` = 1, also for the zero polynomial).
    pub fn pow(&self, e: u32) -> NPoly {
        let mut out = NPoly::one();
        for _ in 0..e {
            out = out.mul(self);
        }
        out
    }

    /// The value at a point; a symbol without a value is an error naming it.
    pub fn eval(&self, point: &HashMap<String, BigRational>) -> Result<BigRational, String> {
        let mut sum = BigRational::zero();
        for (m, c) in &self.terms {
            let mut t = c.clone();
            for (name, e) in m {
                let Some(x) = point.get(&**name) else {
                    return Err(format!("the point gives no value for `{name}`"));
                };
                t *= num_traits::pow(x.clone(), *e as usize);
            }
            sum += t;
        }
        Ok(sum)
    }
}

impl fmt::Display for NPoly {
    /// `2*q0^2*q1 - 1/2*x'0 + 3`, highest monomials (in map order) first; `0` for zero.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.terms.is_empty() {
            return f.write_str("0");
        }
        for (n, (m, c)) in self.terms.iter().rev().enumerate() {
            let neg = c.is_negative();
            match (n, neg) {
                (0, true) => f.write_str("-")?,
                (0, false) => {}
                (_, true) => f.write_str(" - ")?,
                (_, false) => f.write_str(" + ")?,
            }
            let a = c.abs();
            let factors: Vec<String> = m
                .iter()
                .map(|(name, e)| if *e == 1 { name.to_string() } else { format!("{name}^{e}") })
                .collect();
            if m.is_empty() {
                write!(f, "{a}")?;
            } else if a.is_one() {
                f.write_str(&factors.join("*"))?;
            } else {
                write!(f, "{a}*{}", factors.join("*"))?;
            }
        }
        Ok(())
    }
}

impl serde::Serialize for NPoly {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(BigInt::from(n), BigInt::from(d))
    }

    fn x() -> NPoly {
        NPoly::var("x")
    }
    fn y() -> NPoly {
        NPoly::var("y")
    }

    #[test]
    fn canonical_form_has_no_zero_terms() {
        let p = x().add(&y()).sub(&x());
        assert_eq!(p, y());
        assert_eq!(p.len(), 1);
        assert!(x().sub(&x()).is_zero());
        assert!(x().scale(&q(0, 1)).is_zero());
        assert_eq!(NPoly::integer(0), NPoly::zero());
    }

    #[test]
    fn products_combine_equal_names() {
        // (x + y)(x − y) = x² − y²
        let p = x().add(&y()).mul(&x().sub(&y()));
        assert_eq!(p, x().pow(2).sub(&y().pow(2)));
        // (x + y)² = x² + 2xy + y², with the monomial xy built in either order
        let s = x().add(&y()).pow(2);
        let two_xy = NPoly::term(q(2, 1), &[("y", 1), ("x", 1)]);
        assert_eq!(s, x().pow(2).add(&two_xy).add(&y().pow(2)));
        assert_eq!(x().pow(0), NPoly::one());
        assert_eq!(NPoly::zero().pow(0), NPoly::one());
        assert!(NPoly::zero().pow(3).is_zero());
    }

    #[test]
    fn evaluation_is_exact_and_needs_every_name() {
        let p = x().pow(2).scale(&q(1, 2)).sub(&y()).add(&NPoly::integer(3));
        let point: HashMap<String, BigRational> = [("x".into(), q(2, 3)), ("y".into(), q(-1, 5))].into();
        // (4/9)/2 + 1/5 + 3
        assert_eq!(p.eval(&point).unwrap(), q(2, 9) + q(1, 5) + q(3, 1));
        let partial: HashMap<String, BigRational> = [("x".into(), q(1, 1))].into();
        assert!(p.eval(&partial).unwrap_err().contains("`y`"));
    }

    #[test]
    fn display_is_readable() {
        let p = NPoly::term(q(-2, 1), &[("q0", 1), ("q3", 1)]).add(&NPoly::term(q(1, 2), &[("x'1", 2)]));
        let s = p.to_string();
        assert!(s.contains("2*q0*q3") && s.contains("1/2*x'1^2"), "{s}");
        assert_eq!(NPoly::zero().to_string(), "0");
        assert_eq!(NPoly::integer(-3).to_string(), "-3");
        assert_eq!(x().sub(&NPoly::one()).to_string(), "x - 1");
        assert_eq!(serde_json::to_string(&x().neg()).unwrap(), "\"-x\"");
    }

    #[test]
    fn names_and_constants() {
        let p = x().mul(&y()).add(&x());
        assert_eq!(p.names(), vec![Rc::from("x"), Rc::from("y")]);
        assert_eq!(NPoly::integer(5).as_constant(), Some(q(5, 1)));
        assert_eq!(NPoly::zero().as_constant(), Some(q(0, 1)));
        assert_eq!(p.as_constant(), None);
    }
}
