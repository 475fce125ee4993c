//! Ideal membership with a witness: cofactors `cᵢ` with `target = Σ cᵢ·gᵢ` exactly.
//!
//! [`super::GroebnerBasis`] answers *whether* a polynomial is in an ideal; a certificate that an
//! independent checker can re-multiply needs *how*. [`express`] runs Buchberger's algorithm again
//! with every basis element carrying its representation in the original generators, then divides
//! the target by that basis, accumulating the quotients in the same coordinates. It is only used
//! to produce certificates, after the fast path has already decided membership, so it favours
//! simplicity: no chain criterion, no inter-reduction (a Gröbner basis need not be reduced for
//! its normal forms to decide membership).
//!
//! Before that, as [`super::GroebnerBasis`] does, every variable that a generator gives linearly
//! (`M = R(q)`: nine entries of `M`) is substituted out, with the quotients of the substitution
//! kept, so that Buchberger's algorithm runs only on what is left (for Shepperd's method, the
//! unit norm alone, instead of ten generators in thirteen variables).

use super::groebner::{Budget, BudgetExceeded, cost, divide_with_quotients, solvable};
use super::monomial::{Monomial, Var};
use super::poly::Poly;
use super::rational::Rational;

/// A basis element and its coordinates: `poly = Σ rep[i]·generators[i]`.
struct Tracked {
    poly: Poly,
    rep: Vec<Poly>,
}

fn step(budget: &mut Budget, used: &mut u64) -> Result<(), BudgetExceeded> {
    if budget.steps_left == 0 {
        return Err(BudgetExceeded { steps: *used });
    }
    budget.steps_left -= 1;
    *used += 1;
    Ok(())
}

/// Adds `c·t·rep` to `acc`, entry by entry; `None` if an exponent would exceed 255.
fn add_scaled(acc: &mut [Poly], rep: &[Poly], t: &Monomial, c: &Rational) -> Option<()> {
    for (a, r) in acc.iter_mut().zip(rep) {
        if !r.is_zero() {
            *a = a.add(&r.checked_mul_monomial(t, c)?);
        }
    }
    Some(())
}

/// Reduces `p` (with coordinates `rep`) by `basis` (monic) until no term is divisible by a
/// leading monomial: returns the remainder and its coordinates. One heap division records the
/// quotients; the coordinates are then `rep − Σ quotient_k·rep_k`, one product per element.
fn reduce(
    basis: &[Tracked],
    p: Poly,
    mut rep: Vec<Poly>,
    budget: &mut Budget,
    used: &mut u64,
) -> Result<(Poly, Vec<Poly>), BudgetExceeded> {
    let polys: Vec<Poly> = basis.iter().map(|b| b.poly.clone()).collect();
    let (r, quotients) = divide_with_quotients(&polys, &p, budget, used)?;
    for (b, q) in basis.iter().zip(&quotients) {
        if q.is_zero() {
            continue;
        }
        for (a, x) in rep.iter_mut().zip(&b.rep) {
            if x.is_zero() {
                continue;
            }
            let work = q.len().saturating_mul(x.len()) as u64;
            if budget.steps_left < work {
                *used += budget.steps_left;
                budget.steps_left = 0;
                return Err(BudgetExceeded { steps: *used });
            }
            budget.steps_left -= work;
            *used += work;
            if q.total_degree() + x.total_degree() > 255 {
                return Err(BudgetExceeded { steps: *used });
            }
            *a = a.sub(&q.mul(x));
        }
    }
    Ok((r, rep))
}

/// `t` monic, with its coordinates scaled alike.
fn monic(poly: Poly, rep: Vec<Poly>) -> Tracked {
    match poly.leading().map(|(_, c)| c.recip()) {
        Some(Some(k)) if !k.is_one() => {
            Tracked { poly: poly.scale(&k), rep: rep.iter().map(|p| p.scale(&k)).collect() }
        }
        _ => Tracked { poly, rep },
    }
}

/// Takes `work` units, or all that are left and stops.
fn charge(budget: &mut Budget, used: &mut u64, work: u64) -> Result<(), BudgetExceeded> {
    if budget.steps_left < work {
        *used += budget.steps_left;
        budget.steps_left = 0;
        return Err(BudgetExceeded { steps: *used });
    }
    budget.steps_left -= work;
    *used += work;
    Ok(())
}

/// One substitution `x := f` (from the generator `g = c·(x − f)`): `p(x := f)` and the quotient
/// `Q` with `p − p(x := f) = (x − f)·Q`.
///
/// Writing `p = Σₑ aₑ·xᵉ` with the `aₑ` free of `x`, `p(x := f) = Σₑ aₑ·fᵉ` and
/// `Q = Σₑ aₑ·hₑ`, where `hₑ = (xᵉ − fᵉ)/(x − f) = x·hₑ₋₁ + fᵉ⁻¹` (`h₀ = 0`).
fn split_off(
    p: &Poly,
    x: Var,
    f: &Poly,
    budget: &mut Budget,
    used: &mut u64,
) -> Result<(Poly, Poly), BudgetExceeded> {
    let mut by_power: Vec<Vec<(Monomial, Rational)>> = Vec::new();
    let mut rest = Vec::new();
    for (m, c) in p.terms() {
        match m.exp(x) {
            0 => rest.push((m.clone(), c.clone())),
            e => {
                let e = usize::from(e);
                if by_power.len() < e {
                    by_power.resize(e, Vec::new());
                }
                by_power[e - 1].push((m.with_exp(x, 0), c.clone()));
            }
        }
    }
    if by_power.is_empty() {
        return Ok((p.clone(), Poly::zero()));
    }
    let overflow = |used: &u64| BudgetExceeded { steps: *used };
    let xp = Poly::var(x);
    let (mut substituted, mut quotient) = (Poly::from_terms(rest), Poly::zero());
    // f^(e−1) and h_e as e runs up.
    let (mut f_pow, mut h) = (Poly::one(), Poly::zero());
    for terms in by_power {
        if h.total_degree() >= 255 || f_pow.total_degree() + f.total_degree() > 255 {
            return Err(overflow(used));
        }
        h = xp.mul(&h).add(&f_pow);
        let next = f_pow.mul(f);
        charge(
            budget,
            used,
            cost(
                f_pow.len().saturating_mul(f.len()),
                f_pow.max_coefficient_bits() + f.max_coefficient_bits(),
            ),
        )?;
        f_pow = next;
        if terms.is_empty() {
            continue;
        }
        let a = Poly::from_terms(terms);
        let work = a.len().saturating_mul(f_pow.len() + h.len());
        charge(budget, used, cost(work, a.max_coefficient_bits() + f_pow.max_coefficient_bits()))?;
        if a.total_degree() + f_pow.total_degree().max(h.total_degree()) > 255 {
            return Err(overflow(used));
        }
        substituted = substituted.add(&a.mul(&f_pow));
        quotient = quotient.add(&a.mul(&h));
    }
    Ok((substituted, quotient))
}

/// Cofactors `c` with `target = Σ c[i]·generators[i]`, or `None` when `target` is not in the
/// ideal; `Err` when the budget runs out first.
pub fn express(
    generators: &[Poly],
    target: &Poly,
    budget: &mut Budget,
) -> Result<Option<Vec<Poly>>, BudgetExceeded> {
    let mut used = 0u64;
    // Each stage eliminates one variable: generator `k` is `c·(x − f)`; the quotients of the
    // target and of every generator by `x − f` are kept for the way back.
    struct Stage {
        k: usize,
        c: Rational,
        target_q: Poly,
        gen_q: Vec<(usize, Poly)>,
    }
    let mut gens: Vec<Poly> = generators.to_vec();
    let mut target = target.clone();
    let mut stages: Vec<Stage> = Vec::new();
    while let Some((k, x, f)) = gens.iter().enumerate().find_map(|(k, g)| solvable(g).map(|(x, f)| (k, x, f)))
    {
        let c =
            gens[k].terms().iter().find(|(m, _)| m.exp(x) == 1).map(|(_, c)| c.clone()).expect("x occurs");
        let (t, target_q) = split_off(&target, x, &f, budget, &mut used)?;
        target = t;
        let mut gen_q = Vec::new();
        for (j, g) in gens.iter_mut().enumerate() {
            if j == k || g.is_zero() {
                continue;
            }
            let (s, q) = split_off(g, x, &f, budget, &mut used)?;
            if !q.is_zero() {
                gen_q.push((j, q));
                *g = s;
            }
        }
        gens[k] = Poly::zero();
        stages.push(Stage { k, c, target_q, gen_q });
    }
    let Some(mut cof) = express_by_buchberger(&gens, &target, budget, &mut used)? else {
        return Ok(None);
    };
    // target_s = target_{s+1} + (g_k/c)·Q_t and g_j,s = g_j,s+1 + (g_k/c)·Q_j, so
    // c_k = (Q_t − Σ c_j·Q_j)/c, the other cofactors unchanged.
    for stage in stages.into_iter().rev() {
        let mut ck = stage.target_q;
        for (j, q) in &stage.gen_q {
            if cof[*j].is_zero() {
                continue;
            }
            charge(
                budget,
                &mut used,
                cost(
                    cof[*j].len().saturating_mul(q.len()),
                    cof[*j].max_coefficient_bits() + q.max_coefficient_bits(),
                ),
            )?;
            if cof[*j].total_degree() + q.total_degree() > 255 {
                return Err(BudgetExceeded { steps: used });
            }
            ck = ck.sub(&cof[*j].mul(q));
        }
        let inv = stage.c.recip().expect("a nonzero coefficient");
        cof[stage.k] = ck.scale(&inv);
    }
    Ok(Some(cof))
}

/// [`express`] by Buchberger's algorithm with tracked coordinates, once the linear generators
/// are gone.
fn express_by_buchberger(
    generators: &[Poly],
    target: &Poly,
    budget: &mut Budget,
    used_before: &mut u64,
) -> Result<Option<Vec<Poly>>, BudgetExceeded> {
    let n = generators.len();
    let mut used = *used_before;
    let mut basis: Vec<Tracked> = Vec::new();
    for (i, g) in generators.iter().enumerate() {
        if g.is_zero() {
            continue;
        }
        let mut rep = vec![Poly::zero(); n];
        rep[i] = Poly::one();
        basis.push(monic(g.clone(), rep));
    }
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    for j in 0..basis.len() {
        for i in 0..j {
            pairs.push((i, j));
        }
    }
    // Buchberger with the product criterion; pairs in the order they arise.
    let mut next = 0;
    while next < pairs.len() {
        let (i, j) = pairs[next];
        next += 1;
        step(budget, &mut used)?;
        let (li, ci) = basis[i].poly.leading().map(|(m, c)| (m.clone(), c.clone())).expect("nonzero");
        let (lj, cj) = basis[j].poly.leading().map(|(m, c)| (m.clone(), c.clone())).expect("nonzero");
        if li.is_coprime(&lj) {
            continue;
        }
        let lcm = li.lcm(&lj);
        let (ti, tj) = (lcm.div(&li), lcm.div(&lj));
        let (Some(ti), Some(tj)) = (ti, tj) else { return Err(BudgetExceeded { steps: used }) };
        // s = (1/ci)·ti·bi − (1/cj)·tj·bj
        let (ki, kj) = (ci.recip().expect("nonzero"), -cj.recip().expect("nonzero"));
        let overflow = || BudgetExceeded { steps: used };
        let s = basis[i]
            .poly
            .checked_mul_monomial(&ti, &ki)
            .ok_or_else(overflow)?
            .add(&basis[j].poly.checked_mul_monomial(&tj, &kj).ok_or_else(overflow)?);
        let mut rep = vec![Poly::zero(); n];
        add_scaled(&mut rep, &basis[i].rep, &ti, &ki).ok_or_else(overflow)?;
        add_scaled(&mut rep, &basis[j].rep, &tj, &kj).ok_or_else(overflow)?;
        let (r, rep) = reduce(&basis, s, rep, budget, &mut used)?;
        if r.is_zero() {
            continue;
        }
        let t = basis.len();
        basis.push(monic(r, rep));
        for i in 0..t {
            pairs.push((i, t));
        }
    }
    // target − Σ q·b = remainder; accumulate −(coordinates of the subtracted part).
    let (r, rep) = reduce(&basis, target.clone(), vec![Poly::zero(); n], budget, &mut used)?;
    *used_before = used;
    if !r.is_zero() {
        return Ok(None);
    }
    // `rep` holds the coordinates of (remainder − target) = −target.
    Ok(Some(rep.into_iter().map(|p| p.neg()).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algebra::Var;

    fn v(i: u16) -> Poly {
        Poly::var(Var(i))
    }

    fn c(n: i64) -> Poly {
        Poly::constant(Rational::from_i64(n))
    }

    fn combine(gens: &[Poly], cof: &[Poly]) -> Poly {
        gens.iter().zip(cof).fold(Poly::zero(), |acc, (g, c)| acc.add(&g.mul(c)))
    }

    #[test]
    fn cofactors_multiply_back_to_the_target() {
        // x y − y and t (x − 1) − 1: y is in the ideal (the saturation by x − 1).
        let (x, y, t) = (v(0), v(1), v(2));
        let gens = vec![x.mul(&y).sub(&y), t.mul(&x.sub(&c(1))).sub(&c(1))];
        let cof = express(&gens, &y, &mut Budget::new(10_000)).unwrap().expect("y is in the ideal");
        assert_eq!(combine(&gens, &cof), y);
        // x is not.
        assert_eq!(express(&gens, &x, &mut Budget::new(10_000)).unwrap(), None);
    }

    #[test]
    fn unit_norm_cofactors() {
        let q: Vec<Poly> = (0..4).map(v).collect();
        let n2 = q.iter().fold(Poly::zero(), |a, p| a.add(&p.mul(p)));
        let gens = vec![n2.sub(&c(1)), q[0].sub(&c(1))];
        // q1² + q2² + q3² is in the ideal.
        let target = q[1].mul(&q[1]).add(&q[2].mul(&q[2])).add(&q[3].mul(&q[3]));
        let cof = express(&gens, &target, &mut Budget::new(10_000)).unwrap().unwrap();
        assert_eq!(combine(&gens, &cof), target);
    }

    #[test]
    fn linear_generators_are_substituted_and_their_cofactors_recovered() {
        // m0 = q0² + q1 q2 and 3·m1 = m0² − q1 (a chain: m1's f mentions m0), with the unit
        // circle q0² + q1² = 1; the target mentions m0 and m1 to the second power and mixes
        // them with the circle.
        let (m0, m1, q0, q1, q2) = (v(0), v(1), v(2), v(3), v(4));
        let circle = q0.mul(&q0).add(&q1.mul(&q1)).sub(&c(1));
        let f0 = q0.mul(&q0).add(&q1.mul(&q2));
        let gens =
            vec![m1.scale(&Rational::from_i64(3)).sub(&m0.mul(&m0)).add(&q1), circle.clone(), m0.sub(&f0)];
        let m1_value = f0.mul(&f0).sub(&q1).scale(&Rational::from_i64(3).recip().unwrap());
        // m1² − (value of m1)² + (m0 − f0)·q2 + q2·(q0² + q1² − 1): in the ideal.
        let target =
            m1.mul(&m1).sub(&m1_value.mul(&m1_value)).add(&m0.sub(&f0).mul(&q2)).add(&q2.mul(&circle));
        let cof = express(&gens, &target, &mut Budget::new(1_000_000)).unwrap().expect("in the ideal");
        assert_eq!(combine(&gens, &cof), target);
        // Off by q2: not in the ideal, and no cofactors are made up.
        let off = target.add(&q2);
        assert_eq!(express(&gens, &off, &mut Budget::new(1_000_000)).unwrap(), None);
        // A linear generator that is also the whole story: x − 1 and (x − 1)·y + x² − 1.
        let (x, y) = (v(0), v(1));
        let gens = vec![x.sub(&c(1))];
        let target = x.sub(&c(1)).mul(&y).add(&x.mul(&x)).sub(&c(1));
        let cof = express(&gens, &target, &mut Budget::new(10_000)).unwrap().unwrap();
        assert_eq!(combine(&gens, &cof), target);
    }

    #[test]
    fn the_budget_bounds_the_work() {
        let (x, y, z) = (v(0), v(1), v(2));
        let gens = vec![x.mul(&y).sub(&z), y.mul(&z).sub(&x), z.mul(&x).sub(&y)];
        assert!(express(&gens, &x.mul(&y).mul(&z), &mut Budget::new(1)).is_err());
    }
}
