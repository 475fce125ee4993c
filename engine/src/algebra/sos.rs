//! Sums of squares: polynomials that are visibly `Σ wₖ·sₖ² + c` with every weight `wₖ > 0` and
//! `c ≥ 0`.
//!
//! Symbols are real, so such a polynomial vanishes at a real point only where every `sₖ` does and
//! `c = 0`; with `c > 0` it vanishes at no real point at all. The checker uses this as the short
//! real argument of the real radical: `q1² + q2² + q3² = 0` forces `q1 = q2 = q3 = 0` over ℝ,
//! though not over ℂ. Two shapes are recognised, both exactly:
//!
//! - every term is an even power product with a positive coefficient (`x² + 3 y⁴ z² + 1`): the
//!   squares are the power products' square roots;
//! - a polynomial of degree at most 2 whose Gram matrix (over the variables and 1) is positive
//!   semidefinite, found by an exact LDLᵀ factorisation (`x² + x y + y² = (x + y/2)² + 3/4 y²`).
//!
//! Every decomposition is re-multiplied and compared with the input before it is returned.

use super::monomial::{Monomial, Var};
use super::poly::Poly;
use super::rational::Rational;

/// `Σ weights[k]·squares[k]² + constant`, every weight positive and the constant non-negative.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Squares {
    pub weights: Vec<Rational>,
    pub squares: Vec<Poly>,
    pub constant: Rational,
}

impl Squares {
    /// The polynomial this decomposition stands for.
    pub fn expand(&self) -> Poly {
        let mut p = Poly::constant(self.constant.clone());
        for (w, s) in self.weights.iter().zip(&self.squares) {
            p = p.add(&s.mul(s).scale(w));
        }
        p
    }
}

/// A decomposition of `p` as a sum of squares plus a non-negative constant, if one of the two
/// shapes above fits. The zero polynomial and negative constants have none.
pub fn decompose(p: &Poly) -> Option<Squares> {
    if p.is_zero() {
        return None;
    }
    let found = termwise(p).or_else(|| quadratic(p))?;
    // Never trust a decomposition that was not re-checked.
    (found.expand() == *p).then_some(found)
}

fn termwise(p: &Poly) -> Option<Squares> {
    let mut out = Squares { weights: Vec::new(), squares: Vec::new(), constant: Rational::zero() };
    for (m, c) in p.terms() {
        if !c.is_positive() {
            return None;
        }
        if m.is_one() {
            out.constant = c.clone();
            continue;
        }
        let exps = m.exps();
        if exps.iter().any(|e| e % 2 != 0) {
            return None;
        }
        let half: Vec<u8> = exps.iter().map(|e| e / 2).collect();
        out.weights.push(c.clone());
        out.squares.push(Poly::term(Monomial::from_exps(&half), Rational::one()));
    }
    Some(out)
}

/// Exact LDLᵀ of the Gram matrix of a polynomial of degree ≤ 2 in the basis (x₁, …, xₙ, 1).
fn quadratic(p: &Poly) -> Option<Squares> {
    if p.total_degree() > 2 {
        return None;
    }
    let vars: Vec<Var> = p.vars();
    let n = vars.len();
    let index = |v: Var| vars.iter().position(|&w| w == v);
    // Gram matrix G (size n+1, the last index is the constant 1), p = zᵀ G z.
    let mut g = vec![vec![Rational::zero(); n + 1]; n + 1];
    let half = Rational::new(1, 2).expect("nonzero denominator");
    for (m, c) in p.terms() {
        let vs: Vec<(Var, u8)> = m.vars().collect();
        match vs.as_slice() {
            [] => g[n][n] = c.clone(),
            [(v, 1)] => {
                let i = index(*v)?;
                let h = c * &half;
                g[i][n] = h.clone();
                g[n][i] = h;
            }
            [(v, 2)] => {
                let i = index(*v)?;
                g[i][i] = c.clone();
            }
            [(v, 1), (w, 1)] => {
                let (i, j) = (index(*v)?, index(*w)?);
                let h = c * &half;
                g[i][j] = h.clone();
                g[j][i] = h;
            }
            _ => return None,
        }
    }
    // Symmetric elimination: after step k, row k holds Lᵀ's row scaled by the pivot.
    let size = n + 1;
    let mut out = Squares { weights: Vec::new(), squares: Vec::new(), constant: Rational::zero() };
    for k in 0..size {
        let d = g[k][k].clone();
        if d.is_negative() {
            return None;
        }
        if d.is_zero() {
            // A zero pivot needs a zero row, or the form is indefinite.
            if (k + 1..size).any(|j| !g[k][j].is_zero()) {
                return None;
            }
            continue;
        }
        if k == n {
            out.constant = d;
            break;
        }
        // The square: x_k + Σ_{j>k} (g[k][j]/d) x_j (x_n = 1).
        let mut s = Poly::var(vars[k]);
        for j in k + 1..size {
            if g[k][j].is_zero() {
                continue;
            }
            let coeff = g[k][j].checked_div(&d)?;
            let term = if j == n { Poly::constant(coeff) } else { Poly::var(vars[j]).scale(&coeff) };
            s = s.add(&term);
        }
        // Schur complement.
        for i in k + 1..size {
            for j in k + 1..size {
                let delta = (&g[i][k] * &g[k][j]).checked_div(&d)?;
                g[i][j] = &g[i][j] - &delta;
            }
        }
        out.weights.push(d);
        out.squares.push(s);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(i: u16) -> Poly {
        Poly::var(Var(i))
    }

    fn c(n: i64) -> Poly {
        Poly::constant(Rational::from_i64(n))
    }

    #[test]
    fn even_power_products_with_positive_coefficients_are_squares() {
        let p = v(0).mul(&v(0)).add(&v(1).pow(4).mul(&v(2).pow(2)).scale(&Rational::from_i64(3)));
        let s = decompose(&p).expect("a sum of squares");
        assert!(s.constant.is_zero());
        assert_eq!(s.squares.len(), 2);
        assert!(s.squares.contains(&v(0)) && s.squares.contains(&v(1).pow(2).mul(&v(2))));
        assert_eq!(s.expand(), p);
        // A positive constant is kept apart: no real point.
        let q = p.add(&c(1));
        assert_eq!(decompose(&q).map(|s| s.constant), Some(Rational::one()));
    }

    #[test]
    fn positive_definite_quadratics_are_found_by_ldl() {
        // x² + x y + y² = (x + y/2)² + 3/4 y²
        let p = v(0).mul(&v(0)).add(&v(0).mul(&v(1))).add(&v(1).mul(&v(1)));
        let s = decompose(&p).expect("positive definite");
        assert_eq!(s.weights.len(), 2);
        assert!(s.weights.iter().all(Rational::is_positive));
        assert_eq!(s.expand(), p);
        // (x − 1)² + y² = x² − 2x + 1 + y²: squares x − 1 and y, constant 0.
        let q = v(0).mul(&v(0)).sub(&v(0).scale(&Rational::from_i64(2))).add(&c(1)).add(&v(1).mul(&v(1)));
        let s = decompose(&q).expect("a shifted sum of squares");
        assert!(s.constant.is_zero() && s.squares.contains(&v(0).sub(&c(1))));
    }

    #[test]
    fn indefinite_or_negative_polynomials_are_not_squares() {
        let unit = v(0).mul(&v(0)).add(&v(1).mul(&v(1))).sub(&c(1));
        assert_eq!(decompose(&unit), None);
        assert_eq!(decompose(&unit.neg()), None);
        assert_eq!(decompose(&v(0).mul(&v(1))), None, "x y is indefinite");
        assert_eq!(decompose(&v(0)), None, "a linear form is indefinite");
        assert_eq!(decompose(&c(-1)), None);
        assert_eq!(decompose(&Poly::zero()), None);
        // x² − 2xy + y² = (x − y)² is semidefinite: one square.
        let p = v(0).mul(&v(0)).sub(&v(0).mul(&v(1)).scale(&Rational::from_i64(2))).add(&v(1).mul(&v(1)));
        let s = decompose(&p).expect("semidefinite");
        assert_eq!(s.squares, vec![v(0).sub(&v(1))]);
        // A cubic is not handled.
        assert_eq!(decompose(&v(0).pow(3)), None);
    }
}
