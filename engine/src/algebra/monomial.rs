//! Power products: [`Var`] (a variable index), [`Monomial`] (a dense exponent vector) and the
//! graded reverse lexicographic order the whole engine uses.

use std::cmp::Ordering;
use std::fmt;

use smallvec::SmallVec;

/// A variable, as an index into a table the caller owns.
///
/// A smaller index is a larger variable in the monomial order, so callers choose the order by
/// choosing the indices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Var(pub u16);

/// A power product `x0^e0 · x1^e1 · …` with one byte per exponent.
///
/// Exponents are stored densely because the engine's polynomials have few variables, and inline
/// up to 16 of them so that monomial arithmetic does not allocate. Trailing zero exponents are
/// always trimmed, so equal monomials have equal vectors and the derived `Eq`/`Hash` are
/// structural; the cached total degree is a function of the vector, so it keeps them consistent.
///
/// The order ([`Ord`]) is graded reverse lexicographic with `Var(0) > Var(1) > …`: the larger
/// total degree wins; on a tie, the monomial with the *smaller* exponent in the last variable
/// where they differ is the larger. In degree 2 with three variables:
/// `q0² > q0q1 > q1² > q0q2 > q1q2 > q2²`.
///
/// Products require every exponent to stay ≤ 255: callers bound degrees first (the polynomial
/// layer checks `max_degree ≤ 255` before multiplying), and [`Monomial::checked_mul`] is there
/// for everyone else.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Monomial {
    exps: SmallVec<[u8; 16]>,
    degree: u32,
}

impl Monomial {
    fn from_vec(mut exps: SmallVec<[u8; 16]>) -> Monomial {
        while exps.last() == Some(&0) {
            exps.pop();
        }
        let degree = exps.iter().fold(0u32, |d, &e| d.saturating_add(u32::from(e)));
        Monomial { exps, degree }
    }

    /// Builds from 16 exponents packed little-endian in a `u128` (byte `i` is the exponent of
    /// `Var(i)`), whose total degree is already known.
    #[inline]
    pub(crate) fn from_packed(exps: u128, degree: u32) -> Monomial {
        let len = 16 - (exps.leading_zeros() / 8) as usize;
        let m = Monomial { exps: SmallVec::from_buf_and_len(exps.to_le_bytes(), len), degree };
        debug_assert!(m.is_canonical());
        m
    }

    /// The empty product, 1.
    #[inline]
    pub fn one() -> Monomial {
        Monomial { exps: SmallVec::new(), degree: 0 }
    }

    /// The variable `v` itself.
    pub fn var(v: Var) -> Monomial {
        Monomial::var_pow(v, 1)
    }

    /// `v^e` (1 when `e == 0`).
    pub fn var_pow(v: Var, e: u8) -> Monomial {
        if e == 0 {
            return Monomial::one();
        }
        let i = usize::from(v.0);
        let mut exps: SmallVec<[u8; 16]> = SmallVec::from_elem(0, i + 1);
        exps[i] = e;
        Monomial { exps, degree: u32::from(e) }
    }

    /// The monomial with exponent `exps[i]` on `Var(i)` (trailing zeros allowed).
    ///
    /// Only indices up to 65535 can be named by a [`Var`]; exponents beyond are kept (so the
    /// value is faithful) but [`Monomial::vars`] does not list them.
    pub fn from_exps(exps: &[u8]) -> Monomial {
        Monomial::from_vec(SmallVec::from_slice(exps))
    }

    /// The exponent vector, without trailing zeros.
    #[inline]
    pub fn exps(&self) -> &[u8] {
        &self.exps
    }

    /// The exponent of `v`.
    #[inline]
    pub fn exp(&self, v: Var) -> u8 {
        self.exps.get(usize::from(v.0)).copied().unwrap_or(0)
    }

    /// Total degree (the sum of the exponents).
    #[inline]
    pub fn degree(&self) -> u32 {
        self.degree
    }

    /// Whether this is 1.
    #[inline]
    pub fn is_one(&self) -> bool {
        self.exps.is_empty()
    }

    /// The product, or `None` if some exponent would exceed 255.
    pub fn checked_mul(&self, other: &Monomial) -> Option<Monomial> {
        let (long, short) = if self.exps.len() >= other.exps.len() { (self, other) } else { (other, self) };
        let mut exps = long.exps.clone();
        for (e, &s) in exps.iter_mut().zip(short.exps.iter()) {
            *e = e.checked_add(s)?;
        }
        // No trailing zeros can appear: the longer vector's last entry only grows.
        Some(Monomial { exps, degree: self.degree.saturating_add(other.degree) })
    }

    /// The product.
    ///
    /// Requires every exponent sum to fit in a `u8` (guaranteed when the total degrees add up
    /// to at most 255, which is what the engine's degree limit enforces before any product).
    ///
    /// # Panics
    ///
    /// If an exponent sum exceeds 255, in every build: a wrapped or saturated exponent would be
    /// a silently wrong result. Use [`Monomial::checked_mul`] where the bound is not known.
    pub fn mul(&self, other: &Monomial) -> Monomial {
        match self.checked_mul(other) {
            Some(m) => m,
            None => {
                panic!("monomial exponent above 255: callers must bound degrees before multiplying")
            }
        }
    }

    /// Whether `self` divides `other`.
    pub fn divides(&self, other: &Monomial) -> bool {
        self.degree <= other.degree
            && self.exps.len() <= other.exps.len()
            && self.exps.iter().zip(other.exps.iter()).all(|(a, b)| a <= b)
    }

    /// `self / other` when `other` divides `self`.
    pub fn div(&self, other: &Monomial) -> Option<Monomial> {
        if !other.divides(self) {
            return None;
        }
        let mut exps = self.exps.clone();
        for (e, &o) in exps.iter_mut().zip(other.exps.iter()) {
            *e -= o;
        }
        let mut m = Monomial::from_vec(exps);
        m.degree = self.degree - other.degree;
        Some(m)
    }

    /// Least common multiple (exponent-wise maximum).
    pub fn lcm(&self, other: &Monomial) -> Monomial {
        let (long, short) = if self.exps.len() >= other.exps.len() { (self, other) } else { (other, self) };
        let mut exps = long.exps.clone();
        for (e, &s) in exps.iter_mut().zip(short.exps.iter()) {
            *e = (*e).max(s);
        }
        Monomial::from_vec(exps)
    }

    /// Greatest common divisor (exponent-wise minimum).
    pub fn gcd(&self, other: &Monomial) -> Monomial {
        let exps = self.exps.iter().zip(other.exps.iter()).map(|(&a, &b)| a.min(b)).collect();
        Monomial::from_vec(exps)
    }

    /// Whether `self` and `other` share no variable.
    pub fn is_coprime(&self, other: &Monomial) -> bool {
        self.exps.iter().zip(other.exps.iter()).all(|(&a, &b)| a == 0 || b == 0)
    }

    /// The variables with a nonzero exponent, in index order.
    pub fn vars(&self) -> impl Iterator<Item = (Var, u8)> + '_ {
        self.exps
            .iter()
            .enumerate()
            .filter(|&(_, &e)| e > 0)
            .map_while(|(i, &e)| u16::try_from(i).ok().map(|i| (Var(i), e)))
    }

    /// The same monomial with the exponent of `v` replaced by `e`.
    pub(crate) fn with_exp(&self, v: Var, e: u8) -> Monomial {
        let i = usize::from(v.0);
        let mut exps = self.exps.clone();
        if i >= exps.len() {
            if e == 0 {
                return self.clone();
            }
            exps.resize(i + 1, 0);
        }
        exps[i] = e;
        Monomial::from_vec(exps)
    }

    /// Whether the private invariants hold (trimmed vector, consistent degree cache).
    pub(crate) fn is_canonical(&self) -> bool {
        self.exps.last() != Some(&0)
            && self.degree == self.exps.iter().fold(0u32, |d, &e| d.saturating_add(u32::from(e)))
    }
}

impl Ord for Monomial {
    fn cmp(&self, other: &Monomial) -> Ordering {
        self.degree.cmp(&other.degree).then_with(|| {
            let (a, b) = (&self.exps, &other.exps);
            // Past the shorter vector the shorter one has zeros, which is the smaller exponent.
            let n = a.len().min(b.len());
            match a.len().cmp(&b.len()) {
                Ordering::Less => {
                    if b[n..].iter().any(|&e| e != 0) {
                        return Ordering::Greater;
                    }
                }
                Ordering::Greater => {
                    if a[n..].iter().any(|&e| e != 0) {
                        return Ordering::Less;
                    }
                }
                Ordering::Equal => {}
            }
            for i in (0..n).rev() {
                if a[i] != b[i] {
                    return b[i].cmp(&a[i]);
                }
            }
            Ordering::Equal
        })
    }
}

impl PartialOrd for Monomial {
    fn partial_cmp(&self, other: &Monomial) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl fmt::Debug for Monomial {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_one() {
            return f.write_str("1");
        }
        let mut first = true;
        for (i, &e) in self.exps.iter().enumerate() {
            if e == 0 {
                continue;
            }
            if !first {
                f.write_str("*")?;
            }
            first = false;
            write!(f, "q{i}")?;
            if e > 1 {
                write!(f, "^{e}")?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(e: &[u8]) -> Monomial {
        Monomial::from_exps(e)
    }

    /// Checks the listed monomials are in strictly descending grevlex order, pairwise.
    fn check_descending(ms: &[&[u8]]) {
        for (i, a) in ms.iter().enumerate() {
            for (j, b) in ms.iter().enumerate() {
                assert_eq!(m(a).cmp(&m(b)), j.cmp(&i), "{a:?} vs {b:?}");
                assert_eq!(m(a).partial_cmp(&m(b)), Some(j.cmp(&i)));
            }
        }
    }

    #[test]
    fn documented_degree_two_order() {
        // q0² > q0q1 > q1² > q0q2 > q1q2 > q2²
        check_descending(&[&[2], &[1, 1], &[0, 2], &[1, 0, 1], &[0, 1, 1], &[0, 0, 2]]);
    }

    #[test]
    fn graded_first_then_reverse_lex() {
        check_descending(&[&[0, 0, 0, 3], &[2, 0, 0], &[0, 0, 0, 2], &[1], &[0, 1], &[0, 0, 0, 0, 1], &[]]);
        // Degree 3 in two variables, and a grevlex-vs-lex distinction: x0x2² vs x1³.
        check_descending(&[&[3], &[2, 1], &[1, 2], &[0, 3]]);
        check_descending(&[&[0, 3, 0], &[1, 0, 2]]);
    }

    #[test]
    fn canonical_trimming() {
        assert_eq!(m(&[1, 0, 0]), m(&[1]));
        assert_eq!(m(&[1, 0, 0]).exps(), &[1]);
        assert_eq!(m(&[0, 0]), Monomial::one());
        assert!(m(&[0, 0]).is_one());
        assert_eq!(Monomial::var_pow(Var(3), 0), Monomial::one());
        assert_eq!(Monomial::var_pow(Var(2), 4).exps(), &[0, 0, 4]);
        assert_eq!(Monomial::var(Var(1)), m(&[0, 1]));
        assert!(m(&[3, 0, 2, 0]).is_canonical());
    }

    #[test]
    fn accessors() {
        let a = m(&[2, 0, 3]);
        assert_eq!(a.degree(), 5);
        assert_eq!(a.exp(Var(0)), 2);
        assert_eq!(a.exp(Var(1)), 0);
        assert_eq!(a.exp(Var(2)), 3);
        assert_eq!(a.exp(Var(200)), 0);
        assert_eq!(a.vars().collect::<Vec<_>>(), vec![(Var(0), 2), (Var(2), 3)]);
        assert_eq!(Monomial::one().vars().count(), 0);
        assert_eq!(format!("{a:?}"), "q0^2*q2^3");
        assert_eq!(format!("{:?}", Monomial::one()), "1");
    }

    /// (a, b, a·b, lcm, gcd)
    type Case<'a> = (&'a [u8], &'a [u8], Option<&'a [u8]>, &'a [u8], &'a [u8]);

    #[test]
    fn arithmetic() {
        let cases: &[Case] = &[
            (&[1, 2], &[0, 1, 3], Some(&[1, 3, 3]), &[1, 2, 3], &[0, 1]),
            (&[], &[4], Some(&[4]), &[4], &[]),
            (&[2, 0, 1], &[0, 5], Some(&[2, 5, 1]), &[2, 5, 1], &[]),
            (&[200], &[55], Some(&[255]), &[200], &[55]),
            (&[200], &[56], None, &[200], &[56]),
            (&[0, 255], &[0, 1], None, &[0, 255], &[0, 1]),
        ];
        for &(a, b, prod, lcm, gcd) in cases {
            let (a, b) = (m(a), m(b));
            assert_eq!(a.checked_mul(&b), prod.map(m));
            assert_eq!(b.checked_mul(&a), prod.map(m));
            if let Some(p) = prod {
                let p = m(p);
                assert_eq!(a.mul(&b), p);
                assert!(a.mul(&b).is_canonical());
                assert_eq!(p.div(&a), Some(b.clone()));
                assert_eq!(p.div(&b), Some(a.clone()));
                assert!(a.divides(&p) && b.divides(&p));
                assert!(p.div(&b).unwrap().is_canonical());
            }
            assert_eq!(a.lcm(&b), m(lcm));
            assert_eq!(a.gcd(&b), m(gcd));
            assert!(a.lcm(&b).is_canonical() && a.gcd(&b).is_canonical());
            assert_eq!(a.is_coprime(&b), a.gcd(&b).is_one());
        }
    }

    #[test]
    fn divisibility() {
        let cases: &[(&[u8], &[u8], bool)] = &[
            (&[], &[], true),
            (&[], &[1], true),
            (&[1], &[], false),
            (&[1, 1], &[2, 1], true),
            (&[1, 1], &[2], false),
            (&[0, 0, 1], &[5, 5], false),
            (&[2, 3], &[2, 3], true),
        ];
        for &(a, b, want) in cases {
            assert_eq!(m(a).divides(&m(b)), want, "{a:?} | {b:?}");
            assert_eq!(m(b).div(&m(a)).is_some(), want);
        }
        assert_eq!(m(&[1, 1]).div(&m(&[1, 1])), Some(Monomial::one()));
        assert_eq!(m(&[2, 1]).div(&m(&[0, 1])), Some(m(&[2])));
    }
}
