//! Jacobian kernels: `jacobian = [q, v]` returns the value and its Jacobians by those
//! parameters from one straight-line program, so the value and the derivatives share their
//! subexpressions.
//!
//! ```text
//! #[kernel(derivation = "versor:rotate-vector", claim = "(RV.3)", form = "unit", jacobian = [q, v])]
//! pub fn rotate_with_jacobians(q: [f64; 4], v: [f64; 3]) -> ([f64; 3], [[f64; 4]; 3], [[f64; 3]; 3]);
//!   ─▶ entries E (the form's contract, as for any kernel), then ∂Eᵢ/∂xⱼ exactly
//!   ─▶ one program for all of them, re-checked exactly against E and the derivatives,
//!      and again by forward differentiation of the program itself
//! ```
//!
//! The contract: the value is what the form computes, exactly as without `jacobian`; each
//! Jacobian is the exact partial derivative of that polynomial function of the parameters' raw
//! components, every component independent. Under form "unit" the value is the entries reduced
//! modulo the unit norm, which agree with the claim's left side only on unit quaternions, so its
//! derivative is that of the reduced polynomial: not a derivative along the sphere, and not the
//! derivative of the homogeneous form. The docs say which.
//!
//! Layouts: for a scalar, vector or quaternion value, `J[i][j]` is ∂valueᵢ/∂pⱼ (entries in
//! rows, the parameter's components in columns); for a 3×3 matrix value `J[j]` is the matrix
//! ∂value/∂pⱼ; by a scalar parameter the Jacobian has the value's shape.

use quote::quote;
use syn::spanned::Spanned;

use super::claim::Claim;
use super::docs::{self, Rounding};
use super::form::{Computes, Plan};
use super::signature::{self, Input, Signature};
use super::suggest::did_you_mean;
use super::{Errs, Form, Kernel, KernelError};
use crate::algebra::{Poly, Var};
use crate::codegen::emit::{self, Nest, Output, Scalar};
use crate::codegen::{bound, build, structural, verify};
use crate::limits::Limits;
use crate::replay::Replay;
use crate::value::Shape;

/// What the caller already has for the kernel.
pub(crate) struct Context<'a> {
    pub func: &'a syn::ForeignItemFn,
    pub key: &'a syn::Ident,
    pub wrt: &'a [super::args::JacobianParam],
    pub form: Form,
    pub limits: &'a Limits,
    pub derivation: &'a str,
    pub track: Option<std::path::PathBuf>,
    pub layout: Option<&'a syn::LitStr>,
    pub errs: &'a Errs,
}

/// One Jacobian: the parameter, and the outputs it occupies.
struct Block<'i> {
    input: &'i Input,
    /// The array dimensions of its Rust type, outermost first.
    dims: Vec<usize>,
    /// The claim whose right side states this Jacobian as written (`q = "(JA.2)"`).
    claim: Option<Claim>,
}

/// Output k must be the derivative of value output i by the variable: what the forward
/// re-check checks.
type Check = (usize, usize, Var);

/// A program for the value and its Jacobians, the exact entries it must compute, and how the
/// forward re-check relates them.
struct Candidate {
    slp: crate::codegen::slp::Slp,
    entries: Vec<Poly>,
    checks: Vec<Check>,
    nests: Vec<Nest>,
    /// Computed as written in the claims (the value's left side, the Jacobians' right sides).
    written: bool,
}

/// The dimensions of a value of `shape` as the kernels lay it out.
fn dims_of(shape: Shape) -> Vec<usize> {
    match shape {
        Shape::Scalar => vec![],
        Shape::Matrix(r, c) => vec![r as usize, c as usize],
        s => vec![s.len()],
    }
}

/// `T`, `[T; 3]`, `[[T; 4]; 3]` for the dimensions.
fn type_text(dims: &[usize]) -> String {
    dims.iter().rev().fold("T".to_string(), |t, n| format!("[{t}; {n}]"))
}

/// The dimensions of an array type and its element; `None` for anything else.
fn array_dims(ty: &syn::Type) -> Option<(Vec<usize>, syn::Type)> {
    let mut dims = Vec::new();
    let mut t = ty.clone();
    loop {
        match signature::array_of(&t)? {
            (Some(n), elem) => {
                dims.push(n);
                t = elem;
            }
            (None, elem) => return Some((dims, elem)),
        }
    }
}

pub(crate) fn generate(
    ctx: &Context,
    r: &Replay,
    claim: &Claim,
    sig: &Signature,
    plan: &Plan,
    scalar: &Scalar,
) -> Result<Kernel, KernelError> {
    let shape = plan.entries.shape;
    if !matches!(shape, Shape::Scalar | Shape::Vector(_) | Shape::Quaternion | Shape::MAT3) {
        return Err(ctx.errs.at(
            ctx.key.span(),
            format!(
                "a Jacobian kernel differentiates scalars, vectors, quaternions and 3×3 matrices, not {}",
                shape.article()
            ),
        ));
    }
    let blocks = blocks(ctx, r, sig, shape)?;
    let value = polynomial_value(ctx, claim, plan)?;
    let value_out = result_type(ctx, sig, shape, &blocks)?;
    let input_vars: Vec<Var> = sig.inputs.iter().flat_map(|i| i.vars.clone()).collect();
    let named: Vec<(Var, String)> = input_vars.iter().map(|v| (*v, r.var_name(*v).to_string())).collect();
    let setup = Setup { shape, blocks, value, value_out, named };
    let Candidate { slp, nests, written, .. } = program(ctx, r, claim, &setup)?;
    let ops = slp.op_count();
    let all = bound::absolute_error_in_u(&slp);
    let (locals, bind) = signature::bindings(&sig.inputs, &setup.named, None);
    let body = emit::body(&slp, &locals, scalar, &Output::Nested(Nest::Tuple(nests)));
    let lines = doc_lines(ctx, r, claim, sig, plan, &setup, ops, &all, written);
    let item = super::function_item(ctx.func, &lines, ctx.track.clone(), quote!(#(#bind)* #body));
    Ok(Kernel {
        name: ctx.func.sig.ident.to_string(),
        item,
        ops,
        form: ctx.form,
        claim: claim.label.clone(),
        derivation: ctx.derivation.to_string(),
        hypotheses: plan.hypotheses.clone(),
        error_bounds: all,
    })
}

/// What every step after the signature works from.
struct Setup<'i> {
    shape: Shape,
    blocks: Vec<Block<'i>>,
    /// The value's entries as the form computes them, polynomials.
    value: Vec<Poly>,
    value_out: Output,
    /// The program's inputs, in parameter order.
    named: Vec<(Var, String)>,
}

/// The parameters to differentiate by, each with the Rust type its Jacobian has and the claim
/// named for it.
fn blocks<'i>(
    ctx: &Context,
    r: &Replay,
    sig: &'i Signature,
    shape: Shape,
) -> Result<Vec<Block<'i>>, KernelError> {
    let errs = ctx.errs;
    let mut blocks: Vec<Block> = Vec::new();
    for (k, (p, claim_lit)) in ctx.wrt.iter().enumerate() {
        let Some(input) = sig.inputs.iter().find(|i| i.ident == *p) else {
            let names: Vec<String> = sig.inputs.iter().map(|i| i.ident.to_string()).collect();
            return Err(errs.at(
                p.span(),
                format!(
                    "`jacobian` names `{p}`, which is not a parameter of `{}`{}",
                    ctx.func.sig.ident,
                    did_you_mean(&p.to_string(), names.iter().map(String::as_str), ("`", "`"))
                ),
            ));
        };
        if ctx.wrt[..k].iter().any(|(q, _)| q == p) {
            return Err(errs.at(p.span(), format!("`{p}` is named twice in `jacobian`")));
        }
        if input.angle.is_some()
            || !matches!(input.shape, Shape::Scalar | Shape::Vector(_) | Shape::Quaternion)
        {
            return Err(errs.at(
                p.span(),
                format!(
                    "a Jacobian is taken by a scalar, vector or quaternion parameter; `{p}` is {}",
                    if input.angle.is_some() { "an angle".to_string() } else { input.shape.article() }
                ),
            ));
        }
        let mut dims = dims_of(input.shape);
        let value = dims_of(shape);
        dims = if shape == Shape::MAT3 { [dims, value].concat() } else { [value, dims].concat() };
        let claim = match claim_lit {
            None => None,
            Some(lit) => {
                let c = super::claim::find(r, lit, ctx.derivation, errs)?;
                if c.last_rhs_node.is_none() {
                    return Err(errs.at(lit.span(), format!("({}) has no right side to compute", c.label)));
                }
                Some(c)
            }
        };
        blocks.push(Block { input, dims, claim });
    }
    Ok(blocks)
}

/// The form's entries over their constant denominator: a derivative of a quotient is another
/// quotient, and the forward re-check reads programs that do not divide.
fn polynomial_value(ctx: &Context, claim: &Claim, plan: &Plan) -> Result<Vec<Poly>, KernelError> {
    let errs = ctx.errs;
    let Some(c) = plan.entries.den.as_constant().and_then(|c| c.recip()) else {
        return Err(errs.at(
            ctx.key.span(),
            format!(
                "({})'s value in form \"{}\" divides by an expression in the inputs; a Jacobian kernel needs polynomial entries{}",
                claim.label,
                ctx.form.name(),
                if plan.computes == Computes::Divided { " (form \"normalised\" divides by |q|²: use \"unit\" or \"homogeneous\")" } else { "" }
            ),
        ));
    };
    let value: Vec<Poly> = plan.entries.num.iter().map(|p| p.scale(&c)).collect();
    Ok(value)
}

/// The return type `(value, J₁, J₂, …)`: the value's output kind, and each Jacobian's type.
fn result_type(
    ctx: &Context,
    sig: &Signature,
    shape: Shape,
    blocks: &[Block],
) -> Result<Output, KernelError> {
    let errs = ctx.errs;
    let syn::Type::Tuple(ret) = &sig.ret else {
        let want: Vec<String> = std::iter::once(type_text(&dims_of(shape)))
            .chain(blocks.iter().map(|b| type_text(&b.dims)))
            .collect();
        return Err(errs.at(
            sig.ret.span(),
            format!("a Jacobian kernel returns the value and each Jacobian: `({})`", want.join(", ")),
        ));
    };
    let elems: Vec<&syn::Type> = ret.elems.iter().collect();
    if elems.len() != 1 + blocks.len() {
        return Err(errs.at(
            sig.ret.span(),
            format!(
                "the result is a tuple of {} items: the value and {} Jacobian{}, not {}",
                1 + blocks.len(),
                blocks.len(),
                if blocks.len() == 1 { "" } else { "s" },
                elems.len()
            ),
        ));
    }
    let value_out = signature::output_kind(elems[0], shape, ctx.layout).map_err(|(s, m)| errs.at(s, m))?;
    let element = quote::ToTokens::to_token_stream(&sig.element).to_string();
    for (b, ty) in blocks.iter().zip(&elems[1..]) {
        let ok = array_dims(ty)
            .is_some_and(|(d, e)| d == b.dims && quote::ToTokens::to_token_stream(&e).to_string() == element);
        if !ok {
            return Err(errs.at(
                ty.span(),
                format!(
                    "the Jacobian by `{}` is `{}` with T = {element}: {}",
                    b.input.ident,
                    type_text(&b.dims),
                    if shape == Shape::MAT3 {
                        format!("J[j] is the matrix ∂value/∂{}ⱼ", b.input.ident)
                    } else {
                        format!("J[i][j] is ∂valueᵢ/∂{}ⱼ", b.input.ident)
                    }
                ),
            ));
        }
    }
    Ok(value_out)
}

/// The program: expanded, or as the claims write it when that re-checks and is cheaper; the
/// chosen one re-checked exactly and within `max_kernel_ops`.
fn program(ctx: &Context, r: &Replay, claim: &Claim, setup: &Setup) -> Result<Candidate, KernelError> {
    let errs = ctx.errs;
    let Setup { shape, blocks, value, value_out, named } = setup;
    let (shape, named) = (*shape, named.as_slice());
    let input_vars: Vec<Var> = named.iter().map(|(v, _)| *v).collect();
    let provided = |entries: &[Poly]| -> Result<(), KernelError> {
        match entries.iter().flat_map(|p| p.vars()).find(|v| !input_vars.contains(v)) {
            Some(v) => Err(errs.at(
                ctx.func.sig.inputs.span(),
                format!("({}) depends on `{}`, which no parameter provides", claim.label, r.var_name(v)),
            )),
            None => Ok(()),
        }
    };

    // The expanded candidate: the form's entries and their derivatives, built together.
    let (entries, checks, nests) = layout_entries(value, value_out, shape, blocks);
    provided(&entries)?;
    let slp = build::build(named, &entries, &Poly::one()).map_err(|m| errs.at(ctx.func.sig.span(), m))?;
    let expanded = Candidate { slp, entries, checks, nests, written: false };
    // As written: the value's left side and each Jacobian claim's right side, translated
    // together so that what they share is computed once; the Jacobians must be the exact
    // derivatives of the value *as written* (what this program computes).
    let as_written = match (claim.lhs_node, blocks.iter().all(|b| b.claim.is_some())) {
        (Some(lhs), true) if claim.lhs.den.as_constant().is_some_and(|d| d.is_one()) => {
            let roots: Vec<crate::typed::Id> = std::iter::once(lhs)
                .chain(blocks.iter().filter_map(|b| b.claim.as_ref()?.last_rhs_node))
                .collect();
            structural::translate_all(&r.prog, &roots, named).map(|slp| {
                let (entries, checks, nests) = layout_entries(&claim.lhs.num, value_out, shape, blocks);
                Candidate { slp, entries, checks, nests, written: true }
            })
        }
        _ => None,
    };
    let named_claims = blocks.iter().any(|b| b.claim.is_some());
    // Each candidate with the outcome of its exact re-check, computed once.
    let as_written = as_written.map(|w| {
        let checked = exact(&w, named);
        (w, checked)
    });
    // `checked`: the chosen program's exact re-checks have run already.
    let (chosen, checked) = match as_written {
        Some((w, Ok(()))) => {
            if w.slp.op_count().total() <= expanded.slp.op_count().total() {
                (w, true)
            } else {
                (expanded, false)
            }
        }
        w if named_claims => {
            let why = match w {
                None => {
                    // Name what cannot be translated: a parameter without a claim, else the first
                    // expression that uses an operation with no program as written.
                    let untranslatable = |id: Option<crate::typed::Id>| {
                        id.is_none_or(|id| structural::translate(&r.prog, id, named).is_none())
                    };
                    if let Some(b) = blocks.iter().find(|b| b.claim.is_none()) {
                        format!("`{}` has no claim (name one for every parameter, or none)", b.input.ident)
                    } else if let Some(c) = blocks
                        .iter()
                        .filter_map(|b| b.claim.as_ref())
                        .find(|c| untranslatable(c.last_rhs_node))
                    {
                        format!(
                            "({})'s last right side uses an operation that has no program as written (a definition by `such that`, a division, an inverse)",
                            c.label
                        )
                    } else {
                        format!("({})'s left side has no program as written, or divides", claim.label)
                    }
                }
                Some((_, checked)) => format!(
                    "output {} of the program as written is not the derivative of ({})'s left side as written",
                    checked.err().unwrap_or_default(),
                    claim.label
                ),
            };
            let at = ctx.wrt.iter().find_map(|(_, c)| c.as_ref()).map_or(ctx.key.span(), |c| c.span());
            return Err(errs.at(at, format!("the Jacobian claims cannot be computed as written: {why}")));
        }
        _ => (expanded, false),
    };
    let ops = chosen.slp.op_count();
    if ops.total() > ctx.limits.max_kernel_ops {
        return Err(errs.at(
            ctx.func.sig.ident.span(),
            format!(
                "the kernel would take {} operations, more than the limit `max_kernel_ops` = {}; {}",
                ops.total(),
                ctx.limits.max_kernel_ops,
                Limits::how_to_raise("max_kernel_ops")
            ),
        ));
    }
    if !checked {
        exact(&chosen, named).map_err(|k| {
            errs.at(
                ctx.func.sig.span(),
                format!("internal error: the generated program differs from output {k}"),
            )
        })?;
    }
    Ok(chosen)
}

/// The doc comment: the value's, as for any kernel, then what the Jacobians are.
#[allow(clippy::too_many_arguments)] // one call, each argument a different fact stated
fn doc_lines(
    ctx: &Context,
    r: &Replay,
    claim: &Claim,
    sig: &Signature,
    plan: &Plan,
    setup: &Setup,
    ops: crate::codegen::slp::OpCount,
    all: &Option<Vec<f64>>,
    written: bool,
) -> Vec<String> {
    let Setup { shape, blocks, value, value_out, .. } = setup;
    let (shape, n) = (*shape, value.len());
    let element = quote::ToTokens::to_token_stream(&sig.element).to_string();
    let rounding = match all {
        Some(b) => Rounding::Box(b[..n].to_vec()),
        None => Rounding::Unbounded("the program's error is not bounded over [−1, 1]".to_string()),
    };
    let mut lines = docs::lines(&docs::DocFacts {
        derivation: ctx.derivation,
        claim,
        plan,
        form: ctx.form,
        inputs: &sig.inputs,
        r,
        output: value_out,
        ops,
        rounding: &rounding,
        written,
    });
    lines[0] = lines[0].replacen(" computes ", " computes, with its Jacobians, ", 1);
    let names: Vec<String> = blocks.iter().map(|b| format!("∂value/∂{}", b.input.ident)).collect();
    let mut extra = vec![
        String::new(),
        format!(" Returns `(value, {})`.", names.join(", ")),
        format!(
            " Jacobians: each is the exact partial derivative of the polynomial this function computes for the value, as a function of the parameters' raw components, every component independent{}.",
            match (plan.computes, written) {
                (Computes::Reduced, false) => " — for form \"unit\" that is the polynomial reduced modulo the unit norm, which equals the claim's left side only where the unit norm holds, so this is its derivative in ℝ⁴, not a derivative along the sphere and not that of the homogeneous form",
                (Computes::Reduced, true) => " — for form \"unit\" that is the claim's left side as written, which equals its right side only where the unit norm holds, so this is its derivative in ℝ⁴, not a derivative along the sphere and not that of the homogeneous form",
                _ => "",
            }
        ),
        " They are re-checked exactly twice: against the derivatives of the verified entries, and by forward differentiation of this program (sum and product rules, node by node).".to_string(),
    ];
    if written {
        let used: Vec<String> = blocks
            .iter()
            .filter_map(|b| {
                b.claim
                    .as_ref()
                    .map(|c| format!("∂value/∂{} as ({})'s last right side", b.input.ident, c.label))
            })
            .collect();
        extra.push(format!(
            " Computed as written: the value as ({})'s left side, {}.",
            claim.label,
            used.join(", ")
        ));
    }
    for (b, name) in blocks.iter().zip(&names) {
        let layout = if shape == Shape::MAT3 {
            format!("`J[j]` is the matrix ∂value/∂{}ⱼ (rows)", b.input.ident)
        } else if b.input.shape == Shape::Scalar {
            "the value's layout".to_string()
        } else if shape == Shape::Scalar {
            format!("`J[j]` is ∂value/∂{}ⱼ", b.input.ident)
        } else {
            format!("`J[i][j]` is ∂valueᵢ/∂{}ⱼ", b.input.ident)
        };
        extra.push(format!(" `{name}`: `{}`, {layout}.", type_text(&b.dims).replace('T', &element)));
    }
    if let Some(b) = all {
        let worst = b[n..].iter().copied().fold(0.0f64, f64::max);
        extra.push(format!(
            " Rounding of the Jacobians (same model and domain as the value's): every entry within {worst} u."
        ));
    }
    lines.extend(extra);
    lines
}

/// The value's outputs `0..n` arranged as its own output kind says.
fn value_nest(out: &Output, shape: Shape) -> Nest {
    match out {
        Output::Scalar => Nest::Leaf(0),
        Output::Flat(order) => Nest::Array(order.iter().map(|&k| Nest::Leaf(k)).collect()),
        Output::Rows | Output::Nested(_) => shape_nest(shape, (0..shape.len()).map(Nest::Leaf).collect()),
    }
}

/// Leaves in a value's shape: one leaf, a flat array, or rows of a 3×3 matrix.
fn shape_nest(shape: Shape, mut leaves: Vec<Nest>) -> Nest {
    match shape {
        Shape::Scalar => leaves.pop().unwrap_or(Nest::Leaf(0)),
        Shape::MAT3 => {
            let rows: Vec<Nest> = (0..3).map(|_| Nest::Array(leaves.drain(..3).collect())).collect();
            Nest::Array(rows)
        }
        _ => Nest::Array(leaves),
    }
}

/// The exact re-checks of a candidate: every output against its entry, and the Jacobians
/// against forward differentiation of the program.
fn exact(c: &Candidate, named: &[(Var, String)]) -> Result<(), String> {
    // The program is evaluated exactly once, for both checks.
    let vals = verify::values(&c.slp, named);
    verify::outputs_of(&c.slp, &vals, &c.entries, &Poly::one()).map_err(|k| format!("{k}"))?;
    verify::derivatives(&c.slp, named, &vals, &c.checks)
        .map_err(|k| format!("{k:?} (forward differentiation of the program disagrees with its Jacobian)"))
}

/// The entries a program must compute for the value `value`: the value, then each block's
/// derivatives in the order its Rust type nests them; the forward re-checks; and the nesting of
/// the outputs into the result.
fn layout_entries(
    value: &[Poly],
    value_out: &Output,
    shape: Shape,
    blocks: &[Block],
) -> (Vec<Poly>, Vec<Check>, Vec<Nest>) {
    let n = value.len();
    let mut entries = value.to_vec();
    let mut checks = Vec::new();
    let mut nests = vec![value_nest(value_out, shape)];
    for b in blocks {
        let m = b.input.vars.len();
        let mut leaf = |i: usize, j: usize| {
            let v = b.input.vars[j];
            entries.push(value[i].derivative(v));
            checks.push((entries.len() - 1, i, v));
            Nest::Leaf(entries.len() - 1)
        };
        let nest = match (shape, b.input.shape) {
            (_, Shape::Scalar) => {
                let leaves: Vec<Nest> = (0..n).map(|i| leaf(i, 0)).collect();
                shape_nest(shape, leaves)
            }
            (Shape::Scalar, _) => Nest::Array((0..m).map(|j| leaf(0, j)).collect()),
            (Shape::MAT3, _) => Nest::Array(
                (0..m)
                    .map(|j| {
                        let leaves: Vec<Nest> = (0..n).map(|i| leaf(i, j)).collect();
                        shape_nest(shape, leaves)
                    })
                    .collect(),
            ),
            _ => Nest::Array((0..n).map(|i| Nest::Array((0..m).map(|j| leaf(i, j)).collect())).collect()),
        };
        nests.push(nest);
    }
    (entries, checks, nests)
}
