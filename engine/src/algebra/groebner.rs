//! Gröbner bases by Buchberger's algorithm: [`GroebnerBasis`] (the reduced basis of an ideal,
//! after eliminating the variables its linear generators solve for), the work [`Budget`] that
//! bounds the time, [`BudgetExceeded`], and normal forms.

use std::collections::{BTreeSet, BinaryHeap, HashMap, HashSet};

use super::monomial::{Monomial, Var};
use super::poly::{Poly, merge_into};
use super::rational::Rational;

/// Work allowance for one computation. Input can make Buchberger's algorithm arbitrarily
/// expensive, so the work is metered in units that track time: every term a reduction or a
/// substitution produces costs one unit per 64 bits of its coefficients, every S-pair taken from
/// the queue costs its terms and the pairs the chain criterion scans.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Budget {
    /// Units still allowed; decremented as work is done.
    pub steps_left: u64,
}

impl Budget {
    /// A budget of `steps` units.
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
    /// Units this computation had used when it stopped.
    pub steps: u64,
}

/// Why a reduction stopped early (both are reported as [`BudgetExceeded`]; kept apart so the
/// reason is explicit where it arises).
enum Stop {
    Budget,
    Overflow,
}

/// Counts the units one computation uses against the caller's budget.
struct Meter<'a> {
    budget: &'a mut Budget,
    used: u64,
}

impl Meter<'_> {
    /// Takes `n` units, or all that are left and stops.
    fn charge(&mut self, n: u64) -> Result<(), Stop> {
        if self.budget.steps_left < n {
            self.used += self.budget.steps_left;
            self.budget.steps_left = 0;
            return Err(Stop::Budget);
        }
        self.budget.steps_left -= n;
        self.used += n;
        Ok(())
    }

    fn exceeded(&self) -> BudgetExceeded {
        BudgetExceeded { steps: self.used }
    }
}

/// The cost of forming `terms` terms whose coefficients come from numbers of `bits` bits in
/// all: one unit per term, and for big numbers one per machine word and per word squared
/// (exact rational arithmetic normalises by a gcd, quadratic in the words), so the count keeps
/// tracking time when coefficients grow.
pub(crate) fn cost(terms: usize, bits: u64) -> u64 {
    let w = bits / 64;
    (terms as u64).saturating_mul(1 + w + w.saturating_mul(w))
}

/// A reduced Gröbner basis of an ideal, in two blocks.
///
/// First the *eliminated* variables: a generator `c·x + f` with `c` a constant and `x` not in
/// `f` (a linear hypothesis such as `M = R(q)`, `h = 0`, `x = y`) says `x = −f/c`; `x` is
/// substituted out of everything else before Buchberger's algorithm runs, which is the
/// expensive part for such systems in grevlex, where `x` is rarely the leading term. Then the
/// reduced grevlex basis (monic, inter-reduced) of what remains, which mentions no eliminated
/// variable. Together they are the reduced basis for the block order (eliminated variables
/// first, by index, then grevlex), so normal forms are unique for the ideal given the
/// eliminated variables, and `p` is in the ideal exactly when its normal form is 0. Which
/// variables are eliminated can depend on how the ideal is presented; for linear generators
/// they are the grevlex leading ones, so the basis is the grevlex one.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct GroebnerBasis {
    /// `x = f` for each eliminated `x`, by variable; `f` mentions no eliminated variable and is
    /// reduced modulo `rest`.
    elim: Vec<(Var, Poly)>,
    /// The reduced grevlex basis of the rest, largest leading monomial first.
    rest: Vec<Poly>,
    /// `x − f` for each eliminated `x`, then `rest`: the whole basis as polynomials.
    all: Vec<Poly>,
}

type Term = (Monomial, Rational);

/// `c·t·tail(g)` for monic `g`, or `None` if an exponent would overflow.
fn shifted_tail(g: &Poly, t: &Monomial, c: &Rational) -> Option<Vec<Term>> {
    g.terms()[1..].iter().map(|(m, k)| Some((m.checked_mul(t)?, k * c))).collect()
}

/// One summand of a reduction: `c·t·src[pos..]`, with `src` the input or a basis element's tail.
struct Stream {
    src: Src,
    pos: usize,
    t: Monomial,
    c: Rational,
}

#[derive(Clone, Copy)]
enum Src {
    Input,
    Basis(usize),
    /// A tail formed (checked) up front, in `owned`.
    Owned(usize),
}

/// `m / lm`, known to divide.
fn t_of(m: &Monomial, lm: &Monomial) -> Monomial {
    m.div(lm).unwrap_or_else(Monomial::one)
}

/// Division with quotients, for [`super::cofactor`]: the remainder of `p` modulo the monic
/// `basis`, and for each basis element the terms of its quotient, so that
/// `p = Σ quotient[k]·basis[k] + remainder`. `used` counts the units taken from `budget`.
pub(crate) fn divide_with_quotients(
    basis: &[Poly],
    p: &Poly,
    budget: &mut Budget,
    used: &mut u64,
) -> Result<(Poly, Vec<Poly>), BudgetExceeded> {
    let mut meter = Meter { budget, used: 0 };
    let mut steps = Vec::new();
    let result = divide(basis, p, &mut meter, true, Some(&mut steps), false);
    *used += meter.used;
    let r = result.map_err(|_| BudgetExceeded { steps: *used })?;
    let mut terms: Vec<Vec<Term>> = vec![Vec::new(); basis.len()];
    for (k, t, c) in steps {
        terms[k].push((t, c));
    }
    Ok((r, terms.into_iter().map(Poly::from_terms).collect()))
}

fn term_at<'x>(
    src: Src,
    pos: usize,
    p: &'x Poly,
    basis: &'x [Poly],
    owned: &'x [Vec<Term>],
) -> Option<&'x Term> {
    match src {
        Src::Input => p.terms().get(pos),
        Src::Basis(i) => basis[i].terms().get(pos),
        Src::Owned(i) => owned[i].get(pos),
    }
}

/// Full normal form of `p` modulo the monic polynomials `basis`.
///
/// The sum `p − Σ cᵢ·tᵢ·gᵢ` is never formed: each summand is a lazy stream of terms, merged
/// through a heap keyed by monomial (the heap division of Monagan and Pearce), so the cost is
/// the terms produced times the logarithm of the number of summands — linear in the length of
/// `p` when the divisors are short (`h·(…) mod h`), not quadratic as re-merging the whole
/// remainder after every step was.
///
/// With `strict`, a needed product whose exponents do not fit stops the reduction with
/// `Stop::Overflow`; without, that divisor is simply not used for that term, so the result is
/// still congruent to `p` (sound), only possibly not fully reduced.
fn normal_form(basis: &[Poly], p: &Poly, meter: &mut Meter<'_>, strict: bool) -> Result<Poly, Stop> {
    divide(basis, p, meter, strict, None, false)
}

/// [`normal_form`], recording each step `p −= c·t·basis[k]` as `(k, t, c)` in `quotients`.
///
/// With `leading_only`, it stops at the first term that no leading monomial divides and returns
/// that term alone: terms reach the remainder largest first and never leave it, so that term is
/// the normal form's leading term, and the result is zero exactly when the normal form is (a
/// membership test that fails stops early instead of reducing the whole polynomial).
fn divide(
    basis: &[Poly],
    p: &Poly,
    meter: &mut Meter<'_>,
    strict: bool,
    mut quotients: Option<&mut Vec<(usize, Monomial, Rational)>>,
    leading_only: bool,
) -> Result<Poly, Stop> {
    meter.charge(cost(p.len(), p.max_coefficient_bits()))?;
    if p.is_zero() || basis.is_empty() {
        return Ok(p.clone());
    }
    let bits: Vec<u64> = basis.iter().map(Poly::max_coefficient_bits).collect();
    let mut streams: Vec<Stream> =
        vec![Stream { src: Src::Input, pos: 0, t: Monomial::one(), c: Rational::one() }];
    let mut owned: Vec<Vec<Term>> = Vec::new();
    // The current term of every unfinished stream, by monomial (largest first).
    let mut heap: BinaryHeap<(Monomial, usize)> = BinaryHeap::new();
    heap.push((p.terms()[0].0.clone(), 0));
    let mut rem: Vec<Term> = Vec::new();
    while let Some((m, s)) = heap.pop() {
        // Sum the coefficients of `m` over every stream whose current term it is, advancing each.
        let mut coef = Rational::zero();
        let mut next = Some(s);
        while let Some(s) = next {
            let st = &mut streams[s];
            let (_, k) = term_at(st.src, st.pos, p, basis, &owned).expect("a queued stream has a term");
            if st.c.is_one() {
                coef += k;
            } else {
                coef += &(&st.c * k);
            }
            st.pos += 1;
            if let Some((u, _)) = term_at(st.src, st.pos, p, basis, &owned) {
                let mu = if st.t.is_one() { u.clone() } else { u.mul(&st.t) };
                heap.push((mu, s));
            }
            next = match heap.peek() {
                Some((m2, _)) if *m2 == m => heap.pop().map(|(_, s)| s),
                _ => None,
            };
        }
        if coef.is_zero() {
            continue;
        }
        let mut reduced = false;
        for (i, g) in basis.iter().enumerate() {
            let Some((lm, _)) = g.leading() else { continue };
            let Some(t) = m.div(lm) else { continue };
            let neg = -&coef;
            // Every tail monomial u has deg u ≤ deg lm, so an exponent of t·u is at most
            // deg t + deg lm = deg m: up to 255 nothing can overflow and the tail is formed
            // lazily. Beyond, it is formed (checked) up front.
            let stream = if m.degree() <= 255 {
                Stream { src: Src::Basis(i), pos: 1, t, c: neg }
            } else {
                match shifted_tail(g, &t, &neg) {
                    Some(tail) => {
                        owned.push(tail);
                        Stream {
                            src: Src::Owned(owned.len() - 1),
                            pos: 0,
                            t: Monomial::one(),
                            c: Rational::one(),
                        }
                    }
                    None if strict => return Err(Stop::Overflow),
                    None => continue,
                }
            };
            meter.charge(1 + cost(g.len() - 1, coef.bits() + bits[i]))?;
            if let Some(q) = quotients.as_deref_mut() {
                q.push((i, t_of(&m, lm), coef.clone()));
            }
            let n = streams.len();
            if let Some((u, _)) = term_at(stream.src, stream.pos, p, basis, &owned) {
                let mu = if stream.t.is_one() { u.clone() } else { u.mul(&stream.t) };
                heap.push((mu, n));
                streams.push(stream);
            }
            reduced = true;
            break;
        }
        if !reduced {
            if leading_only {
                return Ok(Poly::term(m, coef));
            }
            rem.push((m, coef));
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

/// `(x, f)` when `g = c·x + b` with `c` a nonzero constant and `x` not in `b`: then `x = f`
/// with `f = −b/c`. The smallest such `x` (the grevlex-largest variable), so a linear generator
/// eliminates its leading variable.
pub(crate) fn solvable(g: &Poly) -> Option<(Var, Poly)> {
    let mut vars = g.vars();
    vars.sort();
    vars.into_iter().find_map(|x| {
        let (a, b) = g.linear_in(x)?;
        let c = a.as_constant()?;
        let inv = c.recip()?;
        Some((x, b.scale(&-inv)))
    })
}

/// `p` with each eliminated variable `x` replaced by its `f` (which mention no eliminated
/// variable). Each distinct product of powers of the `f`s is formed once.
///
/// With `strict`, a product whose degree would exceed 255 stops with `Stop::Overflow`; without,
/// that term is left as it is (the result is still congruent to `p`).
fn substitute(elim: &[(Var, Poly)], p: &Poly, meter: &mut Meter<'_>, strict: bool) -> Result<Poly, Stop> {
    if elim.is_empty() || p.terms().iter().all(|(m, _)| elim.iter().all(|(x, _)| m.exp(*x) == 0)) {
        return Ok(p.clone());
    }
    // The product ∏ f_x^e for each pattern of exponents of the eliminated variables.
    let mut products: HashMap<Vec<u8>, Poly> = HashMap::new();
    let mut out: Vec<Term> = Vec::with_capacity(p.len());
    for (m, c) in p.terms() {
        let pattern: Vec<u8> = elim.iter().map(|(x, _)| m.exp(*x)).collect();
        if pattern.iter().all(|&e| e == 0) {
            out.push((m.clone(), c.clone()));
            continue;
        }
        let mut rest = m.clone();
        for (x, _) in elim {
            rest = rest.with_exp(*x, 0);
        }
        let mut degree = rest.degree();
        for ((_, f), &e) in elim.iter().zip(&pattern) {
            degree = degree.saturating_add(f.total_degree().saturating_mul(u32::from(e)));
        }
        let product = if degree > 255 {
            None
        } else if let Some(q) = products.get(&pattern) {
            Some(q.clone())
        } else {
            let mut q = Poly::one();
            for ((_, f), &e) in elim.iter().zip(&pattern) {
                for _ in 0..e {
                    let work = cost(
                        q.len().saturating_mul(f.len()),
                        q.max_coefficient_bits() + f.max_coefficient_bits(),
                    );
                    meter.charge(work)?;
                    q = q.mul(f);
                }
            }
            products.insert(pattern, q.clone());
            Some(q)
        };
        match product {
            Some(q) => {
                // deg(rest) + deg(q) ≤ 255 was checked, so these products cannot overflow.
                meter.charge(cost(q.len(), c.bits() + q.max_coefficient_bits()))?;
                out.extend(q.terms().iter().map(|(u, k)| (u.mul(&rest), k * c)));
            }
            None if strict => return Err(Stop::Overflow),
            None => out.push((m.clone(), c.clone())),
        }
    }
    meter.charge(cost(out.len(), 0))?;
    Ok(Poly::from_terms(out))
}

impl GroebnerBasis {
    /// The basis of the ideal `generators` spans (zero generators ignored; none at all gives
    /// the zero ideal, whose basis is empty).
    ///
    /// First every variable a generator solves for linearly (`c·x + f`, `c` constant, `x` not
    /// in `f`) is substituted out of the others; then Buchberger's algorithm runs on the rest
    /// with the normal selection strategy (smallest lcm first), skipping pairs by the product
    /// criterion (coprime leading monomials, so a set of such generators costs no pair at all)
    /// and Buchberger's chain criterion; the result is then minimised and inter-reduced.
    pub fn new(generators: &[Poly], budget: &mut Budget) -> Result<GroebnerBasis, BudgetExceeded> {
        let mut meter = Meter { budget, used: 0 };
        let trivial = || GroebnerBasis { elim: Vec::new(), rest: vec![Poly::one()], all: vec![Poly::one()] };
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

        // Linear elimination, one variable at a time: the smallest variable any generator
        // solves for (so the result does not depend on the generators' order), by the shortest
        // such generator. A basis can reveal a new linear element (q0²q1 and q0² − 1 give q1): that variable is
        // eliminated too and the rest recomputed, so the basis depends on the ideal only.
        let mut elim: Vec<(Var, Poly)> = Vec::new();
        let rest = loop {
            let overflowed = Self::eliminate(&mut g, &mut elim, &mut meter)?;
            if g.first().is_some_and(|p| p.as_constant().is_some()) {
                return Ok(trivial());
            }
            let rest = buchberger(g, &mut meter)?;
            // Each round eliminates a new variable, unless a substitution would overflow (that
            // variable then stays in the rest).
            if !overflowed && rest.iter().any(|p| solvable(p).is_some()) {
                g = rest;
                continue;
            }
            break rest;
        };
        if matches!(rest.as_slice(), [p] if p.as_constant().is_some()) {
            return Ok(trivial());
        }
        // Each `f` reduced modulo the rest: the block-order basis is then reduced.
        let mut reduced = Vec::with_capacity(elim.len());
        for (x, f) in elim {
            let f = normal_form(&rest, &f, &mut meter, true).map_err(|_| meter.exceeded())?;
            reduced.push((x, f));
        }
        let all: Vec<Poly> =
            reduced.iter().map(|(x, f)| Poly::var(*x).sub(f)).chain(rest.iter().cloned()).collect();
        Ok(GroebnerBasis { elim: reduced, rest, all })
    }

    /// Substitutes out of `g`, one at a time, every variable a generator solves for linearly,
    /// recording each in `elim` (kept free of later ones). `g` becomes `[1]` when a substitution
    /// leaves a nonzero constant. `true` when it stopped because a substitution would need an
    /// exponent above 255.
    fn eliminate(
        g: &mut Vec<Poly>,
        elim: &mut Vec<(Var, Poly)>,
        meter: &mut Meter<'_>,
    ) -> Result<bool, BudgetExceeded> {
        loop {
            meter.charge(cost(g.iter().map(Poly::len).sum(), 0)).map_err(|_| meter.exceeded())?;
            let best = g
                .iter()
                .enumerate()
                .filter_map(|(i, p)| solvable(p).map(|(x, f)| (x, p.len(), i, f)))
                .min_by(|a, b| (a.0, a.1).cmp(&(b.0, b.1)));
            let Some((x, _, i, f)) = best else { return Ok(false) };
            let one = [(x, f)];
            let mut next: Vec<Poly> = Vec::with_capacity(g.len());
            let mut overflow = false;
            for (k, p) in g.iter().enumerate() {
                if k == i {
                    continue;
                }
                match substitute(&one, p, meter, true) {
                    Ok(q) => next.push(q),
                    Err(Stop::Budget) => return Err(meter.exceeded()),
                    Err(Stop::Overflow) => {
                        overflow = true;
                        break;
                    }
                }
            }
            let mut earlier: Vec<(Var, Poly)> = Vec::with_capacity(elim.len() + 1);
            for (y, fy) in elim.iter() {
                match substitute(&one, fy, meter, true) {
                    Ok(q) => earlier.push((*y, q)),
                    Err(Stop::Budget) => return Err(meter.exceeded()),
                    Err(Stop::Overflow) => overflow = true,
                }
            }
            if overflow {
                // The substitution does not fit in 255 degrees: leave `x` to Buchberger.
                return Ok(true);
            }
            let [(x, f)] = one;
            earlier.push((x, f));
            earlier.sort_by_key(|(y, _)| *y);
            *elim = earlier;
            g.clear();
            for p in next {
                if p.is_zero() {
                    continue;
                }
                if p.as_constant().is_some() {
                    *g = vec![Poly::one()];
                    return Ok(false);
                }
                let p = p.monic();
                if !g.contains(&p) {
                    g.push(p);
                }
            }
        }
    }

    /// The basis polynomials: `x − f` for each eliminated variable `x`, by variable, then the
    /// grevlex basis of the rest, largest leading monomial first.
    pub fn polys(&self) -> &[Poly] {
        &self.all
    }

    /// The leading monomial of each of [`GroebnerBasis::polys`] in the block order: `x` for an
    /// eliminated variable, the grevlex one for the rest. No term of a normal form is divisible
    /// by any of them.
    pub fn leading_monomials(&self) -> Vec<Monomial> {
        self.elim.iter().map(|(x, _)| Monomial::var(*x)).chain(self.rest.iter().map(lm)).collect()
    }

    /// The variables the linear generators were solved for (the first block of the order).
    pub fn eliminated(&self) -> impl Iterator<Item = Var> + '_ {
        self.elim.iter().map(|(x, _)| *x)
    }

    /// Whether the ideal is the whole ring (basis `{1}`): the generators have no common zero,
    /// i.e. the hypotheses are inconsistent.
    pub fn is_trivial(&self) -> bool {
        matches!(self.rest.as_slice(), [p] if p.as_constant().is_some_and(|c| c.is_one()))
    }

    /// The normal form of `p`: the unique representative of `p` modulo the ideal with no
    /// eliminated variable and no term divisible by a leading monomial of the rest.
    ///
    /// If a step would need an exponent above 255 (only possible when `p` itself has a high
    /// degree), that term is left in place: the result is then still congruent to `p` but not
    /// fully reduced, so a zero result always means `p` is in the ideal.
    pub fn reduce(&self, p: &Poly) -> Poly {
        let mut budget = Budget::new(u64::MAX);
        self.reduce_with_budget(p, &mut budget).unwrap_or_else(|_| p.clone())
    }

    /// [`GroebnerBasis::reduce`], charging the work to `budget`.
    pub fn reduce_with_budget(&self, p: &Poly, budget: &mut Budget) -> Result<Poly, BudgetExceeded> {
        let mut meter = Meter { budget, used: 0 };
        let run = |meter: &mut Meter<'_>| -> Result<Poly, Stop> {
            let q = substitute(&self.elim, p, meter, false)?;
            normal_form(&self.rest, &q, meter, false)
        };
        run(&mut meter).map_err(|_| meter.exceeded())
    }

    /// Whether `p` reduces to 0, charging the work to `budget`. The same answer as
    /// `reduce_with_budget(p)?.is_zero()`, but a polynomial outside the ideal costs only the
    /// reduction down to its normal form's leading term.
    pub fn reduces_to_zero(&self, p: &Poly, budget: &mut Budget) -> Result<bool, BudgetExceeded> {
        let mut meter = Meter { budget, used: 0 };
        let run = |meter: &mut Meter<'_>| -> Result<bool, Stop> {
            let q = substitute(&self.elim, p, meter, false)?;
            Ok(divide(&self.rest, &q, meter, false, None, true)?.is_zero())
        };
        run(&mut meter).map_err(|_| meter.exceeded())
    }

    /// Whether `p` is in the ideal (its normal form is 0).
    pub fn contains(&self, p: &Poly) -> bool {
        self.reduces_to_zero(p, &mut Budget::new(u64::MAX)).unwrap_or(false)
    }
}

/// Buchberger's algorithm on monic, distinct, nonconstant generators: the reduced grevlex basis,
/// or `[1]`.
fn buchberger(mut g: Vec<Poly>, meter: &mut Meter<'_>) -> Result<Vec<Poly>, BudgetExceeded> {
    if g.is_empty() {
        return Ok(g);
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
        meter.charge(t as u64).map_err(|_| meter.exceeded())?;
        add_pairs(&lms, &mut queue, &mut pending, t);
    }

    while let Some((lcm, i, j)) = queue.pop_first() {
        pending.remove(&(i, j));
        // The pair, and the scan of the chain criterion over the basis.
        meter.charge(1 + lms.len() as u64 / 8).map_err(|_| meter.exceeded())?;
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
        let r = normal_form(&g, &s, meter, true).map_err(|_| meter.exceeded())?;
        if r.is_zero() {
            continue;
        }
        if r.as_constant().is_some() {
            return Ok(vec![Poly::one()]);
        }
        let r = r.monic();
        lms.push(lm(&r));
        g.push(r);
        meter.charge(g.len() as u64).map_err(|_| meter.exceeded())?;
        add_pairs(&lms, &mut queue, &mut pending, g.len() - 1);
    }

    // Minimise: drop every element whose leading monomial another one's divides (of equal
    // leading monomials keep the first), then inter-reduce the rest.
    meter.charge((g.len() as u64).saturating_mul(g.len() as u64)).map_err(|_| meter.exceeded())?;
    let keep: Vec<bool> = (0..g.len())
        .map(|i| !(0..g.len()).any(|k| k != i && lms[k].divides(&lms[i]) && (lms[k] != lms[i] || k < i)))
        .collect();
    let minimal: Vec<Poly> = g.into_iter().zip(keep).filter_map(|(p, k)| k.then_some(p)).collect();
    let mut reduced = Vec::with_capacity(minimal.len());
    for (i, p) in minimal.iter().enumerate() {
        let others: Vec<Poly> =
            minimal.iter().enumerate().filter(|&(k, _)| k != i).map(|(_, q)| q.clone()).collect();
        // The leading term is not divisible by any other leading monomial, so it stays.
        let r = normal_form(&others, p, meter, true).map_err(|_| meter.exceeded())?;
        reduced.push(r.monic());
    }
    reduced.sort_by_key(|p| std::cmp::Reverse(lm(p)));
    Ok(reduced)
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
        check(&[&(&(&x * &x) + &(&y * &y)) - &k(1), &x - &y], &["x - y", "y^2 - 1/2"]);
        // Cyclic-3.
        check(
            &[&(&x + &y) + &z, &(&(&x * &y) + &(&y * &z)) + &(&z * &x), &(&(&x * &y) * &z) - &k(1)],
            &["x + y + z", "z^3 - 1", "y^2 + y*z + z^2"],
        );
        // A principal ideal: just the monic generator.
        check(&[(&(&x * &y) - &k(2)).scale(&Rational::from_i64(3))], &["x*y - 2"]);
        // The twisted cubic {y − x², z − x³}: y and z are solved for, nothing is left.
        check(&[&y - &(&x * &x), &z - &(&(&x * &x) * &x)], &["-x^2 + y", "-x^3 + z"]);
        // No variable is linear in the three quadrics of the twisted cubic's cone: grevlex.
        let w = q(3);
        check(
            &[&(&y * &y) - &(&x * &z), &(&x * &w) - &(&y * &z), &(&y * &w) - &(&z * &z)],
            &["y^2 - x*z", "y*z - x*w", "z^2 - y*w"],
        );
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
    fn the_early_membership_test_agrees_with_the_full_reduction() {
        let (x, y, z) = (q(0), q(1), q(2));
        let g = basis(&[&(&x * &x) - &y, &(&y * &z) - &k(1)]);
        let members = [&(&x * &x) - &y, &(&(&x * &x) * &z) - &k(1), &(&(&y * &z) - &k(1)) * &(&x + &z)];
        let others = [x.clone(), &(&x * &x) - &z, &(&(&(&y * &z) - &k(1)) * &(&x + &z)) + &(&z * &z)];
        for p in members.iter().chain(&others) {
            let full = g.reduce(p).is_zero();
            assert_eq!(g.reduces_to_zero(p, &mut Budget::new(u64::MAX)).unwrap(), full, "{}", ascii(p));
            assert_eq!(g.contains(p), full);
        }
        assert!(members.iter().all(|p| g.contains(p)) && !others.iter().any(|p| g.contains(p)));
    }

    #[test]
    fn reduction_is_full() {
        let (x, y) = (q(0), q(1));
        let g = basis(&[&(&x * &x) - &y]);
        // y = x² is solved for y: every y anywhere in the polynomial is replaced.
        let p = &(&(&y * &y) * &y) + &(&(&x * &x) * &y);
        assert_eq!(ascii(&g.reduce(&p)), "x^6 + x^4");
        let p = &(&(&x * &x) * &(&x * &x)) + &y;
        assert_eq!(ascii(&g.reduce(&p)), "x^4 + x^2");
        // Without a linear variable every x² is replaced, not only in the leading term.
        let g = basis(&[&(&x * &x) - &(&y * &y)]);
        let p = &(&(&x * &x) * &(&x * &x)) + &(&x * &(&x * &y));
        assert_eq!(ascii(&g.reduce(&p)), "y^4 + y^3");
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
        assert!(GroebnerBasis::new(&gens, &mut Budget::new(1_000)).is_err());
        // A normal form that would need y^256 leaves that term alone (still congruent).
        let g = basis(&[&Poly::var(x) + &Poly::var(y)]);
        let p = &m(1, 255) + &m(1, 0);
        assert_eq!(ascii(&g.reduce(&p)), "x*y^255 - y");
        assert!(!g.contains(&p));
    }
}
