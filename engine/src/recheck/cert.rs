//! Ideal-membership certificates and their verification: the only trusted part of a
//! "holds under" verdict.
//!
//! An oracle (untrusted: the engine's Gröbner bases, a division, a hand-written list) proposes
//! how a residual is a combination of the hypotheses' generators; this module checks the
//! arithmetic exactly, term by term. Over the reals a generator vanishes wherever its hypothesis
//! holds, so a residual that is a polynomial combination of generators vanishes there too, and a
//! basis polynomial that is a positive-weighted sum of squares forces each square to vanish.

use num_rational::BigRational;
use num_traits::Zero;

use super::npoly::NPoly;

/// Where a residual comes from the hypotheses: `basis = generators ++ what each fact adds`, and
/// `target = Σ cofactors[i]·basis[i]` exactly.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct IdealCertificate {
    pub facts: Vec<Fact>,
    pub cofactors: Vec<NPoly>,
}

/// A polynomial that vanishes wherever the basis so far does (at real points).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum Fact {
    /// `poly = Σ cofactors[i]·basis_so_far[i]` exactly: adds `poly` to the basis.
    Combination { poly: NPoly, cofactors: Vec<NPoly> },
    /// `basis_so_far[of] = Σ weights[k]·squares[k]²` exactly with every weight > 0: over the
    /// reals each `squares[k]` vanishes wherever the basis does; adds every `squares[k]`.
    SumOfSquares {
        of: usize,
        #[serde(serialize_with = "rationals")]
        weights: Vec<BigRational>,
        squares: Vec<NPoly>,
    },
}

pub(crate) fn rationals<S: serde::Serializer>(v: &[BigRational], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter().map(|r| r.to_string()))
}

/// Proposes certificates. Its answers are never trusted: [`verify`] checks each one.
pub trait Oracle {
    /// A certificate that `target` is in the ideal of `generators` (with facts), or `None`.
    fn prove(&mut self, generators: &[NPoly], target: &NPoly) -> Option<IdealCertificate>;
}

/// `Σ cofactors[i]·basis[i]`, requiring exactly one cofactor per basis polynomial.
fn combination(basis: &[NPoly], cofactors: &[NPoly], what: &str) -> Result<NPoly, String> {
    if cofactors.len() != basis.len() {
        return Err(format!(
            "{what} has {} cofactors for a basis of {} polynomials",
            cofactors.len(),
            basis.len()
        ));
    }
    let pairs: Vec<(&NPoly, &NPoly, bool)> =
        basis.iter().zip(cofactors).map(|(b, c)| (b, c, false)).collect();
    Ok(NPoly::sum_of_products(&pairs))
}

/// Checks `cert` exactly: every fact, then `target = Σ cofactors[i]·basis[i]`.
pub fn verify(generators: &[NPoly], target: &NPoly, cert: &IdealCertificate) -> Result<(), String> {
    let mut basis: Vec<NPoly> = generators.to_vec();
    for (n, fact) in cert.facts.iter().enumerate() {
        let what = format!("fact {}", n + 1);
        match fact {
            Fact::Combination { poly, cofactors } => {
                let sum = combination(&basis, cofactors, &what)?;
                if &sum != poly {
                    return Err(format!(
                        "{what}: the combination is {sum}, not the claimed {poly} (difference {})",
                        sum.sub(poly)
                    ));
                }
                basis.push(poly.clone());
            }
            Fact::SumOfSquares { of, weights, squares } => {
                let Some(p) = basis.get(*of) else {
                    return Err(format!(
                        "{what}: basis polynomial {of} does not exist ({} so far)",
                        basis.len()
                    ));
                };
                if weights.len() != squares.len() || squares.is_empty() {
                    return Err(format!("{what}: {} weights for {} squares", weights.len(), squares.len()));
                }
                if let Some(w) = weights.iter().find(|w| *w <= &BigRational::zero()) {
                    return Err(format!("{what}: the weight {w} is not positive"));
                }
                let sum = weights
                    .iter()
                    .zip(squares)
                    .fold(NPoly::zero(), |acc, (w, s)| acc.add(&s.mul(s).scale(w)));
                if &sum != p {
                    return Err(format!(
                        "{what}: basis polynomial {of} is {p}, not the weighted sum of squares {sum}"
                    ));
                }
                basis.extend(squares.iter().cloned());
            }
        }
    }
    let sum = combination(&basis, &cert.cofactors, "the certificate")?;
    if &sum != target {
        return Err(format!(
            "the combination is {sum}, not the residual {target} (difference {})",
            sum.sub(target)
        ));
    }
    Ok(())
}
