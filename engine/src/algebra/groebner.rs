//! Gröbner bases by Buchberger's algorithm: [`GroebnerBasis`] (the reduced basis of an ideal in
//! grevlex), the step [`Budget`] that bounds the work, [`BudgetExceeded`], and normal forms.

use std::collections::{BTreeSet, HashSet};

use super::monomial::Monomial;
use super::poly::{Poly, merge_into};
use super::rational::Rational;

/// Work allowance for one computation; input can make Buchberger's algorithm arbitrarily
/// expensive, so every reduction step (one leading-term cancellation) and every S-pair taken
/// from the queue costs one step.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Budget {
    /// Steps still allowed; decremented as work is done.
    pub steps_left: u64,
}

impl Budget {
    /// A budget of `steps` steps.
    pub fn new(steps: u64) -> Budget {
        Budget { steps_left: steps }
    }
}

/// The computation stopped before finishing.
///
/// Also returned when Buchberger's algorithm would need an exponent above 255 (the widest a
/// monomial stores): it cannot finish exactly, which for the caller is the same as running out
/// of room.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BudgetExceeded {
    /// Steps this computation had taken when it stopped.
    pub steps: u64,
}

/// Why a reduction stopped early (both are reported as [`BudgetExceeded`]; kept apart so the
/// reason is explicit where it arises).
enum Stop {
    Budget,
    Overflow,
}

/// Counts the steps one computation takes against the caller's budget.
struct Meter<'a> {
    budget: &'a mut Budget,
    used: u64,
}

impl Meter<'_> {
    fn step(&mut self) -> Result<(), Stop> {
        if self.budget.steps_left == 0 {
            return Err(Stop::Budget);
        }
        self.budget.steps_left -= 1;
        self.used += 1;
        Ok(())
    }

    fn exceeded(&self) -> BudgetExceeded {
        BudgetExceeded { steps: self.used }
    }
}

/// The reduced Gröbner basis of an ideal for grevlex: monic, inter-reduced, sorted by leading
/// monomial (largest first). It is unique for the ideal, so two ideals are equal exactly when
/// their bases are, and `p` is in the ideal exactly when its normal form is 0.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct GroebnerBasis {
    polys: Vec<Poly>,
}

type Term = (Monomial, Rational);

/// `c·t·tail(g)` for monic `g`, or `None` if an exponent would overflow.
fn shifted_tail(g: &Poly, t: &Monomial, c: &Rational) -> Option<Vec<Term>> {
    g.terms()[1..].iter().map(|(m, k)| Some((m.checked_mul(t)?, k * c))).collect()
}

/// Full normal form of `p` modulo the monic polynomials `basis`.
///
/// With `strict`, a needed product whose exponents do not fit stops the reduction with
/// `Stop::Overflow`; without, that divisor is simply not used for that term, so the result is
/// still congruent to `p` (sound), only possibly not fully reduced.
fn normal_form(basis: &[Poly], p: &Poly, meter: &mut Meter<'_>, strict: bool) -> Result<Poly, Stop> {
    let mut rem: Vec<Term> = Vec::new();
    let mut work: Vec<Term> = p.terms().to_vec();
    // Each reduction merges the rest of `work` with a shifted tail into `spare`, and the two
    // swap: two buffers for the whole reduction instead of one allocation per step.
    let mut spare: Vec<Term> = Vec::new();
    let mut start = 0;
    // Terms before `start` have been moved to `rem`; reducing the term at `start` only touches
    // smaller monomials, so the remainder is final once written.
    while start < work.len() {
        let (m, c) = &work[start];
        let mut step: Option<(&Poly, Monomial, Option<Vec<Term>>)> = None;
        for g in basis {
            let Some((lm, _)) = g.leading() else { continue };
            let Some(t) = m.div(lm) else { continue };
            // Every tail monomial u has deg u ≤ deg lm, so an exponent of t·u is at most
            // deg t + deg lm = deg m: up to 255 nothing can overflow and the tail is formed
            // lazily while merging. Beyond, it is formed (checked) up front.
            if m.degree() <= 255 {
                step = Some((g, t, None));
                break;
            }
            match shifted_tail(g, &t, &-c) {
                Some(tail) => {
                    step = Some((g, t, Some(tail)));
                    break;
                }
                None if strict => return Err(Stop::Overflow),
                None => {}
            }
        }
        match step {
            Some((g, t, tail)) => {
                meter.step()?;
                let neg = -c;
                spare.clear();
                let rest = work.drain(start + 1..);
                match tail {
                    Some(tail) => merge_into(&mut spare, rest, tail),
                    None => {
                        let tail = g.terms()[1..].iter().map(|(u, k)| (u.mul(&t), k * &neg));
                        merge_into(&mut spare, rest, tail);
                    }
                }
                std::mem::swap(&mut work, &mut spare);
                start = 0;
            }
            None => {
                rem.push(std::mem::replace(&mut work[start], (Monomial::one(), Rational::zero())));
                start += 1;
            }
        }
    }
    Ok(Poly::from_canonical(rem))
}

/// The S-polynomial of monic `f` and `g`, or `None` if an exponent would overflow.
fn s_poly(f: &Poly, g: &Poly, lcm: &Monomial) -> Option<Poly> {
    let (lf, lg) = (f.leading()?.0, g.leading()?.0);
    let one = Rational::one();
    let a = shifted_tail(f, &lcm.div(lf)?, &one)?;
    let b = shifted_tail(g, &lcm.div(lg)?, &-one)?;
    let mut out = Vec::with_capacity(a.len() + b.len());
    merge_into(&mut out, a, b);
    Some(Poly::from_canonical(out))
}

/// The leading monomial (1 for 0, which never occurs in a basis).
fn lm(p: &Poly) -> Monomial {
    p.leading().map_or_else(Monomial::one, |(m, _)| m.clone())
}

fn ordered(i: usize, j: usize) -> (usize, usize) {
    if i < j { (i, j) } else { (j, i) }
}

impl GroebnerBasis {
    /// The basis of the ideal `generators` spans (zero generators ignored; none at all gives
    /// the zero ideal, whose basis is empty).
    ///
    /// Buchberger's algorithm with the normal selection strategy (smallest lcm first), skipping
    /// pairs by the product criterion (coprime leading monomials) and Buchberger's chain
    /// criterion; the result is then minimised and inter-reduced.
    pub fn new(generators: &[Poly], budget: &mut Budget) -> Result<GroebnerBasis, BudgetExceeded> {
        let mut meter = Meter { budget, used: 0 };
        let trivial = || GroebnerBasis { polys: vec![Poly::one()] };
        let mut g: Vec<Poly> = Vec::new();
        for p in generators {
            if p.is_zero() {
                continue;
            }
            if p.as_constant().is_some() {
                return Ok(trivial());
            }
            let p = p.monic();
            if !g.contains(&p) {
                g.push(p);
            }
        }
        if g.is_empty() {
            return Ok(GroebnerBasis { polys: g });
        }

        // Pairs still to do, by (lcm, i, j) so the smallest lcm comes first; `pending` mirrors
        // it for the chain criterion's membership test. Pairs with coprime leading monomials
        // are never queued: their S-polynomials reduce to 0 (product criterion), which is all
        // the chain criterion needs to know about a pair that is not pending.
        let mut queue: BTreeSet<(Monomial, usize, usize)> = BTreeSet::new();
        let mut pending: HashSet<(usize, usize)> = HashSet::new();
        let mut lms: Vec<Monomial> = g.iter().map(lm).collect();
        let add_pairs = |lms: &[Monomial],
                         queue: &mut BTreeSet<(Monomial, usize, usize)>,
                         pending: &mut HashSet<(usize, usize)>,
                         t: usize| {
            let lt = &lms[t];
            for (i, li) in lms[..t].iter().enumerate() {
                if li.is_coprime(lt) {
                    continue;
                }
                queue.insert((li.lcm(lt), i, t));
                pending.insert((i, t));
            }
        };
        for t in 1..g.len() {
            add_pairs(&lms, &mut queue, &mut pending, t);
        }

        while let Some((lcm, i, j)) = queue.pop_first() {
            pending.remove(&(i, j));
            meter.step().map_err(|_| meter.exceeded())?;
            let chain = lms.iter().enumerate().any(|(k, lk)| {
                k != i
                    && k != j
                    && lk.divides(&lcm)
                    && !pending.contains(&ordered(i, k))
                    && !pending.contains(&ordered(j, k))
            });
            if chain {
                continue;
            }
            let Some(s) = s_poly(&g[i], &g[j], &lcm) else {
                return Err(meter.exceeded());
            };
            let r = normal_form(&g, &s, &mut meter, true).map_err(|_| meter.exceeded())?;
            if r.is_zero() {
                continue;
            }
            if r.as_constant().is_some() {
                return Ok(trivial());
            }
            let r = r.monic();
            lms.push(lm(&r));
            g.push(r);
            add_pairs(&lms, &mut queue, &mut pending, g.len() - 1);
        }

        // Minimise: drop every element whose leading monomial another one's divides (of equal
        // leading monomials keep the first), then inter-reduce the rest.
        let keep: Vec<bool> = (0..g.len())
            .map(|i| !(0..g.len()).any(|k| k != i && lms[k].divides(&lms[i]) && (lms[k] != lms[i] || k < i)))
            .collect();
        let minimal: Vec<Poly> = g.into_iter().zip(keep).filter_map(|(p, k)| k.then_some(p)).collect();
        let mut reduced = Vec::with_capacity(minimal.len());
        for (i, p) in minimal.iter().enumerate() {
            let others: Vec<Poly> =
                minimal.iter().enumerate().filter(|&(k, _)| k != i).map(|(_, q)| q.clone()).collect();
            // The leading term is not divisible by any other leading monomial, so it stays.
            let r = normal_form(&others, p, &mut meter, true).map_err(|_| meter.exceeded())?;
            reduced.push(r.monic());
        }
        reduced.sort_by_key(|p| std::cmp::Reverse(lm(p)));
        Ok(GroebnerBasis { polys: reduced })
    }

    /// The basis polynomials, largest leading monomial first.
    pub fn polys(&self) -> &[Poly] {
        &self.polys
    }

    /// Whether the ideal is the whole ring (basis `{1}`): the generators have no common zero,
    /// i.e. the hypotheses are inconsistent.
    pub fn is_trivial(&self) -> bool {
        matches!(self.polys.as_slice(), [p] if p.as_constant().is_some_and(|c| c.is_one()))
    }

    /// The normal form of `p`: the unique representative of `p` modulo the ideal with no term
    /// divisible by a leading monomial of the basis.
    ///
    /// If a reduction step would need an exponent above 255 (only possible when `p` itself has
    /// degree above 255), that term is left in place: the result is then still congruent to
    /// `p` but not fully reduced, so a zero result always means `p` is in the ideal.
    pub fn reduce(&self, p: &Poly) -> Poly {
        let mut budget = Budget::new(u64::MAX);
        let mut meter = Meter { budget: &mut budget, used: 0 };
        match normal_form(&self.polys, p, &mut meter, false) {
            Ok(r) => r,
            // Unreachable: 2^64 steps cannot be taken, and overflow is not fatal here.
            Err(_) => p.clone(),
        }
    }

    /// [`GroebnerBasis::reduce`], charging each leading-term cancellation to `budget`.
    pub fn reduce_with_budget(&self, p: &Poly, budget: &mut Budget) -> Result<Poly, BudgetExceeded> {
        let mut meter = Meter { budget, used: 0 };
        normal_form(&self.polys, p, &mut meter, false).map_err(|_| meter.exceeded())
    }

    /// Whether `p` is in the ideal (its normal form is 0).
    pub fn contains(&self, p: &Poly) -> bool {
        self.reduce(p).is_zero()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algebra::monomial::Var;

    fn q(i: u16) -> Poly {
        Poly::var(Var(i))
    }

    fn k(n: i64) -> Poly {
        Poly::constant(Rational::from_i64(n))
    }

    fn ascii(p: &Poly) -> String {
        let name = |v: Var| {
            ["x", "y", "z", "w"].get(usize::from(v.0)).map_or_else(|| format!("q{}", v.0), |s| s.to_string())
        };
        p.display(crate::algebra::PolyStyle::Ascii, &name).to_string()
    }

    /// Past degree 255 a reduction step can need an exponent above 255: strictly (while a basis
    /// is built) that stops the reduction, otherwise the divisor is skipped for that term, which
    /// leaves a congruent, partly reduced result. Below the overflow the step is exact.
    #[test]
    fn reductions_past_degree_255() {
        let (x, y, z) = (q(0), q(1), q(2));
        let p = x.pow(255).mul(&y.pow(2));
        let mut budget = Budget::new(1000);
        let mut meter = Meter { budget: &mut budget, used: 0 };
        // y ↦ 1 on x^255 y (degree 256): one step of the shifted-tail path, whose sign matters.
        let one_step = x.pow(255).mul(&y);
        assert_eq!(normal_form(&[y.sub(&k(1))], &one_step, &mut meter, true).ok(), Some(x.pow(255)));
        assert_eq!(normal_form(&[y.add(&k(1))], &one_step, &mut meter, true).ok(), Some(x.pow(255).neg()));
        // y ↦ 1: x^255 y^2 reduces to x^255 through the degree-256 term x^255 y.
        assert_eq!(normal_form(&[y.sub(&k(1))], &p, &mut meter, true).ok(), Some(x.pow(255)));
        assert_eq!(normal_form(&[y.add(&k(1))], &p, &mut meter, true).ok(), Some(x.pow(255)));
        // y² ↦ x z needs x^256 z: skipped (p stays), or an error when strict.
        let g = [y.mul(&y).sub(&x.mul(&z))];
        assert_eq!(normal_form(&g, &p, &mut meter, false).ok(), Some(p.clone()));
        assert!(matches!(normal_form(&g, &p, &mut meter, true), Err(Stop::Overflow)));
    }

    fn basis(gens: &[Poly]) -> GroebnerBasis {
        GroebnerBasis::new(gens, &mut Budget::new(100_000)).expect("within budget")
    }

    /// Checks the reduced basis of `gens` prints as `want`, and that it is self-consistent:
    /// every generator reduces to 0 and the basis of the basis is itself.
    fn check(gens: &[Poly], want: &[&str]) {
        let g = basis(gens);
        let got: Vec<String> = g.polys().iter().map(ascii).collect();
        assert_eq!(got, want);
        for p in gens {
            assert!(g.contains(p), "generator {} not in its ideal", ascii(p));
        }
        assert_eq!(basis(g.polys()), g);
        let mut rev = gens.to_vec();
        rev.reverse();
        assert_eq!(basis(&rev), g, "basis depends on generator order");
    }

    #[test]
    fn unit_sphere_reduction() {
        let (q0, q1, q2, q3) = (q(0), q(1), q(2), q(3));
        let sq = |p: &Poly| p * p;
        let norm = &(&(&(&sq(&q0) + &sq(&q1)) + &sq(&q2)) + &sq(&q3)) - &k(1);
        let g = basis(std::slice::from_ref(&norm));
        assert_eq!(g.polys(), std::slice::from_ref(&norm));
        let p = &(&(&sq(&q0) + &sq(&q1)) - &sq(&q2)) - &sq(&q3);
        let want = &(&k(1) - &sq(&q2).scale(&Rational::from_i64(2))) - &sq(&q3).scale(&Rational::from_i64(2));
        assert_eq!(g.reduce(&p), want);
        assert_eq!(ascii(&want), "-2*z^2 - 2*w^2 + 1");
    }

    #[test]
    fn known_bases() {
        let (x, y, z) = (q(0), q(1), q(2));
        // {x² + y² − 1, x − y}: x ≡ y, so 2y² = 1.
        check(&[&(&(&x * &x) + &(&y * &y)) - &k(1), &x - &y], &["y^2 - 1/2", "x - y"]);
        // Cyclic-3.
        check(
            &[&(&x + &y) + &z, &(&(&x * &y) + &(&y * &z)) + &(&z * &x), &(&(&x * &y) * &z) - &k(1)],
            &["z^3 - 1", "y^2 + y*z + z^2", "x + y + z"],
        );
        // A principal ideal: just the monic generator.
        check(&[(&(&x * &y) - &k(2)).scale(&Rational::from_i64(3))], &["x*y - 2"]);
        // The twisted cubic {y − x², z − x³} in grevlex.
        check(&[&y - &(&x * &x), &z - &(&(&x * &x) * &x)], &["x^2 - y", "x*y - z", "y^2 - x*z"]);
        // Redundant generators collapse.
        check(&[x.clone(), &x * &y, &x * &x, x.scale(&Rational::from_i64(-5))], &["x"]);
    }

    #[test]
    fn trivial_and_empty_ideals() {
        let x = q(0);
        let g = basis(&[x.clone(), &x - &k(1)]);
        assert!(g.is_trivial());
        assert_eq!(g.polys(), &[Poly::one()]);
        assert!(g.contains(&(&x * &x)));
        assert!(g.reduce(&(&x + &k(7))).is_zero());
        assert!(basis(&[k(3)]).is_trivial());
        assert!(basis(&[Poly::zero(), k(-1)]).is_trivial());
        let (xx, y) = (&x * &x, q(1));
        assert!(basis(&[&xx - &y, &(&y - &xx) + &k(2)]).is_trivial());

        let empty = basis(&[]);
        assert!(empty.polys().is_empty() && !empty.is_trivial());
        assert_eq!(basis(&[Poly::zero(), Poly::zero()]), empty);
        let p = &xx + &y;
        assert_eq!(empty.reduce(&p), p);
        assert!(!empty.contains(&p));
        assert!(empty.contains(&Poly::zero()));
        assert!(!basis(std::slice::from_ref(&x)).is_trivial());
    }

    #[test]
    fn reduction_is_full() {
        let (x, y) = (q(0), q(1));
        let g = basis(&[&(&x * &x) - &y]);
        // Every x² anywhere in the polynomial is replaced, not only in the leading term.
        let p = &(&(&y * &y) * &y) + &(&(&x * &x) * &y);
        assert_eq!(ascii(&g.reduce(&p)), "y^3 + y^2");
        let p = &(&(&x * &x) * &(&x * &x)) + &x;
        assert_eq!(ascii(&g.reduce(&p)), "y^2 + x");
        assert_eq!(g.reduce(&g.reduce(&p)), g.reduce(&p));
    }

    #[test]
    fn budgets() {
        let (x, y, z) = (q(0), q(1), q(2));
        let gens = [&(&x + &y) + &z, &(&(&x * &y) + &(&y * &z)) + &(&z * &x), &(&(&x * &y) * &z) - &k(1)];
        let mut tiny = Budget::new(3);
        assert_eq!(GroebnerBasis::new(&gens, &mut tiny), Err(BudgetExceeded { steps: 3 }));
        assert_eq!(tiny.steps_left, 0);
        let mut plenty = Budget::new(10_000);
        let g = GroebnerBasis::new(&gens, &mut plenty).unwrap();
        let used = 10_000 - plenty.steps_left;
        assert!(used > 3);
        // Exactly the steps it needs suffice; one fewer does not.
        assert!(GroebnerBasis::new(&gens, &mut Budget::new(used)).is_ok());
        assert_eq!(
            GroebnerBasis::new(&gens, &mut Budget::new(used - 1)),
            Err(BudgetExceeded { steps: used - 1 })
        );
        let p = (&(&x * &y) * &(&z * &z)).pow(2);
        let mut b = Budget::new(1);
        assert_eq!(g.reduce_with_budget(&p, &mut b), Err(BudgetExceeded { steps: 1 }));
        let mut b = Budget::new(1_000);
        assert_eq!(g.reduce_with_budget(&p, &mut b), Ok(g.reduce(&p)));
        assert!(b.steps_left < 1_000);
    }

    #[test]
    fn exponent_overflow_is_reported_not_wrapped() {
        let (x, y) = (Var(0), Var(1));
        let m = |a: u8, b: u8| Poly::term(Monomial::from_exps(&[a, b]), Rational::one());
        // The S-polynomial of these needs y^99 · y^201 = y^300.
        let gens = [&m(200, 1) + &m(0, 201), m(1, 100)];
        assert_eq!(GroebnerBasis::new(&gens, &mut Budget::new(1_000)), Err(BudgetExceeded { steps: 1 }));
        // A normal form that would need y^256 leaves that term alone (still congruent).
        let g = basis(&[&Poly::var(x) + &Poly::var(y)]);
        let p = &m(1, 255) + &m(1, 0);
        assert_eq!(ascii(&g.reduce(&p)), "x*y^255 - y");
        assert!(!g.contains(&p));
    }
}
