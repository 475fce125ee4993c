//! The kernel's contract: from the claim's verdict and the form, what the program computes, the
//! hypotheses its result relies on and the divisors that must not vanish — or a refusal when the
//! form would promise more than was verified.
//!
//! - `homogeneous` and `normalised` promise their result for every input, so the claim must
//!   hold with no hypothesis at all;
//! - `unit` reduces modulo the unit norm Σ qᵢ² = 1 of the quaternion parameters, so the claim
//!   may rest on that hypothesis and on no other.
//!
//! A verdict is a statement about real inputs at which every divisor is nonzero; the divisors are
//! part of the contract ([`Plan::side_conditions`]).

use super::claim::Claim;
use super::docs::stated;
use super::signature::Input;
use super::{Errs, Form, KernelError};
use crate::algebra::{Budget, GroebnerBasis, Poly, PolyStyle, Var};
use crate::check::{Checker, Verdict};
use crate::limits::Limits;
use crate::names::show;
use crate::replay::Replay;
use crate::report::verdict_word;
use crate::value::{Bounds, Shape, Value};

/// Which expression the program computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Computes {
    /// The claim's left side, as verified (expanded, or as written when that is cheaper).
    Left,
    /// The left side reduced modulo the unit norm: equal to it where the unit norm holds.
    Reduced,
    /// The left side divided by |q|² of the first quaternion parameter.
    Divided,
}

/// What the kernel computes and promises.
pub(crate) struct Plan {
    /// The exact entries the program must compute (re-checked against it).
    pub entries: Value,
    pub computes: Computes,
    /// The hypotheses the result relies on, in file order: what the claim's verdict needed, and
    /// for the unit form the unit norm it reduces by.
    pub hypotheses: Vec<String>,
    /// Divisors that must not vanish: the claim's own, the entries' denominator, and for the
    /// normalised form |q|².
    pub side_conditions: Vec<String>,
}

/// The indices of the hypotheses that state exactly the unit norm of `vars`: one generator,
/// Σ v² − 1 (or 1 − Σ v²).
pub(crate) fn unit_norms(r: &Replay, vars: &[Var]) -> Vec<usize> {
    let norm = vars.iter().fold(Poly::zero(), |acc, v| acc.add(&Poly::var(*v).mul(&Poly::var(*v))));
    let g = norm.sub(&Poly::one());
    r.hypotheses()
        .iter()
        .enumerate()
        .filter(|(_, h)| matches!(h.generators.as_slice(), [p] if *p == g || p.neg() == g))
        .map(|(i, _)| i)
        .collect()
}

/// `|q|² = q0² + q1² + q2² + q3²` for a quaternion parameter.
fn squared_norm(r: &Replay, q: &Input) -> (Poly, String) {
    let n2 = q.vars.iter().fold(Poly::zero(), |acc, v| acc.add(&Poly::var(*v).mul(&Poly::var(*v))));
    let text = format!("|{}|² = {}", q.ident, show(&n2, PolyStyle::Unicode, &r.vars));
    (n2, text)
}

/// The contract of `form` for `claim` with the signature's `inputs`, or the refusal.
pub(crate) fn plan(
    r: &Replay,
    claim: &Claim,
    inputs: &[Input],
    form: Form,
    limits: &Limits,
    span: proc_macro2::Span,
    errs: &Errs,
) -> Result<Plan, KernelError> {
    let bounds = limits.bounds();
    let value = &*claim.lhs;
    let label = &claim.label;
    let quats: Vec<&Input> = inputs.iter().filter(|i| i.shape == Shape::Quaternion).collect();
    let (entries, computes, hypotheses, divisor) = match form {
        Form::Homogeneous | Form::Normalised => {
            if !claim.hypotheses.is_empty() {
                let unit = quats.iter().any(|q| {
                    let norms = unit_norms(r, &q.vars);
                    claim.hypotheses.iter().all(|l| norms.iter().any(|&i| &r.hypotheses()[i].label == l))
                });
                return Err(errs.at(
                    span,
                    format!(
                        "form \"{}\" promises its result for every input, but ({label}) holds only under {}{}",
                        form.name(),
                        stated(r, &claim.hypotheses),
                        if unit {
                            ": build it with form \"unit\" (valid for unit quaternions only), or from a claim that holds identically"
                        } else {
                            ": build it from a claim that holds identically"
                        }
                    ),
                ));
            }
            if form == Form::Homogeneous {
                (value.clone(), Computes::Left, Vec::new(), None)
            } else {
                let Some(q) = quats.first() else {
                    return Err(errs.at(
                        span,
                        "form \"normalised\" divides by |q|² of a quaternion parameter, and there is none"
                            .to_string(),
                    ));
                };
                let (n2, text) = squared_norm(r, q);
                let normalised = value
                    .div(&Value::scalar(n2.clone()), bounds)
                    .map_err(|e| errs.at(span, format!("{e:?}")))?;
                // normalised · |q|² must be the verified entries, identically.
                let back = normalised
                    .scale(&Value::scalar(n2), bounds)
                    .map_err(|e| errs.at(span, format!("{e:?}")))?;
                let residual = back.residual(value, bounds).map_err(|e| errs.at(span, format!("{e:?}")))?;
                if !residual.iter().all(Poly::is_zero) {
                    return Err(
                        errs.at(span, "internal error: the normalised form does not verify".to_string())
                    );
                }
                (normalised, Computes::Divided, Vec::new(), Some(format!("{text} ≠ 0")))
            }
        }
        Form::Unit => {
            let (reduced, used) = unit(r, claim, &quats, limits, bounds, span, errs)?;
            (reduced, Computes::Reduced, used, None)
        }
        Form::Pivot | Form::Select => {
            return Err(errs.at(span, "internal error: a pivoting kernel without branches".to_string()));
        }
    };
    let mut side_conditions = claim.side_conditions.clone();
    if entries.den.as_constant().is_none() && computes != Computes::Divided {
        side_conditions.push(format!("{} ≠ 0", show(&entries.den, PolyStyle::Unicode, &r.vars)));
    }
    side_conditions.extend(divisor);
    Ok(Plan { entries, computes, hypotheses, side_conditions })
}

/// The unit form: the left side reduced modulo the unit norm of each quaternion parameter the
/// file states one for, checked against the verified left side; and the hypotheses used.
fn unit(
    r: &Replay,
    claim: &Claim,
    quats: &[&Input],
    limits: &Limits,
    bounds: Bounds,
    span: proc_macro2::Span,
    errs: &Errs,
) -> Result<(Value, Vec<String>), KernelError> {
    let label = &claim.label;
    // For each quaternion parameter, the unit norm to reduce by: the one the verdict used, else
    // the first stated (a reduction modulo Σ qᵢ² − 1 is checked below, wherever it is stated).
    let mut chosen: Vec<usize> = Vec::new();
    let mut all_norms: Vec<usize> = Vec::new();
    for q in quats {
        let norms = unit_norms(r, &q.vars);
        all_norms.extend(&norms);
        let pick =
            norms.iter().find(|&&i| claim.hypotheses.contains(&r.hypotheses()[i].label)).or(norms.first());
        chosen.extend(pick);
    }
    let others: Vec<String> = claim
        .hypotheses
        .iter()
        .filter(|l| !all_norms.iter().any(|&i| &r.hypotheses()[i].label == *l))
        .cloned()
        .collect();
    if !others.is_empty() {
        return Err(errs.at(
            span,
            format!(
                "form \"unit\" assumes only the unit norm of the quaternion parameter, but ({label}) also needs {}: a kernel cannot check that of its inputs",
                stated(r, &others)
            ),
        ));
    }
    if chosen.is_empty() {
        let names: Vec<String> = quats.iter().map(|q| format!("`{}`", q.ident)).collect();
        let what = if quats.is_empty() {
            "but the kernel has no quaternion parameter".to_string()
        } else {
            let vars: Vec<&str> = quats[0].vars.iter().map(|v| r.var_name(*v)).collect();
            format!(
                "but `{}` states none for {}: add `assume {} = 1`",
                r.file_name,
                names.join(", "),
                vars.iter().map(|v| format!("{v}²")).collect::<Vec<_>>().join(" + ")
            )
        };
        return Err(errs.at(
            span,
            format!(
                "form \"unit\" reduces the entries modulo the unit norm of a quaternion parameter, {what}"
            ),
        ));
    }
    let gens: Vec<Poly> = chosen.iter().flat_map(|&i| r.hypotheses()[i].generators.clone()).collect();
    let mut budget = Budget { steps_left: limits.max_groebner_steps };
    let basis = GroebnerBasis::new(&gens, &mut budget).map_err(|e| {
        errs.at(
            span,
            Limits::exceeded_message("max_groebner_steps", "the reduction modulo the unit norm", e.steps),
        )
    })?;
    let value = &*claim.lhs;
    let num = value.num.iter().map(|p| basis.reduce(p)).collect();
    let reduced = Value { shape: value.shape, num, den: value.den.clone() };
    // The unit form is checked against the verified entries, not taken on trust.
    let mut checker =
        Checker::with_limits(r.limits().max_groebner_steps, r.limits().max_hypotheses, r.vars.len());
    let mut assumed = Ok(());
    for &i in &chosen {
        assumed = assumed.and(checker.assume(r.hypotheses()[i].clone()));
    }
    let verdict = match (assumed, value.residual(&reduced, bounds)) {
        (Err(why), _) => Verdict::Undecided(why),
        (Ok(()), Ok(res)) => checker.check(value, &reduced, &res),
        (Ok(()), Err(e)) => Verdict::Undecided(format!("{e}; {}", Limits::how_to_raise(e.name()))),
    };
    if !verdict.holds() {
        let why = match &verdict {
            Verdict::Undecided(why) => why.clone(),
            v => format!("internal error: the unit form does not verify: {}", verdict_word(v)),
        };
        return Err(errs.at(span, format!("form \"unit\" could not be verified: {why}")));
    }
    let mut used: Vec<String> = Vec::new();
    for (i, h) in r.hypotheses().iter().enumerate() {
        if (chosen.contains(&i) || claim.hypotheses.contains(&h.label)) && !used.contains(&h.label) {
            used.push(h.label.clone());
        }
    }
    Ok((reduced, used))
}
