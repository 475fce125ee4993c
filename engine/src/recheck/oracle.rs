//! Simple, untrusted oracles, in graded lexicographic order (names in ascending order are the
//! larger variables).
//!
//! [`Division`] divides the residual by the generators as given: it finds a certificate when
//! their leading terms reduce the target to zero — always when they are a Gröbner basis (the
//! annex's unit norm `q0² + … − 1` and `x'0` are: coprime leading terms). [`Groebner`] first
//! tries that, then runs a naive Buchberger algorithm that keeps, for every basis polynomial, its
//! cofactors over the generators, so the certificate it returns is over the generators
//! themselves. Whatever either returns is checked by [`super::cert::verify`]; they are a
//! convenience, not part of the re-check's trust.

use std::cmp::Ordering;

use std::rc::Rc;

use super::cert::{IdealCertificate, Oracle};
use super::npoly::{self, NPoly, Q, Sym};

/// A monomial as these oracles see it: `(name, exponent)` pairs sorted by name.
type Monomial = Vec<(Rc<str>, u32)>;

fn named(m: &npoly::Monomial) -> Monomial {
    let mut out: Monomial = m.factors().iter().map(|(s, e)| (s.name(), *e)).collect();
    out.sort();
    out
}

/// `c · m`.
fn term(m: Monomial, c: Q) -> NPoly {
    NPoly::from_term(npoly::Monomial::from_factors(m.iter().map(|(n, e)| (Sym::of(n), *e))), c)
}

/// Division by the generators in the order given, under each term order in turn.
#[derive(Clone, Copy, Debug, Default)]
pub struct Division {
    /// The most division steps per target and order (0: 100,000).
    pub max_steps: usize,
}

/// A term order: graded or pure lexicographic, with the names in ascending or descending order
/// as the larger variables. A claim about a matrix of symbols under `M = R(q)` divides cleanly in
/// the pure orders where the matrix entries come first.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Order {
    pub graded: bool,
    pub descending: bool,
}

/// The orders [`Division`] tries.
pub const ORDERS: [Order; 4] = [
    Order { graded: true, descending: false },
    Order { graded: true, descending: true },
    Order { graded: false, descending: true },
    Order { graded: false, descending: false },
];

fn degree(m: &Monomial) -> u32 {
    m.iter().map(|t| t.1).sum()
}

impl Order {
    fn cmp(self, a: &Monomial, b: &Monomial) -> Ordering {
        let by_degree = if self.graded { degree(a).cmp(&degree(b)) } else { Ordering::Equal };
        by_degree.then_with(|| {
            // Walk the names from the largest variable down.
            let (mut i, mut j) = if self.descending { (a.len(), b.len()) } else { (0, 0) };
            loop {
                let (x, y) = if self.descending {
                    (i.checked_sub(1).map(|k| &a[k]), j.checked_sub(1).map(|k| &b[k]))
                } else {
                    (a.get(i), b.get(j))
                };
                let (x, y) = match (x, y) {
                    (None, None) => return Ordering::Equal,
                    (Some(_), None) => return Ordering::Greater,
                    (None, Some(_)) => return Ordering::Less,
                    (Some(x), Some(y)) => (x, y),
                };
                let first = if self.descending { x.0.cmp(&y.0) } else { y.0.cmp(&x.0) };
                match first {
                    // `a` has a power of a larger variable that `b` lacks.
                    Ordering::Greater => return Ordering::Greater,
                    Ordering::Less => return Ordering::Less,
                    Ordering::Equal if x.1 != y.1 => return x.1.cmp(&y.1),
                    Ordering::Equal => {}
                }
                if self.descending {
                    i -= 1;
                    j -= 1;
                } else {
                    i += 1;
                    j += 1;
                }
            }
        })
    }
}

fn leading(p: &NPoly, o: Order) -> Option<(Monomial, Q)> {
    p.terms().map(|(m, c)| (named(m), c)).max_by(|x, y| o.cmp(&x.0, &y.0)).map(|(m, c)| (m, c.clone()))
}

/// `a / b` when the monomial `b` divides `a`.
fn mono_div(a: &Monomial, b: &Monomial) -> Option<Monomial> {
    let mut out = Vec::new();
    let mut j = 0;
    for (name, e) in a {
        if j < b.len() && b[j].0 == *name {
            match e.cmp(&b[j].1) {
                Ordering::Less => return None,
                Ordering::Equal => {}
                Ordering::Greater => out.push((name.clone(), e - b[j].1)),
            }
            j += 1;
        } else {
            out.push((name.clone(), *e));
        }
    }
    (j == b.len()).then_some(out)
}

impl Division {
    fn divide(&self, generators: &[NPoly], target: &NPoly, o: Order) -> Option<IdealCertificate> {
        let leads: Vec<Option<(Monomial, Q)>> = generators.iter().map(|g| leading(g, o)).collect();
        let mut cofactors = vec![NPoly::zero(); generators.len()];
        let mut p = target.clone();
        let limit = if self.max_steps == 0 { 100_000 } else { self.max_steps };
        for _ in 0..limit {
            let Some((m, c)) = leading(&p, o) else {
                return Some(IdealCertificate { facts: Vec::new(), cofactors });
            };
            let (i, q) = leads.iter().enumerate().find_map(|(i, l)| {
                let (lm, lc) = l.as_ref()?;
                Some((i, term(mono_div(&m, lm)?, c.div(lc)?)))
            })?;
            p = p.sub(&q.mul(&generators[i]));
            cofactors[i] = cofactors[i].add(&q);
        }
        None
    }
}

impl Oracle for Division {
    fn prove(&mut self, generators: &[NPoly], target: &NPoly) -> Option<IdealCertificate> {
        ORDERS.iter().find_map(|&o| self.divide(generators, target, o))
    }
}

/// `p` reduced by `basis` (each with its cofactors over the generators): the remainder and its
/// cofactors, `rem = p − Σ qₖ·basisₖ`, so `rep(rem) = rep(p) − Σ qₖ·rep(basisₖ)`.
fn reduce(
    p: &NPoly,
    rep: &[NPoly],
    basis: &[(NPoly, Vec<NPoly>)],
    steps: &mut usize,
) -> Option<(NPoly, Vec<NPoly>)> {
    let o = GROEBNER_ORDER;
    let leads: Vec<(Monomial, Q)> = basis.iter().map(|(b, _)| leading(b, o).expect("nonzero")).collect();
    let mut rest = p.clone();
    let mut rep = rep.to_vec();
    let mut rem = NPoly::zero();
    while let Some((m, c)) = leading(&rest, o) {
        // A step costs one, and a large polynomial its size: the budget bounds the work.
        *steps = steps.checked_sub(1 + rest.len() + rep.iter().map(NPoly::len).sum::<usize>())?;
        let hit =
            leads.iter().enumerate().find_map(|(k, (lm, lc))| Some((k, term(mono_div(&m, lm)?, c.div(lc)?))));
        match hit {
            Some((k, q)) => {
                rest = rest.sub(&q.mul(&basis[k].0));
                for (r, b) in rep.iter_mut().zip(&basis[k].1) {
                    *r = r.sub(&q.mul(b));
                }
            }
            None => {
                let t = term(m, c);
                rest = rest.sub(&t);
                rem = rem.add(&t);
            }
        }
    }
    Some((rem, rep))
}

/// The least common multiple of two monomials.
fn mono_lcm(a: &Monomial, b: &Monomial) -> Monomial {
    let mut out: Monomial = a.clone();
    for (n, e) in b {
        match out.iter_mut().find(|(m, _)| m == n) {
            Some(t) => t.1 = t.1.max(*e),
            None => out.push((n.clone(), *e)),
        }
    }
    out.sort();
    out
}

/// The order of [`Groebner`]'s bases.
const GROEBNER_ORDER: Order = ORDERS[0];

/// Division, then a Buchberger basis with tracked cofactors (product criterion only).
#[derive(Clone, Copy, Debug)]
pub struct Groebner {
    /// The most reduction steps in all (a bound, so a hard ideal cannot run long).
    pub max_steps: usize,
}

impl Default for Groebner {
    fn default() -> Groebner {
        Groebner { max_steps: 1_000_000 }
    }
}

impl Oracle for Groebner {
    fn prove(&mut self, generators: &[NPoly], target: &NPoly) -> Option<IdealCertificate> {
        if let Some(c) = (Division::default()).prove(generators, target) {
            return Some(c);
        }
        let n = generators.len();
        let unit =
            |i: usize| (0..n).map(|j| if i == j { NPoly::one() } else { NPoly::zero() }).collect::<Vec<_>>();
        let mut steps = self.max_steps;
        let mut basis: Vec<(NPoly, Vec<NPoly>)> = Vec::new();
        for (i, g) in generators.iter().enumerate() {
            let (h, rep) = reduce(g, &unit(i), &basis, &mut steps)?;
            if !h.is_zero() {
                basis.push((h, rep));
            }
        }
        let mut pairs: Vec<(usize, usize)> =
            (0..basis.len()).flat_map(|j| (0..j).map(move |i| (i, j))).collect();
        while let Some((i, j)) = pairs.pop() {
            let o = GROEBNER_ORDER;
            let ((mi, ci), (mj, cj)) = (leading(&basis[i].0, o)?, leading(&basis[j].0, o)?);
            let l = mono_lcm(&mi, &mj);
            if mono_div(&l, &mi).is_some_and(|r| r == mj) {
                continue; // coprime leading monomials: the S-polynomial reduces to zero
            }
            let fi = term(mono_div(&l, &mi)?, Q::one().div(&ci)?);
            let fj = term(mono_div(&l, &mj)?, Q::one().div(&cj)?);
            let s = fi.mul(&basis[i].0).sub(&fj.mul(&basis[j].0));
            let rep: Vec<NPoly> =
                basis[i].1.iter().zip(&basis[j].1).map(|(a, b)| fi.mul(a).sub(&fj.mul(b))).collect();
            let (h, rep) = reduce(&s, &rep, &basis, &mut steps)?;
            if !h.is_zero() {
                let k = basis.len();
                basis.push((h, rep));
                pairs.extend((0..k).map(|i| (i, k)));
            }
        }
        let (rem, rep) = reduce(target, &vec![NPoly::zero(); n], &basis, &mut steps)?;
        // target − Σ qₖ bₖ = rem = 0 and rep = −Σ qₖ·rep(bₖ): the cofactors are −rep.
        rem.is_zero()
            .then(|| IdealCertificate { facts: Vec::new(), cofactors: rep.iter().map(NPoly::neg).collect() })
    }
}
