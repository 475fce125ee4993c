//! Exact polynomials → verdicts.
//!
//! A claim `lhs = rhs` becomes one residual polynomial per entry (over the common denominator).
//! It *holds* when every residual is the zero polynomial; it *holds under* a set of hypotheses
//! when every residual reduces to zero modulo the Gröbner basis of that set (ideal membership:
//! sound, so "holds" is never said of a false step); the set reported is the smallest that works.
//! Otherwise the engine looks for a rational point where the hypotheses hold and the sides differ,
//! re-checked exactly: found, the claim *fails*; not found, it is *undecided*.

use std::collections::HashMap;
use std::rc::Rc;

use crate::algebra::{Budget, BudgetExceeded, GroebnerBasis, Poly, PolyStyle, Rational, Var};
use crate::diag::Span;
use crate::sample;
use crate::value::Value;

/// A named hypothesis: the polynomials that vanish when it holds.
#[derive(Clone, Debug)]
pub struct Hypothesis {
    pub label: String,
    pub generators: Vec<Poly>,
    pub span: Span,
}

/// The verdict on one link `a = b` of a claim.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// An identity in the symbols.
    Holds,
    /// Holds modulo these hypotheses (labels, in file order), and not modulo any smaller set.
    HoldsUnder(Vec<String>),
    Fails(Box<Failure>),
    /// Neither proved nor refuted; the reason says why.
    Undecided(String),
}

impl Verdict {
    pub fn holds(&self) -> bool {
        matches!(self, Verdict::Holds | Verdict::HoldsUnder(_))
    }

    pub fn hypotheses(&self) -> &[String] {
        match self {
            Verdict::HoldsUnder(h) => h,
            _ => &[],
        }
    }

    /// Worse verdicts compare greater: holds < holds under < undecided < fails.
    pub fn severity(&self) -> u8 {
        match self {
            Verdict::Holds => 0,
            Verdict::HoldsUnder(_) => 1,
            Verdict::Undecided(_) => 2,
            Verdict::Fails(_) => 3,
        }
    }
}

/// Where and how a claim fails.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Failure {
    /// The first entry that differs, e.g. "entry (2,3)".
    pub entry: String,
    pub entry_index: usize,
    /// The residual lhs − rhs of that entry, reduced modulo the hypotheses in force.
    pub residual: Poly,
    /// Labels of the hypotheses in force (the point satisfies all of them).
    pub hypotheses: Vec<String>,
    /// A point, by variable, where the hypotheses hold and the entry differs.
    pub point: Vec<(Var, Rational)>,
    pub lhs_value: Rational,
    pub rhs_value: Rational,
}

/// Checks claims against the hypotheses in force, caching Gröbner bases by subset.
pub struct Checker {
    hypotheses: Vec<Hypothesis>,
    bases: HashMap<u64, Result<Rc<GroebnerBasis>, BudgetExceeded>>,
    max_steps: u64,
    max_subset_search: usize,
    max_hypotheses: usize,
    nvars: usize,
}

impl Checker {
    pub fn new(max_groebner_steps: u64, nvars: usize) -> Checker {
        Checker::with_limits(max_groebner_steps, usize::MAX, nvars)
    }

    /// A checker that refuses to reason under more than `max_hypotheses` hypotheses at once.
    pub fn with_limits(max_groebner_steps: u64, max_hypotheses: usize, nvars: usize) -> Checker {
        Checker {
            hypotheses: Vec::new(),
            bases: HashMap::new(),
            max_steps: max_groebner_steps,
            max_subset_search: 10,
            max_hypotheses,
            nvars,
        }
    }

    pub fn set_nvars(&mut self, nvars: usize) {
        self.nvars = nvars;
    }

    pub fn hypotheses(&self) -> &[Hypothesis] {
        &self.hypotheses
    }

    /// Adds a hypothesis; from now on it is in force.
    pub fn assume(&mut self, h: Hypothesis) {
        self.hypotheses.push(h);
    }

    /// The reduced Gröbner basis of the hypotheses in `mask`.
    pub fn basis(&mut self, mask: u64) -> Result<Rc<GroebnerBasis>, BudgetExceeded> {
        if let Some(b) = self.bases.get(&mask) {
            return b.clone();
        }
        let gens: Vec<Poly> = self
            .hypotheses
            .iter()
            .enumerate()
            .filter(|(i, _)| mask >> i & 1 == 1)
            .flat_map(|(_, h)| h.generators.iter().cloned())
            .collect();
        let mut budget = Budget { steps_left: self.max_steps };
        let result = GroebnerBasis::new(&gens, &mut budget).map(Rc::new);
        self.bases.insert(mask, result.clone());
        result
    }

    fn all_mask(&self) -> u64 {
        if self.hypotheses.len() >= 64 { u64::MAX } else { (1u64 << self.hypotheses.len()) - 1 }
    }

    fn labels(&self, mask: u64) -> Vec<String> {
        self.hypotheses
            .iter()
            .enumerate()
            .filter(|(i, _)| mask >> i & 1 == 1)
            .map(|(_, h)| h.label.clone())
            .collect()
    }

    /// Whether the hypotheses in force contradict each other (their ideal contains 1).
    pub fn inconsistent(&mut self) -> bool {
        let all = self.all_mask();
        self.basis(all).map(|b| b.is_trivial()).unwrap_or(false)
    }

    fn reduces_to_zero(&mut self, mask: u64, residuals: &[Poly]) -> Result<bool, BudgetExceeded> {
        let basis = self.basis(mask)?;
        let mut budget = Budget { steps_left: self.max_steps };
        for r in residuals {
            if !basis.reduce_with_budget(r, &mut budget)?.is_zero() {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// The verdict on `lhs = rhs` under the hypotheses in force now.
    pub fn check(&mut self, lhs: &Value, rhs: &Value, residuals: &[Poly]) -> Verdict {
        if residuals.iter().all(Poly::is_zero) {
            return Verdict::Holds;
        }
        if self.hypotheses.len() > self.max_hypotheses {
            return Verdict::Undecided(format!(
                "{} hypotheses are in force, more than the limit `max_hypotheses` = {}; {}",
                self.hypotheses.len(),
                self.max_hypotheses,
                crate::limits::Limits::how_to_raise("max_hypotheses")
            ));
        }
        let all = self.all_mask();
        let budget_msg = |e: BudgetExceeded| {
            Verdict::Undecided(format!(
                "the reduction modulo the hypotheses exceeded its budget of {} steps (limit `max_groebner_steps`); {}",
                e.steps,
                crate::limits::Limits::how_to_raise("max_groebner_steps")
            ))
        };
        match self.reduces_to_zero(all, residuals) {
            Err(e) => return budget_msg(e),
            Ok(true) => {
                if self.basis(all).is_ok_and(|b| b.is_trivial()) {
                    return Verdict::Undecided(format!(
                        "the hypotheses in force ({}) contradict each other, so every claim would hold vacuously",
                        self.labels(all).join(", ")
                    ));
                }
                return match self.smallest_subset(all, residuals) {
                    Ok(mask) => Verdict::HoldsUnder(self.labels(mask)),
                    Err(e) => budget_msg(e),
                };
            }
            Ok(false) => {}
        }
        self.refute(all, lhs, rhs, residuals)
    }

    /// The smallest subset of `all` modulo which the residuals vanish: exhaustive by size for
    /// up to `max_subset_search` hypotheses, else greedy removal (minimal, perhaps not minimum).
    fn smallest_subset(&mut self, all: u64, residuals: &[Poly]) -> Result<u64, BudgetExceeded> {
        let n = self.hypotheses.len();
        if n <= self.max_subset_search {
            let mut masks: Vec<u64> = (1..=all).collect();
            masks.sort_by_key(|m| (m.count_ones(), *m));
            for m in masks {
                if self.reduces_to_zero(m, residuals)? {
                    return Ok(m);
                }
            }
            return Ok(all);
        }
        let mut mask = all;
        for i in 0..n {
            let without = mask & !(1 << i);
            if without != 0 && self.reduces_to_zero(without, residuals)? {
                mask = without;
            }
        }
        Ok(mask)
    }

    fn refute(&mut self, all: u64, lhs: &Value, rhs: &Value, residuals: &[Poly]) -> Verdict {
        let basis = match self.basis(all) {
            Ok(b) => b,
            Err(e) => {
                return Verdict::Undecided(format!("Gröbner basis budget exceeded ({} steps)", e.steps));
            }
        };
        let reduced: Vec<Poly> = residuals.iter().map(|r| basis.reduce(r)).collect();
        // Sample on the hypotheses as written: their simple shapes (a vanishing variable, a sum of
        // squares) are what the sampler can solve; the basis may have mixed them.
        let generators: Vec<Poly> = self
            .hypotheses
            .iter()
            .enumerate()
            .filter(|(i, _)| all >> i & 1 == 1)
            .flat_map(|(_, h)| h.generators.iter().cloned())
            .collect();
        let nvars = self.nvars;
        let mut found = None;
        let point = sample::find_point(&generators, nvars, 48, &mut |p| {
            for (i, r) in reduced.iter().enumerate() {
                if r.is_zero() {
                    continue;
                }
                let (Some(a), Some(b)) = (lhs.eval_entry(i, p), rhs.eval_entry(i, p)) else {
                    return false; // a denominator vanishes here
                };
                if a != b {
                    found = Some((i, a, b));
                    return true;
                }
            }
            false
        });
        let (Some(point), Some((i, a, b))) = (point, found) else {
            let first = reduced.iter().position(|r| !r.is_zero()).unwrap_or(0);
            return Verdict::Undecided(format!(
                "{} does not reduce to zero modulo the hypotheses in force, but no rational point \
                 was found where they hold and the two sides differ",
                lhs.shape.entry_name(first)
            ));
        };
        // Report only the variables that matter: those of the hypotheses and both sides.
        let mut used: Vec<Var> = Vec::new();
        for p in generators.iter().chain(&lhs.num).chain(&rhs.num).chain([&lhs.den, &rhs.den]) {
            used.extend(p.vars());
        }
        used.sort();
        used.dedup();
        Verdict::Fails(Box::new(Failure {
            entry: lhs.shape.entry_name(i),
            entry_index: i,
            residual: reduced[i].clone(),
            hypotheses: self.labels(all),
            point: used.into_iter().map(|v| (v, point[v.0 as usize].clone())).collect(),
            lhs_value: a,
            rhs_value: b,
        }))
    }
}

/// Renders a polynomial with the variables' names, in the given style.
pub fn show(p: &Poly, style: PolyStyle, names: &[String]) -> String {
    let name = |v: Var| -> String {
        let n = names.get(v.0 as usize).cloned().unwrap_or_else(|| format!("v{}", v.0));
        match style {
            PolyStyle::Latex => crate::report::latex_name(&n),
            _ => n,
        }
    };
    p.display(style, &name).to_string()
}
