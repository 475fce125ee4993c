//! Ideal membership with a witness: cofactors `cᵢ` with `target = Σ cᵢ·gᵢ` exactly.
//!
//! [`super::GroebnerBasis`] answers *whether* a polynomial is in an ideal; a certificate that an
//! independent checker can re-multiply needs *how*. [`express`] runs Buchberger's algorithm again
//! with every basis element carrying its representation in the original generators, then divides
//! the target by that basis, accumulating the quotients in the same coordinates. It is only used
//! to produce certificates, after the fast path has already decided membership, so it favours
//! simplicity: no chain criterion, no inter-reduction (a Gröbner basis need not be reduced for
//! its normal forms to decide membership).

use super::groebner::{Budget, BudgetExceeded};
use super::monomial::Monomial;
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

/// Reduces `p` (with coordinates `rep`) by `basis` until no term is divisible by a leading
/// monomial: returns the remainder and its coordinates.
fn reduce(
    basis: &[Tracked],
    p: Poly,
    mut rep: Vec<Poly>,
    budget: &mut Budget,
    used: &mut u64,
) -> Result<(Poly, Vec<Poly>), BudgetExceeded> {
    let mut rem: Vec<(Monomial, Rational)> = Vec::new();
    let mut work = p;
    while let Some((m, c)) = work.leading().map(|(m, c)| (m.clone(), c.clone())) {
        let hit = basis.iter().find_map(|b| {
            let (lm, lc) = b.poly.leading()?;
            let t = m.div(lm)?;
            Some((b, t, lc.clone()))
        });
        match hit {
            Some((b, t, lc)) => {
                step(budget, used)?;
                let k = -(c.checked_div(&lc).ok_or(BudgetExceeded { steps: *used })?);
                // work := work − (c/lc)·t·b, and the same for the coordinates.
                let sub = b.poly.checked_mul_monomial(&t, &k).ok_or(BudgetExceeded { steps: *used })?;
                work = work.add(&sub);
                add_scaled(&mut rep, &b.rep, &t, &k).ok_or(BudgetExceeded { steps: *used })?;
            }
            None => {
                rem.push((m.clone(), c.clone()));
                work = work.sub(&Poly::term(m, c));
            }
        }
    }
    Ok((Poly::from_terms(rem), rep))
}

/// Cofactors `c` with `target = Σ c[i]·generators[i]`, or `None` when `target` is not in the
/// ideal; `Err` when the budget runs out first.
pub fn express(
    generators: &[Poly],
    target: &Poly,
    budget: &mut Budget,
) -> Result<Option<Vec<Poly>>, BudgetExceeded> {
    let n = generators.len();
    let mut used = 0u64;
    let mut basis: Vec<Tracked> = Vec::new();
    for (i, g) in generators.iter().enumerate() {
        if g.is_zero() {
            continue;
        }
        let mut rep = vec![Poly::zero(); n];
        rep[i] = Poly::one();
        basis.push(Tracked { poly: g.clone(), rep });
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
        basis.push(Tracked { poly: r, rep });
        for i in 0..t {
            pairs.push((i, t));
        }
    }
    // target − Σ q·b = remainder; accumulate −(coordinates of the subtracted part).
    let (r, rep) = reduce(&basis, target.clone(), vec![Poly::zero(); n], budget, &mut used)?;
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
    fn the_budget_bounds_the_work() {
        let (x, y, z) = (v(0), v(1), v(2));
        let gens = vec![x.mul(&y).sub(&z), y.mul(&z).sub(&x), z.mul(&x).sub(&y)];
        assert!(express(&gens, &x.mul(&y).mul(&z), &mut Budget::new(1)).is_err());
    }
}
