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

use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use proc_macro2::{Span, TokenStream};
use quote::{ToTokens, quote};
use syn::parse::{Parse, ParseStream};
use syn::spanned::Spanned;

use crate::algebra::{Budget, GroebnerBasis, Poly, PolyStyle, Var};
use crate::check::{Checker, Verdict, show};
use crate::codegen::build;
use crate::codegen::emit::{self, Output, Scalar};
use crate::codegen::slp::{OpCount, SNode, Slp};
use crate::limits::Limits;
use crate::replay::{Replay, replay_focused};
use crate::report::{paren_labels, verdict_word};
use crate::value::{Bounds, Shape, Value};

mod pivot;

/// Which form of the verified entries the kernel computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// The entries as verified: for (A.38), |q|²·R for any q.
    Homogeneous,
    /// Reduced modulo the unit-norm hypothesis on the inputs: valid for unit q only.
    Unit,
    /// Divided by |q|² of the first quaternion input: a rotation for any q ≠ 0.
    Normalised,
    /// A choice between branch claims `4 qk q = …` by the largest pivot (Shepperd's method).
    Pivot,
    /// [`Form::Pivot`] without branches: every branch is computed and the largest pivot's is
    /// chosen by selects, with the same result bit for bit. More operations per element, but a
    /// loop over it can be vectorised across elements.
    Select,
}

impl Form {
    fn parse(s: &str) -> Option<Form> {
        match s {
            "homogeneous" => Some(Form::Homogeneous),
            "unit" => Some(Form::Unit),
            "normalised" | "normalized" => Some(Form::Normalised),
            "pivot" => Some(Form::Pivot),
            "select" => Some(Form::Select),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Form::Homogeneous => "homogeneous",
            Form::Unit => "unit",
            Form::Normalised => "normalised",
            Form::Pivot => "pivot",
            Form::Select => "select",
        }
    }
}

/// The macro's arguments: `claim = "(A.38)"` or `branches = ["(S.20)", …]`, optionally
/// `derivation = "path"`, `form = "unit"`, `layout = "column-major"`, `real = path::Trait`,
/// `real_ord = path::Trait`, `limits(max_terms = 10)`.
pub struct KernelArgs {
    pub derivation: Option<syn::LitStr>,
    pub claim: Option<syn::LitStr>,
    /// The branch claims of a pivoting kernel (form "pivot"), and the `branches` key.
    pub branches: Option<(syn::Ident, Vec<syn::LitStr>)>,
    pub form: Option<syn::LitStr>,
    pub layout: Option<syn::LitStr>,
    pub real: Option<syn::Path>,
    /// The trait with `sqrt` and comparisons that pivoting kernels need of a generic `T`.
    pub real_ord: Option<syn::Path>,
    pub limits: Vec<(syn::Ident, syn::LitInt)>,
}

impl Parse for KernelArgs {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut args = KernelArgs {
            derivation: None,
            claim: None,
            branches: None,
            form: None,
            layout: None,
            real: None,
            real_ord: None,
            limits: Vec::new(),
        };
        while !input.is_empty() {
            let key: syn::Ident = input.parse()?;
            let name = key.to_string();
            if name == "limits" {
                let content;
                syn::parenthesized!(content in input);
                while !content.is_empty() {
                    let k: syn::Ident = content.parse()?;
                    content.parse::<syn::Token![=]>()?;
                    let v: syn::LitInt = content.parse()?;
                    args.limits.push((k, v));
                    if !content.is_empty() {
                        content.parse::<syn::Token![,]>()?;
                    }
                }
            } else {
                input.parse::<syn::Token![=]>()?;
                let slot = match name.as_str() {
                    "derivation" => &mut args.derivation,
                    "claim" => &mut args.claim,
                    "form" => &mut args.form,
                    "layout" => &mut args.layout,
                    "real" | "real_ord" => {
                        let slot = if name == "real" { &mut args.real } else { &mut args.real_ord };
                        if slot.is_some() {
                            return Err(syn::Error::new(key.span(), format!("`{name}` is given twice")));
                        }
                        *slot = Some(input.parse()?);
                        if !input.is_empty() {
                            input.parse::<syn::Token![,]>()?;
                        }
                        continue;
                    }
                    "branches" => {
                        if args.branches.is_some() {
                            return Err(syn::Error::new(key.span(), "`branches` is given twice"));
                        }
                        let content;
                        syn::bracketed!(content in input);
                        let lits = content.parse_terminated(<syn::LitStr as Parse>::parse, syn::Token![,])?;
                        args.branches = Some((key, lits.into_iter().collect()));
                        if !input.is_empty() {
                            input.parse::<syn::Token![,]>()?;
                        }
                        continue;
                    }
                    _ => {
                        return Err(syn::Error::new(
                            key.span(),
                            format!(
                                "unknown argument `{name}`; the arguments are claim, branches, derivation, form, layout, real, real_ord, limits(…)"
                            ),
                        ));
                    }
                };
                if slot.is_some() {
                    return Err(syn::Error::new(key.span(), format!("`{name}` is given twice")));
                }
                *slot = Some(input.parse()?);
            }
            if !input.is_empty() {
                input.parse::<syn::Token![,]>()?;
            }
        }
        Ok(args)
    }
}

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

type ReplayCache = HashMap<(String, String, String), Rc<RefCell<Replay>>>;

thread_local! {
    /// Replays by (file name, source, limits): several kernels from one file replay it once per
    /// compilation.
    static REPLAYS: RefCell<ReplayCache> = RefCell::new(HashMap::new());
}

/// Forgets the cached replays (benchmarks measure the cold path with it).
pub fn clear_replay_cache() {
    REPLAYS.with(|c| c.borrow_mut().clear());
}

fn cached_replay(name: &str, source: &str, limits: &Limits, focus: &[String]) -> Rc<RefCell<Replay>> {
    let key = (name.to_string(), source.to_string(), format!("{limits:?} {focus:?}"));
    REPLAYS.with(|c| {
        c.borrow_mut()
            .entry(key)
            .or_insert_with(|| Rc::new(RefCell::new(replay_focused(name, source, limits, Some(focus)))))
            .clone()
    })
}

/// Parameters of the signature, bound to the derivation's symbols.
struct Input {
    ident: syn::Ident,
    vars: Vec<Var>,
    shape: Shape,
}

/// Generates the kernel, or the first error on the user's tokens.
pub fn generate(
    args: TokenStream,
    item: TokenStream,
    base_dir: Option<&Path>,
) -> Result<Kernel, KernelError> {
    let args: KernelArgs = syn::parse2(args)?;
    let func: syn::ForeignItemFn = syn::parse2(item.clone()).map_err(|e| {
        if let Ok(f) = syn::parse2::<syn::ItemFn>(item.clone()) {
            syn::Error::new_spanned(
                &f.block,
                "write only the signature, ending in `;`: the macro generates the body from the derivation",
            )
        } else {
            syn::Error::new(
                e.span(),
                format!(
                    "expected a function signature such as `pub fn rot(q: [f64; 4]) -> [[f64; 3]; 3];`: {e}"
                ),
            )
        }
    })?;
    let claim_lit = match (&args.claim, &args.branches) {
        (Some(c), None) => Some(c),
        (None, Some(_)) => None,
        (Some(c), Some(_)) => {
            return Err(syn::Error::new(
                c.span(),
                "give either `claim` or `branches`: a pivoting kernel is built from its branch claims alone",
            )
            .into());
        }
        (None, None) => {
            return Err(syn::Error::new(
                Span::call_site(),
                "missing `claim = \"(A.38)\"`: the label of the verified claim to build from (or `branches = [\"(S.20)\", …]` for a pivoting kernel)",
            )
            .into());
        }
    };
    let mut limits = Limits::default();
    for (k, v) in &args.limits {
        let value: u64 = v.base10_parse()?;
        limits.set(&k.to_string(), value).map_err(|m| syn::Error::new(k.span(), m))?;
    }
    let form = match &args.form {
        None if args.branches.is_some() => Form::Pivot,
        None => Form::Homogeneous,
        Some(f) => Form::parse(&f.value()).ok_or_else(|| {
            syn::Error::new(
                f.span(),
                format!(
                    "unknown form \"{}\"; the forms are \"homogeneous\", \"unit\", \"normalised\", \"pivot\" and \"select\"",
                    f.value()
                ),
            )
        })?,
    };
    match (&args.form, matches!(form, Form::Pivot | Form::Select), args.branches.is_some()) {
        (Some(f), true, false) => {
            return Err(syn::Error::new(
                f.span(),
                format!(
                    "form \"{}\" chooses between branch claims: give them as `branches = [\"(S.20)\", \"(S.21)\", \"(S.22)\", \"(S.23)\"]` instead of `claim`",
                    form.name()
                ),
            )
            .into());
        }
        (Some(f), false, true) => {
            return Err(syn::Error::new(
                f.span(),
                format!(
                    "`branches` builds a pivoting kernel: its form is \"pivot\" or \"select\", not \"{}\"",
                    f.value()
                ),
            )
            .into());
        }
        _ => {}
    }

    // The derivation.
    let (name, source, track) = match &args.derivation {
        None => (crate::ANNEX_A_NAME.to_string(), crate::ANNEX_A.to_string(), None),
        Some(lit) => {
            let rel = PathBuf::from(lit.value());
            let path = match base_dir {
                Some(b) if rel.is_relative() => b.join(&rel),
                _ => rel.clone(),
            };
            let text = crate::read_source(&path, &limits).map_err(|m| {
                syn::Error::new(lit.span(), format!("{m} (paths are relative to the crate's Cargo.toml)"))
            })?;
            (rel.display().to_string(), text, Some(path))
        }
    };
    let errs = Errs { track: track.clone() };
    let err_at = |span: Span, msg: String| errs.at(span, msg);
    let err_on = |tokens: &dyn ToTokens, msg: String| errs.on(tokens, msg);
    let derivation_span = match (&args.derivation, claim_lit, &args.branches) {
        (Some(d), _, _) => d.span(),
        (None, Some(c), _) => c.span(),
        (None, None, Some((key, _))) => key.span(),
        (None, None, None) => Span::call_site(),
    };

    // Only the claims the kernel is built from are checked (the rest of the file is still
    // parsed and type-checked): checking every other claim would be most of the macro's cost.
    let focus: Vec<String> =
        args.claim.iter().chain(args.branches.iter().flat_map(|(_, lits)| lits)).map(label_of).collect();
    let shared = cached_replay(&name, &source, &limits, &focus);
    let mut r = shared.borrow_mut();
    let errors: Vec<_> = r.diagnostics.iter().filter(|d| d.is_error()).cloned().collect();
    if !errors.is_empty() {
        const SHOWN: usize = 5;
        let mut rendered = crate::diag::render(&r.file_name, &r.source, &errors[..errors.len().min(SHOWN)]);
        if errors.len() > SHOWN {
            rendered.push_str(&format!(
                "… and {} more (`versor verify` on the file shows them all)\n",
                errors.len() - SHOWN
            ));
        }
        return Err(err_at(
            derivation_span,
            format!(
                "the derivation `{}` has {} error{}:\n{rendered}",
                name,
                errors.len(),
                if errors.len() == 1 { "" } else { "s" }
            ),
        ));
    }

    if let (Some((key, lits)), None) = (&args.branches, claim_lit) {
        let select = form == Form::Select;
        let ctx = pivot::Context { args: &args, key, lits, func: &func, name: &name, errs: &errs, select };
        return pivot::generate(&ctx, &mut r);
    }
    let Some(claim_lit) = claim_lit else {
        return Err(err_at(Span::call_site(), "missing `claim`".to_string()));
    };

    // The claim.
    let Claim { label, verdict: claim_verdict, lhs_text, lhs_node, lhs: value, .. } =
        find_claim(&r, claim_lit, &name, &errs)?;

    // Inputs from the signature.
    let sig = &func.sig;
    let Signature { inputs, element, ret } = signature(&mut r, &func, &name, &errs)?;
    let scalar = scalar_kind(&element, sig, args.real.clone(), None).map_err(|m| err_on(&element, m))?;

    // The form.
    let bounds = Bounds { max_degree: limits.max_degree.min(255), max_terms: limits.max_terms };
    let input_vars: Vec<Var> = inputs.iter().flat_map(|i| i.vars.clone()).collect();
    let on_inputs: Vec<usize> = r
        .hypotheses()
        .iter()
        .enumerate()
        .filter(|(_, h)| h.generators.iter().all(|g| g.vars().iter().all(|v| input_vars.contains(v))))
        .map(|(i, _)| i)
        .collect();
    let form_span = args.form.as_ref().map_or(claim_lit.span(), |f| f.span());
    let quat = inputs.iter().find(|i| i.shape == Shape::Quaternion);
    let (entries, hypotheses): (Value, Vec<String>) = match form {
        Form::Homogeneous => ((*value).clone(), claim_verdict.hypotheses().to_vec()),
        Form::Unit => {
            if on_inputs.is_empty() {
                return Err(err_at(
                    form_span,
                    format!(
                        "form \"unit\" reduces the entries modulo a hypothesis on the inputs ({}), such as the unit norm (A.4), but `{name}` declares none",
                        input_vars.iter().map(|v| r.var_name(*v).to_string()).collect::<Vec<_>>().join(", ")
                    ),
                ));
            }
            let gens: Vec<Poly> =
                on_inputs.iter().flat_map(|&i| r.hypotheses()[i].generators.clone()).collect();
            let mut budget = Budget { steps_left: limits.max_groebner_steps };
            let basis = GroebnerBasis::new(&gens, &mut budget).map_err(|e| {
                err_at(
                    form_span,
                    format!(
                        "the reduction exceeded its budget of {} steps (limit `max_groebner_steps`)",
                        e.steps
                    ),
                )
            })?;
            let num = value.num.iter().map(|p| basis.reduce(p)).collect();
            let unit = Value { shape: value.shape, num, den: value.den.clone() };
            // The unit form is checked against the verified entries, not taken on trust.
            let verdict = check_pair(&r, &on_inputs, &value, &unit, bounds);
            if !verdict.holds() {
                let why = match &verdict {
                    Verdict::Undecided(why) => why.clone(),
                    v => format!("internal error: the unit form does not verify: {}", verdict_word(v)),
                };
                return Err(err_at(form_span, format!("form \"unit\" could not be verified: {why}")));
            }
            let mut h = claim_verdict.hypotheses().to_vec();
            for x in verdict.hypotheses() {
                if !h.contains(x) {
                    h.push(x.clone());
                }
            }
            (unit, h)
        }
        Form::Pivot | Form::Select => {
            return Err(err_at(form_span, "internal error: a pivoting kernel without branches".to_string()));
        }
        Form::Normalised => {
            let Some(q) = quat else {
                return Err(err_at(
                    form_span,
                    "form \"normalised\" divides by |q|² of a quaternion parameter, and there is none"
                        .to_string(),
                ));
            };
            let n2 = q.vars.iter().fold(Poly::zero(), |acc, v| acc.add(&Poly::var(*v).mul(&Poly::var(*v))));
            let normalised = value
                .div(&Value::scalar(n2.clone()), bounds)
                .map_err(|e| err_at(form_span, format!("{e:?}")))?;
            // normalised · |q|² must be the verified entries, identically.
            let back = normalised
                .scale(&Value::scalar(n2), bounds)
                .map_err(|e| err_at(form_span, format!("{e:?}")))?;
            let residual = back.residual(&value, bounds).map_err(|e| err_at(form_span, format!("{e:?}")))?;
            if !residual.iter().all(Poly::is_zero) {
                return Err(err_at(
                    form_span,
                    "internal error: the normalised form does not verify".to_string(),
                ));
            }
            (normalised, claim_verdict.hypotheses().to_vec())
        }
    };

    // Output layout.
    let output = output_kind(&ret, entries.shape, args.layout.as_ref()).map_err(|(s, m)| err_at(s, m))?;
    for p in entries.num.iter().chain([&entries.den]) {
        if let Some(v) = p.vars().into_iter().find(|v| !input_vars.contains(v)) {
            return Err(err_at(
                sig.inputs.span(),
                format!("({label}) depends on `{}`, which no parameter provides", r.var_name(v)),
            ));
        }
    }

    // Straight-line program, then an exact re-check that it computes the verified entries.
    let named: Vec<(Var, String)> = input_vars.iter().map(|v| (*v, r.var_name(*v).to_string())).collect();
    let expanded = build::build(&named, &entries.num, &entries.den).map_err(|m| err_at(sig.span(), m))?;
    // The claim's side as written may be cheaper than any expansion (𝐭 = 2 (𝐪 × 𝐯) forms). It
    // computes the verified left side itself, which equals the form's entries where the form's
    // hypotheses hold; it is used only if it is cheaper and re-checks exactly.
    let as_written = match (form, lhs_node) {
        (Form::Homogeneous | Form::Unit, Some(id)) => {
            crate::codegen::structural::translate(&r.prog, id, &named)
                .filter(|s| s.op_count().total() < expanded.op_count().total())
        }
        _ => None,
    };
    // The size limit comes before the exact re-check, whose cost grows with the program.
    let too_big = |ops: OpCount| {
        err_at(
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
    let (slp, written) = match as_written.filter(|s| verify_program(s, &named, &value).is_ok()) {
        Some(s) => (s, true),
        None => {
            if expanded.op_count().total() > limits.max_kernel_ops {
                return Err(too_big(expanded.op_count()));
            }
            verify_program(&expanded, &named, &entries)
                .map_err(|m| err_at(sig.span(), format!("internal error: {m}")))?;
            (expanded, false)
        }
    };
    let ops = slp.op_count();

    // Tokens.
    let (locals, bind) = bindings(&inputs, &named);
    let body = emit::body(&slp, &locals, &scalar, &output);
    let docs = doc_lines(&DocFacts {
        derivation: &name,
        label: &label,
        lhs: &lhs_text,
        form,
        verdict: &claim_verdict,
        hypotheses: &hypotheses,
        inputs: &inputs,
        r: &r,
        output: &output,
        shape: entries.shape,
        ops,
        written,
    });
    let item = function_item(&func, &docs, track, quote!(#(#bind)* #body));
    Ok(Kernel { name: sig.ident.to_string(), item, ops, form, claim: label, derivation: name, hypotheses })
}

/// The generated function: the user's attributes, the generated docs, `#[inline]`, the user's
/// signature, and a body that first tracks the derivation file (so editing it rebuilds).
fn function_item(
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

/// A claim that holds, as the kernel builds from it: its first link.
struct Claim {
    label: String,
    verdict: Verdict,
    lhs_text: String,
    rhs_text: String,
    lhs_node: Option<crate::typed::Id>,
    lhs: Rc<Value>,
    rhs: Rc<Value>,
}

/// The label a claim literal names: `"(A.38)"` → `A.38`.
fn label_of(lit: &syn::LitStr) -> String {
    lit.value().trim().trim_start_matches('(').trim_end_matches(')').to_string()
}

/// Finds the claim a literal such as `"(A.38)"` names, and checks that every link of it holds;
/// otherwise an error on the literal that names the verdict and the failing entry.
fn find_claim(r: &Replay, lit: &syn::LitStr, name: &str, errs: &Errs) -> Result<Claim, KernelError> {
    let label = label_of(lit);
    let Some(item_ix) = r.items.iter().position(|i| i.label.as_deref() == Some(label.as_str())) else {
        let mut labels: Vec<String> = r.items.iter().filter_map(|i| i.label.clone()).collect();
        labels.dedup();
        let close: Vec<String> = labels
            .iter()
            .filter(|l| l.split('.').next() == label.split('.').next())
            .take(6)
            .map(|l| format!("({l})"))
            .collect();
        return Err(errs.at(
            lit.span(),
            format!(
                "`{}` has no claim labelled ({label}){}",
                name,
                if close.is_empty() {
                    String::new()
                } else {
                    format!("; labels there include {}", close.join(", "))
                }
            ),
        ));
    };
    let it = &r.items[item_ix];
    let Some(link) = it.links.first() else {
        return Err(errs.at(lit.span(), format!("({label}) in `{name}` states no equation to build from")));
    };
    if let Some(bad) = it.links.iter().find(|l| !l.verdict.holds()) {
        let detail = match &bad.verdict {
            Verdict::Fails(f) => format!(
                "{}: lhs − rhs = {}; counterexample {}",
                f.entry,
                show(&f.residual, PolyStyle::Unicode, &r.vars),
                crate::replay::show_point(&f.point, &r.vars)
            ),
            Verdict::Undecided(why) => why.clone(),
            _ => String::new(),
        };
        let (line, _) = bad.lhs_span.line_col(&r.source);
        return Err(errs.at(
            lit.span(),
            format!(
                "({label}) does not hold ({name}:{line}), so no kernel is generated: {} — {detail}",
                verdict_word(&bad.verdict)
            ),
        ));
    }
    let verdict = link.verdict.clone();
    let lhs_text = r.text(link.lhs_span).to_string();
    let rhs_text = r.text(link.rhs_span).to_string();
    let lhs_node = link.nodes.map(|(l, _)| l);
    let Some((lhs, rhs)) = link.values.clone() else {
        return Err(errs.at(lit.span(), format!("({label}) has no value to build from")));
    };
    Ok(Claim { label, verdict, lhs_text, rhs_text, lhs_node, lhs, rhs })
}

/// The parameters and the result type of a kernel's signature, bound to the derivation's objects.
struct Signature {
    inputs: Vec<Input>,
    /// The scalar type of every parameter and of the result.
    element: syn::Type,
    ret: syn::Type,
}

/// Where errors go: a span of the user's tokens, and the derivation file to watch.
struct Errs {
    track: Option<PathBuf>,
}

impl Errs {
    fn at(&self, span: Span, msg: String) -> KernelError {
        KernelError { error: syn::Error::new(span, msg), track: self.track.clone() }
    }

    /// On stable Rust a span cannot be joined: `new_spanned` marks the first to the last token.
    fn on(&self, tokens: &dyn ToTokens, msg: String) -> KernelError {
        KernelError {
            error: syn::Error::new_spanned(tokens.to_token_stream(), msg),
            track: self.track.clone(),
        }
    }
}

/// Reads the signature: each parameter is an object of the derivation made of distinct symbols
/// (a scalar `T`, a vector `[T; 3]`, a quaternion `[T; 4]` or a matrix `[[T; 3]; 3]` of rows).
fn signature(
    r: &mut Replay,
    func: &syn::ForeignItemFn,
    name: &str,
    errs: &Errs,
) -> Result<Signature, KernelError> {
    let sig = &func.sig;
    let mut inputs: Vec<Input> = Vec::new();
    let mut element: Option<syn::Type> = None;
    for arg in &sig.inputs {
        let syn::FnArg::Typed(pt) = arg else {
            return Err(errs.on(arg, "a kernel is a free function: no `self`".to_string()));
        };
        let syn::Pat::Ident(pi) = &*pt.pat else {
            return Err(errs.at(
                pt.pat.span(),
                "parameters must be plain names of objects of the derivation".to_string(),
            ));
        };
        let (n, elem) = param_type(&pt.ty).ok_or_else(|| {
            errs.on(
                &pt.ty,
                "parameter types are `[T; 4]` (a quaternion), `[T; 3]` (a vector), `[[T; 3]; 3]` (a matrix, rows) or `T` (a scalar)"
                    .to_string(),
            )
        })?;
        match &element {
            None => element = Some(elem.clone()),
            Some(e) if e.to_token_stream().to_string() != elem.to_token_stream().to_string() => {
                return Err(
                    errs.on(&pt.ty, "all parameters and the result must have one element type".to_string())
                );
            }
            _ => {}
        }
        if inputs.iter().any(|i| i.ident == pi.ident) {
            return Err(errs.on(&pi.ident, format!("`{}` is a parameter twice", pi.ident)));
        }
        // A derivation name that is not a Rust identifier (`x'`) is written as `emit` spells it (`xp`).
        let mut pname = pi.ident.to_string();
        if r.symbols_of(&pname).is_none() {
            if let Some(n) = r.names().into_iter().find(|n| emit::input_ident(n) == pi.ident) {
                pname = n;
            } else {
                // Rust parameters are snake case, matrices are capitals in print: `m` binds `M`
                // when the file has no `m` and exactly one name that lowercases to it.
                let lower: Vec<String> = r
                    .names()
                    .into_iter()
                    .filter(|n| emit::input_ident(n).to_string().to_lowercase() == pname)
                    .collect();
                if let [n] = lower.as_slice() {
                    pname = n.clone();
                }
            }
        }
        let vars = r.symbols_of(&pname).ok_or_else(|| {
            errs.at(
                pi.ident.span(),
                format!("`{pname}` is not an object of `{name}` made of distinct symbols (such as q = (q0, ⟨q1 q2 q3⟩))"),
            )
        })?;
        let shape = match vars.len() {
            1 => Shape::Scalar,
            3 => Shape::Vector,
            4 => Shape::Quaternion,
            9 => Shape::Matrix,
            _ => return Err(errs.at(pi.ident.span(), format!("`{pname}` has {} components", vars.len()))),
        };
        let (want, written) = match shape {
            Shape::Scalar => (ParamType::Scalar, "`T`".to_string()),
            Shape::Matrix => (ParamType::Rows, "`[[T; 3]; 3]` (rows)".to_string()),
            s => (ParamType::Array(s.len()), format!("`[T; {}]`", s.len())),
        };
        if n != want {
            return Err(errs.on(
                &pt.ty,
                format!("`{pname}` is {} of the derivation, so its type is {written}", shape.article()),
            ));
        }
        inputs.push(Input { ident: pi.ident.clone(), vars, shape });
    }
    let ret = match &sig.output {
        syn::ReturnType::Type(_, t) => (**t).clone(),
        syn::ReturnType::Default => {
            return Err(
                errs.on(sig, "the kernel returns its result: add `-> [[T; 3]; 3]` or the like".to_string())
            );
        }
    };
    let element = match element {
        Some(e) => e,
        None => {
            return Err(KernelError {
                error: syn::Error::new(sig.paren_token.span.join(), "a kernel takes at least one parameter"),
                track: errs.track.clone(),
            });
        }
    };
    if let Some((_, elem)) = array_of(&ret) {
        let inner = array_of(&elem).map_or(elem.clone(), |(_, e)| e);
        let leaf = array_of(&inner).map_or(inner.clone(), |(_, e)| e);
        if leaf.to_token_stream().to_string() != element.to_token_stream().to_string() {
            return Err(errs.on(
                &leaf,
                format!(
                    "all parameters and the result must have one element type: the parameters are `{}`",
                    element.to_token_stream()
                ),
            ));
        }
    }
    Ok(Signature { inputs, element, ret })
}

/// Local names for the inputs' symbols, and the statements that bind them from the parameters:
/// `let [q0, q1, q2, q3] = q;`, `let [[r11, r12, r13], [r21, …], […]] = m;`, `let s = s;`.
fn bindings(inputs: &[Input], named: &[(Var, String)]) -> (Vec<syn::Ident>, Vec<TokenStream>) {
    let locals: Vec<syn::Ident> = named.iter().map(|(_, n)| emit::input_ident(n)).collect();
    let mut k = 0;
    let mut bind = Vec::new();
    for inp in inputs {
        let id = &inp.ident;
        let names = &locals[k..k + inp.vars.len()];
        k += inp.vars.len();
        bind.push(match inp.shape {
            Shape::Scalar => quote!(let #(#names)* = #id;),
            Shape::Matrix => {
                let rows = names.chunks(3).map(|row| quote!([#(#row),*]));
                quote!(let [#(#rows),*] = #id;)
            }
            _ => quote!(let [#(#names),*] = #id;),
        });
    }
    (locals, bind)
}

/// `lhs = rhs` under the given hypotheses only.
fn check_pair(r: &Replay, hyps: &[usize], lhs: &Value, rhs: &Value, bounds: Bounds) -> Verdict {
    let mut checker =
        Checker::with_limits(r.limits().max_groebner_steps, r.limits().max_hypotheses, r.vars.len());
    for &i in hyps {
        if let Err(why) = checker.assume(r.hypotheses()[i].clone()) {
            return Verdict::Undecided(why);
        }
    }
    match lhs.residual(rhs, bounds) {
        Ok(res) => checker.check(lhs, rhs, &res),
        Err(e) => Verdict::Undecided(format!("{e:?}")),
    }
}

/// How a parameter is typed: `T`, `[T; n]`, or `[[T; 3]; 3]` (a matrix as rows).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ParamType {
    Scalar,
    Array(usize),
    Rows,
}

/// A parameter's type and its element type; `None` for a type no parameter can have.
fn param_type(ty: &syn::Type) -> Option<(ParamType, syn::Type)> {
    match array_of(ty)? {
        (None, t) => Some((ParamType::Scalar, t)),
        (Some(n), inner) => match array_of(&inner)? {
            (None, t) => Some((ParamType::Array(n), t)),
            (Some(3), t) if n == 3 && matches!(array_of(&t), Some((None, _))) => Some((ParamType::Rows, t)),
            _ => None,
        },
    }
}

/// `[T; n]` → (Some(n), T); a plain type → (None, it).
fn array_of(ty: &syn::Type) -> Option<(Option<usize>, syn::Type)> {
    match ty {
        syn::Type::Array(a) => {
            let n: usize = match &a.len {
                syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Int(i), .. }) => i.base10_parse().ok()?,
                _ => return None,
            };
            Some((Some(n), (*a.elem).clone()))
        }
        syn::Type::Path(_) => Some((None, ty.clone())),
        _ => None,
    }
}

/// The element type as emitted. A generic `T` must carry the bound `bound` (by default the
/// constant-conversion trait `real`, itself `::versor::Real` by default).
fn scalar_kind(
    elem: &syn::Type,
    sig: &syn::Signature,
    real: Option<syn::Path>,
    bound: Option<syn::Path>,
) -> Result<Scalar, String> {
    let syn::Type::Path(p) = elem else {
        return Err("the element type must be f32, f64 or a type parameter".into());
    };
    let Some(id) = p.path.get_ident() else {
        return Err("the element type must be f32, f64 or a type parameter".into());
    };
    if id == "f32" || id == "f64" {
        return Ok(Scalar::Float(id.clone()));
    }
    let Some(param) = sig.generics.type_params().find(|t| &t.ident == id) else {
        return Err(format!("`{id}` is neither f32, f64 nor a type parameter of the function"));
    };
    let real: syn::Path = real.unwrap_or_else(|| syn::parse_quote!(::versor::Real));
    let bound = bound.unwrap_or_else(|| real.clone());
    let wanted = bound.segments.last().map(|s| s.ident.to_string()).unwrap_or_default();
    // The bound may be written in the parameter list or in a where clause.
    let mut bounds: Vec<&syn::TypeParamBound> = param.bounds.iter().collect();
    if let Some(w) = &sig.generics.where_clause {
        for pred in &w.predicates {
            if let syn::WherePredicate::Type(pt) = pred {
                if matches!(&pt.bounded_ty, syn::Type::Path(tp) if tp.path.is_ident(id)) {
                    bounds.extend(pt.bounds.iter());
                }
            }
        }
    }
    let bounded = bounds.iter().any(|b| match b {
        syn::TypeParamBound::Trait(t) => t.path.segments.last().is_some_and(|s| s.ident == wanted),
        _ => false,
    });
    if !bounded {
        return Err(format!(
            "generic kernels need the bound `{id}: {}` (it supplies the arithmetic{})",
            bound.to_token_stream().to_string().replace(' ', ""),
            if bound.to_token_stream().to_string() == real.to_token_stream().to_string() {
                " and the constants"
            } else {
                ", the constants, sqrt and comparisons"
            }
        ));
    }
    Ok(Scalar::Generic { ty: id.clone(), real })
}

fn output_kind(
    ret: &syn::Type,
    shape: Shape,
    layout: Option<&syn::LitStr>,
) -> Result<Output, (Span, String)> {
    let want = match shape {
        Shape::Matrix => "`[[T; 3]; 3]` (rows) or `[T; 9]`",
        Shape::Vector | Shape::Row => "`[T; 3]`",
        Shape::Quaternion => "`[T; 4]`",
        Shape::Scalar => "`T`",
    };
    let bad =
        || (ret.span(), format!("the claim's value is {}, so the return type is {want}", shape.article()));
    let column_major = match layout {
        None => false,
        Some(l) => match l.value().as_str() {
            "row-major" => false,
            "column-major" => true,
            v => {
                return Err((
                    l.span(),
                    format!("unknown layout \"{v}\"; the layouts are \"row-major\" and \"column-major\""),
                ));
            }
        },
    };
    let (n, elem) = array_of(ret).ok_or_else(bad)?;
    let nested = matches!(&elem, syn::Type::Array(_));
    match (shape, n, nested) {
        (Shape::Scalar, None, _) => Ok(Output::Scalar),
        (Shape::Matrix, Some(3), true) => {
            if let Some(l) = layout.filter(|_| column_major) {
                return Err((
                    l.span(),
                    "`[[T; 3]; 3]` is rows; use `[T; 9]` for a column-major layout".to_string(),
                ));
            }
            match array_of(&elem) {
                Some((Some(3), _)) => Ok(Output::Rows),
                _ => Err(bad()),
            }
        }
        (Shape::Matrix, Some(9), false) => Ok(Output::Flat(if column_major {
            (0..9).map(|i| (i % 3) * 3 + i / 3).collect()
        } else {
            (0..9).collect()
        })),
        (s, Some(n), false) if s != Shape::Matrix && s != Shape::Scalar && n == s.len() => {
            Ok(Output::Flat((0..n).collect()))
        }
        _ => Err(bad()),
    }
}

/// Evaluates the program over exact rational functions and compares with the entries.
fn verify_program(slp: &Slp, inputs: &[(Var, String)], entries: &Value) -> Result<(), String> {
    verify_outputs(slp, inputs, &entries.num, &entries.den).map_err(|k| {
        format!("the generated program differs from the verified {}", entries.shape.entry_name(k))
    })
}

/// Evaluates the program over exact rational functions: output `k` must be `num[k] / den`;
/// otherwise the first `k` that differs.
fn verify_outputs(slp: &Slp, inputs: &[(Var, String)], num: &[Poly], den: &Poly) -> Result<(), usize> {
    if slp.outputs.len() != num.len() {
        return Err(slp.outputs.len().min(num.len()));
    }
    let mut vals: Vec<(Poly, Poly)> = Vec::with_capacity(slp.nodes().len());
    for n in slp.nodes() {
        let get = |id: crate::codegen::slp::NodeId| vals[id.0 as usize].clone();
        let v = match n {
            SNode::Input(i) => (Poly::var(inputs[*i].0), Poly::one()),
            SNode::Const(c) => (Poly::constant(c.clone()), Poly::one()),
            SNode::Add(a, b) | SNode::Sub(a, b) => {
                let ((an, ad), (bn, bd)) = (get(*a), get(*b));
                let (an, bn, d) =
                    if ad == bd { (an, bn, ad) } else { (an.mul(&bd), bn.mul(&ad), ad.mul(&bd)) };
                (if matches!(n, SNode::Add(..)) { an.add(&bn) } else { an.sub(&bn) }, d)
            }
            SNode::Mul(a, b) => {
                let ((an, ad), (bn, bd)) = (get(*a), get(*b));
                (an.mul(&bn), ad.mul(&bd))
            }
            SNode::Div(a, b) => {
                let ((an, ad), (bn, bd)) = (get(*a), get(*b));
                (an.mul(&bd), ad.mul(&bn))
            }
            SNode::Neg(a) => {
                let (an, ad) = get(*a);
                (an.neg(), ad)
            }
        };
        vals.push(v);
    }
    for (k, o) in slp.outputs.iter().enumerate() {
        let (n, d) = &vals[o.0 as usize];
        if n.mul(den) != num[k].mul(d) {
            return Err(k);
        }
    }
    Ok(())
}

struct DocFacts<'a> {
    derivation: &'a str,
    label: &'a str,
    lhs: &'a str,
    form: Form,
    verdict: &'a Verdict,
    hypotheses: &'a [String],
    inputs: &'a [Input],
    r: &'a Replay,
    output: &'a Output,
    shape: Shape,
    ops: OpCount,
    /// The program follows the claim's left side as written rather than its expansion.
    written: bool,
}

/// The doc line of one parameter: its symbols, in the order the parameter holds them.
fn input_doc(inp: &Input, r: &Replay) -> String {
    let comps: Vec<&str> = inp.vars.iter().map(|v| r.var_name(*v)).collect();
    let (list, note) = match inp.shape {
        Shape::Matrix => (
            comps.chunks(3).map(|row| format!("[{}]", row.join(", "))).collect::<Vec<_>>().join(", "),
            format!(", rows: `{}[i][j]` is entry (i+1, j+1)", inp.ident),
        ),
        Shape::Quaternion => (comps.join(", "), ", scalar first; products are Hamilton's".to_string()),
        _ => (comps.join(", "), String::new()),
    };
    format!(" Input `{}`: [{list}] ({}{note}).", inp.ident, inp.shape)
}

/// The generated doc comment: what it computes, from what it was verified, its conventions.
fn doc_lines(f: &DocFacts) -> Vec<String> {
    let mut d = Vec::new();
    if !d.is_empty() {
        d.push(String::new());
    }
    let what = match f.form {
        Form::Homogeneous => format!("`{}` of ({}) as verified, for any input", f.lhs, f.label),
        Form::Unit if f.written => format!(
            "`{}` of ({}) as written: equal to its verified right side where {} hold{}",
            f.lhs,
            f.label,
            paren_labels(f.hypotheses),
            if f.hypotheses.len() == 1 { "s" } else { "" }
        ),
        Form::Unit => format!(
            "`{}` of ({}) reduced modulo {}: equal to it only where {} hold{}",
            f.lhs,
            f.label,
            paren_labels(f.hypotheses),
            paren_labels(f.hypotheses),
            if f.hypotheses.len() == 1 { "s" } else { "" }
        ),
        Form::Normalised => format!("`{}` of ({}) divided by |q|²: defined for q ≠ 0", f.lhs, f.label),
        Form::Pivot | Form::Select => format!("`{}` of ({})", f.lhs, f.label),
    };
    d.push(format!(" Generated by versor: computes {what}."));
    d.push(String::new());
    d.push(format!(
        " Verified at compile time from `{}`: ({}) {}; form `{}`{}.",
        f.derivation,
        f.label,
        verdict_word(f.verdict),
        f.form.name(),
        if f.hypotheses.is_empty() {
            String::new()
        } else {
            format!(", relying on {}", paren_labels(f.hypotheses))
        }
    ));
    for inp in f.inputs {
        d.push(input_doc(inp, f.r));
    }
    let layout = match (f.output, f.shape) {
        (Output::Rows, _) => "rows: `m[i][j]` is entry (i+1, j+1)".to_string(),
        (Output::Flat(o), Shape::Matrix) if o[1] == 3 => {
            "column-major: `m[3*j + i]` is entry (i+1, j+1)".to_string()
        }
        (Output::Flat(_), Shape::Matrix) => "row-major: `m[3*i + j]` is entry (i+1, j+1)".to_string(),
        _ => format!("{}", f.shape),
    };
    d.push(format!(" Output: {layout}."));
    let how = if f.written { "evaluated as written in the claim" } else { "expanded and optimised" };
    d.push(format!(" Cost: {} ({how}).", f.ops));
    d
}

/// The kernels declared in a Rust source file (items under `#[kernel(…)]`, `#[crate::kernel(…)]`
/// or `#[versor::kernel(…)]`), generated exactly as the macro generates them.
pub fn kernels_in(
    source: &str,
    base_dir: Option<&Path>,
) -> Result<Vec<Result<Kernel, KernelError>>, syn::Error> {
    let file = syn::parse_file(source)?;
    let mut out = Vec::new();
    for item in file.items {
        let tokens = match item {
            syn::Item::Verbatim(t) => t,
            other => other.into_token_stream(),
        };
        let Ok(mut f) = syn::parse2::<syn::ForeignItemFn>(tokens) else { continue };
        let Some(pos) =
            f.attrs.iter().position(|a| a.path().segments.last().is_some_and(|s| s.ident == "kernel"))
        else {
            continue;
        };
        let attr = f.attrs.remove(pos);
        let args = match &attr.meta {
            syn::Meta::List(l) => l.tokens.clone(),
            _ => TokenStream::new(),
        };
        out.push(generate(args, f.into_token_stream(), base_dir));
    }
    Ok(out)
}

/// A generated item as formatted Rust (prettyplease), as `versor emit` prints it.
pub fn pretty(item: &TokenStream) -> Result<String, syn::Error> {
    let file: syn::File = syn::parse2(item.clone())?;
    Ok(prettyplease::unparse(&file))
}
