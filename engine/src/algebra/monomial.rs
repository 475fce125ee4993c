//! Power products: [`Var`] (a variable index), [`Monomial`] (a dense exponent vector) and the
//! graded reverse lexicographic order the whole engine uses.

use std::cmp::Ordering;
use std::fmt;

/// A variable, as an index into a table the caller owns.
///
/// A smaller index is a larger variable in the monomial order, so callers choose the order by
/// choosing the indices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Var(pub u16);

/// Exponent vectors up to this length are stored inline.
pub(crate) const INLINE: usize = 24;

/// The inline exponent buffer, word-aligned so that moving and cloning a monomial are word
/// copies (a byte-aligned buffer is copied with overlapping partial moves that stall on
/// store-to-load forwarding).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
#[repr(align(8))]
struct Buf([u8; INLINE]);

impl Buf {
    /// The buffer as three little-endian words (byte `i` of the buffer is byte `i % 8` of word
    /// `i / 8`).
    #[inline(always)]
    fn words(&self) -> [u64; 3] {
        let w = |k: usize| {
            let mut b = [0u8; 8];
            b.copy_from_slice(&self.0[8 * k..8 * k + 8]);
            u64::from_le_bytes(b)
        };
        [w(0), w(1), w(2)]
    }
}

/// The representation, canonical so that the derived `Eq`/`Hash` are structural: a vector of
/// length ≤ [`INLINE`] is always `Inline`, with zeros past `len` (so inline arithmetic can work
/// on the whole buffer), and only longer ones go to the heap. The exponent vector never ends in
/// a zero, and `degree` is its sum (saturating; inline sums are at most 24 · 255).
#[derive(Clone, PartialEq, Eq, Hash)]
enum Repr {
    Inline { len: u8, degree: u16, buf: Buf },
    Heap { degree: u32, exps: Box<[u8]> },
}

fn trim(exps: &[u8]) -> &[u8] {
    let len = exps.iter().rposition(|&e| e != 0).map_or(0, |i| i + 1);
    &exps[..len]
}

fn degree_of(exps: &[u8]) -> u32 {
    exps.iter().fold(0u32, |d, &e| d.saturating_add(u32::from(e)))
}

/// A power product `x0^e0 · x1^e1 · …` with one byte per exponent.
///
/// Exponents are stored densely because the engine's polynomials have few variables, and inline
/// up to 24 of them (in 32 bytes) so that monomial arithmetic does not allocate and cloning is a
/// copy. Trailing zero exponents are always trimmed, so equal monomials have equal vectors and
/// the derived `Eq`/`Hash` are structural; the cached total degree is a function of the vector,
/// so it keeps them consistent.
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
pub struct Monomial(Repr);

impl Monomial {
    /// From a full inline buffer (trailing zeros allowed) and its length once trimmed and its
    /// degree, both already known.
    #[inline(always)]
    fn inline(buf: [u8; INLINE], len: usize, degree: u32) -> Monomial {
        debug_assert!(len <= INLINE && degree <= 24 * 255);
        Monomial(Repr::Inline { len: len as u8, degree: degree as u16, buf: Buf(buf) })
    }

    /// From an exponent vector whose trailing zeros are trimmed and whose degree is known.
    #[inline]
    fn from_trimmed(exps: &[u8], degree: u32) -> Monomial {
        debug_assert!(exps.last() != Some(&0));
        if exps.len() <= INLINE {
            let mut buf = [0u8; INLINE];
            buf[..exps.len()].copy_from_slice(exps);
            Monomial::inline(buf, exps.len(), degree)
        } else {
            Monomial(Repr::Heap { degree, exps: exps.into() })
        }
    }

    /// Builds from an exponent vector (trailing zeros allowed) whose total degree is already
    /// known.
    #[inline]
    pub(crate) fn from_exps_and_degree(exps: &[u8], degree: u32) -> Monomial {
        let m = Monomial::from_trimmed(trim(exps), degree);
        debug_assert!(m.is_canonical());
        m
    }

    /// Builds from exponents packed little-endian in words (byte `i` is the exponent of
    /// `Var(i)`), whose total degree is already known.
    #[inline(always)]
    pub(crate) fn from_words(words: [u64; 3], degree: u32) -> Monomial {
        let len = match words {
            [0, 0, 0] => 0,
            [w, 0, 0] => 8 - w.leading_zeros() as usize / 8,
            [_, w, 0] => 16 - w.leading_zeros() as usize / 8,
            [_, _, w] => 24 - w.leading_zeros() as usize / 8,
        };
        let mut buf = [0u8; INLINE];
        buf[..8].copy_from_slice(&words[0].to_le_bytes());
        buf[8..16].copy_from_slice(&words[1].to_le_bytes());
        buf[16..].copy_from_slice(&words[2].to_le_bytes());
        let m = Monomial::inline(buf, len, degree);
        debug_assert!(m.is_canonical());
        m
    }

    /// The empty product, 1.
    #[inline]
    pub fn one() -> Monomial {
        Monomial::inline([0; INLINE], 0, 0)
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
        let mut exps = vec![0u8; i + 1];
        exps[i] = e;
        Monomial::from_trimmed(&exps, u32::from(e))
    }

    /// The monomial with exponent `exps[i]` on `Var(i)` (trailing zeros allowed).
    ///
    /// Only indices up to 65535 can be named by a [`Var`]; exponents beyond are kept (so the
    /// value is faithful) but [`Monomial::vars`] does not list them.
    pub fn from_exps(exps: &[u8]) -> Monomial {
        Monomial::from_trimmed(trim(exps), degree_of(exps))
    }

    /// The exponent vector, without trailing zeros.
    #[inline]
    pub fn exps(&self) -> &[u8] {
        match &self.0 {
            Repr::Inline { len, buf, .. } => &buf.0[..usize::from(*len)],
            Repr::Heap { exps, .. } => exps,
        }
    }

    /// The exponent of `v`.
    #[inline]
    pub fn exp(&self, v: Var) -> u8 {
        self.exps().get(usize::from(v.0)).copied().unwrap_or(0)
    }

    /// Total degree (the sum of the exponents).
    #[inline]
    pub fn degree(&self) -> u32 {
        match &self.0 {
            Repr::Inline { degree, .. } => u32::from(*degree),
            Repr::Heap { degree, .. } => *degree,
        }
    }

    /// Whether this is 1.
    #[inline]
    pub fn is_one(&self) -> bool {
        matches!(self.0, Repr::Inline { len: 0, .. })
    }

    /// The product, or `None` if some exponent would exceed 255.
    #[inline]
    pub fn checked_mul(&self, other: &Monomial) -> Option<Monomial> {
        if let (Repr::Inline { len: la, degree: da, buf: a }, Repr::Inline { len: lb, degree: db, buf: b }) =
            (&self.0, &other.0)
        {
            // Whole-buffer arithmetic (the padding is zeros), which the compiler vectorises.
            let mut buf = [0u8; INLINE];
            let mut overflow = false;
            for ((out, &x), &y) in buf.iter_mut().zip(&a.0).zip(&b.0) {
                let (s, o) = x.overflowing_add(y);
                *out = s;
                overflow |= o;
            }
            // No trailing zeros can appear: the longer vector's last entry only grows.
            let (len, degree) = (usize::from(*la.max(lb)), u32::from(*da) + u32::from(*db));
            return (!overflow).then(|| Monomial::inline(buf, len, degree));
        }
        let (long, short) =
            if self.exps().len() >= other.exps().len() { (self, other) } else { (other, self) };
        let mut exps = long.exps().to_vec();
        for (e, &s) in exps.iter_mut().zip(short.exps()) {
            *e = e.checked_add(s)?;
        }
        Some(Monomial::from_trimmed(&exps, self.degree().saturating_add(other.degree())))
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
    #[inline]
    pub fn mul(&self, other: &Monomial) -> Monomial {
        match self.checked_mul(other) {
            Some(m) => m,
            None => overflow_panic(),
        }
    }

    /// Whether `self` divides `other`.
    pub fn divides(&self, other: &Monomial) -> bool {
        if let (Repr::Inline { buf: a, degree: da, .. }, Repr::Inline { buf: b, degree: db, .. }) =
            (&self.0, &other.0)
        {
            return da <= db && a.0.iter().zip(&b.0).fold(true, |ok, (x, y)| ok & (x <= y));
        }
        let (a, b) = (self.exps(), other.exps());
        self.degree() <= other.degree() && a.len() <= b.len() && a.iter().zip(b).all(|(x, y)| x <= y)
    }

    /// `self / other` when `other` divides `self`.
    pub fn div(&self, other: &Monomial) -> Option<Monomial> {
        if !other.divides(self) {
            return None;
        }
        let degree = self.degree() - other.degree();
        if let (Repr::Inline { buf: a, .. }, Repr::Inline { buf: b, .. }) = (&self.0, &other.0) {
            let mut buf = [0u8; INLINE];
            for ((out, &x), &y) in buf.iter_mut().zip(&a.0).zip(&b.0) {
                *out = x - y;
            }
            let len = trim(&buf).len();
            return Some(Monomial::inline(buf, len, degree));
        }
        let mut exps = self.exps().to_vec();
        for (e, &o) in exps.iter_mut().zip(other.exps()) {
            *e -= o;
        }
        Some(Monomial::from_trimmed(trim(&exps), degree))
    }

    /// Least common multiple (exponent-wise maximum).
    pub fn lcm(&self, other: &Monomial) -> Monomial {
        let (long, short) =
            if self.exps().len() >= other.exps().len() { (self, other) } else { (other, self) };
        let mut exps = long.exps().to_vec();
        for (e, &s) in exps.iter_mut().zip(short.exps()) {
            *e = (*e).max(s);
        }
        Monomial::from_exps(&exps)
    }

    /// Greatest common divisor (exponent-wise minimum).
    pub fn gcd(&self, other: &Monomial) -> Monomial {
        let exps: Vec<u8> = self.exps().iter().zip(other.exps()).map(|(&a, &b)| a.min(b)).collect();
        Monomial::from_exps(&exps)
    }

    /// Whether `self` and `other` share no variable.
    pub fn is_coprime(&self, other: &Monomial) -> bool {
        self.exps().iter().zip(other.exps()).all(|(&a, &b)| a == 0 || b == 0)
    }

    /// The variables with a nonzero exponent, in index order.
    pub fn vars(&self) -> impl Iterator<Item = (Var, u8)> + '_ {
        self.exps()
            .iter()
            .enumerate()
            .filter(|&(_, &e)| e > 0)
            .map_while(|(i, &e)| u16::try_from(i).ok().map(|i| (Var(i), e)))
    }

    /// The same monomial with the exponent of `v` replaced by `e`.
    pub(crate) fn with_exp(&self, v: Var, e: u8) -> Monomial {
        let i = usize::from(v.0);
        let mut exps = self.exps().to_vec();
        if i >= exps.len() {
            if e == 0 {
                return self.clone();
            }
            exps.resize(i + 1, 0);
        }
        exps[i] = e;
        Monomial::from_exps(&exps)
    }

    /// Whether the private invariants hold: trimmed vector, stored inline exactly when it is
    /// short and then zero-padded, consistent degree cache.
    pub(crate) fn is_canonical(&self) -> bool {
        let repr = match &self.0 {
            Repr::Inline { len, buf, .. } => {
                usize::from(*len) <= INLINE && buf.0[usize::from(*len)..].iter().all(|&e| e == 0)
            }
            Repr::Heap { exps, .. } => exps.len() > INLINE,
        };
        repr && self.exps().last() != Some(&0) && self.degree() == degree_of(self.exps())
    }
}

#[cold]
#[inline(never)]
fn overflow_panic() -> ! {
    panic!("monomial exponent above 255: callers must bound degrees before multiplying")
}

impl Ord for Monomial {
    #[inline]
    fn cmp(&self, other: &Monomial) -> Ordering {
        if let (Repr::Inline { degree: da, buf: a, .. }, Repr::Inline { degree: db, buf: b, .. }) =
            (&self.0, &other.0)
        {
            // Both are zero-padded. Read as little-endian words, the last differing exponent is
            // the most significant differing byte, so comparing words from the last one down
            // finds it; the smaller exponent there wins.
            return da.cmp(db).then_with(|| {
                let (a, b) = (a.words(), b.words());
                b[2].cmp(&a[2]).then(b[1].cmp(&a[1])).then(b[0].cmp(&a[0]))
            });
        }
        cmp_slices(self, other)
    }
}

/// [`Monomial::cmp`] when either vector is on the heap.
#[inline(never)]
fn cmp_slices(x: &Monomial, y: &Monomial) -> Ordering {
    x.degree().cmp(&y.degree()).then_with(|| {
        let (a, b) = (x.exps(), y.exps());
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
        for (i, &e) in self.exps().iter().enumerate() {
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

    #[test]
    fn debug_shows_exponents_above_one() {
        assert_eq!(format!("{:?}", m(&[1, 0, 2])), "q0*q2^2");
        assert_eq!(format!("{:?}", Monomial::one()), "1");
    }

    #[test]
    fn with_exp_sets_one_exponent() {
        assert_eq!(m(&[1, 2]).with_exp(Var(0), 3), m(&[3, 2]));
        assert_eq!(m(&[1, 2]).with_exp(Var(1), 0), m(&[1]));
        assert_eq!(m(&[1]).with_exp(Var(3), 2), m(&[1, 0, 0, 2]));
        assert_eq!(m(&[1]).with_exp(Var(3), 0), m(&[1]));
        let long: Vec<u8> = (0..30).map(|i| (i % 3) as u8).collect();
        let mut want = long.clone();
        want.resize(41, 0);
        want[40] = 5;
        assert_eq!(m(&long).with_exp(Var(40), 5), m(&want));
        assert_eq!(m(&long).with_exp(Var(40), 5).degree(), m(&long).degree() + 5);
    }

    /// `is_canonical` must reject each way the representation can be broken (it guards the
    /// structural `Eq`/`Hash` in debug assertions and the property tests).
    #[test]
    fn is_canonical_rejects_broken_representations() {
        let mut buf = Buf([0; INLINE]);
        buf.0[0] = 2;
        buf.0[1] = 1;
        let good = Monomial(Repr::Inline { len: 2, degree: 3, buf: Buf(buf.0) });
        assert!(good.is_canonical() && good == m(&[2, 1]));
        // A wrong degree cache.
        assert!(!Monomial(Repr::Inline { len: 2, degree: 4, buf: Buf(buf.0) }).is_canonical());
        // A trailing zero exponent.
        assert!(!Monomial(Repr::Inline { len: 3, degree: 3, buf: Buf(buf.0) }).is_canonical());
        // Nonzero bytes past `len`.
        let mut dirty = buf.0;
        dirty[5] = 1;
        assert!(!Monomial(Repr::Inline { len: 2, degree: 3, buf: Buf(dirty) }).is_canonical());
        // A length past the buffer.
        assert!(!Monomial(Repr::Inline { len: INLINE as u8 + 1, degree: 3, buf: Buf(buf.0) }).is_canonical());
        // A short vector on the heap (even one that exactly fills the inline buffer), and a long
        // one that is fine there.
        assert!(!Monomial(Repr::Heap { degree: 3, exps: vec![2, 1].into() }).is_canonical());
        let full: Vec<u8> = (0..INLINE).map(|i| u8::from(i + 1 == INLINE)).collect();
        assert!(!Monomial(Repr::Heap { degree: 1, exps: full.into() }).is_canonical());
        let long: Vec<u8> = (0..=INLINE).map(|i| u8::from(i == INLINE)).collect();
        assert!(Monomial(Repr::Heap { degree: 1, exps: long.clone().into() }).is_canonical());
        let mut trailing = long;
        trailing.push(0);
        assert!(!Monomial(Repr::Heap { degree: 1, exps: trailing.into() }).is_canonical());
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
