//! The kernel macro's whole job, as a function that tests can call without a compiler:
//! macro arguments + a function signature → a verified, optimised Rust function, or errors on the
//! offending tokens.
//!
//! ```text
//! #[kernel(claim = "(A.38)", form = "unit")]      ─▶ replay the derivation, checking only (A.38)
//! pub fn rot<T: Real>(q: [T; 4]) -> [[T; 3]; 3];   ─▶ its lhs entries; the form: reduce under (A.4)
//!                                                   ─▶ straight-line program, re-checked exactly
//!                                                   ─▶ `#[doc] #[inline] pub fn rot… { let … }`
//! ```
//!
//! It never panics: every failure is a `syn::Error` on a span of the user's tokens, and the
//! macro then emits the signature with an `unreachable!()` body so that one error is all the user
//! sees.

use std::path::{Path, PathBuf};

use proc_macro2::{Span, TokenStream};
use quote::{ToTokens, quote};
use syn::spanned::Spanned;

use crate::algebra::Var;
use crate::codegen::slp::{OpCount, Slp};
use crate::codegen::{build, emit, verify};
use crate::limits::Limits;
use crate::replay::Replay;

mod angles;
pub(crate) mod args;
pub(crate) mod claim;
mod docs;
pub(crate) mod form;
mod jacobian;
pub(crate) mod load;
mod pivot;
pub(crate) mod signature;
mod suggest;

pub use args::{Form, KernelArgs};
pub use load::{SHIPPED, clear_replay_cache};

/// A generated kernel and what was verified for it.
pub struct Kernel {
    /// The function's name.
    pub name: String,
    /// The complete function item, docs included.
    pub item: TokenStream,
    pub ops: OpCount,
    pub form: Form,
    pub claim: String,
    pub derivation: String,
    /// Hypotheses the kernel's form relies on (labels).
    pub hypotheses: Vec<String>,
    /// Per entry of the result, a proven bound on the absolute rounding error in units of u
    /// (`codegen::bound`) over the form's domain, as the doc comment states it: inputs in
    /// [−1, 1] for programs that do not divide; every nonzero quaternion for `normalised`; every
    /// matrix with entries in [−1, 1], given the branch taken, for the pivoting forms. `None`
    /// when no lower bound on a divisor is known (a claim that itself divides).
    pub error_bounds: Option<Vec<f64>>,
}

/// The macro entry point: errors become `compile_error!` plus a fallback function.
pub fn expand(args: TokenStream, item: TokenStream) -> TokenStream {
    let base = std::env::var_os("CARGO_MANIFEST_DIR").map(PathBuf::from);
    // The fallback repeats the signature, unless the signature itself would be a second error.
    let sig_fallback = syn::parse2::<syn::ForeignItemFn>(item.clone()).ok().filter(|f| {
        let names: Vec<String> = f
            .sig
            .inputs
            .iter()
            .filter_map(|a| match a {
                syn::FnArg::Typed(p) => Some(p.pat.to_token_stream().to_string()),
                syn::FnArg::Receiver(_) => None,
            })
            .collect();
        (1..names.len()).all(|i| !names[..i].contains(&names[i]))
    });
    match generate(args, item, base.as_deref()) {
        Ok(k) => k.item,
        Err(e) => {
            let err = e.error.into_compile_error();
            let track = e.track.map(track_file);
            match sig_fallback {
                Some(f) => {
                    let (attrs, vis, sig) = (&f.attrs, &f.vis, &f.sig);
                    quote! {
                        #err
                        #(#attrs)*
                        #[allow(unused_variables)]
                        #vis #sig {
                            #track
                            ::core::unreachable!()
                        }
                    }
                }
                None => err,
            }
        }
    }
}

/// An error with, where known, the derivation file to watch so fixing it triggers a rebuild.
pub struct KernelError {
    pub error: syn::Error,
    pub track: Option<PathBuf>,
}

impl From<syn::Error> for KernelError {
    fn from(error: syn::Error) -> Self {
        KernelError { error, track: None }
    }
}

fn track_file(p: PathBuf) -> TokenStream {
    let s = p.display().to_string();
    quote!(
        const _: &[u8] = ::core::include_bytes!(#s);
    )
}

/// Generates the kernel, or the first error on the user's tokens. The steps, in order: the
/// arguments, the derivation (replayed once per file), the claim, the signature, the form's
/// contract, the program (re-checked exactly), the docs.
pub fn generate(
    args: TokenStream,
    item: TokenStream,
    base_dir: Option<&Path>,
) -> Result<Kernel, KernelError> {
    let args::Request { args, func, form, limits } = args::read(args, item)?;
    let source = load::derivation(&args, base_dir, &limits)?;
    let errs = Errs { track: source.track.clone() };

    // Only the claims the kernel is built from are checked (the rest of the file is still
    // parsed and type-checked): checking every other claim would be most of the macro's cost.
    let focus: Vec<String> = args
        .claim
        .iter()
        .chain(args.branches.iter().flat_map(|(_, lits)| lits))
        .chain(args.jacobian.iter().flat_map(|(_, ps)| ps.iter().filter_map(|(_, c)| c.as_ref())))
        .map(claim::label_of)
        .collect();
    let shared = load::replay(&source, &limits, &focus);
    let mut r = shared.borrow_mut();
    let identity = format!("{} {}", func.sig.ident, focus.join(","));
    load::file_errors(&r, &source, &identity, derivation_span(&args), &errs)?;

    let claim_lit = match (&args.claim, &args.branches) {
        (Some(c), _) => c,
        (None, Some((key, lits))) => {
            let select = form == Form::Select;
            let ctx = pivot::Context {
                args: &args,
                key,
                lits,
                func: &func,
                name: &source.name,
                errs: &errs,
                select,
            };
            return pivot::generate(&ctx, &mut r);
        }
        (None, None) => return Err(errs.at(Span::call_site(), "missing `claim`".to_string())),
    };
    let claim = claim::find(&r, claim_lit, &source.name, &errs)?;
    let sig = signature::read(&mut r, &func, &source.name, &args.binds, &errs)?;
    if sig.inputs.iter().any(|i| i.angle.is_some()) {
        if let Some((key, _)) = &args.jacobian {
            return Err(errs.at(
                key.span(),
                "a Jacobian kernel takes polynomial parameters, not angles: differentiate by the angle \
                 in the derivation (`∂(f)/∂θ`) and build a kernel from that claim"
                    .to_string(),
            ));
        }
        let ctx =
            angles::Context { args: &args, func: &func, form, limits: &limits, source: &source, errs: &errs };
        return angles::generate(&ctx, &r, &claim, sig);
    }
    let scalar = signature::scalar_kind(&sig.element, &func.sig, args.real.clone(), None)
        .map_err(|m| errs.on(&sig.element, m))?;
    let form_span = args.form.as_ref().map_or(claim_lit.span(), |f| f.span());
    let plan = form::plan(&r, &claim, &sig.inputs, form, &limits, form_span, &errs)?;
    if let Some((key, wrt)) = &args.jacobian {
        let ctx = jacobian::Context {
            func: &func,
            key,
            wrt,
            form,
            limits: &limits,
            derivation: &source.name,
            track: source.track.clone(),
            layout: args.layout.as_ref(),
            errs: &errs,
        };
        return jacobian::generate(&ctx, &r, &claim, &sig, &plan, &scalar);
    }
    let output = signature::output_kind(&sig.ret, plan.entries.shape, args.layout.as_ref())
        .map_err(|(s, m)| errs.at(s, m))?;
    let input_vars = provided(&r, &claim, &plan, &sig.inputs, func.sig.inputs.span(), &errs)?;
    let named: Vec<(Var, String)> = input_vars.iter().map(|v| (*v, r.var_name(*v).to_string())).collect();
    let (slp, written) = program(&r, &claim, &plan, &named, &limits, &func.sig, &errs)?;
    let ops = slp.op_count();
    let rounding = rounding_of(&slp, &named, &sig.inputs, &plan);
    let error_bounds = rounding.bounds();

    let (locals, bind) = signature::bindings(&sig.inputs, &named, None);
    let body = emit::body(&slp, &locals, &scalar, &output);
    let docs = docs::lines(&docs::DocFacts {
        derivation: &source.name,
        claim: &claim,
        plan: &plan,
        form,
        inputs: &sig.inputs,
        r: &r,
        output: &output,
        ops,
        rounding: &rounding,
        written,
    });
    let item = function_item(&func, &docs, source.track, quote!(#(#bind)* #body));
    Ok(Kernel {
        name: func.sig.ident.to_string(),
        item,
        ops,
        form,
        claim: claim.label,
        derivation: source.name,
        hypotheses: plan.hypotheses,
        error_bounds,
    })
}

/// The proven rounding bound of a one-claim kernel's program over its form's domain.
fn rounding_of(
    slp: &Slp,
    named: &[(Var, String)],
    inputs: &[signature::Input],
    plan: &form::Plan,
) -> docs::Rounding {
    use crate::codegen::bound;
    if plan.computes == form::Computes::Divided {
        let Some(q) = inputs.iter().find(|i| i.shape == crate::value::Shape::Quaternion) else {
            return docs::Rounding::Unbounded("no quaternion parameter".to_string());
        };
        let idx: Vec<usize> = q.vars.iter().filter_map(|v| named.iter().position(|(w, _)| w == v)).collect();
        let n2 = q.vars.iter().fold(crate::algebra::Poly::zero(), |acc, v| {
            acc.add(&crate::algebra::Poly::var(*v).mul(&crate::algebra::Poly::var(*v)))
        });
        return match bound::normalised_error_in_u(slp, named, &idx, &n2) {
            Ok(b) => docs::Rounding::Normalised {
                q: q.ident.to_string(),
                bound: b,
                others: named.len() > idx.len(),
            },
            Err(why) => docs::Rounding::Unbounded(why),
        };
    }
    match bound::absolute_error_in_u(slp) {
        Some(b) => docs::Rounding::Box(b),
        None => docs::Rounding::Unbounded(
            "the program divides by a value that may vanish for inputs in [−1, 1], so its error there is unbounded near a zero divisor".to_string(),
        ),
    }
}

/// The symbols the parameters provide, in order; an error on `span` when the plan's entries use
/// one that no parameter provides.
pub(crate) fn provided(
    r: &Replay,
    claim: &claim::Claim,
    plan: &form::Plan,
    inputs: &[signature::Input],
    span: Span,
    errs: &Errs,
) -> Result<Vec<Var>, KernelError> {
    let input_vars: Vec<Var> = inputs.iter().flat_map(|i| i.vars.clone()).collect();
    let used = plan.entries.num.iter().chain([&plan.entries.den]).flat_map(|p| p.vars());
    if let Some(v) = used.into_iter().find(|v| !input_vars.contains(v)) {
        return Err(errs.at(
            span,
            format!("({}) depends on `{}`, which no parameter provides", claim.label, r.var_name(v)),
        ));
    }
    Ok(input_vars)
}

/// Where errors about the derivation file go: its literal, else the claim's.
pub(crate) fn derivation_span(args: &KernelArgs) -> Span {
    match (&args.derivation, &args.claim, &args.branches) {
        (Some(d), _, _) => d.span(),
        (None, Some(c), _) => c.span(),
        (None, None, Some((key, _))) => key.span(),
        (None, None, None) => Span::call_site(),
    }
}

/// The straight-line program of the plan's entries, re-checked exactly; or, when cheaper, the
/// claim's left side as written (𝐭 = 2 (𝐪 × 𝐯) forms), re-checked against the verified left
/// side, which equals the plan's entries where its hypotheses hold. `true` for the latter.
fn program(
    r: &Replay,
    claim: &claim::Claim,
    plan: &form::Plan,
    named: &[(Var, String)],
    limits: &Limits,
    sig: &syn::Signature,
    errs: &Errs,
) -> Result<(Slp, bool), KernelError> {
    let entries = &plan.entries;
    let expanded = build::build(named, &entries.num, &entries.den).map_err(|m| errs.at(sig.span(), m))?;
    let as_written = match (plan.computes, claim.lhs_node) {
        (form::Computes::Left | form::Computes::Reduced, Some(id)) => {
            crate::codegen::structural::translate(&r.prog, id, named)
                .filter(|s| s.op_count().total() < expanded.op_count().total())
        }
        _ => None,
    };
    // The size limit comes before the exact re-check, whose cost grows with the program.
    let too_big = |ops: OpCount| {
        errs.at(
            sig.ident.span(),
            format!(
                "the kernel would take {} operations, more than the limit `max_kernel_ops` = {}; {}",
                ops.total(),
                limits.max_kernel_ops,
                Limits::how_to_raise("max_kernel_ops")
            ),
        )
    };
    let smallest = as_written.as_ref().unwrap_or(&expanded).op_count();
    if smallest.total() > limits.max_kernel_ops {
        return Err(too_big(smallest));
    }
    if let Some(s) = as_written.filter(|s| verify::program(s, named, &claim.lhs).is_ok()) {
        return Ok((s, true));
    }
    if expanded.op_count().total() > limits.max_kernel_ops {
        return Err(too_big(expanded.op_count()));
    }
    verify::program(&expanded, named, entries)
        .map_err(|m| errs.at(sig.span(), format!("internal error: {m}")))?;
    Ok((expanded, false))
}

/// The generated function: the user's attributes, the generated docs, `#[inline]`, the user's
/// signature, and a body that first tracks the derivation file (so editing it rebuilds).
pub(crate) fn function_item(
    func: &syn::ForeignItemFn,
    docs: &[String],
    track: Option<PathBuf>,
    body: TokenStream,
) -> TokenStream {
    let track = track.map(track_file);
    let (attrs, vis, sig) = (&func.attrs, &func.vis, &func.sig);
    quote! {
        #(#attrs)*
        #(#[doc = #docs])*
        #[inline]
        #[allow(clippy::all)]
        #vis #sig {
            #track
            #body
        }
    }
}

/// Where errors go: a span of the user's tokens, and the derivation file to watch.
pub(crate) struct Errs {
    track: Option<PathBuf>,
}

impl Errs {
    pub(crate) fn new(track: Option<PathBuf>) -> Errs {
        Errs { track }
    }

    pub(crate) fn at(&self, span: Span, msg: String) -> KernelError {
        KernelError { error: syn::Error::new(span, msg), track: self.track.clone() }
    }

    /// On stable Rust a span cannot be joined: `new_spanned` marks the first to the last token.
    pub(crate) fn on(&self, tokens: &dyn ToTokens, msg: String) -> KernelError {
        KernelError {
            error: syn::Error::new_spanned(tokens.to_token_stream(), msg),
            track: self.track.clone(),
        }
    }
}

/// The kernels declared in a Rust source file (items under `#[kernel(…)]`, `#[crate::kernel(…)]`
/// or `#[versor::kernel(…)]`), generated exactly as the macro generates them.
pub fn kernels_in(
    source: &str,
    base_dir: Option<&Path>,
) -> Result<Vec<Result<Kernel, KernelError>>, syn::Error> {
    Ok(declared_kernels(source)?.into_iter().map(|(_, args, item)| generate(args, item, base_dir)).collect())
}

/// The kernel declarations of a Rust source file: (function name, macro arguments, the item
/// without the `#[kernel]` attribute), as the macro receives them.
pub fn declared_kernels(source: &str) -> Result<Vec<(String, TokenStream, TokenStream)>, syn::Error> {
    let file = syn::parse_file(source)?;
    Ok(file.items.iter().filter_map(kernel_declaration).collect())
}

/// One item as a kernel declaration: (function name, macro arguments, the item without the
/// `#[kernel]` attribute), or `None` when it is not one.
pub(crate) fn kernel_declaration(item: &syn::Item) -> Option<(String, TokenStream, TokenStream)> {
    let tokens = match item {
        syn::Item::Verbatim(t) => t.clone(),
        other => other.into_token_stream(),
    };
    let mut f = syn::parse2::<syn::ForeignItemFn>(tokens).ok()?;
    let pos = f.attrs.iter().position(|a| a.path().segments.last().is_some_and(|s| s.ident == "kernel"))?;
    let attr = f.attrs.remove(pos);
    let args = match &attr.meta {
        syn::Meta::List(l) => l.tokens.clone(),
        _ => TokenStream::new(),
    };
    Some((f.sig.ident.to_string(), args, f.into_token_stream()))
}

/// A generated item as formatted Rust (prettyplease), as `versor emit` prints it.
pub fn pretty(item: &TokenStream) -> Result<String, syn::Error> {
    let file: syn::File = syn::parse2(item.clone())?;
    Ok(prettyplease::unparse(&file))
}
