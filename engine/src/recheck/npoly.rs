//! An exact polynomial over ℚ keyed by symbol *names*, for the independent re-checker.
//!
//! Nothing here is shared with the engine's `algebra` module. A name is interned to a [`Sym`]
//! (a small integer, the same for equal names, in a table of the thread: [`NPoly`] is not
//! `Send`, so a polynomial never meets another thread's table); a monomial is a list of
//! `(symbol, exponent)` pairs sorted by symbol (exponents ≥ 1, symbols distinct); a polynomial is
//! a list of `(monomial, nonzero coefficient)` sorted strictly by monomial. Every operation
//! rebuilds that canonical form, so two polynomials are equal exactly when their lists are
//! equal, and "is zero" is "the list is empty". Coefficients are exact ([`Q`]: machine integers
//! while they fit, big ones beyond). The symbols stand for real numbers; everything shown
//! (names, [`fmt::Display`]) is by name, never by symbol number.

use std::cell::RefCell;
use std::cmp::Ordering;
use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::fmt;
use std::marker::PhantomData;
use std::rc::Rc;

use num_rational::BigRational;
use num_traits::Zero;
use rustc_hash::FxHashMap;
use smallvec::SmallVec;

pub use super::rat::Q;

/// An interned symbol name. Equal names have equal symbols within a thread.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Sym(u32);

#[derive(Default)]
struct Table {
    ids: FxHashMap<Rc<str>, u32>,
    names: Vec<Rc<str>>,
}

thread_local! {
    static TABLE: RefCell<Table> = RefCell::default();
}

impl Sym {
    pub fn of(name: &str) -> Sym {
        TABLE.with(|t| {
            let mut t = t.borrow_mut();
            if let Some(&id) = t.ids.get(name) {
                return Sym(id);
            }
            let id = u32::try_from(t.names.len()).expect("fewer than 2³² names");
            let name: Rc<str> = Rc::from(name);
            t.names.push(name.clone());
            t.ids.insert(name, id);
            Sym(id)
        })
    }

    pub fn name(self) -> Rc<str> {
        TABLE.with(|t| t.borrow().names[self.0 as usize].clone())
    }
}

/// Factors stored inline: most monomials of a derivation have at most four symbols (eight cost
/// the annex's re-check 4% more instructions in moves than the heap costs the rare longer ones).
const INLINE_FACTORS: usize = 4;

/// Up to this many term products, a sum of products is sorted rather than tabled.
const SMALL_PRODUCT: usize = 256;

/// A monomial: `(symbol, exponent)` pairs sorted by symbol, every exponent ≥ 1 (empty is 1).
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Monomial(SmallVec<[(Sym, u32); INLINE_FACTORS]>);

impl Monomial {
    /// From pairs in any order; exponents of a repeated symbol add, zero exponents are dropped.
    pub fn from_factors(factors: impl IntoIterator<Item = (Sym, u32)>) -> Monomial {
        let mut v: SmallVec<[(Sym, u32); INLINE_FACTORS]> = factors.into_iter().filter(|f| f.1 > 0).collect();
        v.sort_by_key(|f| f.0);
        let mut out: SmallVec<[(Sym, u32); INLINE_FACTORS]> = SmallVec::with_capacity(v.len());
        for (s, e) in v {
            match out.last_mut() {
                Some(last) if last.0 == s => last.1 = last.1.checked_add(e).expect("exponent overflow"),
                _ => out.push((s, e)),
            }
        }
        Monomial(out)
    }

    /// The `(symbol, exponent)` pairs, by symbol.
    pub fn factors(&self) -> &[(Sym, u32)] {
        &self.0
    }

    pub fn is_one(&self) -> bool {
        self.0.is_empty()
    }

    /// The product: exponents of equal symbols add.
    pub fn mul(&self, b: &Monomial) -> Monomial {
        let (a, b) = (&self.0, &b.0);
        let mut out = SmallVec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].0.cmp(&b[j].0) {
                Ordering::Less => {
                    out.push(a[i]);
                    i += 1;
                }
                Ordering::Greater => {
                    out.push(b[j]);
                    j += 1;
                }
                Ordering::Equal => {
                    out.push((a[i].0, a[i].1.checked_add(b[j].1).expect("exponent overflow")));
                    i += 1;
                    j += 1;
                }
            }
        }
        for &f in a[i..].iter().chain(&b[j..]) {
            out.push(f);
        }
        Monomial(out)
    }
}

impl Ord for Monomial {
    /// Lexicographic on exponent vectors with the lower-numbered symbols first: a total order
    /// that multiplication preserves (so a polynomial times one term stays sorted). It only
    /// makes the stored form canonical; nothing shown depends on it.
    fn cmp(&self, other: &Monomial) -> Ordering {
        for (x, y) in self.0.iter().zip(&other.0) {
            if x.0 != y.0 {
                // The one with the lower symbol has a power of it that the other lacks.
                return y.0.cmp(&x.0);
            }
            if x.1 != y.1 {
                return x.1.cmp(&y.1);
            }
        }
        self.0.len().cmp(&other.0.len())
    }
}

impl PartialOrd for Monomial {
    fn partial_cmp(&self, other: &Monomial) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// An exact polynomial in named real symbols. Canonical: terms sorted strictly by monomial, no
/// zero coefficient. Not `Send` (its symbols are numbered in this thread's table).
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct NPoly {
    terms: Vec<(Monomial, Q)>,
    local: PhantomData<Rc<()>>,
}

impl NPoly {
    fn of_sorted(terms: Vec<(Monomial, Q)>) -> NPoly {
        debug_assert!(terms.windows(2).all(|w| w[0].0 < w[1].0) && terms.iter().all(|t| !t.1.is_zero()));
        NPoly { terms, local: PhantomData }
    }

    /// From terms in any order: like monomials are combined and zero coefficients dropped.
    pub fn from_terms(mut terms: Vec<(Monomial, Q)>) -> NPoly {
        // A stable sort: runs already in order (a product's rows) are merged, not re-sorted.
        terms.sort_by(|a, b| a.0.cmp(&b.0));
        let mut out: Vec<(Monomial, Q)> = Vec::with_capacity(terms.len());
        for (m, c) in terms {
            match out.last_mut() {
                Some(last) if last.0 == m => last.1 = last.1.add(&c),
                _ => out.push((m, c)),
            }
        }
        out.retain(|t| !t.1.is_zero());
        NPoly::of_sorted(out)
    }

    pub fn zero() -> NPoly {
        NPoly::default()
    }

    pub fn one() -> NPoly {
        NPoly::constant_q(Q::one())
    }

    pub fn constant(c: BigRational) -> NPoly {
        NPoly::constant_q(Q::from_big(c))
    }

    pub fn constant_q(c: Q) -> NPoly {
        NPoly::from_term(Monomial::default(), c)
    }

    pub fn integer(n: i64) -> NPoly {
        NPoly::constant_q(Q::int(n))
    }

    /// The symbol `name` itself.
    pub fn var(name: &str) -> NPoly {
        NPoly::from_term(Monomial::from_factors([(Sym::of(name), 1)]), Q::one())
    }

    /// `c · m` for a monomial given as a list of `(name, exponent)` in any order.
    pub fn term(c: BigRational, factors: &[(&str, u32)]) -> NPoly {
        NPoly::from_term(
            Monomial::from_factors(factors.iter().map(|&(n, e)| (Sym::of(n), e))),
            Q::from_big(c),
        )
    }

    /// `c · m`.
    pub fn from_term(m: Monomial, c: Q) -> NPoly {
        if c.is_zero() {
            return NPoly::zero();
        }
        NPoly::of_sorted(vec![(m, c)])
    }

    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The constant value, if the polynomial has no symbol.
    pub fn as_constant(&self) -> Option<BigRational> {
        self.as_constant_q().map(|c| c.to_big())
    }

    pub fn as_constant_q(&self) -> Option<Q> {
        match self.terms.as_slice() {
            [] => Some(Q::zero()),
            [(m, c)] if m.is_one() => Some(c.clone()),
            _ => None,
        }
    }

    /// The terms, in the stored (canonical) order.
    pub fn terms(&self) -> impl Iterator<Item = (&Monomial, &Q)> {
        self.terms.iter().map(|(m, c)| (m, c))
    }

    /// The number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Every symbol that occurs, by symbol number.
    pub fn syms(&self) -> Vec<Sym> {
        let mut out: Vec<Sym> = self.terms.iter().flat_map(|(m, _)| m.0.iter().map(|f| f.0)).collect();
        out.sort();
        out.dedup();
        out
    }

    /// Every symbol name that occurs, sorted by name.
    pub fn names(&self) -> Vec<Rc<str>> {
        let mut out: Vec<Rc<str>> = self.syms().into_iter().map(Sym::name).collect();
        out.sort();
        out
    }

    /// `self + sign·other` by a merge of the two sorted lists.
    fn combine(&self, other: &NPoly, negate: bool) -> NPoly {
        let (a, b) = (&self.terms, &other.terms);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        let signed = |c: &Q| if negate { c.neg() } else { c.clone() };
        while i < a.len() && j < b.len() {
            match a[i].0.cmp(&b[j].0) {
                Ordering::Less => {
                    out.push(a[i].clone());
                    i += 1;
                }
                Ordering::Greater => {
                    out.push((b[j].0.clone(), signed(&b[j].1)));
                    j += 1;
                }
                Ordering::Equal => {
                    let c = if negate { a[i].1.sub(&b[j].1) } else { a[i].1.add(&b[j].1) };
                    if !c.is_zero() {
                        out.push((a[i].0.clone(), c));
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend(b[j..].iter().map(|(m, c)| (m.clone(), signed(c))));
        NPoly::of_sorted(out)
    }

    pub fn add(&self, other: &NPoly) -> NPoly {
        self.combine(other, false)
    }

    pub fn neg(&self) -> NPoly {
        NPoly::of_sorted(self.terms.iter().map(|(m, c)| (m.clone(), c.neg())).collect())
    }

    pub fn sub(&self, other: &NPoly) -> NPoly {
        self.combine(other, true)
    }

    pub fn scale(&self, c: &BigRational) -> NPoly {
        self.scale_q(&Q::from_big(c.clone()))
    }

    pub fn scale_q(&self, c: &Q) -> NPoly {
        if c.is_zero() {
            return NPoly::zero();
        }
        if c.is_one() {
            return self.clone();
        }
        // A product of nonzero rationals is nonzero: the form stays canonical.
        NPoly::of_sorted(self.terms.iter().map(|(m, k)| (m.clone(), k.mul(c))).collect())
    }

    pub fn mul(&self, other: &NPoly) -> NPoly {
        // A constant factor (most denominators are 1) only scales.
        if let Some(c) = other.as_constant_q() {
            return self.scale_q(&c);
        }
        if let Some(c) = self.as_constant_q() {
            return other.scale_q(&c);
        }
        NPoly::sum_of_products(&[(self, other, false)])
    }

    /// `Σ ±aₖ·bₖ` (minus where the flag is set), with every term product accumulated in one
    /// table: a matrix entry or a dot product forms its distinct monomials once, instead of one
    /// sorted polynomial per product and per partial sum.
    pub fn sum_of_products(pairs: &[(&NPoly, &NPoly, bool)]) -> NPoly {
        let n: usize = pairs.iter().map(|(a, b, _)| a.len().saturating_mul(b.len())).sum();
        // Metered against the re-check's allowance (certify stops between verdicts once it is
        // used up; one product is already bounded by the engine's `max_terms`).
        crate::work::spend(n as u64);
        if n <= SMALL_PRODUCT {
            // Small products (most of a derivation's): sorting the products beats a table.
            let mut out = Vec::with_capacity(n);
            for &(a, b, minus) in pairs {
                for (ma, ca) in &a.terms {
                    for (mb, cb) in &b.terms {
                        out.push((ma.mul(mb), if minus { ca.mul(cb).neg() } else { ca.mul(cb) }));
                    }
                }
            }
            return NPoly::from_terms(out);
        }
        if let Some(p) = NPoly::sum_of_products_packed(pairs) {
            return p;
        }
        let mut acc: FxHashMap<Monomial, Q> =
            FxHashMap::with_capacity_and_hasher(n.min(1 << 16), Default::default());
        for &(a, b, minus) in pairs {
            for (ma, ca) in &a.terms {
                for (mb, cb) in &b.terms {
                    let c = if minus { ca.mul(cb).neg() } else { ca.mul(cb) };
                    match acc.entry(ma.mul(mb)) {
                        Entry::Occupied(mut e) => {
                            let sum = e.get().add(&c);
                            *e.get_mut() = sum;
                        }
                        Entry::Vacant(e) => {
                            e.insert(c);
                        }
                    }
                }
            }
        }
        let mut out: Vec<(Monomial, Q)> = acc.into_iter().filter(|t| !t.1.is_zero()).collect();
        // Distinct monomials: an unstable sort is canonical.
        out.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        NPoly::of_sorted(out)
    }

    /// [`NPoly::sum_of_products`] with each monomial packed into one `u128`, eight bits per
    /// symbol, when the operands have at most 16 symbols and no product's exponent can pass 255:
    /// a product of monomials is then one addition (no field carries into the next), and the
    /// table is keyed by an integer. `None` when the operands do not fit.
    fn sum_of_products_packed(pairs: &[(&NPoly, &NPoly, bool)]) -> Option<NPoly> {
        let mut syms: Vec<Sym> = Vec::new();
        for (a, b, _) in pairs {
            for p in [a, b] {
                for (m, _) in &p.terms {
                    syms.extend(m.0.iter().map(|f| f.0));
                }
            }
        }
        syms.sort_unstable();
        syms.dedup();
        if syms.len() > 16 || syms.is_empty() {
            return None;
        }
        let slot = |s: Sym| syms.binary_search(&s).expect("collected above");
        // The largest exponent of each symbol in a polynomial.
        let maxima = |p: &NPoly| {
            let mut max = [0u32; 16];
            for (m, _) in &p.terms {
                for &(s, e) in m.0.iter() {
                    let k = slot(s);
                    max[k] = max[k].max(e);
                }
            }
            max
        };
        for (a, b, _) in pairs {
            let (ma, mb) = (maxima(a), maxima(b));
            if ma.iter().zip(&mb).any(|(x, y)| x + y > 255) {
                return None;
            }
        }
        let pack = |m: &Monomial| m.0.iter().fold(0u128, |k, &(s, e)| k | u128::from(e) << (8 * slot(s)));
        let n: usize = pairs.iter().map(|(a, b, _)| a.len().saturating_mul(b.len())).sum();
        let mut acc: FxHashMap<u128, Q> =
            FxHashMap::with_capacity_and_hasher(n.min(1 << 16), Default::default());
        for &(a, b, minus) in pairs {
            let kb: Vec<u128> = b.terms.iter().map(|(m, _)| pack(m)).collect();
            for (ma, ca) in &a.terms {
                let ka = pack(ma);
                for ((_, cb), kb) in b.terms.iter().zip(&kb) {
                    let c = if minus { ca.mul(cb).neg() } else { ca.mul(cb) };
                    match acc.entry(ka + kb) {
                        Entry::Occupied(mut e) => {
                            let sum = e.get().add(&c);
                            *e.get_mut() = sum;
                        }
                        Entry::Vacant(e) => {
                            e.insert(c);
                        }
                    }
                }
            }
        }
        let unpack = |k: u128| {
            Monomial(
                (0..syms.len())
                    .filter_map(|i| {
                        let e = (k >> (8 * i)) as u32 & 0xff;
                        (e > 0).then_some((syms[i], e))
                    })
                    .collect(),
            )
        };
        let mut out: Vec<(Monomial, Q)> =
            acc.into_iter().filter(|t| !t.1.is_zero()).map(|(k, c)| (unpack(k), c)).collect();
        out.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        Some(NPoly::of_sorted(out))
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
            let mut t = c.to_big();
            for (s, e) in m.factors() {
                let name = s.name();
                let Some(x) = point.get(&*name) else {
                    return Err(format!("the point gives no value for `{name}`"));
                };
                t *= num_traits::pow(x.clone(), *e as usize);
            }
            sum += t;
        }
        Ok(sum)
    }
}

impl NPoly {
    /// The value at a point in Q or Q(√d); a symbol without a value is an error naming it.
    pub fn eval_in(
        &self,
        k: &super::quad::Field,
        point: &HashMap<String, super::quad::Elem>,
    ) -> Result<super::quad::Elem, String> {
        let mut sum = super::quad::Elem::rational(BigRational::zero());
        for (m, c) in &self.terms {
            let mut t = super::quad::Elem::rational(c.to_big());
            for (s, e) in m.factors() {
                let name = s.name();
                let Some(x) = point.get(&*name) else {
                    return Err(format!("the point gives no value for `{name}`"));
                };
                t = k.mul(&t, &k.pow(x, *e));
            }
            sum = k.add(&sum, &t);
        }
        Ok(sum)
    }
}

impl fmt::Display for NPoly {
    /// `2*q0^2*q1 - 1/2*x'0 + 3`: the factors of a monomial by name, the monomials by name
    /// (compared as lists of `(name, exponent)`), highest first; `0` for zero.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.terms.is_empty() {
            return f.write_str("0");
        }
        type Named<'a> = (Vec<(Rc<str>, u32)>, &'a Q);
        let mut named: Vec<Named> = self
            .terms
            .iter()
            .map(|(m, c)| {
                let mut ns: Vec<(Rc<str>, u32)> = m.factors().iter().map(|(s, e)| (s.name(), *e)).collect();
                ns.sort();
                (ns, c)
            })
            .collect();
        named.sort_by(|a, b| b.0.cmp(&a.0));
        for (n, (m, c)) in named.iter().enumerate() {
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
    use num_bigint::BigInt;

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
