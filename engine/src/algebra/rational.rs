//! Exact rational numbers: [`Rational`], with a machine-word fast path and an arbitrary-precision
//! fallback, their field operations, numeric order, decimal parsing and exact square roots.

use std::borrow::Cow;
use std::cmp::Ordering;
use std::fmt;
use std::num::NonZeroI64;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use num_bigint::BigInt;
use num_integer::Roots;
use num_rational::{BigRational, Ratio};
use num_traits::{One, Signed, ToPrimitive, Zero};

/// An exact rational number.
///
/// Almost every coefficient the engine meets is a small fraction, so values that fit two `i64`s
/// are kept inline and computed with `i128` intermediates; anything larger moves to a
/// [`BigRational`] and comes back as soon as it fits again. The representation is canonical (a
/// value that fits the small form is always in it, reduced, with a positive denominator), which
/// is what makes the derived `Eq` and `Hash` agree with numeric equality.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Rational(Repr);

#[derive(Clone, PartialEq, Eq, Hash)]
enum Repr {
    /// `den > 0`, `gcd(num, den) == 1`. (`NonZeroI64` lets `Big` share its niche: 16 bytes.)
    Small { num: i64, den: NonZeroI64 },
    /// Reduced, positive denominator, and does not fit `Small`.
    Big(Box<BigRational>),
}

/// Binary gcd; `gcd(0, b) == b`.
fn gcd_u64(mut a: u64, mut b: u64) -> u64 {
    if a == 0 {
        return b;
    }
    if b == 0 {
        return a;
    }
    let shift = (a | b).trailing_zeros();
    a >>= a.trailing_zeros();
    loop {
        b >>= b.trailing_zeros();
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b -= a;
        if b == 0 {
            return a << shift;
        }
    }
}

fn gcd_u128(mut a: u128, mut b: u128) -> u128 {
    if a == 0 {
        return b;
    }
    if b == 0 {
        return a;
    }
    if let (Ok(x), Ok(y)) = (u64::try_from(a), u64::try_from(b)) {
        return u128::from(gcd_u64(x, y));
    }
    let shift = (a | b).trailing_zeros();
    a >>= a.trailing_zeros();
    loop {
        b >>= b.trailing_zeros();
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b -= a;
        if b == 0 {
            return a << shift;
        }
    }
}

impl Rational {
    /// Wraps parts that are already canonical.
    #[inline]
    const fn small(num: i64, den: i64) -> Rational {
        debug_assert!(den > 0);
        let den = match NonZeroI64::new(den) {
            Some(d) => d,
            None => NonZeroI64::MAX, // unreachable: callers pass den > 0
        };
        Rational(Repr::Small { num, den })
    }

    /// Numerator and denominator of the small form.
    #[inline]
    fn parts(&self) -> Option<(i64, i64)> {
        match &self.0 {
            Repr::Small { num, den } => Some((*num, den.get())),
            Repr::Big(_) => None,
        }
    }

    /// The numerator when the value is a small integer.
    #[inline]
    fn small_int(&self) -> Option<i64> {
        match self.parts() {
            Some((n, 1)) => Some(n),
            _ => None,
        }
    }

    /// Bits of the numerator plus bits of the denominator: the size a product adds up.
    pub fn bits(&self) -> u64 {
        match &self.0 {
            Repr::Small { num, den } => {
                u64::from(64 - num.unsigned_abs().leading_zeros()) + u64::from(64 - den.get().leading_zeros())
            }
            Repr::Big(b) => b.numer().bits() + b.denom().bits(),
        }
    }

    /// 0.
    #[inline]
    pub const fn zero() -> Rational {
        Rational::small(0, 1)
    }

    /// 1.
    #[inline]
    pub const fn one() -> Rational {
        Rational::small(1, 1)
    }

    /// The integer `n`.
    #[inline]
    pub const fn from_i64(n: i64) -> Rational {
        Rational::small(n, 1)
    }

    /// `num / den`, or `None` when `den == 0`.
    pub fn new(num: i64, den: i64) -> Option<Rational> {
        if den == 0 {
            return None;
        }
        Some(Rational::from_i128(i128::from(num), i128::from(den)))
    }

    /// Reduces `n / d` (`d != 0`, neither is `i128::MIN`) into canonical form.
    fn from_i128(mut n: i128, mut d: i128) -> Rational {
        debug_assert!(d != 0);
        if n == 0 {
            return Rational::zero();
        }
        if d < 0 {
            match (n.checked_neg(), d.checked_neg()) {
                (Some(nn), Some(dd)) => {
                    n = nn;
                    d = dd;
                }
                _ => {
                    return Rational::from_big(BigRational::new(BigInt::from(n), BigInt::from(d)));
                }
            }
        }
        let g = gcd_u128(n.unsigned_abs(), d.unsigned_abs());
        if g > 1 {
            // `g` divides `d > 0`, so it fits `i128`.
            let g = g as i128;
            n /= g;
            d /= g;
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(num), Ok(den)) => Rational::small(num, den),
            _ => Rational(Repr::Big(Box::new(BigRational::new_raw(BigInt::from(n), BigInt::from(d))))),
        }
    }

    /// The integer `n`.
    #[inline(always)]
    pub(crate) fn from_i128_int(n: i128) -> Rational {
        match i64::try_from(n) {
            Ok(n) => Rational::small(n, 1),
            Err(_) => Rational::from_big_i128(n),
        }
    }

    #[inline(never)]
    fn from_big_i128(n: i128) -> Rational {
        Rational::from_big_reduced(BigRational::from_integer(BigInt::from(n)))
    }

    /// Takes any `BigRational`, reducing it and demoting it to the small form when it fits.
    ///
    /// A zero denominator can only come from `Ratio::new_raw`; it trips a debug assertion and is
    /// read as zero in release builds.
    pub fn from_big(r: BigRational) -> Rational {
        if r.denom().is_zero() {
            debug_assert!(false, "Rational::from_big: zero denominator");
            return Rational::zero();
        }
        let (n, d) = r.into_raw();
        Rational::from_big_reduced(BigRational::new(n, d))
    }

    /// `r` must be reduced with a positive denominator (every `Ratio` operation returns that).
    fn from_big_reduced(r: BigRational) -> Rational {
        match (r.numer().to_i64(), r.denom().to_i64()) {
            (Some(num), Some(den)) => Rational::small(num, den),
            _ => Rational(Repr::Big(Box::new(r))),
        }
    }

    /// Parses an unsigned decimal literal exactly: `12`, `0.5`, `3.25` (digits, at most one
    /// point with digits on both sides; no sign, no exponent).
    pub fn parse_decimal(s: &str) -> Option<Rational> {
        let (int_part, frac_part) = match s.split_once('.') {
            Some((i, f)) => {
                if f.is_empty() {
                    return None;
                }
                (i, f)
            }
            None => (s, ""),
        };
        let digits = |t: &str| t.bytes().all(|b| b.is_ascii_digit());
        if int_part.is_empty() || !digits(int_part) || !digits(frac_part) {
            return None;
        }
        let total = int_part.len() + frac_part.len();
        if total <= 18 {
            // 10^18 < i64::MAX, so both parts fit.
            let mut n: i64 = 0;
            for b in int_part.bytes().chain(frac_part.bytes()) {
                n = n * 10 + i64::from(b - b'0');
            }
            let d = 10i64.pow(frac_part.len() as u32);
            return Rational::new(n, d);
        }
        let mut all = String::with_capacity(total);
        all.push_str(int_part);
        all.push_str(frac_part);
        let n = BigInt::parse_bytes(all.as_bytes(), 10)?;
        let d = num_traits::pow(BigInt::from(10u32), frac_part.len());
        Some(Rational::from_big(BigRational::new(n, d)))
    }

    /// The value as a `BigRational` (borrowed when it already is one).
    fn big(&self) -> Cow<'_, BigRational> {
        match &self.0 {
            Repr::Small { num, den } => {
                Cow::Owned(BigRational::new_raw(BigInt::from(*num), BigInt::from(den.get())))
            }
            Repr::Big(b) => Cow::Borrowed(b),
        }
    }

    /// The value as a `BigRational`, for callers that need the general type.
    pub fn to_big(&self) -> BigRational {
        self.big().into_owned()
    }

    /// Whether the value is 0.
    #[inline]
    pub fn is_zero(&self) -> bool {
        matches!(self.0, Repr::Small { num: 0, .. })
    }

    /// Whether the value is 1.
    #[inline]
    pub fn is_one(&self) -> bool {
        self.small_int() == Some(1)
    }

    /// Whether the value is < 0.
    pub fn is_negative(&self) -> bool {
        self.signum() < 0
    }

    /// Whether the value is > 0.
    pub fn is_positive(&self) -> bool {
        self.signum() > 0
    }

    /// Whether the denominator is 1.
    pub fn is_integer(&self) -> bool {
        match &self.0 {
            Repr::Small { den, .. } => den.get() == 1,
            Repr::Big(b) => b.denom().is_one(),
        }
    }

    /// −1, 0 or 1.
    pub fn signum(&self) -> i32 {
        match &self.0 {
            Repr::Small { num, .. } => num.signum() as i32,
            Repr::Big(b) => {
                if b.numer().is_negative() {
                    -1
                } else {
                    1
                }
            }
        }
    }

    /// |self|.
    pub fn abs(&self) -> Rational {
        if self.is_negative() { -self } else { self.clone() }
    }

    /// 1/self, or `None` for 0.
    pub fn recip(&self) -> Option<Rational> {
        if self.is_zero() {
            return None;
        }
        Some(match &self.0 {
            Repr::Small { num, den } => Rational::from_i128(i128::from(den.get()), i128::from(*num)),
            Repr::Big(b) => Rational::from_big_reduced(b.recip()),
        })
    }

    /// self / other, or `None` when `other` is 0.
    pub fn checked_div(&self, other: &Rational) -> Option<Rational> {
        other.recip().map(|r| self * &r)
    }

    /// self^e (with 0^0 = 1). The result's size grows linearly with `e`: callers bound `e`.
    pub fn pow(&self, mut e: u32) -> Rational {
        let mut base = self.clone();
        let mut acc = Rational::one();
        while e > 0 {
            if e & 1 == 1 {
                acc *= &base;
            }
            e >>= 1;
            if e > 0 {
                base = &base * &base;
            }
        }
        acc
    }

    /// The nearest `f64` (correctly rounded; ±∞ when out of range).
    pub fn to_f64(&self) -> f64 {
        const EXACT: u64 = 1 << 53;
        match &self.0 {
            Repr::Small { num, den } => {
                let (num, den) = (*num, den.get());
                if num.unsigned_abs() <= EXACT && den.unsigned_abs() <= EXACT {
                    num as f64 / den as f64
                } else {
                    Ratio::new_raw(num, den).to_f64().unwrap_or(f64::NAN)
                }
            }
            Repr::Big(b) => b.to_f64().unwrap_or(f64::NAN),
        }
    }

    /// Numerator and (positive) denominator in lowest terms.
    pub fn numer_denom(&self) -> (BigInt, BigInt) {
        match &self.0 {
            Repr::Small { num, den } => (BigInt::from(*num), BigInt::from(den.get())),
            Repr::Big(b) => (b.numer().clone(), b.denom().clone()),
        }
    }

    /// The value as an `i64` when it is an integer in range.
    pub fn as_i64(&self) -> Option<i64> {
        self.small_int()
    }

    /// The exact square root when the value is the square of a rational (the non-negative root).
    pub fn is_square(&self) -> Option<Rational> {
        if self.is_negative() {
            return None;
        }
        match &self.0 {
            Repr::Small { num, den } => {
                let (n, d) = (num.unsigned_abs(), den.get().unsigned_abs());
                let (rn, rd) = (n.sqrt(), d.sqrt());
                // Roots of u64 values are < 2^32, so the squares and the casts cannot overflow.
                (rn * rn == n && rd * rd == d).then(|| Rational::small(rn as i64, rd as i64))
            }
            Repr::Big(b) => {
                let (rn, rd) = (b.numer().sqrt(), b.denom().sqrt());
                (&rn * &rn == *b.numer() && &rd * &rd == *b.denom())
                    .then(|| Rational::from_big_reduced(BigRational::new_raw(rn, rd)))
            }
        }
    }

    /// Integer fast path, inlined into the polynomial loops.
    #[inline]
    fn add_impl(&self, other: &Rational, negate_other: bool) -> Rational {
        if let (Some(a), Some(b)) = (self.small_int(), other.small_int()) {
            let r = if negate_other { a.checked_sub(b) } else { a.checked_add(b) };
            if let Some(r) = r {
                return Rational::small(r, 1);
            }
        }
        self.add_general(other, negate_other)
    }

    #[inline(never)]
    fn add_general(&self, other: &Rational, negate_other: bool) -> Rational {
        if let (Some((an, ad)), Some((bn, bd))) = (self.parts(), other.parts()) {
            let (an, ad, bn, bd) = (i128::from(an), i128::from(ad), i128::from(bn), i128::from(bd));
            // |an·bd| and |bn·ad| are below 2^126, so neither the sum nor the difference
            // overflows.
            return if ad == bd {
                let n = if negate_other { an - bn } else { an + bn };
                Rational::from_i128(n, ad)
            } else {
                let n = if negate_other { an * bd - bn * ad } else { an * bd + bn * ad };
                Rational::from_i128(n, ad * bd)
            };
        }
        let (a, b) = (self.big(), other.big());
        let r = if negate_other { a.as_ref() - b.as_ref() } else { a.as_ref() + b.as_ref() };
        Rational::from_big_reduced(r)
    }

    /// Integer fast path, inlined into the polynomial loops.
    #[inline]
    fn mul_impl(&self, other: &Rational) -> Rational {
        if let (Some(a), Some(b)) = (self.small_int(), other.small_int()) {
            if let Some(p) = a.checked_mul(b) {
                return Rational::small(p, 1);
            }
        }
        self.mul_general(other)
    }

    #[inline(never)]
    fn mul_general(&self, other: &Rational) -> Rational {
        if let (Some((an, ad)), Some((bn, bd))) = (self.parts(), other.parts()) {
            if an == 0 || bn == 0 {
                return Rational::zero();
            }
            if ad == 1 && bd == 1 {
                return match an.checked_mul(bn) {
                    Some(p) => Rational::small(p, 1),
                    None => Rational::from_i128(i128::from(an) * i128::from(bn), 1),
                };
            }
            // Cross-cancel so the product is already reduced.
            let g1 = gcd_u64(an.unsigned_abs(), bd.unsigned_abs()) as i64;
            let g2 = gcd_u64(bn.unsigned_abs(), ad.unsigned_abs()) as i64;
            let n = i128::from(an / g1) * i128::from(bn / g2);
            let d = i128::from(ad / g2) * i128::from(bd / g1);
            return match (i64::try_from(n), i64::try_from(d)) {
                (Ok(num), Ok(den)) => Rational::small(num, den),
                _ => Rational(Repr::Big(Box::new(BigRational::new_raw(BigInt::from(n), BigInt::from(d))))),
            };
        }
        if self.is_zero() || other.is_zero() {
            return Rational::zero();
        }
        Rational::from_big_reduced(self.big().as_ref() * other.big().as_ref())
    }

    fn neg_impl(&self) -> Rational {
        match &self.0 {
            Repr::Small { num, den } => match num.checked_neg() {
                Some(n) => Rational::small(n, den.get()),
                None => Rational::from_i128(-i128::from(*num), i128::from(den.get())),
            },
            Repr::Big(b) => Rational::from_big_reduced(-b.as_ref().clone()),
        }
    }
}

impl Default for Rational {
    fn default() -> Rational {
        Rational::zero()
    }
}

impl From<i64> for Rational {
    fn from(n: i64) -> Rational {
        Rational::from_i64(n)
    }
}

impl Ord for Rational {
    fn cmp(&self, other: &Rational) -> Ordering {
        match (self.parts(), other.parts()) {
            (Some((an, ad)), Some((bn, bd))) => {
                if ad == bd {
                    an.cmp(&bn)
                } else {
                    (i128::from(an) * i128::from(bd)).cmp(&(i128::from(bn) * i128::from(ad)))
                }
            }
            _ => self.big().as_ref().cmp(other.big().as_ref()),
        }
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Rational) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Repr::Small { num, den } if den.get() == 1 => write!(f, "{num}"),
            Repr::Small { num, den } => write!(f, "{num}/{den}"),
            Repr::Big(b) if b.denom().is_one() => write!(f, "{}", b.numer()),
            Repr::Big(b) => write!(f, "{}/{}", b.numer(), b.denom()),
        }
    }
}

impl fmt::Debug for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

macro_rules! binop {
    ($trait:ident, $method:ident, $body:expr) => {
        impl $trait<&Rational> for &Rational {
            type Output = Rational;
            #[inline]
            fn $method(self, rhs: &Rational) -> Rational {
                let f: fn(&Rational, &Rational) -> Rational = $body;
                f(self, rhs)
            }
        }
        impl $trait<Rational> for &Rational {
            type Output = Rational;
            #[inline]
            fn $method(self, rhs: Rational) -> Rational {
                $trait::$method(self, &rhs)
            }
        }
        impl $trait<&Rational> for Rational {
            type Output = Rational;
            #[inline]
            fn $method(self, rhs: &Rational) -> Rational {
                $trait::$method(&self, rhs)
            }
        }
        impl $trait<Rational> for Rational {
            type Output = Rational;
            #[inline]
            fn $method(self, rhs: Rational) -> Rational {
                $trait::$method(&self, &rhs)
            }
        }
    };
}

binop!(Add, add, |a, b| a.add_impl(b, false));
binop!(Sub, sub, |a, b| a.add_impl(b, true));
binop!(Mul, mul, |a, b| a.mul_impl(b));

impl Neg for &Rational {
    type Output = Rational;
    #[inline]
    fn neg(self) -> Rational {
        self.neg_impl()
    }
}

impl Neg for Rational {
    type Output = Rational;
    #[inline]
    fn neg(self) -> Rational {
        self.neg_impl()
    }
}

impl AddAssign<&Rational> for Rational {
    #[inline]
    fn add_assign(&mut self, rhs: &Rational) {
        *self = self.add_impl(rhs, false);
    }
}

impl SubAssign<&Rational> for Rational {
    #[inline]
    fn sub_assign(&mut self, rhs: &Rational) {
        *self = self.add_impl(rhs, true);
    }
}

impl MulAssign<&Rational> for Rational {
    #[inline]
    fn mul_assign(&mut self, rhs: &Rational) {
        *self = self.mul_impl(rhs);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::hash_map::DefaultHasher;
    use std::hash::{Hash, Hasher};

    fn r(n: i64, d: i64) -> Rational {
        Rational::new(n, d).unwrap()
    }

    #[test]
    fn signs_and_big_conversion() {
        assert!(r(1, 3).is_positive() && !r(0, 1).is_positive() && !r(-1, 3).is_positive());
        assert!(r(-1, 3).is_negative() && !r(0, 1).is_negative());
        assert_eq!(r(-6, 8).to_big(), BigRational::new(BigInt::from(-3), BigInt::from(4)));
        let big = &Rational::from_i64(i64::MAX) * &Rational::from_i64(i64::MAX);
        assert_eq!(big.to_big(), BigRational::from_integer(BigInt::from(i64::MAX) * BigInt::from(i64::MAX)));
        assert_eq!(Rational::from_big(big.to_big()), big);
    }

    fn big(s: &str) -> Rational {
        let (n, d) = s.split_once('/').unwrap_or((s, "1"));
        Rational::from_big(BigRational::new(n.parse().unwrap(), d.parse().unwrap()))
    }

    fn hash_of(x: &Rational) -> u64 {
        let mut h = DefaultHasher::new();
        x.hash(&mut h);
        h.finish()
    }

    fn is_small(x: &Rational) -> bool {
        matches!(x.0, Repr::Small { .. })
    }

    /// Checks `got` is the value written as `want` ("n" or "n/d") and canonically represented.
    fn check(got: Rational, want: &str) {
        assert_eq!(got.to_string(), want);
        let expected = big(want);
        assert_eq!(got, expected, "{got} vs {expected}");
        assert_eq!(hash_of(&got), hash_of(&expected));
        let fits = {
            let (n, d) = got.numer_denom();
            n.to_i64().is_some() && d.to_i64().is_some()
        };
        assert_eq!(is_small(&got), fits, "{want}: wrong representation");
    }

    #[test]
    fn construction_and_reduction() {
        check(r(6, 4), "3/2");
        check(r(-6, 4), "-3/2");
        check(r(6, -4), "-3/2");
        check(r(-6, -4), "3/2");
        check(r(0, -7), "0");
        check(r(i64::MIN, -1), "9223372036854775808");
        check(r(1, i64::MIN), "-1/9223372036854775808");
        check(r(2, i64::MIN), "-1/4611686018427387904");
        check(r(i64::MIN, i64::MIN), "1");
        assert_eq!(Rational::new(1, 0), None);
        check(Rational::from_big(BigRational::new(10.into(), (-4).into())), "-5/2");
        check(big("18446744073709551616/2"), "9223372036854775808");
        check(big("18446744073709551616/4"), "4611686018427387904");
    }

    #[test]
    fn arithmetic_cases() {
        let cases: &[(Rational, Rational, &str, &str, &str)] = &[
            (r(1, 2), r(1, 3), "5/6", "1/6", "1/6"),
            (r(3, 4), r(-3, 4), "0", "3/2", "-9/16"),
            (r(5, 1), r(7, 1), "12", "-2", "35"),
            (r(i64::MAX, 1), r(1, 1), "9223372036854775808", "9223372036854775806", "9223372036854775807"),
            (
                r(i64::MAX / 3, 1),
                r(7, 1),
                "3074457345618258609",
                "3074457345618258595",
                "21521201419327810214",
            ),
            (r(i64::MIN, 1), r(-1, 1), "-9223372036854775809", "-9223372036854775807", "9223372036854775808"),
            (
                r(1, i64::MAX),
                r(1, i64::MAX - 1),
                "18446744073709551613/85070591730234615838173535747377725442",
                "-1/85070591730234615838173535747377725442",
                "1/85070591730234615838173535747377725442",
            ),
            (
                big("100000000000000000000"),
                big("-99999999999999999999"),
                "1",
                "199999999999999999999",
                "-9999999999999999999900000000000000000000",
            ),
            (
                big("100000000000000000000/3"),
                big("3/100000000000000000000"),
                "10000000000000000000000000000000000000009/300000000000000000000",
                "9999999999999999999999999999999999999991/300000000000000000000",
                "1",
            ),
        ];
        for (a, b, sum, diff, prod) in cases {
            check(a + b, sum);
            check(a - b, diff);
            check(a * b, prod);
            check(b + a, sum);
            check(b * a, prod);
            let mut x = a.clone();
            x += b;
            check(x.clone(), sum);
            x -= b;
            assert_eq!(&x, a);
            x *= b;
            check(x, prod);
            check(-(a - b), &(b - a).to_string());
        }
    }

    #[test]
    fn big_results_demote() {
        let a = r(i64::MAX, 1) + r(1, 1);
        assert!(!is_small(&a));
        let back = &a - &r(1, 1);
        assert!(is_small(&back));
        assert_eq!(back, r(i64::MAX, 1));
        assert_eq!(hash_of(&back), hash_of(&r(i64::MAX, 1)));
        let m = -r(i64::MIN, 1); // 2^63: big
        assert!(!is_small(&m));
        assert!(is_small(&-m.clone()));
        assert_eq!(-m, r(i64::MIN, 1));
    }

    #[test]
    fn predicates_and_conversions() {
        assert!(Rational::zero().is_zero() && !Rational::one().is_zero());
        assert!(Rational::one().is_one() && !r(2, 2).is_zero() && r(2, 2).is_one());
        assert!(r(-1, 3).is_negative() && !r(-1, 3).is_positive());
        assert!(big("-100000000000000000000").is_negative());
        assert!(big("100000000000000000000").is_positive());
        assert_eq!(Rational::zero().signum(), 0);
        assert!(r(4, 2).is_integer() && !r(1, 2).is_integer());
        assert!(big("100000000000000000000").is_integer());
        assert!(!big("100000000000000000001/2").is_integer());
        check(r(-3, 7).abs(), "3/7");
        check(big("-100000000000000000000").abs(), "100000000000000000000");
        check(r(-3, 7).recip().unwrap(), "-7/3");
        check(r(i64::MIN, 1).recip().unwrap(), "-1/9223372036854775808");
        check(big("-1/9223372036854775808").recip().unwrap(), "-9223372036854775808");
        assert_eq!(Rational::zero().recip(), None);
        check(r(1, 2).checked_div(&r(3, 4)).unwrap(), "2/3");
        assert_eq!(r(1, 2).checked_div(&Rational::zero()), None);
        check(r(-2, 3).pow(3), "-8/27");
        check(r(5, 1).pow(0), "1");
        check(Rational::zero().pow(0), "1");
        check(r(2, 1).pow(64), "18446744073709551616");
        check(r(2, 1).pow(63), "9223372036854775808");
        check(r(-2, 1).pow(63), "-9223372036854775808");
        assert_eq!(r(1, 4).to_f64(), 0.25);
        assert_eq!(r(-7, 2).to_f64(), -3.5);
        assert_eq!(r(i64::MAX, 1).to_f64(), 2f64.powi(63));
        assert_eq!(big("1/100000000000000000000").to_f64(), 1e-20);
        // A denominator past 2^53 is not exact in f64, so dividing two f64s would round twice:
        // 1/(2^53 + 1) would come out as 2^-53, one ulp above the correctly rounded value.
        let past_exact = r(1, (1 << 53) + 1).to_f64();
        assert_eq!(past_exact, f64::from_bits(2f64.powi(-53).to_bits() - 1));
        assert_eq!(r(12, 1).as_i64(), Some(12));
        assert_eq!(r(1, 2).as_i64(), None);
        assert_eq!(big("100000000000000000000").as_i64(), None);
        assert_eq!(r(-3, 6).numer_denom(), (BigInt::from(-1), BigInt::from(2)));
        assert_eq!(format!("{:?}", r(-5, 1)), "-5");
        assert_eq!(Rational::from(-7), r(-7, 1));
        assert_eq!(Rational::from(i64::MIN), r(i64::MIN, 1));
    }

    #[test]
    fn ordering() {
        let sorted = [
            big("-100000000000000000000"),
            r(i64::MIN, 1),
            r(-3, 2),
            r(-1, 3),
            Rational::zero(),
            r(1, i64::MAX),
            r(1, 3),
            r(1, 2),
            r(2, 3),
            Rational::one(),
            r(i64::MAX, 1),
            big("100000000000000000000"),
        ];
        for (i, a) in sorted.iter().enumerate() {
            for (j, b) in sorted.iter().enumerate() {
                assert_eq!(a.cmp(b), i.cmp(&j), "{a} vs {b}");
                assert_eq!(a.partial_cmp(b), Some(i.cmp(&j)), "{a} vs {b}");
            }
        }
    }

    #[test]
    fn parse_decimal_cases() {
        let cases: &[(&str, Option<&str>)] = &[
            ("12", Some("12")),
            ("0.5", Some("1/2")),
            ("3.25", Some("13/4")),
            ("007", Some("7")),
            ("1.000", Some("1")),
            ("0.0", Some("0")),
            ("123456789012345678", Some("123456789012345678")),
            ("12345678901234567890", Some("12345678901234567890")),
            ("0.0000000000000000000001", Some("1/10000000000000000000000")),
            ("", None),
            (".5", None),
            ("5.", None),
            ("-1", None),
            ("+1", None),
            ("1e3", None),
            ("1.2.3", None),
            ("1 ", None),
            ("١", None),
        ];
        for (input, want) in cases {
            match (Rational::parse_decimal(input), want) {
                (Some(got), Some(w)) => check(got, w),
                (None, None) => {}
                (got, w) => panic!("{input:?}: got {got:?}, want {w:?}"),
            }
        }
    }

    #[test]
    fn square_roots() {
        let cases: &[(Rational, Option<&str>)] = &[
            (r(9, 4), Some("3/2")),
            (Rational::zero(), Some("0")),
            (Rational::one(), Some("1")),
            (r(2, 1), None),
            (r(9, 2), None),
            (r(-4, 1), None),
            (r(i64::MAX, 1), None),
            (big("100000000000000000000/9"), Some("10000000000/3")),
            (big("85070591730234615847396907784232501249"), Some("9223372036854775807")),
            (big("85070591730234615847396907784232501250"), None),
            (big("-85070591730234615847396907784232501249"), None),
        ];
        for (x, want) in cases {
            match (x.is_square(), want) {
                (Some(got), Some(w)) => {
                    check(got.clone(), w);
                    assert_eq!(&(&got * &got), x);
                }
                (None, None) => {}
                (got, w) => panic!("sqrt {x}: got {got:?}, want {w:?}"),
            }
        }
    }

    #[test]
    fn gcd_helpers() {
        for (a, b, g) in
            [(0u64, 0u64, 0u64), (0, 5, 5), (12, 18, 6), (u64::MAX, 3, 3), (1 << 40, 1 << 20, 1 << 20)]
        {
            assert_eq!(gcd_u64(a, b), g);
            assert_eq!(gcd_u128(u128::from(a), u128::from(b)), u128::from(g));
        }
        assert_eq!(gcd_u128(1 << 100, 6 << 90), 2 << 90);
    }
}
