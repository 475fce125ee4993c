//! Rational points on the variety of the hypotheses, for counterexamples.
//!
//! A failing claim is only reported as *fails* with a point where the hypotheses hold exactly and
//! the two sides differ exactly. The hypotheses versor needs have rational points that are easy to
//! construct: a variable that vanishes or is linear in the others is solved for, and a sum of
//! squares equal to a constant (`q0² + q1² + q2² + q3² = 1`, `c² + s² = 1`) is met by the
//! stereographic parametrisation of the sphere, which gives rational points such as
//! (2/3, 1/3, 2/3). Points are drawn from a fixed-seed generator, so reports are reproducible.

use crate::algebra::surd::{Field, Real};
use crate::algebra::{Monomial, Poly, Rational, Var};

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

/// A point found by [`find_point`]: `values[i]` is the value of `Var(i)`, in `field`.
#[derive(Clone, Debug)]
pub struct Point {
    pub field: Field,
    pub values: Vec<Real>,
}

/// Terms any intermediate polynomial of the sampler may have (an attempt that needs more is
/// abandoned: the sampler must stay cheap on hostile hypotheses).
const MAX_TERMS: usize = 4_000;

/// Tries to find a real point where every generator vanishes and `accept` holds. `nvars` is the
/// number of variables; unconstrained variables get small random values. Rational points are
/// tried first (`attempts` of them); then points in Q(√d), for hypotheses whose real points are
/// all irrational.
pub fn find_point(
    generators: &[Poly],
    nvars: usize,
    attempts: usize,
    accept: &mut dyn FnMut(&Field, &[Real]) -> bool,
) -> Option<Point> {
    let generators: Vec<Poly> = generators.iter().filter(|g| !g.is_zero()).cloned().collect();
    for allow_sqrt in [false, true] {
        let mut rng = Rng::new(0x0005_EED0_FA38);
        for attempt in 0..attempts {
            let Some(point) = Solver::run(&generators, nvars, attempt, allow_sqrt, &mut rng) else {
                continue;
            };
            let on = generators.iter().all(|g| point.field.eval(g, &point.values).is_zero());
            if on && accept(&point.field, &point.values) {
                return Some(point);
            }
        }
    }
    None
}

/// One attempt: a triangular solve of the generators. Each round settles one generator or
/// fixes one variable: a generator in one unknown is solved (rational roots, or a quadratic's
/// root in Q(√d)); one linear in a variable with a constant coefficient eliminates it (the
/// variable is defined by the others and computed last, so the order in which hypotheses are
/// written does not matter); a sphere or quadric gets a rational point of its own; otherwise
/// one variable gets a random value. Polynomials over Q(√d) are polynomials in an extra
/// variable `r`, reduced by r² = d.
struct Solver<'a> {
    rng: &'a mut Rng,
    attempt: usize,
    allow_sqrt: bool,
    field: Field,
    r: Var,
    values: Vec<Option<Real>>,
    defined: Vec<bool>,
    pending: Vec<Poly>,
    defs: Vec<(Var, Poly)>,
}

impl Solver<'_> {
    fn run(
        generators: &[Poly],
        nvars: usize,
        attempt: usize,
        allow_sqrt: bool,
        rng: &mut Rng,
    ) -> Option<Point> {
        let width =
            generators.iter().filter_map(Poly::max_var).map(|v| usize::from(v.0) + 1).max().unwrap_or(0);
        let width = width.max(nvars);
        let r = Var(u16::try_from(width).ok()?);
        let mut s = Solver {
            rng,
            attempt,
            allow_sqrt,
            field: Field::rational(),
            r,
            values: vec![None; width],
            defined: vec![false; width],
            pending: generators.to_vec(),
            defs: Vec::new(),
        };
        for _round in 0..4 * (width + generators.len() + 1) {
            s.normalise()?;
            if s.pending.is_empty() {
                break;
            }
            if s.univariate()? || s.eliminate_linear() || s.quadric()? {
                continue;
            }
            s.free()?;
        }
        if !s.pending.is_empty() {
            return None;
        }
        s.finish()
    }

    /// Variables of `p` other than `r`.
    fn unknowns(&self, p: &Poly) -> Vec<Var> {
        p.vars().into_iter().filter(|&v| v != self.r).collect()
    }

    /// Drops satisfied generators; `None` when one became a nonzero constant.
    fn normalise(&mut self) -> Option<()> {
        let mut kept = Vec::with_capacity(self.pending.len());
        for p in std::mem::take(&mut self.pending) {
            if self.unknowns(&p).is_empty() {
                if !self.field.as_element(&p, self.r)?.is_zero() {
                    return None;
                }
            } else {
                kept.push(p);
            }
        }
        self.pending = kept;
        Some(())
    }

    /// The rotation of `0..n` that this attempt starts from (so attempts differ in order).
    fn order(&mut self, n: usize) -> Vec<usize> {
        let start = if n == 0 { 0 } else { (self.rng.next_u64() % n as u64) as usize };
        (0..n).map(|i| (i + start) % n).collect()
    }

    fn assign(&mut self, v: Var, x: Real) -> Option<()> {
        let q = self.field.embed(&x, self.r);
        let mut next = Vec::with_capacity(self.pending.len());
        for p in &self.pending {
            next.push(match x.as_rational() {
                Some(a) => p.substitute(v, a),
                None => self.field.substitute(p, v, &q, self.r, MAX_TERMS)?,
            });
        }
        self.pending = next;
        self.values[usize::from(v.0)] = Some(x);
        Some(())
    }

    /// Solves a generator in one unknown. `Some(false)`: there is none; `None`: one has no
    /// root this attempt can use (a dead end).
    fn univariate(&mut self) -> Option<bool> {
        let Some((n, v)) = self.pending.iter().enumerate().find_map(|(n, p)| match self.unknowns(p)[..] {
            [v] => Some((n, v)),
            _ => None,
        }) else {
            return Some(false);
        };
        let p = self.pending.remove(n);
        let coeffs = self.coefficients(&p, v)?;
        let roots = self.roots(&coeffs);
        if roots.is_empty() {
            return None;
        }
        let pick = (self.rng.next_u64() % roots.len() as u64) as usize;
        self.assign(v, roots[pick].clone())?;
        Some(true)
    }

    /// The coefficients of `p` as a polynomial in `v` (every other variable is `r`).
    fn coefficients(&self, p: &Poly, v: Var) -> Option<Vec<Real>> {
        let deg = p.degree_in(v) as usize;
        let mut parts = vec![Vec::new(); deg + 1];
        for (m, c) in p.terms() {
            parts[usize::from(m.exp(v))].push((m.with_exp(v, 0), c.clone()));
        }
        parts.into_iter().map(|t| self.field.as_element(&Poly::from_terms(t), self.r)).collect()
    }

    /// Roots of Σ cₖ vᵏ that this attempt can use: 0, the roots of a linear or quadratic
    /// factor (adjoining √Δ when allowed and the field is still Q), and rational roots of a
    /// rational polynomial of higher degree.
    fn roots(&mut self, coeffs: &[Real]) -> Vec<Real> {
        let low = coeffs.iter().position(|c| !c.is_zero()).unwrap_or(0);
        let c = &coeffs[low..];
        let mut roots = if low > 0 { vec![Real::zero()] } else { Vec::new() };
        let f = self.field.clone();
        match c.len() {
            0 | 1 => {}
            2 => roots.extend(f.div(&f.neg(&c[0]), &c[1])),
            3 => {
                let disc = f.sub(
                    &f.mul(&c[1], &c[1]),
                    &f.mul(&Real::rational(Rational::from(4)), &f.mul(&c[2], &c[0])),
                );
                let sq = match f.sqrt(&disc) {
                    Some(sq) => Some(sq),
                    None if self.allow_sqrt && f.radicand().is_none() => {
                        disc.as_rational().and_then(Field::adjoin_sqrt).map(|(field, sq)| {
                            self.field = field;
                            sq
                        })
                    }
                    None => None,
                };
                if let Some(sq) = sq {
                    let f = self.field.clone();
                    let two_a = f.add(&c[2], &c[2]);
                    for s in [sq.clone(), f.neg(&sq)] {
                        roots.extend(f.div(&f.sub(&s, &c[1]), &two_a));
                    }
                }
            }
            _ => {
                if let Some(rational) = c.iter().map(|x| x.as_rational().cloned()).collect::<Option<Vec<_>>>()
                {
                    roots.extend(rational_roots(&rational).into_iter().map(Real::rational));
                }
            }
        }
        roots.dedup();
        roots
    }

    /// Eliminates a variable that a generator gives linearly with a constant coefficient.
    fn eliminate_linear(&mut self) -> bool {
        for n in self.order(self.pending.len()) {
            let vars = self.unknowns(&self.pending[n]);
            for k in self.order(vars.len()) {
                let v = vars[k];
                if self.pending[n].degree_in(v) != 1 {
                    continue;
                }
                let Some((coeff, rest)) = self.pending[n].linear_in(v) else { continue };
                if !self.unknowns(&coeff).is_empty() {
                    continue;
                }
                let Some(inv) = self.field.as_element(&coeff, self.r).and_then(|c| self.field.recip(&c))
                else {
                    continue;
                };
                let Ok(def) = rest.neg().checked_mul(&self.field.embed(&inv, self.r), 255, MAX_TERMS) else {
                    continue;
                };
                let def = self.field.reduce(&def, self.r);
                let others: Option<Vec<Poly>> = self
                    .pending
                    .iter()
                    .enumerate()
                    .filter(|&(i, _)| i != n)
                    .map(|(_, p)| self.field.substitute(p, v, &def, self.r, MAX_TERMS))
                    .collect();
                let Some(others) = others else { continue };
                self.pending = others;
                self.defined[usize::from(v.0)] = true;
                self.defs.push((v, def));
                return true;
            }
        }
        false
    }

    /// A rational point of a generator of degree 2 in several unknowns: a sphere by its
    /// stereographic parametrisation; another quadric by trying small values for all but one
    /// variable until the rest has a rational root, then moving along a random line through
    /// that point (which meets the quadric again at a rational point).
    /// `None`: an assignment could not be substituted (a dead end, as in [`Solver::univariate`]).
    fn quadric(&mut self) -> Option<bool> {
        for n in self.order(self.pending.len()) {
            let p = self.pending[n].clone();
            let vars = self.unknowns(&p);
            if vars.len() < 2 || p.total_degree() != 2 || p.vars().contains(&self.r) {
                continue;
            }
            let mut point = sphere(&p, &vars, self.attempt, self.rng);
            if point.is_none() {
                point = sphere(&p.neg(), &vars, self.attempt, self.rng);
            }
            // Rational points of other quadrics are for the first pass; the second looks for
            // irrational ones, through the univariate step.
            if point.is_none() && !self.allow_sqrt {
                point = self.quadric_point(&p, &vars);
            }
            if let Some(point) = point {
                self.pending.remove(n);
                for (v, x) in vars.iter().zip(point) {
                    self.assign(*v, Real::rational(x))?;
                }
                return Some(true);
            }
        }
        Some(false)
    }

    fn quadric_point(&mut self, p: &Poly, vars: &[Var]) -> Option<Vec<Rational>> {
        const SMALL: [(i64, i64); 9] =
            [(0, 1), (1, 1), (-1, 1), (2, 1), (1, 2), (-2, 1), (-1, 2), (3, 1), (1, 3)];
        let n = vars.len();
        let solve = vars.iter().position(|&v| p.degree_in(v) >= 1)?;
        for tries in 0..24 {
            let mut at: Vec<Rational> = (0..n)
                .map(|k| match tries {
                    t if t < 9 => {
                        Rational::new(SMALL[(t + k) % 9].0, SMALL[(t + k) % 9].1).unwrap_or_default()
                    }
                    _ => self.rng.small(self.attempt + 8),
                })
                .collect();
            let mut q = p.clone();
            for (k, &v) in vars.iter().enumerate() {
                if k != solve {
                    q = q.substitute(v, &at[k]);
                }
            }
            let coeffs: Option<Vec<Real>> = (0..=q.degree_in(vars[solve]))
                .map(|e| coefficient(&q, vars[solve], e).map(Real::rational))
                .collect();
            // Only in the rational pass, so `roots` adjoins no square root: every root is rational.
            let roots = self.roots(&coeffs?);
            let Some(root) = roots.first().and_then(Real::as_rational) else { continue };
            at[solve] = root.clone();
            return Some(self.along_a_line(p, vars, at));
        }
        None
    }

    /// The second point where the line through `at` (on the quadric `p`) in a random rational
    /// direction meets it: g(at + t·w) = α t² + β t, so t = −β/α; `at` itself if α = 0.
    fn along_a_line(&mut self, p: &Poly, vars: &[Var], at: Vec<Rational>) -> Vec<Rational> {
        let w: Vec<Rational> = vars.iter().map(|_| self.rng.small(self.attempt)).collect();
        let t = self.r; // `r` is free here: the quadric has rational coefficients
        let mut q = p.clone();
        for (k, &v) in vars.iter().enumerate() {
            let line = Poly::constant(at[k].clone()).add(&Poly::term(Monomial::var(t), w[k].clone()));
            match Field::rational().substitute(&q, v, &line, self.r, MAX_TERMS) {
                Some(next) => q = next,
                None => return at,
            }
        }
        let (alpha, beta) = (coefficient(&q, t, 2), coefficient(&q, t, 1));
        match (alpha, beta) {
            (Some(a), Some(b)) if !a.is_zero() => {
                let Some(step) = (-b).checked_div(&a) else { return at };
                at.iter().zip(&w).map(|(x, d)| x + &(d * &step)).collect()
            }
            _ => at,
        }
    }

    /// Gives one variable a random value: in a generator with the fewest unknowns, one other
    /// than the variable it is best solved for.
    fn free(&mut self) -> Option<()> {
        let fewest = self.pending.iter().map(|p| self.unknowns(p).len()).min()?;
        let candidates: Vec<usize> =
            (0..self.pending.len()).filter(|&n| self.unknowns(&self.pending[n]).len() == fewest).collect();
        let n = candidates[(self.rng.next_u64() % candidates.len() as u64) as usize];
        let p = self.pending[n].clone();
        let vars = self.unknowns(&p);
        // Keep the variable of lowest degree for the univariate step; free one in the fewest
        // other generators (it constrains least).
        let keep = *vars.iter().min_by_key(|&&v| (p.degree_in(v), v))?;
        let uses = |v: Var| self.pending.iter().filter(|q| q.degree_in(v) > 0).count();
        let free = vars.iter().copied().filter(|&v| v != keep).min_by_key(|&v| (uses(v), v)).unwrap_or(keep);
        let x = self.rng.small(self.attempt);
        self.assign(free, Real::rational(x))
    }

    /// Random values for what is still free, then the eliminated variables from their
    /// definitions, last defined first.
    fn finish(mut self) -> Option<Point> {
        for i in 0..self.values.len() {
            if self.values[i].is_none() && !self.defined[i] {
                self.values[i] = Some(Real::rational(self.rng.small(self.attempt)));
            }
        }
        let root = Real { a: Rational::zero(), b: Rational::one() };
        for (v, def) in std::mem::take(&mut self.defs).into_iter().rev() {
            let mut at: Vec<Real> =
                self.values.iter().map(|x| x.clone().unwrap_or_else(Real::zero)).collect();
            at.push(root.clone());
            self.values[usize::from(v.0)] = Some(self.field.eval(&def, &at));
        }
        let values = self.values.into_iter().collect::<Option<Vec<_>>>()?;
        Some(Point { field: self.field, values })
    }
}

/// The coefficient of `v^e` in `p` when it is a constant.
fn coefficient(p: &Poly, v: Var, e: u32) -> Option<Rational> {
    let terms: Vec<_> = p
        .terms()
        .iter()
        .filter(|(m, _)| u32::from(m.exp(v)) == e)
        .map(|(m, c)| (m.with_exp(v, 0), c.clone()))
        .collect();
    Poly::from_terms(terms).as_constant()
}

/// The rational roots of Σ cₖ xᵏ (c₀ ≠ 0; [`Solver::roots`] has taken out the root 0 and the
/// degrees it solves in closed form) by the rational root theorem, when the integer coefficients
/// are small enough to enumerate divisors cheaply (otherwise fewer or none: a sampler may miss
/// points, never invent one).
fn rational_roots(c: &[Rational]) -> Vec<Rational> {
    let mut roots = Vec::new();
    let (Some(first), Some(last)) = (c.first(), c.last()) else { return roots };
    let (Some(a0), Some(an)) = (integer_part(first, c), integer_part(last, c)) else {
        return roots;
    };
    let (Some(ps), Some(qs)) = (divisors(a0.unsigned_abs()), divisors(an.unsigned_abs())) else {
        return roots;
    };
    for p in &ps {
        for q in &qs {
            for sign in [1i64, -1] {
                let Some(x) = Rational::new(sign * *p as i64, *q as i64) else { continue };
                let value = c.iter().rev().fold(Rational::zero(), |acc, k| &(&acc * &x) + k);
                if value.is_zero() && !roots.contains(&x) {
                    roots.push(x);
                }
            }
        }
    }
    roots
}

/// `x` times the common denominator of `all`, as an `i64`.
fn integer_part(x: &Rational, all: &[Rational]) -> Option<i64> {
    let mut l = Rational::one();
    for k in all {
        let (_, d) = k.numer_denom();
        let d = Rational::from_big(num_rational::BigRational::from_integer(d));
        let g = &l * &d;
        l = g; // a common multiple (not least): enough for the theorem
        if l.bits() > 32 {
            return None;
        }
    }
    (x * &l).as_i64()
}

/// The positive divisors of `n` when `n` < 2³² (trial division up to √n < 2¹⁶).
fn divisors(n: u64) -> Option<Vec<u64>> {
    if n == 0 || n >= 1 << 32 {
        return None;
    }
    let mut small = Vec::new();
    let mut large = Vec::new();
    let mut k = 1;
    while k * k <= n {
        if n % k == 0 {
            small.push(k);
            if k * k != n {
                large.push(n / k);
            }
        }
        k += 1;
    }
    small.extend(large.into_iter().rev());
    (small.len() <= 64).then_some(small)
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
        let p = find_point(&gens, 6, 20, &mut |_, _| true).expect("a point");
        assert!(p.field.eval(&sphere, &p.values).is_zero());
        assert!(p.values[4].is_zero());
    }

    #[test]
    fn solves_linear_generators_in_terms_of_random_values() {
        // x0 − x1·x2 − 1 = 0
        let g = var(0).sub(&var(1).mul(&var(2))).sub(&Poly::one());
        let p = find_point(std::slice::from_ref(&g), 3, 5, &mut |_, _| true).expect("a point");
        assert!(p.field.eval(&g, &p.values).is_zero());
    }

    #[test]
    fn respects_the_acceptance_test() {
        let g = var(0).sub(&var(1));
        let p = find_point(std::slice::from_ref(&g), 2, 20, &mut |_, p| !p[0].is_zero()).expect("a point");
        assert!(!p.values[0].is_zero() && p.values[0] == p.values[1]);
    }

    #[test]
    fn a_sphere_written_the_other_way_round_is_sampled_too() {
        // 1 − Σ qᵢ² = 0, as `assume 1 = q0² + q1² + q2² + q3²` gives it.
        let one = Poly::one();
        let sphere = one.sub(&(0..4).fold(Poly::zero(), |acc, i| acc.add(&var(i).mul(&var(i)))));
        let p = find_point(std::slice::from_ref(&sphere), 4, 10, &mut |_, _| true).expect("a point");
        assert!(p.field.eval(&sphere, &p.values).is_zero());
    }

    fn rational(p: &Point) -> bool {
        p.field.radicand().is_none() && p.values.iter().all(|x| x.as_rational().is_some())
    }

    #[test]
    fn the_order_of_the_hypotheses_does_not_matter() {
        // x − y = 0 and x² + y² + z² = 1 (a sphere that the first one turns into 2y² + z² = 1),
        // and half-angle definitions c = h² − k², s = 2hk with h² + k² = 1, in every order.
        let one = Poly::one();
        let sq = |i| var(i).mul(&var(i));
        let gens = [
            var(0).sub(&var(1)),
            sq(0).add(&sq(1)).add(&sq(2)).sub(&one),
            var(3).sub(&sq(5)).add(&sq(6)),
            var(4).sub(&var(5).mul(&var(6)).scale(&Rational::from(2))),
            sq(5).add(&sq(6)).sub(&one),
        ];
        for shift in 0..gens.len() {
            for rev in [false, true] {
                let mut g = gens.to_vec();
                g.rotate_left(shift);
                if rev {
                    g.reverse();
                }
                let p = find_point(&g, 7, 48, &mut |_, _| true).expect("a point");
                assert!(rational(&p), "a rational point exists: {p:?}");
                assert!(g.iter().all(|h| p.field.eval(h, &p.values).is_zero()));
            }
        }
    }

    #[test]
    fn irrational_points_when_there_is_no_rational_one() {
        // c = s and c² + s² = 1: c = s = ±√2/2 (gimbal lock), no rational point at all.
        let g = [var(0).sub(&var(1)), var(0).mul(&var(0)).add(&var(1).mul(&var(1))).sub(&Poly::one())];
        let p = find_point(&g, 2, 48, &mut |_, _| true).expect("a point in Q(√2)");
        assert_eq!(p.field.radicand(), Some(&Rational::from(2)));
        assert!(g.iter().all(|h| p.field.eval(h, &p.values).is_zero()));
        assert!(!rational(&p));
        // x² = 3y², y ≠ 0 (the acceptance test) likewise needs √3.
        let g = [var(0).mul(&var(0)).sub(&var(1).mul(&var(1)).scale(&Rational::from(3)))];
        let p = find_point(&g, 2, 48, &mut |f, p| !f.eval(&var(1), p).is_zero()).expect("a point in Q(√3)");
        assert_eq!(p.field.radicand(), Some(&Rational::from(3)));
    }

    #[test]
    fn rational_roots_of_higher_degree() {
        // (x − 2)(x + 1/2)(x − 3) = x³ − 9/2 x² + 7/2 x + 3
        let c: Vec<Rational> =
            [(3, 1), (7, 2), (-9, 2), (1, 1)].iter().map(|&(n, d)| Rational::new(n, d).unwrap()).collect();
        let mut roots = rational_roots(&c);
        roots.sort();
        let want: Vec<Rational> =
            [(-1, 2), (2, 1), (3, 1)].iter().map(|&(n, d)| Rational::new(n, d).unwrap()).collect();
        assert_eq!(roots, want);
    }

    #[test]
    fn gives_up_on_an_empty_variety() {
        // x² + 1 = 0 has no rational (or real) point.
        let g = var(0).mul(&var(0)).add(&Poly::one());
        assert!(find_point(&[g], 1, 10, &mut |_, _| true).is_none());
    }
}
