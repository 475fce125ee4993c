//! A simple, untrusted oracle: multivariate division of the residual by the generators, as
//! given, in graded lexicographic order (names in ascending order are the larger variables).
//!
//! It finds a certificate exactly when the generators' leading terms happen to reduce the target
//! to zero — always when they are a Gröbner basis (the annex's unit norm `q0² + … − 1` and
//! `x'0` are: coprime leading terms). Whatever it returns is checked by
//! [`super::cert::verify`]; it is a convenience, not part of the re-check's trust.

use std::cmp::Ordering;

use num_rational::BigRational;

use super::cert::{IdealCertificate, Oracle};
use super::npoly::{Monomial, NPoly};

/// Division by the generators in the order given.
#[derive(Clone, Copy, Debug, Default)]
pub struct Division {
    /// The most division steps per target (a bound, so a bad order cannot run long).
    pub max_steps: usize,
}

fn degree(m: &Monomial) -> u32 {
    m.iter().map(|t| t.1).sum()
}

/// Graded lex: total degree first, then the exponent of the smallest name, and so on.
fn grlex(a: &Monomial, b: &Monomial) -> Ordering {
    degree(a).cmp(&degree(b)).then_with(|| {
        for (x, y) in a.iter().zip(b) {
            match x.0.cmp(&y.0) {
                // `a` has a positive power of a larger variable that `b` lacks.
                Ordering::Less => return Ordering::Greater,
                Ordering::Greater => return Ordering::Less,
                Ordering::Equal if x.1 != y.1 => return x.1.cmp(&y.1),
                Ordering::Equal => {}
            }
        }
        a.len().cmp(&b.len())
    })
}

fn leading(p: &NPoly) -> Option<(Monomial, BigRational)> {
    p.terms().max_by(|x, y| grlex(x.0, y.0)).map(|(m, c)| (m.clone(), c.clone()))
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

impl Oracle for Division {
    fn prove(&mut self, generators: &[NPoly], target: &NPoly) -> Option<IdealCertificate> {
        let leads: Vec<Option<(Monomial, BigRational)>> = generators.iter().map(leading).collect();
        let mut cofactors = vec![NPoly::zero(); generators.len()];
        let mut p = target.clone();
        let limit = if self.max_steps == 0 { 100_000 } else { self.max_steps };
        for _ in 0..limit {
            let Some((m, c)) = leading(&p) else {
                return Some(IdealCertificate { facts: Vec::new(), cofactors });
            };
            let (i, q) = leads.iter().enumerate().find_map(|(i, l)| {
                let (lm, lc) = l.as_ref()?;
                Some((i, NPoly::from_term(mono_div(&m, lm)?, &c / lc)))
            })?;
            p = p.sub(&q.mul(&generators[i]));
            cofactors[i] = cofactors[i].add(&q);
        }
        None
    }
}
