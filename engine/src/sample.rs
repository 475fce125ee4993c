//! Rational points on the variety of the hypotheses, for counterexamples.
//!
//! A failing claim is only reported as *fails* with a point where the hypotheses hold exactly and
//! the two sides differ exactly. The hypotheses versor needs have rational points that are easy to
//! construct: a variable that vanishes or is linear in the others is solved for, and a sum of
//! squares equal to a constant (`q0² + q1² + q2² + q3² = 1`, `c² + s² = 1`) is met by the
//! stereographic parametrisation of the sphere, which gives rational points such as
//! (2/3, 1/3, 2/3). Points are drawn from a fixed-seed generator, so reports are reproducible.

use crate::algebra::{Poly, Rational, Var};

/// A small deterministic generator (xorshift64*): reports must not change between runs.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.max(1))
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A small rational: the first attempts use small integers so printed points stay readable.
    pub fn small(&mut self, attempt: usize) -> Rational {
        const INTS: [i64; 7] = [2, -1, 3, 1, -2, 5, -3];
        const FRACS: [(i64, i64); 8] = [(1, 2), (-2, 3), (3, 4), (-1, 3), (5, 2), (-3, 5), (2, 7), (7, 3)];
        let r = self.next_u64();
        if attempt < 8 {
            Rational::from_i64(INTS[(r % INTS.len() as u64) as usize])
        } else {
            let (n, d) = FRACS[(r % FRACS.len() as u64) as usize];
            Rational::new(n, d).expect("nonzero denominator")
        }
    }
}

/// Tries to find a point (indexed by variable) where every generator vanishes and `accept`
/// holds. `nvars` is the number of variables; unconstrained variables get small random values.
pub fn find_point(
    generators: &[Poly],
    nvars: usize,
    attempts: usize,
    accept: &mut dyn FnMut(&[Rational]) -> bool,
) -> Option<Vec<Rational>> {
    let mut rng = Rng::new(0x0005_EED0_FA38);
    for attempt in 0..attempts {
        if let Some(point) = try_point(generators, nvars, attempt, &mut rng) {
            if generators.iter().all(|g| g.eval(&point).is_zero()) && accept(&point) {
                return Some(point);
            }
        }
    }
    None
}

fn try_point(generators: &[Poly], nvars: usize, attempt: usize, rng: &mut Rng) -> Option<Vec<Rational>> {
    let mut value: Vec<Option<Rational>> = vec![None; nvars];
    let mut pending: Vec<Poly> = generators.iter().filter(|g| !g.is_zero()).cloned().collect();
    // Each round assigns at least one variable or settles one generator, so this terminates.
    for _round in 0..(nvars + generators.len() + 1) * 2 {
        // Substitute what is known.
        pending = pending
            .iter()
            .map(|g| {
                let mut h = g.clone();
                for v in h.vars() {
                    if let Some(x) = &value[v.0 as usize] {
                        h = h.substitute(v, x);
                    }
                }
                h
            })
            .collect();
        let mut settled = Vec::new();
        let mut progress = false;
        for (n, h) in pending.iter().enumerate() {
            if let Some(c) = h.as_constant() {
                if !c.is_zero() {
                    return None;
                }
                settled.push(n);
                continue;
            }
            let vars = h.vars();
            if vars.len() == 1 {
                if let Some((coeff, rest)) = h.linear_in(vars[0]) {
                    let (c, r) = (coeff.as_constant()?, rest.as_constant()?);
                    value[vars[0].0 as usize] = Some((-r).checked_div(&c)?);
                    settled.push(n);
                    progress = true;
                    continue;
                }
            }
            // `1 = Σ vᵢ²` is written either way round: try both signs.
            if let Some(point) =
                sphere(h, &vars, attempt, rng).or_else(|| sphere(&h.neg(), &vars, attempt, rng))
            {
                for (v, x) in vars.iter().zip(point) {
                    value[v.0 as usize] = Some(x);
                }
                settled.push(n);
                progress = true;
            }
        }
        for n in settled.into_iter().rev() {
            pending.remove(n);
        }
        if pending.is_empty() {
            break;
        }
        if !progress {
            // Free a generator: give random values to all but one variable that it is linear in,
            // or, failing that, to one of its variables.
            let h = &pending[0];
            let vars = h.vars();
            let solvable = vars.iter().copied().find(|&v| {
                h.linear_in(v).is_some_and(|(c, _)| c.as_constant().is_some_and(|c| !c.is_zero()))
            });
            match solvable {
                Some(keep) => {
                    for v in vars.into_iter().filter(|&v| v != keep) {
                        value[v.0 as usize] = Some(rng.small(attempt));
                    }
                }
                None => value[vars[0].0 as usize] = Some(rng.small(attempt)),
            }
        }
    }
    if !pending.is_empty() {
        return None;
    }
    Some(value.into_iter().map(|x| x.unwrap_or_else(|| rng.small(attempt))).collect())
}

/// A rational point of `Σ aᵢ vᵢ² = r` (all aᵢ > 0, r > 0, r/aᵢ squares), by the stereographic
/// parametrisation of the unit sphere; `None` if `h` is not of that form.
fn sphere(h: &Poly, vars: &[Var], attempt: usize, rng: &mut Rng) -> Option<Vec<Rational>> {
    if vars.len() < 2 || h.total_degree() != 2 {
        return None;
    }
    let mut coeffs = vec![None; vars.len()];
    let mut constant = Rational::zero();
    for (m, c) in h.terms() {
        if m.is_one() {
            constant = c.clone();
            continue;
        }
        let (v, e) = m.vars().next()?;
        if e != 2 || m.vars().count() != 1 || !c.is_positive() {
            return None;
        }
        let slot = vars.iter().position(|&w| w == v)?;
        coeffs[slot] = Some(c.clone());
    }
    let r = -constant;
    if !r.is_positive() {
        return None;
    }
    let scales: Vec<Rational> =
        coeffs.iter().map(|a| r.checked_div(a.as_ref()?)?.is_square()).collect::<Option<_>>()?;
    // u = (2t, s − 1) / (1 + s) with s = |t|², for t ∈ Q^(n−1).
    let n = vars.len();
    let t: Vec<Rational> = (0..n - 1).map(|_| rng.small(attempt)).collect();
    let s = t.iter().fold(Rational::zero(), |acc, x| acc + x * x);
    let denom = &s + &Rational::one();
    let mut u: Vec<Rational> = t.iter().map(|x| (x + x).checked_div(&denom)).collect::<Option<_>>()?;
    u.push((&s - &Rational::one()).checked_div(&denom)?);
    // Rotate which variable takes the (s − 1)/(1 + s) role, so no coordinate is privileged.
    u.rotate_right((rng.next_u64() % n as u64) as usize);
    Some(u.iter().zip(&scales).map(|(x, k)| x * k).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(i: u16) -> Poly {
        Poly::var(Var(i))
    }

    #[test]
    fn finds_points_on_the_unit_sphere_with_a_vanishing_coordinate() {
        let one = Poly::one();
        let sphere = (0..4).fold(Poly::zero(), |acc, i| acc.add(&var(i).mul(&var(i)))).sub(&one);
        let gens = [sphere.clone(), var(4)];
        let p = find_point(&gens, 6, 20, &mut |_| true).expect("a point");
        assert!(sphere.eval(&p).is_zero());
        assert!(p[4].is_zero());
    }

    #[test]
    fn solves_linear_generators_in_terms_of_random_values() {
        // x0 − x1·x2 − 1 = 0
        let g = var(0).sub(&var(1).mul(&var(2))).sub(&Poly::one());
        let p = find_point(std::slice::from_ref(&g), 3, 5, &mut |_| true).expect("a point");
        assert!(g.eval(&p).is_zero());
    }

    #[test]
    fn respects_the_acceptance_test() {
        let g = var(0).sub(&var(1));
        let p = find_point(std::slice::from_ref(&g), 2, 20, &mut |p| !p[0].is_zero()).expect("a point");
        assert!(!p[0].is_zero() && p[0] == p[1]);
    }

    #[test]
    fn a_sphere_written_the_other_way_round_is_sampled_too() {
        // 1 − Σ qᵢ² = 0, as `assume 1 = q0² + q1² + q2² + q3²` gives it.
        let one = Poly::one();
        let sphere = one.sub(&(0..4).fold(Poly::zero(), |acc, i| acc.add(&var(i).mul(&var(i)))));
        let p = find_point(std::slice::from_ref(&sphere), 4, 10, &mut |_| true).expect("a point");
        assert!(sphere.eval(&p).is_zero());
    }

    #[test]
    fn gives_up_on_an_empty_variety() {
        // x² + 1 = 0 has no rational (or real) point.
        let g = var(0).mul(&var(0)).add(&Poly::one());
        assert!(find_point(&[g], 1, 10, &mut |_| true).is_none());
    }
}
