//! Proving a hand-written Rust function against a verified claim: `#[versor::verify]` and
//! `versor check`.
//!
//! ```text
//! fn body (syn) ──read──▶ small language (spans) ──eval──▶ exact rational functions, per path
//!               ──compare──▶ equal to the claim's entries in the form?  (the kernel's contract)
//! ```
//!
//! The claim, the parameters' binding and the form's contract are the kernel macro's own
//! (`kernel::claim::find`, `kernel::signature::bind`, `kernel::form::plan`): a verified body
//! promises exactly what a generated kernel of that form promises. Symbols are real numbers; a
//! proof is a statement about the real points where the form's hypotheses hold and every divisor
//! (the body's and the claim's) is nonzero, computed in exact arithmetic: floating-point rounding
//! is not modelled. An `if` is not decided: every path must compute the claim wherever it is
//! defined.

use std::path::Path;

use proc_macro2::{Span, TokenStream};
use quote::{ToTokens, quote};
use syn::spanned::Spanned;

use crate::algebra::{Poly, PolyStyle, Var};
use crate::check::{Checker, Verdict};
use crate::kernel::args::{self, Form};
use crate::kernel::signature::{self, ParamType};
use crate::kernel::{Errs, KernelError, claim, form, load};
use crate::names::show;
use crate::replay::Replay;
use crate::value::{Shape, Value};

mod eval;
mod ir;
mod read;

pub use eval::MAX_PATHS;
pub use read::ASSERTIONS;

use eval::{Rf, Val};
use ir::Ctor;

/// What a check found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Every path computes the claim's entries in the form, wherever it is defined.
    Proved,
    /// A path computes something else: where, by how much, and an input that shows it.
    Refuted(Box<Refutation>),
    /// Neither (a budget ran out, or no point was found); the reason says why.
    Undecided(String),
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Refutation {
    /// The path (1-based, in source order of the branches) and how many there are.
    pub path: usize,
    pub paths: usize,
    /// The output entry, as the claim's value names it: "entry (1,2)".
    pub entry: String,
    /// The function's entry minus the claim's, over a common denominator (reduced modulo the
    /// form's hypotheses where it has any).
    pub difference: String,
    /// The input, by symbol: `q0 = 1, q1 = 0, …`.
    pub point: String,
    pub function_value: String,
    pub claim_value: String,
}

/// The result of checking one function.
#[derive(Clone, Debug)]
pub struct Proof {
    pub function: String,
    pub derivation: String,
    pub claim: String,
    pub form: Form,
    /// Paths through the function's `if`s (1 without any).
    pub paths: usize,
    /// The hypotheses the form allows, in force for the comparison (labels).
    pub hypotheses: Vec<String>,
    /// Divisors that must not vanish: the claim's and the form's (as a kernel states them), then
    /// the function's own.
    pub side_conditions: Vec<String>,
    /// Assertions skipped (they can stop the function, never change its result).
    pub skipped: Vec<String>,
    pub outcome: Outcome,
}

impl Proof {
    pub fn proved(&self) -> bool {
        self.outcome == Outcome::Proved
    }

    /// What was proved, in one sentence that says no more than was checked.
    pub fn statement(&self) -> String {
        let under = if self.hypotheses.is_empty() {
            String::new()
        } else {
            format!(
                " where {} hold{}",
                self.hypotheses.iter().map(|h| format!("({h})")).collect::<Vec<_>>().join(", "),
                if self.hypotheses.len() == 1 { "s" } else { "" }
            )
        };
        let defined = if self.side_conditions.is_empty() {
            String::new()
        } else {
            format!(" and {}", self.side_conditions.join(", "))
        };
        let paths =
            if self.paths == 1 { String::new() } else { format!(", on each of its {} paths", self.paths) };
        format!(
            "`{}` computes ({}) of `{}` in the {} form{paths}, in exact real arithmetic, at every real input{under}{defined}",
            self.function,
            self.claim,
            self.derivation,
            self.form.name()
        )
    }

    /// The verdict as text, as `versor check` prints it.
    pub fn text(&self) -> String {
        let mut s = String::new();
        match &self.outcome {
            Outcome::Proved => s.push_str(&format!("proved: {}\n", self.statement())),
            Outcome::Refuted(f) => {
                s.push_str(&format!(
                    "refuted: `{}` does not compute ({}) of `{}` in the {} form\n",
                    self.function,
                    self.claim,
                    self.derivation,
                    self.form.name()
                ));
                s.push_str(&refutation_lines(f));
            }
            Outcome::Undecided(why) => s.push_str(&format!("undecided: {why}\n")),
        }
        for a in &self.skipped {
            s.push_str(&format!("  skipped assertion: {a}\n"));
        }
        s
    }

    pub fn to_json(&self) -> serde_json::Value {
        let (verdict, detail) = match &self.outcome {
            Outcome::Proved => ("proved", serde_json::Value::Null),
            Outcome::Refuted(f) => (
                "refuted",
                serde_json::json!({
                    "path": f.path,
                    "paths": f.paths,
                    "entry": f.entry,
                    "difference": f.difference,
                    "point": f.point,
                    "function_value": f.function_value,
                    "claim_value": f.claim_value,
                }),
            ),
            Outcome::Undecided(why) => ("undecided", serde_json::Value::String(why.clone())),
        };
        serde_json::json!({
            "function": self.function,
            "derivation": self.derivation,
            "claim": self.claim,
            "form": self.form.name(),
            "paths": self.paths,
            "hypotheses": self.hypotheses,
            "side_conditions": self.side_conditions,
            "skipped_assertions": self.skipped,
            "verdict": verdict,
            "refutation": if verdict == "refuted" { detail.clone() } else { serde_json::Value::Null },
            "reason": if verdict == "undecided" { detail } else { serde_json::Value::Null },
            "statement": if verdict == "proved" { serde_json::Value::String(self.statement()) } else { serde_json::Value::Null },
        })
    }
}

fn refutation_lines(f: &Refutation) -> String {
    let path = if f.paths == 1 { String::new() } else { format!(" (path {} of {})", f.path, f.paths) };
    format!(
        "  {}{path}: function − claim = {}\n  counterexample: {} gives {} where the claim gives {}\n",
        f.entry, f.difference, f.point, f.function_value, f.claim_value
    )
}

/// The function to check: its signature and body, and in a method the type of `Self`.
pub struct Function<'a> {
    pub sig: &'a syn::Signature,
    pub block: &'a syn::Block,
    pub self_ty: Option<&'a syn::Type>,
    /// The functions its calls may name: for `versor check`, the file's free functions and the
    /// kernels it declares (generated as the macro generates them); none in the macro.
    pub callees: Vec<syn::ItemFn>,
}

/// The macro entry point: the function unchanged when the proof holds, else a compile error on
/// the function (or the construct) and the function unchanged, so that one error is all.
pub fn expand(args: TokenStream, item: TokenStream) -> TokenStream {
    let base = std::env::var_os("CARGO_MANIFEST_DIR").map(std::path::PathBuf::from);
    let func = match syn::parse2::<syn::ItemFn>(item.clone()) {
        Ok(f) => f,
        Err(e) => {
            let err = syn::Error::new(e.span(), format!("`#[verify]` goes on a function with a body: {e}"));
            let err = err.into_compile_error();
            return quote!(#err #item);
        }
    };
    let f = Function { sig: &func.sig, block: &func.block, self_ty: None, callees: Vec::new() };
    let (err, track) = match check(args, &f, &[], base.as_deref()) {
        Ok((p, track)) => match &p.outcome {
            Outcome::Proved => (None, track),
            Outcome::Refuted(r) => (
                Some(syn::Error::new(
                    func.sig.ident.span(),
                    format!(
                        "`{}` does not compute ({}) of `{}` in the {} form:\n{}",
                        p.function,
                        p.claim,
                        p.derivation,
                        p.form.name(),
                        refutation_lines(r).trim_end()
                    ),
                )),
                track,
            ),
            Outcome::Undecided(why) => (
                Some(syn::Error::new(
                    func.sig.ident.span(),
                    format!("`{}` is not proved to compute ({}): {why}", p.function, p.claim),
                )),
                track,
            ),
        },
        Err(e) => (Some(e.error), e.track),
    };
    let err = err.map(|e| e.into_compile_error());
    let track = track.map(|p| {
        let s = p.display().to_string();
        quote!(
            const _: &[u8] = ::core::include_bytes!(#s);
        )
    });
    quote!(#err #track #item)
}

/// The function named `name` in a Rust source file: a free function, a function in an inline
/// module, or a method (`name` or `Type::name`), with the type of `Self` for a method.
pub fn find_function<'a>(file: &'a syn::File, name: &str) -> Result<Function<'a>, String> {
    let (ty_name, fn_name) = match name.rsplit_once("::") {
        Some((t, f)) => (Some(t), f),
        None => (None, name),
    };
    let mut found: Vec<Function<'a>> = Vec::new();
    fn walk<'a>(items: &'a [syn::Item], ty_name: Option<&str>, fn_name: &str, out: &mut Vec<Function<'a>>) {
        for it in items {
            match it {
                syn::Item::Fn(f) if ty_name.is_none() && f.sig.ident == fn_name => {
                    out.push(Function { sig: &f.sig, block: &f.block, self_ty: None, callees: Vec::new() })
                }
                syn::Item::Mod(m) => {
                    if let Some((_, items)) = &m.content {
                        walk(items, ty_name, fn_name, out);
                    }
                }
                syn::Item::Impl(i) => {
                    let self_name = match &*i.self_ty {
                        syn::Type::Path(p) => p.path.segments.last().map(|s| s.ident.to_string()),
                        _ => None,
                    };
                    if ty_name.is_some_and(|t| Some(t) != self_name.as_deref()) {
                        continue;
                    }
                    for ii in &i.items {
                        if let syn::ImplItem::Fn(f) = ii {
                            if f.sig.ident == fn_name {
                                out.push(Function {
                                    sig: &f.sig,
                                    block: &f.block,
                                    self_ty: Some(&i.self_ty),
                                    callees: Vec::new(),
                                });
                            }
                        }
                    }
                }
                _ => {}
            }
        }
    }
    walk(&file.items, ty_name, fn_name, &mut found);
    match found.len() {
        1 => {
            let mut f = found.pop().expect("one");
            f.callees = callees(file);
            Ok(f)
        }
        0 => Err(format!("no function `{name}` with a body in this file")),
        n => Err(format!(
            "{n} functions are named `{name}` in this file: write `Type::{fn_name}` for a method"
        )),
    }
}

/// The free functions of a file with bodies, and its `#[kernel]` declarations generated as the
/// macro generates them (a declaration that does not generate is left out: calling it is then
/// an error on the call).
fn callees(file: &syn::File) -> Vec<syn::ItemFn> {
    let mut out = Vec::new();
    for it in &file.items {
        match it {
            syn::Item::Fn(f) => out.push(f.clone()),
            other => {
                let Some((_, args, decl)) = crate::kernel::kernel_declaration(other) else { continue };
                if let Ok(k) = crate::kernel::generate(args, decl, None) {
                    if let Ok(f) = syn::parse2::<syn::ItemFn>(k.item) {
                        out.push(f);
                    }
                }
            }
        }
    }
    out
}

/// glam types a parameter may have, and how they bind: a quaternion's `x, y, z, w` are the
/// derivation's `q1, q2, q3, q0`; a vector's `x, y, z` its three components.
fn glam_type(ty: &syn::Type, self_ty: Option<&syn::Type>) -> Option<(Ctor, u32)> {
    let syn::Type::Path(p) = ty else { return None };
    let name = p.path.segments.last()?.ident.to_string();
    match name.as_str() {
        "Quat" => Some((Ctor::Quat, 24)),
        "DQuat" => Some((Ctor::Quat, 53)),
        "Vec3" | "Vec3A" => Some((Ctor::Vec3, 24)),
        "DVec3" => Some((Ctor::Vec3, 53)),
        "Self" => self_ty.and_then(|t| glam_type(t, None)),
        _ => None,
    }
}

/// Checks a function against the claim the arguments name (the `#[verify]` arguments:
/// `claim`, `derivation`, `form`, `limits(…)`). `binds` maps a parameter (or `self`) to the
/// object of the derivation it is, where its name is not that object's. Returns the proof (or
/// refutation) and the derivation file to track.
pub fn check(
    args: TokenStream,
    f: &Function<'_>,
    binds: &[(String, String)],
    base_dir: Option<&Path>,
) -> Result<(Proof, Option<std::path::PathBuf>), KernelError> {
    let sig = f.sig;
    let decl: syn::ForeignItemFn = syn::parse2(quote!(#sig;))?;
    let args::Request { args, form, limits, .. } = args::read(args, decl.to_token_stream())?;
    if let Some(b) = &args.branches {
        return Err(syn::Error::new(
            b.0.span(),
            "`#[verify]` checks a function against one `claim`, not `branches`",
        )
        .into());
    }
    if let Some((key, _)) = &args.jacobian {
        return Err(syn::Error::new(
            key.span(),
            "`#[verify]` does not check Jacobians: it proves a function's value against its claim; \
             a value with its Jacobians is generated, and re-checked, by `#[kernel(…, jacobian = [...])]`",
        )
        .into());
    }
    for (what, t) in [
        ("layout", args.layout.as_ref().map(|l| l.span())),
        ("real", args.real.as_ref().map(|r| r.span())),
        ("real_ord", args.real_ord.as_ref().map(|r| r.span())),
        ("real_trig", args.real_trig.as_ref().map(|r| r.span())),
    ] {
        if let Some(s) = t {
            return Err(syn::Error::new(
                s,
                format!("`{what}` is an argument of `#[kernel]`, not of `#[verify]`"),
            )
            .into());
        }
    }
    let source = load::derivation(&args, base_dir, &limits)?;
    let errs = Errs::new(source.track.clone());
    let Some(claim_lit) = args.claim.clone() else {
        return Err(errs.at(Span::call_site(), "missing `claim`".to_string()));
    };
    let focus = vec![claim::label_of(&claim_lit)];
    let shared = load::replay(&source, &limits, &focus);
    let mut r = shared.borrow_mut();
    let identity = format!("{} {}", sig.ident, focus.join(","));
    load::file_errors(&r, &source, &identity, crate::kernel::derivation_span(&args), &errs)?;
    let claim = claim::find(&r, &claim_lit, &source.name, &errs)?;

    // The parameters, bound through the kernel's rules.
    let mut inputs: Vec<signature::Input> = Vec::new();
    let mut params: Vec<(String, Val)> = Vec::new();
    let mut mantissa = 53;
    for arg in &sig.inputs {
        let (ident, ty, shown): (syn::Ident, syn::Type, TokenStream) = match arg {
            syn::FnArg::Receiver(rcv) => {
                let Some(t) = f.self_ty else {
                    return Err(errs.on(rcv, "`self` is read only in a method of a glam type found by `versor check` (`--fn Quat::mul_vec3`)".to_string()));
                };
                if !matches!(rcv.kind, syn::ReceiverKind::Value) {
                    return Err(errs.on(
                        rcv,
                        "`&self` is not read: the checker reads methods taking `self`".to_string(),
                    ));
                }
                (syn::Ident::new("self", rcv.self_token.span), t.clone(), rcv.to_token_stream())
            }
            syn::FnArg::Typed(pt) => {
                let syn::Pat::Ident(pi) = &*pt.pat else {
                    return Err(errs.at(pt.pat.span(), "parameters must be plain names".to_string()));
                };
                (pi.ident.clone(), (*pt.ty).clone(), pt.ty.to_token_stream())
            }
        };
        let pname = binds
            .iter()
            .find(|(p, _)| ident == p.as_str())
            .map(|(_, o)| o.clone())
            .or_else(|| args.binds.iter().find(|(p, _)| *p == ident).map(|(_, o)| o.value()))
            .unwrap_or_else(|| ident.to_string());
        let glam = glam_type(&ty, f.self_ty);
        let ptype = match glam {
            Some((Ctor::Quat, m)) => {
                mantissa = m;
                ParamType::Array(4)
            }
            Some((Ctor::Vec3, m)) => {
                mantissa = m;
                ParamType::Array(3)
            }
            _ => {
                let Some((n, elem)) = signature::param_type(&ty) else {
                    return Err(errs.on(&shown, "parameter types are `[T; 4]`, `[T; 3]`, `[[T; 3]; 3]` (rows), `T`, or glam's `Quat`/`DQuat`, `Vec3`/`DVec3`".to_string()));
                };
                let ok = match &elem {
                    syn::Type::Path(p) => p.path.get_ident().is_some_and(|i| {
                        if i == "f32" {
                            mantissa = 24;
                        }
                        i == "f32" || i == "f64" || sig.generics.type_params().any(|t| &t.ident == i)
                    }),
                    _ => false,
                };
                if !ok {
                    return Err(errs.on(&elem, format!("the element type `{}` is not read: f32, f64 or a type parameter of the function (taken to be a real number type)", elem.to_token_stream())));
                }
                n
            }
        };
        if ident == "self" && !binds.iter().any(|(p, _)| p == "self") && r.symbols_of("self").is_none() {
            return Err(errs.at(
                ident.span(),
                "bind `self` to an object of the derivation: `--bind self=q`".to_string(),
            ));
        }
        let input = signature::bind(&mut r, &ident, pname, ptype, &shown, &source.name, &errs)?;
        if input.angle.is_some() {
            // sin and cos are not read by the checker: an angle's atoms have no Rust expression.
            return Err(errs.at(
                ident.span(),
                format!("`{ident}` is an angle of the derivation: the checker reads polynomial code only, not functions of angles (sin, cos)"),
            ));
        }
        let poly = |v: &Var| Rf::poly(Poly::var(*v));
        let val = match (glam, ptype) {
            (Some((Ctor::Quat, _)), _) => {
                let v = &input.vars;
                Val::GQuat(vec![poly(&v[1]), poly(&v[2]), poly(&v[3]), poly(&v[0])])
            }
            (Some((Ctor::Vec3, _)), _) => Val::GVec3(input.vars.iter().map(poly).collect()),
            (_, ParamType::Scalar) => Val::S(poly(&input.vars[0])),
            (_, ParamType::Rows) => Val::Array(
                input
                    .vars
                    .chunks(3)
                    .map(|row| Val::Array(row.iter().map(|v| Val::S(poly(v))).collect()))
                    .collect(),
            ),
            (_, ParamType::Array(_)) => Val::Array(input.vars.iter().map(|v| Val::S(poly(v))).collect()),
        };
        if params.iter().any(|(n, _)| ident == n.as_str()) {
            return Err(errs.on(&ident, format!("`{ident}` is a parameter twice")));
        }
        params.push((ident.to_string(), val));
        inputs.push(input);
    }
    if matches!(form, Form::Pivot | Form::Select) {
        let span = args.form.as_ref().map_or(claim_lit.span(), |f| f.span());
        return Err(errs.at(
            span,
            "`#[verify]` checks the forms \"homogeneous\", \"unit\" and \"normalised\"".to_string(),
        ));
    }
    let form_span = args.form.as_ref().map_or(claim_lit.span(), |f| f.span());
    let plan = form::plan(&r, &claim, &inputs, form, &limits, form_span, &errs)?;
    crate::kernel::provided(&r, &claim, &plan, &inputs, sig.inputs.span(), &errs)?;

    // The body, read and evaluated on every path.
    let self_ctor = f.self_ty.and_then(|t| match t {
        syn::Type::Path(p) => p.path.segments.last().and_then(|s| match s.ident.to_string().as_str() {
            "Vec3" | "DVec3" | "Vec3A" => Some(Ctor::Vec3),
            "Quat" | "DQuat" => Some(Ctor::Quat),
            "Mat3" | "DMat3" | "Mat3A" => Some(Ctor::Mat3Cols),
            _ => None,
        }),
        _ => None,
    });
    let mut cx = read::Context {
        mantissa,
        self_ctor,
        max_nesting: limits.max_nesting,
        max_digits: limits.max_number_digits,
        skipped: Vec::new(),
        callees: &f.callees,
        stack: vec![sig.ident.to_string()],
    };
    let body = cx.block(f.block, 0).map_err(|e| KernelError { error: e, track: source.track.clone() })?;
    let ev = eval::Evaluator { bounds: limits.bounds(), max_exponent: limits.max_exponent };
    let paths = ev.run(&body, params).map_err(|e| KernelError { error: e, track: source.track.clone() })?;

    let mut side_conditions = plan.side_conditions.clone();
    for p in &paths {
        for d in &p.divisors {
            let c = format!("{} ≠ 0", show(d, PolyStyle::Unicode, &r.vars));
            if !side_conditions.contains(&c) {
                side_conditions.push(c);
            }
        }
    }
    let ret_span = match &sig.output {
        syn::ReturnType::Type(_, t) => t.span(),
        syn::ReturnType::Default => sig.ident.span(),
    };
    let outcome =
        compare(&r, &plan.entries, &plan.hypotheses, &paths, &limits).map_err(|m| errs.at(ret_span, m))?;
    Ok((
        Proof {
            function: sig.ident.to_string(),
            derivation: source.name.clone(),
            claim: claim.label.clone(),
            form,
            paths: paths.len(),
            hypotheses: plan.hypotheses.clone(),
            side_conditions,
            skipped: cx.skipped,
            outcome,
        },
        source.track.clone(),
    ))
}

/// Each path's entries against the form's entries, modulo the form's hypotheses, at the points
/// where every divisor is nonzero; a refutation comes with a point from the engine's sampler.
fn compare(
    r: &Replay,
    entries: &Value,
    hypotheses: &[String],
    paths: &[eval::PathResult],
    limits: &crate::Limits,
) -> Result<Outcome, String> {
    let bounds = limits.bounds();
    let mut checker = Checker::with_limits(limits.max_groebner_steps, limits.max_hypotheses, r.vars.len());
    for h in r.hypotheses().iter().filter(|h| hypotheses.contains(&h.label)) {
        if let Err(why) = checker.assume(h.clone()) {
            return Ok(Outcome::Undecided(why));
        }
    }
    let shape = entries.shape;
    for (pi, p) in paths.iter().enumerate() {
        let got = eval::entries(&p.value, shape)?;
        let mut divisors: Vec<(String, Poly)> =
            p.divisors.iter().map(|d| (show(d, PolyStyle::Unicode, &r.vars), d.clone())).collect();
        if entries.den.as_constant().is_none() {
            divisors.push((show(&entries.den, PolyStyle::Unicode, &r.vars), entries.den.clone()));
        }
        checker.domain(&divisors).map_err(|why| {
            format!(
                "path {} of {}: {why}, so it is defined at no real input where the form's hypotheses hold",
                pi + 1,
                paths.len()
            )
        })?;
        let polys: Vec<Poly> = divisors.iter().map(|(_, d)| d.clone()).collect();
        for (k, e) in got.iter().enumerate() {
            let lhs = Value { shape: Shape::Scalar, num: vec![e.num.clone()], den: e.den.clone() };
            let rhs =
                Value { shape: Shape::Scalar, num: vec![entries.num[k].clone()], den: entries.den.clone() };
            let res = match lhs.residual(&rhs, bounds) {
                Ok(res) => res,
                Err(e) => {
                    return Ok(Outcome::Undecided(format!("{e}; {}", crate::Limits::how_to_raise(e.name()))));
                }
            };
            match checker.check_defined(&lhs, &rhs, &res, &polys).verdict {
                Verdict::Holds | Verdict::HoldsUnder(_) => {}
                Verdict::Fails(f) => {
                    return Ok(Outcome::Refuted(Box::new(Refutation {
                        path: pi + 1,
                        paths: paths.len(),
                        entry: shape.entry_name(k),
                        difference: show(&f.residual, PolyStyle::Unicode, &r.vars),
                        point: crate::names::show_point(&f.point, &r.vars),
                        function_value: f.lhs_value.to_string(),
                        claim_value: f.rhs_value.to_string(),
                    })));
                }
                Verdict::Undecided(why) => {
                    return Ok(Outcome::Undecided(format!(
                        "{} (path {} of {}): {why}",
                        shape.entry_name(k),
                        pi + 1,
                        paths.len()
                    )));
                }
            }
        }
    }
    Ok(Outcome::Proved)
}

#[cfg(test)]
mod tests;
