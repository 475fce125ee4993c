//! Canonical multivariate polynomials over ℚ: [`Poly`], its ring operations (with the
//! limit-checked [`Poly::checked_mul`] / [`Poly::checked_pow`] and their [`LimitExceeded`]),
//! evaluation and substitution, and text rendering in the three [`PolyStyle`]s.

use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

use super::monomial::{Monomial, Var};
use super::product::{Packing, mul_packed};
use super::rational::Rational;

/// A polynomial with rational coefficients, always in canonical form.
///
/// Terms are kept sorted by the monomial order, leading term first, with no zero coefficients
/// and no repeated monomials. Because the form is unique, equality and hashing are structural,
/// and "is this identity true" is "is this difference `is_zero()`".
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Poly {
    terms: Vec<(Monomial, Rational)>,
}

/// Which limit a checked product would break, and by how much; reported to the user.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LimitExceeded {
    /// The product's total degree would be `needed`; `limit` is the bound in force (never above
    /// 255, the widest exponent a monomial stores).
    Degree {
        /// The bound in force.
        limit: u32,
        /// The degree the product would have.
        needed: u32,
    },
    /// A coefficient of the product could need `needed` bits (numerator and denominator);
    /// `limit` is the bound in force.
    Bits {
        /// The bound in force.
        limit: u64,
        /// The bits a coefficient could need.
        needed: u64,
    },
    /// Expanding the product would form `needed` term products (an upper bound on its size).
    Terms {
        /// The bound in force.
        limit: usize,
        /// The number of term products the expansion would form.
        needed: usize,
    },
    /// The file's work allowance ([`crate::work`]) does not cover the product.
    FileWork {
        /// The allowance of the file.
        limit: u64,
    },
}

impl LimitExceeded {
    /// The name of the limit (as in `Limits::NAMES`).
    pub fn name(&self) -> &'static str {
        match self {
            LimitExceeded::Degree { .. } => "max_degree",
            LimitExceeded::Bits { .. } => "max_constant_bits",
            LimitExceeded::Terms { .. } => "max_terms",
            LimitExceeded::FileWork { .. } => "max_file_work",
        }
    }
}

/// What was too large, naming the limit and its value (the hint for raising it is
/// `Limits::how_to_raise(self.name())`).
impl fmt::Display for LimitExceeded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LimitExceeded::Degree { limit, needed } => {
                write!(f, "this product has degree {needed}, more than the limit `max_degree` = {limit}")
            }
            LimitExceeded::Bits { limit, needed } => write!(
                f,
                "this product's coefficients could need {needed} bits, more than the limit `max_constant_bits` = {limit}"
            ),
            LimitExceeded::Terms { limit, needed } => write!(
                f,
                "this product would have up to {needed} terms, more than the limit `max_terms` = {limit} (a term in symbols past the 63rd counts as more than one)"
            ),
            LimitExceeded::FileWork { limit } => write!(
                f,
                "this product is past the work allowance of the whole file, {limit} units (limit `max_file_work`)"
            ),
        }
    }
}

/// How [`Poly::display`] renders coefficients, exponents, signs and products.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolyStyle {
    /// `q0^2 + 2*q1*q2 - 1/2*q3 - 1`
    Ascii,
    /// `q0² + 2 q1 q2 − (1/2) q3 − 1`
    Unicode,
    /// `q_0^{2} + 2 q_1 q_2 - \frac{1}{2} q_3 - 1`
    Latex,
}

pub(super) type Term = (Monomial, Rational);

/// Merges two canonical term lists into `a + b` (or `a − b`).
fn merge_terms(a: &[Term], b: &[Term], negate_b: bool) -> Vec<Term> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].0.cmp(&b[j].0) {
            Ordering::Greater => {
                out.push(a[i].clone());
                i += 1;
            }
            Ordering::Less => {
                let c = if negate_b { -&b[j].1 } else { b[j].1.clone() };
                out.push((b[j].0.clone(), c));
                j += 1;
            }
            Ordering::Equal => {
                let c = if negate_b { &a[i].1 - &b[j].1 } else { &a[i].1 + &b[j].1 };
                if !c.is_zero() {
                    out.push((a[i].0.clone(), c));
                }
                i += 1;
                j += 1;
            }
        }
    }
    out.extend_from_slice(&a[i..]);
    if negate_b {
        out.extend(b[j..].iter().map(|(m, c)| (m.clone(), -c)));
    } else {
        out.extend_from_slice(&b[j..]);
    }
    out
}

/// Appends the sum of two descending streams of terms (each with distinct monomials) to `out`,
/// moving the terms rather than cloning them; equal monomials are added and zero sums dropped.
pub(crate) fn merge_into(
    out: &mut Vec<Term>,
    a: impl IntoIterator<Item = Term>,
    b: impl IntoIterator<Item = Term>,
) {
    let (mut a, mut b) = (a.into_iter(), b.into_iter());
    let (mut x, mut y) = (a.next(), b.next());
    loop {
        match (x, y) {
            (Some(s), Some(t)) => match s.0.cmp(&t.0) {
                Ordering::Greater => {
                    out.push(s);
                    (x, y) = (a.next(), Some(t));
                }
                Ordering::Less => {
                    out.push(t);
                    (x, y) = (Some(s), b.next());
                }
                Ordering::Equal => {
                    let c = &s.1 + &t.1;
                    if !c.is_zero() {
                        out.push((s.0, c));
                    }
                    (x, y) = (a.next(), b.next());
                }
            },
            (Some(s), None) => {
                out.push(s);
                out.extend(a);
                return;
            }
            (None, Some(t)) => {
                out.push(t);
                out.extend(b);
                return;
            }
            (None, None) => return,
        }
    }
}

impl Poly {
    /// Wraps terms that are already canonical.
    pub(crate) fn from_canonical(terms: Vec<Term>) -> Poly {
        let p = Poly { terms };
        debug_assert!(p.is_canonical(), "non-canonical terms: {p:?}");
        p
    }

    /// 0.
    pub fn zero() -> Poly {
        Poly { terms: Vec::new() }
    }

    /// 1.
    pub fn one() -> Poly {
        Poly::constant(Rational::one())
    }

    /// The constant `c`.
    pub fn constant(c: Rational) -> Poly {
        Poly::term(Monomial::one(), c)
    }

    /// The variable `v`.
    pub fn var(v: Var) -> Poly {
        Poly::term(Monomial::var(v), Rational::one())
    }

    /// The single term `c·m`.
    pub fn term(m: Monomial, c: Rational) -> Poly {
        if c.is_zero() { Poly::zero() } else { Poly::from_canonical(vec![(m, c)]) }
    }

    /// The sum of the given terms, in any order, with repeats and zeros allowed.
    pub fn from_terms(mut terms: Vec<Term>) -> Poly {
        terms.sort_unstable_by(|a, b| b.0.cmp(&a.0));
        let mut out: Vec<Term> = Vec::with_capacity(terms.len());
        for (m, c) in terms {
            match out.last_mut() {
                Some((lm, lc)) if *lm == m => *lc += &c,
                _ => {
                    if out.last().is_some_and(|(_, lc)| lc.is_zero()) {
                        out.pop();
                    }
                    out.push((m, c));
                }
            }
        }
        if out.last().is_some_and(|(_, lc)| lc.is_zero()) {
            out.pop();
        }
        Poly::from_canonical(out)
    }

    /// The terms, leading term first.
    pub fn terms(&self) -> &[(Monomial, Rational)] {
        &self.terms
    }

    /// The largest coefficient size, in bits of numerator plus denominator.
    pub fn max_coefficient_bits(&self) -> u64 {
        self.terms.iter().map(|(_, c)| c.bits()).max().unwrap_or(0)
    }

    /// Number of terms.
    #[allow(clippy::len_without_is_empty)] // the empty polynomial is `is_zero`
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// Whether this is 0.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The value when the polynomial is constant (0 included).
    pub fn as_constant(&self) -> Option<Rational> {
        match self.terms.as_slice() {
            [] => Some(Rational::zero()),
            [(m, c)] if m.is_one() => Some(c.clone()),
            _ => None,
        }
    }

    /// The leading (largest) monomial and its coefficient; `None` for 0.
    pub fn leading(&self) -> Option<(&Monomial, &Rational)> {
        self.terms.first().map(|(m, c)| (m, c))
    }

    /// Total degree (0 for 0). The order is graded, so it is the leading monomial's degree.
    pub fn total_degree(&self) -> u32 {
        self.terms.first().map_or(0, |(m, _)| m.degree())
    }

    /// The largest exponent of `v`.
    pub fn degree_in(&self, v: Var) -> u32 {
        self.terms.iter().map(|(m, _)| u32::from(m.exp(v))).max().unwrap_or(0)
    }

    /// The variables that occur, sorted and distinct.
    pub fn vars(&self) -> Vec<Var> {
        let mut seen: Vec<bool> = Vec::new();
        for (m, _) in &self.terms {
            for (v, _) in m.vars() {
                let i = usize::from(v.0);
                if seen.len() <= i {
                    seen.resize(i + 1, false);
                }
                seen[i] = true;
            }
        }
        seen.iter().enumerate().filter(|&(_, &s)| s).map(|(i, _)| Var(i as u16)).collect()
    }

    /// The occurring variable with the largest index.
    pub fn max_var(&self) -> Option<Var> {
        self.vars().last().copied()
    }

    /// Whether the invariants hold: strictly descending monomials, no zero coefficient,
    /// canonical monomials. Always true; public so that tests can say so.
    pub fn is_canonical(&self) -> bool {
        self.terms.iter().all(|(m, c)| !c.is_zero() && m.is_canonical())
            && self.terms.windows(2).all(|w| w[0].0 > w[1].0)
    }

    /// self + other.
    #[allow(clippy::should_implement_trait)] // the operator impls delegate here
    pub fn add(&self, other: &Poly) -> Poly {
        Poly::from_canonical(merge_terms(&self.terms, &other.terms, false))
    }

    /// self − other.
    #[allow(clippy::should_implement_trait)]
    pub fn sub(&self, other: &Poly) -> Poly {
        Poly::from_canonical(merge_terms(&self.terms, &other.terms, true))
    }

    /// −self.
    #[allow(clippy::should_implement_trait)]
    pub fn neg(&self) -> Poly {
        Poly::from_canonical(self.terms.iter().map(|(m, c)| (m.clone(), -c)).collect())
    }

    /// c·self.
    pub fn scale(&self, c: &Rational) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        Poly::from_canonical(self.terms.iter().map(|(m, k)| (m.clone(), k * c)).collect())
    }

    /// self divided by its leading coefficient (0 stays 0), the representative of its
    /// associates that bases and comparisons use.
    pub fn monic(&self) -> Poly {
        match self.leading() {
            None => Poly::zero(),
            Some((_, c)) if c.is_one() => self.clone(),
            Some((_, c)) => match c.recip() {
                Some(r) => self.scale(&r),
                None => Poly::zero(), // unreachable: coefficients are nonzero
            },
        }
    }

    /// c·m·self.
    ///
    /// # Panics
    ///
    /// If an exponent would exceed 255 (see [`Monomial::mul`]).
    pub fn mul_monomial(&self, m: &Monomial, c: &Rational) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        // Multiplying by a monomial preserves the order, so the result stays sorted.
        Poly::from_canonical(self.terms.iter().map(|(tm, tc)| (tm.mul(m), tc * c)).collect())
    }

    /// c·m·self, or `None` if an exponent would exceed 255.
    pub fn checked_mul_monomial(&self, m: &Monomial, c: &Rational) -> Option<Poly> {
        if c.is_zero() {
            return Some(Poly::zero());
        }
        let terms =
            self.terms.iter().map(|(tm, tc)| Some((tm.checked_mul(m)?, tc * c))).collect::<Option<_>>()?;
        Some(Poly::from_canonical(terms))
    }

    /// self · other.
    ///
    /// # Panics
    ///
    /// If an exponent of the product would exceed 255; bounded callers use
    /// [`Poly::checked_mul`], which never panics.
    #[allow(clippy::should_implement_trait)]
    pub fn mul(&self, other: &Poly) -> Poly {
        if self.is_zero() || other.is_zero() {
            return Poly::zero();
        }
        if self.len() == 1 {
            let (m, c) = &self.terms[0];
            return other.mul_monomial(m, c);
        }
        if other.len() == 1 {
            let (m, c) = &other.terms[0];
            return self.mul_monomial(m, c);
        }
        let terms = match Packing::for_product(self, other) {
            Some(k) if k.width() <= 64 => mul_packed::<u64>(&self.terms, &other.terms, k),
            Some(k) => mul_packed::<u128>(&self.terms, &other.terms, k),
            None => return self.mul_generic(other),
        };
        Poly::from_canonical(terms)
    }

    fn mul_generic(&self, other: &Poly) -> Poly {
        let mut prods: Vec<Term> = Vec::with_capacity(self.len().saturating_mul(other.len()));
        for (ma, ca) in &self.terms {
            for (mb, cb) in &other.terms {
                prods.push((ma.mul(mb), ca * cb));
            }
        }
        Poly::from_terms(prods)
    }

    /// self^e (self^0 = 1).
    ///
    /// # Panics
    ///
    /// If an exponent of the result would exceed 255; see [`Poly::checked_pow`].
    pub fn pow(&self, e: u32) -> Poly {
        if e == 0 {
            return Poly::one();
        }
        if let Some(c) = self.as_constant() {
            return Poly::constant(c.pow(e));
        }
        let mut acc = self.clone();
        for _ in 1..e {
            acc = acc.mul(self);
        }
        acc
    }

    /// self · other, refused before any expansion when the product's degree would exceed
    /// `min(max_degree, 255)` or when it would form more than `max_terms` term products.
    pub fn checked_mul(
        &self,
        other: &Poly,
        max_degree: u32,
        max_terms: usize,
    ) -> Result<Poly, LimitExceeded> {
        if self.is_zero() || other.is_zero() {
            return Ok(Poly::zero());
        }
        let limit = max_degree.min(255);
        let needed = self.total_degree().saturating_add(other.total_degree());
        if needed > limit {
            return Err(LimitExceeded::Degree { limit, needed });
        }
        let needed = self
            .len()
            .saturating_mul(other.len())
            .saturating_mul(self.term_weight().max(other.term_weight()));
        if needed > max_terms {
            return Err(LimitExceeded::Terms { limit: max_terms, needed });
        }
        if !crate::work::charge(needed as u64) {
            return Err(LimitExceeded::FileWork { limit: crate::work::allowance().unwrap_or(0) });
        }
        Ok(self.mul(other))
    }

    /// How many terms one term of this polynomial (or of a product with it) counts as against
    /// `max_terms`: 1 while its exponent vectors are shorter than 64 bytes (inline up to the
    /// 24th variable, then on the heap), and one more per further 64 bytes. So the memory a
    /// product may take is bounded by `max_terms` (within a factor of about 2) whatever the
    /// number of declared symbols.
    pub fn term_weight(&self) -> usize {
        let width = self.terms.iter().map(|(m, _)| m.exps().len()).max().unwrap_or(0);
        if width <= super::monomial::INLINE { 1 } else { 1 + width / 64 }
    }

    /// self^e under the same limits as [`Poly::checked_mul`]: the degree `deg·e` is checked
    /// first, then the term bound before each multiplication.
    ///
    /// A constant is raised directly (its size grows with `e`: callers bound exponents).
    pub fn checked_pow(&self, e: u32, max_degree: u32, max_terms: usize) -> Result<Poly, LimitExceeded> {
        if e == 0 {
            return Ok(Poly::one());
        }
        if let Some(c) = self.as_constant() {
            return Ok(Poly::constant(c.pow(e)));
        }
        let limit = max_degree.min(255);
        let needed = u64::from(self.total_degree()) * u64::from(e);
        if needed > u64::from(limit) {
            return Err(LimitExceeded::Degree { limit, needed: u32::try_from(needed).unwrap_or(u32::MAX) });
        }
        let mut acc = self.clone();
        for _ in 1..e {
            acc = acc.checked_mul(self, max_degree, max_terms)?;
        }
        Ok(acc)
    }

    /// The value at `point`, where `point[i]` is the value of `Var(i)` and variables past the
    /// end of the slice are 0.
    pub fn eval(&self, point: &[Rational]) -> Rational {
        let mut sum = Rational::zero();
        'terms: for (m, c) in &self.terms {
            let mut t = c.clone();
            for (i, &e) in m.exps().iter().enumerate() {
                if e == 0 {
                    continue;
                }
                match point.get(i) {
                    Some(x) => t *= &x.pow(u32::from(e)),
                    None => continue 'terms,
                }
            }
            sum += &t;
        }
        sum
    }

    /// The value at a floating-point `point` (same conventions as [`Poly::eval`]).
    pub fn eval_f64(&self, point: &[f64]) -> f64 {
        self.terms
            .iter()
            .map(|(m, c)| {
                m.exps()
                    .iter()
                    .enumerate()
                    .filter(|&(_, &e)| e > 0)
                    .map(|(i, &e)| point.get(i).map_or(0.0, |x| x.powi(i32::from(e))))
                    .product::<f64>()
                    * c.to_f64()
            })
            .sum()
    }

    /// self with `v` replaced by `value`.
    pub fn substitute(&self, v: Var, value: &Rational) -> Poly {
        if self.degree_in(v) == 0 {
            return self.clone();
        }
        let terms = self
            .terms
            .iter()
            .map(|(m, c)| match m.exp(v) {
                0 => (m.clone(), c.clone()),
                e => (m.with_exp(v, 0), c * &value.pow(u32::from(e))),
            })
            .collect();
        Poly::from_terms(terms)
    }

    /// The partial derivative `∂self/∂v`, every other variable held fixed.
    pub fn derivative(&self, v: Var) -> Poly {
        let terms = self
            .terms
            .iter()
            .filter_map(|(m, c)| {
                let e = m.exp(v);
                (e > 0).then(|| {
                    let mut c = c.clone();
                    c *= &Rational::from_i64(i64::from(e));
                    (m.with_exp(v, e - 1), c)
                })
            })
            .collect();
        Poly::from_terms(terms)
    }

    /// `(a, b)` with `self = a·v + b` and neither mentioning `v`, when `self` has degree ≤ 1
    /// in `v`.
    pub fn linear_in(&self, v: Var) -> Option<(Poly, Poly)> {
        let mut coeff = Vec::new();
        let mut rest = Vec::new();
        for (m, c) in &self.terms {
            match m.exp(v) {
                0 => rest.push((m.clone(), c.clone())),
                1 => coeff.push((m.with_exp(v, 0), c.clone())),
                _ => return None,
            }
        }
        // Dividing every monomial by the same `v` keeps their order, so both stay sorted.
        Some((Poly::from_canonical(coeff), Poly::from_canonical(rest)))
    }

    /// A renderer in `style`, with `name` giving each variable's (already styled) name.
    pub fn display<'a>(
        &'a self,
        style: PolyStyle,
        name: &'a dyn Fn(Var) -> String,
    ) -> impl fmt::Display + 'a {
        PolyDisplay { poly: self, style, name }
    }
}

struct PolyDisplay<'a> {
    poly: &'a Poly,
    style: PolyStyle,
    name: &'a dyn Fn(Var) -> String,
}

fn superscript(n: u8) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    n.to_string().bytes().map(|b| DIGITS[usize::from(b - b'0')]).collect()
}

impl PolyDisplay<'_> {
    /// Writes `|c|` (nonzero); `alone` when no monomial follows it.
    fn coefficient(&self, f: &mut fmt::Formatter<'_>, c: &Rational, alone: bool) -> fmt::Result {
        if !alone && c.is_one() {
            return Ok(());
        }
        let (n, d) = c.numer_denom();
        let frac = d != 1.into();
        match (self.style, frac) {
            (PolyStyle::Ascii, _) => write!(f, "{c}")?,
            (PolyStyle::Unicode, true) if !alone => write!(f, "({c})")?,
            (PolyStyle::Unicode, _) => write!(f, "{c}")?,
            (PolyStyle::Latex, true) => write!(f, "\\frac{{{n}}}{{{d}}}")?,
            (PolyStyle::Latex, false) => write!(f, "{n}")?,
        }
        if !alone {
            f.write_str(if self.style == PolyStyle::Ascii { "*" } else { " " })?;
        }
        Ok(())
    }

    fn monomial(&self, f: &mut fmt::Formatter<'_>, m: &Monomial) -> fmt::Result {
        for (k, (v, e)) in m.vars().enumerate() {
            if k > 0 {
                f.write_str(if self.style == PolyStyle::Ascii { "*" } else { " " })?;
            }
            f.write_str(&(self.name)(v))?;
            if e > 1 {
                match self.style {
                    PolyStyle::Ascii => write!(f, "^{e}")?,
                    PolyStyle::Unicode => f.write_str(&superscript(e))?,
                    PolyStyle::Latex => write!(f, "^{{{e}}}")?,
                }
            }
        }
        Ok(())
    }
}

impl fmt::Display for PolyDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.poly.is_zero() {
            return f.write_str("0");
        }
        let minus = if self.style == PolyStyle::Unicode { "−" } else { "-" };
        for (k, (m, c)) in self.poly.terms.iter().enumerate() {
            let neg = c.is_negative();
            match (k, neg) {
                (0, false) => {}
                (0, true) => f.write_str(minus)?,
                (_, false) => f.write_str(" + ")?,
                (_, true) => write!(f, " {minus} ")?,
            }
            self.coefficient(f, &c.abs(), m.is_one())?;
            self.monomial(f, m)?;
        }
        Ok(())
    }
}

impl fmt::Debug for Poly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = |v: Var| format!("q{}", v.0);
        write!(f, "{}", self.display(PolyStyle::Ascii, &name))
    }
}

impl Add for &Poly {
    type Output = Poly;
    fn add(self, rhs: &Poly) -> Poly {
        Poly::add(self, rhs)
    }
}

impl Sub for &Poly {
    type Output = Poly;
    fn sub(self, rhs: &Poly) -> Poly {
        Poly::sub(self, rhs)
    }
}

impl Mul for &Poly {
    type Output = Poly;
    fn mul(self, rhs: &Poly) -> Poly {
        Poly::mul(self, rhs)
    }
}

impl Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        Poly::neg(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(i: u16) -> Poly {
        Poly::var(Var(i))
    }

    fn c(n: i64, d: i64) -> Poly {
        Poly::constant(Rational::new(n, d).unwrap())
    }

    fn r(n: i64, d: i64) -> Rational {
        Rational::new(n, d).unwrap()
    }

    /// `is_canonical` must reject each broken invariant (it is what the property tests and the
    /// debug assertions rely on).
    #[test]
    fn is_canonical_rejects_broken_term_lists() {
        let (x, y) = (Monomial::from_exps(&[1]), Monomial::from_exps(&[0, 1]));
        let ok = Poly { terms: vec![(x.clone(), r(1, 1)), (y.clone(), r(2, 1))] };
        assert!(x > y && ok.is_canonical());
        assert!(!Poly { terms: vec![(x.clone(), r(0, 1))] }.is_canonical(), "a zero coefficient");
        assert!(
            !Poly { terms: vec![(y.clone(), r(1, 1)), (x.clone(), r(1, 1))] }.is_canonical(),
            "ascending"
        );
        assert!(!Poly { terms: vec![(x.clone(), r(1, 1)), (x.clone(), r(1, 1))] }.is_canonical(), "a repeat");
        assert!(Poly { terms: vec![(x, r(1, 1))] }.is_canonical());
    }

    #[test]
    fn checked_pow_allows_exactly_the_degree_limit() {
        let p = q(0).add(&q(1));
        assert_eq!(p.checked_pow(4, 4, 100).map(|p| p.total_degree()), Ok(4));
        assert!(matches!(p.checked_pow(5, 4, 100), Err(LimitExceeded::Degree { limit: 4, needed: 5 })));
    }

    fn mono(e: &[u8]) -> Monomial {
        Monomial::from_exps(e)
    }

    fn ascii(p: &Poly) -> String {
        let name = |v: Var| format!("q{}", v.0);
        p.display(PolyStyle::Ascii, &name).to_string()
    }

    /// Checks `p` is canonical and prints as `want` (Ascii, names `q0`, `q1`, …).
    fn check(p: &Poly, want: &str) {
        assert!(p.is_canonical(), "{want}: not canonical");
        assert_eq!(ascii(p), want);
    }

    #[test]
    fn constructors() {
        check(&Poly::zero(), "0");
        check(&Poly::one(), "1");
        check(&c(-1, 2), "-1/2");
        check(&Poly::constant(Rational::zero()), "0");
        check(&q(3), "q3");
        check(&Poly::term(mono(&[1, 2]), r(3, 1)), "3*q0*q1^2");
        check(
            &Poly::from_terms(vec![
                (mono(&[]), r(-1, 1)),
                (mono(&[0, 2]), r(1, 1)),
                (mono(&[2]), r(1, 1)),
                (mono(&[0, 2]), r(1, 1)),
                (mono(&[1, 1]), r(0, 1)),
                (mono(&[0, 0, 1]), r(2, 1)),
                (mono(&[0, 0, 1]), r(-2, 1)),
            ]),
            "q0^2 + 2*q1^2 - 1",
        );
        check(&Poly::from_terms(vec![(mono(&[1]), r(1, 1)), (mono(&[1]), r(-1, 1))]), "0");
    }

    #[test]
    fn ring_operations() {
        let x = q(0);
        let y = q(1);
        let s = &x + &y;
        let d = &x - &y;
        check(&s, "q0 + q1");
        check(&(&s * &d), "q0^2 - q1^2");
        check(&(&s * &s), "q0^2 + 2*q0*q1 + q1^2");
        check(&s.pow(3), "q0^3 + 3*q0^2*q1 + 3*q0*q1^2 + q1^3");
        check(&s.pow(0), "1");
        check(&Poly::zero().pow(0), "1");
        check(&Poly::zero().pow(3), "0");
        check(&c(2, 3).pow(2), "4/9");
        check(&(&s - &s), "0");
        check(&-&d, "-q0 + q1");
        check(&d.scale(&r(-1, 2)), "-1/2*q0 + 1/2*q1");
        check(&d.scale(&Rational::zero()), "0");
        check(&(&d * &Poly::zero()), "0");
        check(&(&d * &c(3, 1)), "3*q0 - 3*q1");
        check(&d.scale(&r(3, 1)).monic(), "q0 - q1");
        check(&Poly::zero().monic(), "0");
        check(&(&(&c(-2, 1) * &x) + &c(1, 1)).monic(), "q0 - 1/2");
        check(&d.mul_monomial(&mono(&[0, 0, 1]), &r(2, 1)), "2*q0*q2 - 2*q1*q2");
        check(&d.mul_monomial(&mono(&[1]), &Rational::zero()), "0");
        // A product wide enough for the generic path (17 variables).
        let wide = &q(16) + &x;
        check(&(&wide * &s), "q0^2 + q0*q1 + q0*q16 + q1*q16");
        // And one whose degree sum exceeds the packing bound but whose exponents still fit.
        let big = &Poly::term(mono(&[200]), r(1, 1)) + &c(1, 1);
        let other = &Poly::term(mono(&[0, 100]), r(1, 1)) + &c(1, 1);
        check(&(&big * &other), "q0^200*q1^100 + q0^200 + q1^100 + 1");
    }

    /// xorshift64: deterministic pseudo-random numbers below `n`.
    fn rng(mut seed: u64) -> impl FnMut(u64) -> u64 {
        move |n: u64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed % n
        }
    }

    /// A monomial with at most `nvars` exponents and total degree exactly `degree`.
    fn random_monomial(next: &mut impl FnMut(u64) -> u64, nvars: usize, degree: u32) -> Monomial {
        let mut exps = vec![0u8; nvars];
        if nvars > 0 {
            // Scatter the degree over a random prefix, sometimes piling it on few variables.
            let len = 1 + next(nvars as u64) as usize;
            let spots = 1 + next(len as u64) as usize;
            for _ in 0..degree {
                let i = if next(2) == 0 {
                    len - 1 - next(spots as u64) as usize
                } else {
                    next(len as u64) as usize
                };
                exps[i] += 1;
            }
        }
        mono(&exps)
    }

    #[test]
    fn packing_is_grevlex_and_additive() {
        let mut next = rng(0x9e37_79b9_7f4a_7c15);
        let mut checked = 0;
        for bits in 1..=8u32 {
            let max_degree = (1u32 << bits) - 1;
            for nvars in [1, 2, 3, 5, 8, 13, 16, 20, 21, 22, 23, 24, 31, 32, 40, 64, 100, 128] {
                let Some(p) = Packing::new(nvars, max_degree) else {
                    assert!(nvars as u32 * bits > 128, "{nvars} vars at {bits} bits must fit");
                    continue;
                };
                assert_eq!((p.nvars, p.bits), (nvars as u32, bits));
                assert!(p.width() <= 128);
                if bits < 8 {
                    // One more degree needs one more bit.
                    assert_eq!(Packing::new(nvars, max_degree + 1).map(|q| q.bits), {
                        (nvars as u32 * (bits + 1) <= 128).then_some(bits + 1)
                    });
                }
                let ms: Vec<Monomial> = (0..40)
                    .map(|_| {
                        let d = next(u64::from(max_degree) + 1) as u32;
                        random_monomial(&mut next, nvars, d)
                    })
                    .chain([Monomial::one(), Monomial::var_pow(Var(nvars as u16 - 1), max_degree as u8)])
                    .collect();
                for a in &ms {
                    let ka = p.pack(a);
                    assert_eq!(&p.unpack(ka), a, "{bits} bits, {nvars} vars");
                    if p.width() <= 64 {
                        assert_eq!(&p.unpack(ka as u64), a);
                    }
                    assert!(ka >> p.width().min(127) == 0 || p.width() == 128);
                    for b in &ms {
                        let kb = p.pack(b);
                        assert_eq!(ka.cmp(&kb), a.cmp(b), "{a:?} vs {b:?} at {bits} bits, {nvars} vars");
                        if a.degree() + b.degree() <= max_degree {
                            assert_eq!(ka + kb, p.pack(&a.mul(b)));
                        }
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 100_000);
        assert_eq!(Packing::new(1, 256), None);
        assert_eq!(Packing::new(17, 255), None);
        assert_eq!(Packing::new(16, 255).map(Packing::width), Some(128));
        assert_eq!(Packing::new(16, 15).map(Packing::width), Some(64));
        assert_eq!(Packing::new(20, 10).map(Packing::width), Some(80));
        assert_eq!(Packing::new(0, 0).map(|p| p.unpack(0u64)), Some(Monomial::one()));
    }

    #[test]
    fn packed_and_generic_agree() {
        let mut next = rng(0x2545_f491_4f6c_dd1d);
        // (u64 keys, u128 keys, generic) products seen.
        let mut paths = [0; 3];
        for round in 0..300 {
            // Widths across all three paths: few variables, the 16/20/22/23 boundaries, many.
            let nvars = [4, 12, 16, 20, 22, 23, 30, 40][round % 8];
            let max_exp = 1 + next(4);
            let gen_poly = |next: &mut dyn FnMut(u64) -> u64| {
                let terms = (0..1 + next(14))
                    .map(|_| {
                        let exps: Vec<u8> = (0..1 + next(nvars))
                            .map(|_| (next(3) == 0) as u8 * next(max_exp + 1) as u8)
                            .collect();
                        (Monomial::from_exps(&exps), r(next(7) as i64 - 3, 1 + next(3) as i64))
                    })
                    .collect();
                Poly::from_terms(terms)
            };
            let (a, b) = (gen_poly(&mut next), gen_poly(&mut next));
            let sq = round % 5 == 0;
            let b = if sq { a.clone() } else { b };
            if a.len() < 2 || b.len() < 2 {
                continue;
            }
            let generic = a.mul_generic(&b);
            assert_eq!(a.mul(&b), generic);
            assert_eq!(b.mul(&a), generic);
            match Packing::for_product(&a, &b) {
                Some(k) => {
                    let wide = Poly::from_canonical(mul_packed::<u128>(&a.terms, &b.terms, k));
                    assert_eq!(wide, generic);
                    if k.width() <= 64 {
                        let narrow = Poly::from_canonical(mul_packed::<u64>(&a.terms, &b.terms, k));
                        assert_eq!(narrow, generic);
                        paths[0] += 1;
                    } else {
                        paths[1] += 1;
                    }
                }
                None => paths[2] += 1,
            }
        }
        assert!(paths.iter().all(|&n| n > 10), "paths exercised: {paths:?}");
    }

    #[test]
    fn machine_integer_products_fall_back_when_sums_overflow() {
        let max = Rational::from_i64(i64::MAX);
        let min = Rational::from_i64(i64::MIN);
        let s = &Poly::term(mono(&[1]), min.clone()) + &Poly::term(mono(&[0, 1]), min.clone());
        // The q0·q1 coefficient is 2·(−2^63)² = 2^127, past i128: redone exactly.
        let sq = &s * &s;
        let two_min_sq = &(&min * &min) * &Rational::from_i64(2);
        assert_eq!(sq.terms()[1], (mono(&[1, 1]), two_min_sq));
        assert_eq!(sq, s.mul_generic(&s));
        // 2·(2^63 − 1)² just fits.
        let s = &Poly::term(mono(&[1]), max.clone()) + &Poly::term(mono(&[0, 1]), max.clone());
        assert_eq!((&s * &s).terms()[1], (mono(&[1, 1]), &(&max * &max) * &Rational::from_i64(2)));
        // (−2^63)² = 2^126 fits an i128 but not an i64: a big coefficient from the fast path.
        let t = &Poly::term(mono(&[1]), min.clone()) + &Poly::term(mono(&[0, 1]), r(1, 1));
        let tt = &t * &t;
        assert_eq!(tt.terms()[0], (mono(&[2]), &min * &min));
        assert_eq!(tt, t.mul_generic(&t));
        // A fraction anywhere takes the exact path.
        let f = &s + &c(1, 3);
        assert_eq!(&f * &s, f.mul_generic(&s));
    }

    #[test]
    fn limits() {
        let s = &q(0) + &q(1);
        let cases: &[(u32, u32, usize, Result<&str, LimitExceeded>)] = &[
            (2, 10, 10, Ok("q0^2 + 2*q0*q1 + q1^2")),
            (2, 1, 10, Err(LimitExceeded::Degree { limit: 1, needed: 2 })),
            (2, 10, 3, Err(LimitExceeded::Terms { limit: 3, needed: 4 })),
            (2, 1000, 10, Ok("q0^2 + 2*q0*q1 + q1^2")),
            (300, 1000, usize::MAX, Err(LimitExceeded::Degree { limit: 255, needed: 300 })),
            (u32::MAX, 1000, 10, Err(LimitExceeded::Degree { limit: 255, needed: u32::MAX })),
            (0, 0, 0, Ok("1")),
            (3, 10, 4, Err(LimitExceeded::Terms { limit: 4, needed: 6 })),
            (3, 10, 6, Ok("q0^3 + 3*q0^2*q1 + 3*q0*q1^2 + q1^3")),
        ];
        for (e, deg, terms, want) in cases {
            let got = s.checked_pow(*e, *deg, *terms);
            match (&got, want) {
                (Ok(p), Ok(w)) => check(p, w),
                (Err(g), Err(w)) => assert_eq!(g, w),
                _ => panic!("{e} {deg} {terms}: got {got:?}, want {want:?}"),
            }
        }
        assert_eq!(s.checked_mul(&s, 1, 100), Err(LimitExceeded::Degree { limit: 1, needed: 2 }));
        assert_eq!(s.checked_mul(&s, 2, 3), Err(LimitExceeded::Terms { limit: 3, needed: 4 }));
        assert_eq!(s.checked_mul(&s, 2, 4), Ok(&s * &s));
        assert_eq!(s.checked_mul(&Poly::zero(), 0, 0), Ok(Poly::zero()));
        assert_eq!(c(3, 1).checked_pow(5, 0, 0), Ok(c(243, 1)));
        assert_eq!(Poly::zero().checked_pow(7, 0, 0), Ok(Poly::zero()));
    }

    #[test]
    fn queries() {
        let p = &(&q(0).pow(2) * &q(2)) + &(&q(1).scale(&r(3, 1)) - &c(1, 1));
        check(&p, "q0^2*q2 + 3*q1 - 1");
        assert_eq!(p.len(), 3);
        assert_eq!(p.total_degree(), 3);
        assert_eq!(Poly::zero().total_degree(), 0);
        assert_eq!(p.degree_in(Var(0)), 2);
        assert_eq!(p.degree_in(Var(1)), 1);
        assert_eq!(p.degree_in(Var(7)), 0);
        assert_eq!(p.vars(), vec![Var(0), Var(1), Var(2)]);
        assert_eq!(p.max_var(), Some(Var(2)));
        assert_eq!(c(5, 1).max_var(), None);
        assert_eq!(p.leading(), Some((&mono(&[2, 0, 1]), &r(1, 1))));
        assert_eq!(Poly::zero().leading(), None);
        assert_eq!(p.as_constant(), None);
        assert_eq!(Poly::zero().as_constant(), Some(Rational::zero()));
        assert_eq!(c(-3, 4).as_constant(), Some(r(-3, 4)));
        assert!(Poly::zero().is_zero() && !Poly::one().is_zero());
        assert_eq!(p.terms()[1], (mono(&[0, 1]), r(3, 1)));
    }

    #[test]
    fn evaluation() {
        let p = &(&q(0).pow(2) * &q(2)) + &(&q(1).scale(&r(3, 1)) - &c(1, 2));
        let cases: &[(&[Rational], Rational)] = &[
            (&[r(1, 1), r(1, 1), r(1, 1)], r(7, 2)),
            (&[r(2, 1), r(0, 1), r(1, 3)], r(5, 6)),
            (&[r(1, 2), r(-1, 3)], r(-3, 2)),
            (&[], r(-1, 2)),
        ];
        for (point, want) in cases {
            assert_eq!(&p.eval(point), want, "{point:?}");
            let fp: Vec<f64> = point.iter().map(Rational::to_f64).collect();
            assert!((p.eval_f64(&fp) - want.to_f64()).abs() < 1e-12);
        }
        check(&p.substitute(Var(0), &r(2, 1)), "3*q1 + 4*q2 - 1/2");
        check(&p.substitute(Var(2), &r(0, 1)), "3*q1 - 1/2");
        check(&p.substitute(Var(5), &r(9, 1)), "q0^2*q2 + 3*q1 - 1/2");
        check(&(&(&q(0) * &q(1)) + &q(1).pow(2)).substitute(Var(0), &r(-1, 1)), "q1^2 - q1");
        check(&(&(&q(0) * &q(1)) + &q(1)).substitute(Var(0), &r(-1, 1)), "0");
    }

    #[test]
    fn linear_decomposition() {
        let p = &(&(&q(0) * &q(1)) + &q(1).scale(&r(3, 1))) - &q(2);
        let (a, b) = p.linear_in(Var(1)).unwrap();
        check(&a, "q0 + 3");
        check(&b, "-q2");
        assert_eq!(&(&a * &q(1)) + &b, p);
        let (a, b) = p.linear_in(Var(4)).unwrap();
        check(&a, "0");
        assert_eq!(b, p);
        assert_eq!(q(0).pow(2).linear_in(Var(0)), None);
        let (a, b) = Poly::zero().linear_in(Var(0)).unwrap();
        assert!(a.is_zero() && b.is_zero());
    }

    #[test]
    fn display_styles() {
        let p = Poly::from_terms(vec![
            (mono(&[2]), r(1, 1)),
            (mono(&[0, 1, 1]), r(2, 1)),
            (mono(&[0, 0, 0, 1]), r(-1, 2)),
            (mono(&[]), r(-1, 1)),
        ]);
        let plain = |v: Var| format!("q{}", v.0);
        let latex = |v: Var| format!("q_{}", v.0);
        type Name<'a> = &'a dyn Fn(Var) -> String;
        let cases: &[(&Poly, PolyStyle, Name, &str)] = &[
            (&p, PolyStyle::Ascii, &plain, "q0^2 + 2*q1*q2 - 1/2*q3 - 1"),
            (&p, PolyStyle::Unicode, &plain, "q0² + 2 q1 q2 − (1/2) q3 − 1"),
            (&p, PolyStyle::Latex, &latex, "q_0^{2} + 2 q_1 q_2 - \\frac{1}{2} q_3 - 1"),
            (&Poly::zero(), PolyStyle::Unicode, &plain, "0"),
            (&Poly::zero(), PolyStyle::Latex, &latex, "0"),
            (&c(-1, 1), PolyStyle::Ascii, &plain, "-1"),
            (&c(-3, 2), PolyStyle::Unicode, &plain, "−3/2"),
            (&c(3, 2), PolyStyle::Latex, &latex, "\\frac{3}{2}"),
            (&-&q(0).pow(12), PolyStyle::Unicode, &plain, "−q0¹²"),
            (&-&q(0).pow(12), PolyStyle::Latex, &latex, "-q_0^{12}"),
            (&(&q(0) - &c(1, 2)), PolyStyle::Unicode, &plain, "q0 − 1/2"),
            (&q(1).scale(&r(-7, 3)), PolyStyle::Ascii, &plain, "-7/3*q1"),
        ];
        for (poly, style, name, want) in cases {
            assert_eq!(poly.display(*style, *name).to_string(), *want);
        }
        assert_eq!(format!("{p:?}"), "q0^2 + 2*q1*q2 - 1/2*q3 - 1");
    }
}
