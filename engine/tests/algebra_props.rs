//! Property tests of the exact algebra: field laws of `Rational` (against `BigRational` as an
//! oracle, across the small/big boundary), the grevlex order, ring laws and canonical form of
//! `Poly`, evaluation as a ring homomorphism, and Gröbner-basis normal forms.

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::ToPrimitive;
use proptest::prelude::*;
use versor_engine::algebra::{Budget, GroebnerBasis, LimitExceeded, Monomial, Poly, Rational, Var};

fn hash_of<T: Hash>(x: &T) -> u64 {
    let mut h = DefaultHasher::new();
    x.hash(&mut h);
    h.finish()
}

fn big(x: &Rational) -> BigRational {
    let (n, d) = x.numer_denom();
    BigRational::new(n, d)
}

/// Rationals of every size: small fractions, full-range `i64` fractions, values just past the
/// `i64` range, and genuinely big ones.
fn rational() -> impl Strategy<Value = Rational> {
    prop_oneof![
        (-12i64..=12, 1i64..=6).prop_map(|(n, d)| Rational::new(n, d).unwrap()),
        (any::<i64>(), any::<i64>()).prop_filter_map("zero denominator", |(n, d)| Rational::new(n, d)),
        (any::<i64>(), -8i64..=8, 1i64..=1000).prop_map(|(a, b, d)| {
            Rational::from_i64(a) * Rational::from_i64(b) * Rational::new(1, d).unwrap()
        }),
        (any::<i64>(), any::<i64>(), any::<i64>()).prop_filter_map("zero denominator", |(a, b, d)| {
            Some(Rational::from_i64(a) * Rational::from_i64(b) * Rational::new(1, d)?)
        }),
        prop::sample::select(vec![
            Rational::from_i64(i64::MAX / 3) * Rational::from_i64(7),
            Rational::from_i64(i64::MIN),
            Rational::from_i64(i64::MAX),
            Rational::new(1, i64::MAX).unwrap(),
            Rational::new(-1, i64::MIN).unwrap(),
            -Rational::from_i64(i64::MIN),
        ]),
    ]
}

fn monomial(vars: usize, max_exp: u8) -> impl Strategy<Value = Monomial> {
    prop::collection::vec(0..=max_exp, 0..=vars).prop_map(|e| Monomial::from_exps(&e))
}

fn small_coeff() -> impl Strategy<Value = Rational> {
    (-5i64..=5, 1i64..=3).prop_map(|(n, d)| Rational::new(n, d).unwrap())
}

/// Polynomials in up to four variables, degree ≤ 3 per variable, up to six terms.
fn poly() -> impl Strategy<Value = Poly> {
    prop::collection::vec((monomial(4, 3), small_coeff()), 0..=6).prop_map(Poly::from_terms)
}

fn point() -> impl Strategy<Value = Vec<Rational>> {
    prop::collection::vec((-7i64..=7, 1i64..=4).prop_map(|(n, d)| Rational::new(n, d).unwrap()), 4)
}

/// Generators of small ideals in three variables with integer coefficients.
fn ideal() -> impl Strategy<Value = Vec<Poly>> {
    let gen_poly = prop::collection::vec((monomial(3, 2), (-3i64..=3).prop_map(Rational::from_i64)), 2..=4)
        .prop_map(Poly::from_terms);
    prop::collection::vec(gen_poly, 1..=3)
}

/// Polynomials in the same three variables, for reducing modulo those ideals.
fn poly3() -> impl Strategy<Value = Poly> {
    prop::collection::vec((monomial(3, 3), small_coeff()), 0..=5).prop_map(Poly::from_terms)
}

fn basis_of(gens: &[Poly]) -> Option<GroebnerBasis> {
    GroebnerBasis::new(gens, &mut Budget::new(20_000)).ok()
}

/// Sparse monomials in up to `vars` variables: each exponent is 0 two times in three, so wide
/// vectors of low degree (the shapes the packed products are tuned for) are common.
fn sparse_monomial(vars: usize, max_exp: u8) -> impl Strategy<Value = Monomial> {
    prop::collection::vec(prop_oneof![2 => Just(0u8), 1 => 0..=max_exp], 0..=vars)
        .prop_map(|e| Monomial::from_exps(&e))
}

/// Polynomials for products across every multiplication path: few or many variables (on both
/// sides of the 24 stored inline, of 16 and 32 packed fields) and degrees that need from 1 to 8
/// bits per packed field.
fn wide_poly_pair() -> impl Strategy<Value = (Poly, Poly)> {
    (prop::sample::select(vec![3usize, 8, 16, 20, 24, 25, 32, 40]), 1u8..=12).prop_flat_map(|(vars, e)| {
        let p = move || {
            prop::collection::vec((sparse_monomial(vars, e), small_coeff()), 0..=12)
                .prop_map(Poly::from_terms)
        };
        (p(), p())
    })
}

/// The product the schoolbook way: one monomial multiple of `b` per term of `a`, summed.
fn mul_reference(a: &Poly, b: &Poly) -> Poly {
    a.terms().iter().fold(Poly::zero(), |acc, (m, c)| &acc + &b.mul_monomial(m, c))
}

/// Reference grevlex: degree, then the reversed exponent vector compared with smaller winning.
fn grevlex_reference(a: &Monomial, b: &Monomial) -> std::cmp::Ordering {
    let n = a.exps().len().max(b.exps().len());
    let key = |m: &Monomial| {
        let mut k: Vec<i32> = vec![m.degree() as i32];
        k.extend((0..n).rev().map(|i| -i32::from(m.exp(Var(i as u16)))));
        k
    };
    key(a).cmp(&key(b))
}

proptest! {
    #[test]
    fn rational_matches_bigrational(a in rational(), b in rational()) {
        let (ba, bb) = (big(&a), big(&b));
        prop_assert_eq!(big(&(&a + &b)), &ba + &bb);
        prop_assert_eq!(big(&(&a - &b)), &ba - &bb);
        prop_assert_eq!(big(&(&a * &b)), &ba * &bb);
        prop_assert_eq!(big(&-&a), -ba.clone());
        prop_assert_eq!(a.cmp(&b), ba.cmp(&bb));
        prop_assert_eq!(a.to_string(), ba.to_string());
        prop_assert_eq!(a.is_integer(), ba.is_integer());
        prop_assert_eq!(a.signum(), if ba.numer() < &BigInt::from(0) { -1 } else if ba.numer() == &BigInt::from(0) { 0 } else { 1 });
        match b.checked_div(&a) {
            Some(q) => prop_assert_eq!(big(&q), &bb / &ba),
            None => prop_assert!(a.is_zero()),
        }
    }

    #[test]
    fn rational_field_laws(a in rational(), b in rational(), c in rational()) {
        prop_assert_eq!(&a + &b, &b + &a);
        prop_assert_eq!(&a * &b, &b * &a);
        prop_assert_eq!(&(&a + &b) + &c, &a + &(&b + &c));
        prop_assert_eq!(&(&a * &b) * &c, &a * &(&b * &c));
        prop_assert_eq!(&a * &(&b + &c), &(&a * &b) + &(&a * &c));
        prop_assert_eq!(&a + &Rational::zero(), a.clone());
        prop_assert_eq!(&a * &Rational::one(), a.clone());
        prop_assert!((&a + &-&a).is_zero());
        prop_assert_eq!(&a - &b, &a + &-&b);
        if let Some(r) = a.recip() {
            prop_assert!((&a * &r).is_one());
            prop_assert_eq!(r.recip(), Some(a.clone()));
        } else {
            prop_assert!(a.is_zero());
        }
        // Owned and borrowed operator forms agree, as do the assigning forms.
        prop_assert_eq!(a.clone() + b.clone(), &a + &b);
        prop_assert_eq!(a.clone() - &b, &a - b.clone());
        prop_assert_eq!(a.clone() * b.clone(), &a * &b);
        let mut x = a.clone();
        x += &b;
        x *= &c;
        x -= &a;
        prop_assert_eq!(x, &(&(&a + &b) * &c) - &a);
        prop_assert_eq!(a.pow(3), &(&a * &a) * &a);
        prop_assert_eq!(a.abs(), if a.is_negative() { -&a } else { a.clone() });
    }

    #[test]
    fn rational_representation_is_canonical(a in rational(), b in rational()) {
        // However a value is reached, equal values are equal and hash equally.
        let sum = &a + &b;
        let rebuilt = Rational::from_big(big(&sum));
        prop_assert_eq!(&rebuilt, &sum);
        prop_assert_eq!(hash_of(&rebuilt), hash_of(&sum));
        let roundabout = &(&sum * &Rational::from_i64(3)) - &(&sum + &sum);
        prop_assert_eq!(&roundabout, &sum);
        prop_assert_eq!(hash_of(&roundabout), hash_of(&sum));
        let unreduced = BigRational::new_raw(big(&a).numer() * BigInt::from(6), big(&a).denom() * BigInt::from(6));
        prop_assert_eq!(Rational::from_big(unreduced), a.clone());
        let fits = a.is_integer() && big(&a).numer().to_i64().is_some();
        prop_assert_eq!(a.as_i64().is_some(), fits);
        if let Some(n) = a.as_i64() {
            prop_assert_eq!(Rational::from_i64(n), a.clone());
        }
        prop_assert_eq!((&a * &a).is_square(), Some(a.abs()));
        prop_assert_eq!(a.to_f64(), big(&a).to_f64().unwrap());
    }

    #[test]
    fn parse_decimal_is_exact(int in 0u64..1_000_000_000_000, frac in "[0-9]{1,30}") {
        let text = format!("{int}.{frac}");
        let want = Rational::from_big(BigRational::new(
            format!("{int}{frac}").parse::<BigInt>().unwrap(),
            num_traits::pow(BigInt::from(10), frac.len()),
        ));
        prop_assert_eq!(Rational::parse_decimal(&text), Some(want));
        prop_assert_eq!(Rational::parse_decimal(&int.to_string()), Some(Rational::from_big(BigRational::from_integer(BigInt::from(int)))));
        let neg = format!("-{int}");
        prop_assert_eq!(Rational::parse_decimal(&neg), None);
    }

    #[test]
    fn grevlex_is_a_total_order(a in monomial(6, 5), b in monomial(6, 5), c in monomial(6, 5)) {
        prop_assert_eq!(a.cmp(&b), grevlex_reference(&a, &b));
        prop_assert_eq!(a.cmp(&b), b.cmp(&a).reverse());
        prop_assert_eq!(a.cmp(&b) == std::cmp::Ordering::Equal, a == b);
        if a <= b && b <= c {
            prop_assert!(a <= c);
        }
        prop_assert!(Monomial::one() <= a);
    }

    #[test]
    fn grevlex_is_compatible_with_multiplication(a in monomial(6, 5), b in monomial(6, 5), c in monomial(6, 5)) {
        let (ac, bc) = (a.mul(&c), b.mul(&c));
        prop_assert_eq!(a.cmp(&b), ac.cmp(&bc));
        prop_assert!(a <= ac);
        prop_assert_eq!(ac.div(&c), Some(a.clone()));
        prop_assert_eq!(a.checked_mul(&c), Some(ac.clone()));
        let (l, g) = (a.lcm(&b), a.gcd(&b));
        prop_assert_eq!(l.mul(&g), a.mul(&b));
        prop_assert!(a.divides(&l) && b.divides(&l) && g.divides(&a) && g.divides(&b));
        prop_assert_eq!(ac.degree(), a.degree() + c.degree());
        prop_assert_eq!(hash_of(&ac), hash_of(&Monomial::from_exps(ac.exps())));
    }

    #[test]
    fn wide_monomials_order_and_arithmetic(a in sparse_monomial(40, 9), b in sparse_monomial(40, 9), c in sparse_monomial(40, 9)) {
        // Across the inline/heap boundary of the representation: the same laws as above.
        prop_assert_eq!(a.cmp(&b), grevlex_reference(&a, &b));
        prop_assert_eq!(a.cmp(&b) == std::cmp::Ordering::Equal, a == b);
        let (ac, bc) = (a.mul(&c), b.mul(&c));
        prop_assert_eq!(a.cmp(&b), ac.cmp(&bc));
        prop_assert_eq!(ac.div(&c), Some(a.clone()));
        prop_assert_eq!(ac.div(&a), Some(c.clone()));
        prop_assert_eq!(a.divides(&b), b.div(&a).is_some());
        let sums: Vec<u8> = (0..40).map(|i| a.exp(Var(i)) + c.exp(Var(i))).collect();
        prop_assert_eq!(&ac, &Monomial::from_exps(&sums));
        prop_assert_eq!(ac.degree(), a.degree() + c.degree());
        let (l, g) = (a.lcm(&b), a.gcd(&b));
        prop_assert_eq!(l.mul(&g), a.mul(&b));
        prop_assert_eq!(g.is_one(), a.is_coprime(&b));
        prop_assert_eq!(hash_of(&ac), hash_of(&Monomial::from_exps(ac.exps())));
        prop_assert!(ac.exps().last() != Some(&0));
        let mut padded = a.exps().to_vec();
        padded.extend([0, 0, 0]);
        let same = Monomial::from_exps(&padded);
        prop_assert_eq!(hash_of(&same), hash_of(&a));
        prop_assert_eq!(same, a.clone());
    }

    #[test]
    fn products_agree_on_every_path((a, b) in wide_poly_pair()) {
        // Packed in u64 or u128 keys at any field width, or not packed at all: the product is
        // the schoolbook one.
        let want = mul_reference(&a, &b);
        let got = &a * &b;
        prop_assert!(got.is_canonical());
        prop_assert_eq!(&got, &want);
        prop_assert_eq!(&b * &a, want);
        let sq = &a * &a;
        prop_assert!(sq.is_canonical());
        prop_assert_eq!(sq, mul_reference(&a, &a));
    }

    #[test]
    fn poly_ring_laws(a in poly(), b in poly(), c in poly()) {
        let ops = [&a + &b, &a - &b, &a * &b, -&a, a.scale(&Rational::new(-2, 3).unwrap()), a.monic(), a.pow(2)];
        for p in &ops {
            prop_assert!(p.is_canonical(), "{:?}", p);
        }
        prop_assert_eq!(&a + &b, &b + &a);
        prop_assert_eq!(&a * &b, &b * &a);
        prop_assert_eq!(&(&a + &b) + &c, &a + &(&b + &c));
        prop_assert_eq!(&(&a * &b) * &c, &a * &(&b * &c));
        prop_assert_eq!(&a * &(&b + &c), &(&a * &b) + &(&a * &c));
        prop_assert!((&a + &-&a).is_zero());
        prop_assert_eq!(&a - &b, &a + &-&b);
        prop_assert_eq!(&a + &Poly::zero(), a.clone());
        prop_assert_eq!(&a * &Poly::one(), a.clone());
        prop_assert!((&a * &Poly::zero()).is_zero());
        prop_assert_eq!(a.pow(3), &(&a * &a) * &a);
        prop_assert_eq!(a.checked_mul(&b, 255, usize::MAX), Ok(&a * &b));
        prop_assert_eq!(a.checked_pow(2, 255, usize::MAX), Ok(a.pow(2)));
        if !a.is_zero() && !b.is_zero() {
            prop_assert_eq!((&a * &b).total_degree(), a.total_degree() + b.total_degree());
            let need = a.total_degree() + b.total_degree();
            if need > 0 {
                prop_assert_eq!(a.checked_mul(&b, need - 1, usize::MAX), Err(LimitExceeded::Degree { limit: need - 1, needed: need }));
            }
            let terms = a.len() * b.len();
            prop_assert_eq!(a.checked_mul(&b, 255, terms - 1), Err(LimitExceeded::Terms { limit: terms - 1, needed: terms }));
            prop_assert!(a.monic().leading().unwrap().1.is_one());
        }
        // Rebuilding from the terms in any order gives the same polynomial.
        let mut shuffled = a.terms().to_vec();
        shuffled.reverse();
        shuffled.extend(b.terms().iter().cloned());
        shuffled.extend(b.terms().iter().map(|(m, k)| (m.clone(), -k)));
        prop_assert_eq!(Poly::from_terms(shuffled), a.clone());
    }

    #[test]
    fn eval_is_a_ring_homomorphism(a in poly(), b in poly(), x in point()) {
        prop_assert_eq!((&a * &b).eval(&x), &a.eval(&x) * &b.eval(&x));
        prop_assert_eq!((&a + &b).eval(&x), &a.eval(&x) + &b.eval(&x));
        prop_assert_eq!((-&a).eval(&x), -a.eval(&x));
        prop_assert_eq!(Poly::one().eval(&x), Rational::one());
        let xf: Vec<f64> = x.iter().map(Rational::to_f64).collect();
        prop_assert!((a.eval_f64(&xf) - a.eval(&x).to_f64()).abs() < 1e-9 * (1.0 + a.eval(&x).to_f64().abs()));
        // Substituting a variable is evaluating it early.
        for v in 0..4u16 {
            let s = a.substitute(Var(v), &x[usize::from(v)]);
            prop_assert!(s.is_canonical());
            prop_assert_eq!(s.degree_in(Var(v)), 0);
            prop_assert_eq!(s.eval(&x), a.eval(&x));
            if let Some((k, r)) = a.linear_in(Var(v)) {
                prop_assert!(k.is_canonical() && r.is_canonical());
                prop_assert_eq!(&(&k * &Poly::var(Var(v))) + &r, a.clone());
            } else {
                prop_assert!(a.degree_in(Var(v)) >= 2);
            }
        }
        // Missing coordinates count as zero.
        prop_assert_eq!(a.eval(&x[..2]), a.substitute(Var(2), &Rational::zero()).substitute(Var(3), &Rational::zero()).eval(&x));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn groebner_normal_forms(gens in ideal(), p in poly3(), r in poly3(), m in poly3()) {
        let Some(g) = basis_of(&gens) else { return Ok(()) };
        for g0 in &gens {
            prop_assert!(g.reduce(g0).is_zero(), "generator {:?} of {:?} does not reduce to 0 by {:?}", g0, gens, g.polys());
            prop_assert!(g.reduce(&(g0 * &m)).is_zero());
        }
        let np = g.reduce(&p);
        prop_assert!(np.is_canonical());
        prop_assert_eq!(g.reduce(&np), np.clone());
        prop_assert_eq!(g.reduce(&(&p + &r)), &np + &g.reduce(&r));
        prop_assert!(g.contains(&(&p - &np)));
        // No term of a normal form is divisible by a leading monomial of the basis (in its
        // block order: an eliminated variable, then grevlex).
        let leads = g.leading_monomials();
        for (t, _) in np.terms() {
            for lm in &leads {
                prop_assert!(!lm.divides(t));
            }
        }
        // A combination of the generators is in the ideal.
        let combo = gens.iter().fold(Poly::zero(), |acc, g0| &acc + &(g0 * &r));
        prop_assert!(g.contains(&combo));
        prop_assert_eq!(g.contains(&p), np.is_zero());
    }

    #[test]
    fn groebner_basis_is_reduced_and_unique(gens in ideal(), extra in poly3()) {
        let Some(g) = basis_of(&gens) else { return Ok(()) };
        let polys = g.polys();
        let leads = g.leading_monomials();
        prop_assert_eq!(leads.len(), polys.len());
        for (i, b) in polys.iter().enumerate() {
            prop_assert!(b.is_canonical());
            let lead = b.terms().iter().find(|(t, _)| *t == leads[i]);
            prop_assert!(lead.is_some_and(|(_, c)| c.is_one()), "not monic: {:?}", b);
            for (j, lm) in leads.iter().enumerate() {
                if i != j {
                    prop_assert!(b.terms().iter().all(|(t, _)| !lm.divides(t)), "not inter-reduced: {:?}", polys);
                }
            }
        }
        // Eliminated variables first, by index, then the rest by grevlex, largest first.
        let n = g.eliminated().count();
        prop_assert!(g.eliminated().zip(g.eliminated().skip(1)).all(|(a, b)| a < b));
        prop_assert!(leads[n..].windows(2).all(|w| w[0] > w[1]));
        if g.is_trivial() {
            prop_assert_eq!(polys, &[Poly::one()][..]);
        }
        // The same ideal, presented differently, has a basis of the same ideal (which variables
        // are eliminated can depend on the presentation, so the basis itself may differ): each
        // contains the other's polynomials.
        let same = |a: &GroebnerBasis, b: &GroebnerBasis| {
            a.polys().iter().all(|p| b.contains(p)) && b.polys().iter().all(|p| a.contains(p))
        };
        let mut rev = gens.clone();
        rev.reverse();
        prop_assert!(basis_of(&rev).is_some_and(|b| same(&b, &g)));
        prop_assert!(basis_of(polys).is_some_and(|b| same(&b, &g)));
        let mut more = gens.clone();
        more.push(&gens[0] * &extra);
        more.push(gens[0].scale(&Rational::from_i64(-4)));
        if let Some(g2) = basis_of(&more) {
            prop_assert!(same(&g2, &g));
        }
    }
}
