//! The macro's arguments and the function it is given: parsed, checked against each other, with
//! suggestions for misspellings.

use proc_macro2::{Span, TokenStream};
use syn::parse::{Parse, ParseStream};

use super::suggest::did_you_mean;
use crate::limits::Limits;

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
    pub(crate) fn parse(s: &str) -> Option<Form> {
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

/// One entry of `jacobian = [...]`: the parameter, and the claim stating its Jacobian if named.
pub type JacobianParam = (syn::Ident, Option<syn::LitStr>);

/// The macro's arguments: `claim = "(A.38)"` or `branches = ["(S.20)", …]`, optionally
/// `derivation = "path"`, `form = "unit"`, `layout = "column-major"`, `real = path::Trait`,
/// `real_ord = path::Trait`, `real_trig = path::Trait`, `bind(axis = "𝐧", angle = "θ")`,
/// `limits(max_terms = 10)`.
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
    /// The trait with `sin_cos` that kernels over angles need of a generic `T`.
    pub real_trig: Option<syn::Path>,
    /// `bind(param = "object")`: the derivation's object a parameter is, where its Rust name is
    /// not that object's (`θ`, `𝐧` are not names a Rust API wants).
    pub binds: Vec<(syn::Ident, syn::LitStr)>,
    /// `jacobian = [q = "(JA.2)", v]`: the parameters to differentiate by, each optionally with
    /// the claim whose right side states that Jacobian in a form to compute; the kernel returns
    /// the value and one Jacobian per parameter (`kernel/jacobian.rs`).
    pub jacobian: Option<(syn::Ident, Vec<JacobianParam>)>,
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
            real_trig: None,
            binds: Vec::new(),
            jacobian: None,
            limits: Vec::new(),
        };
        while !input.is_empty() {
            let key: syn::Ident = input.parse()?;
            let name = key.to_string();
            if name == "bind" {
                let content;
                syn::parenthesized!(content in input);
                while !content.is_empty() {
                    let k: syn::Ident = content.parse()?;
                    content.parse::<syn::Token![=]>()?;
                    let v: syn::LitStr = content.parse()?;
                    args.binds.push((k, v));
                    if !content.is_empty() {
                        content.parse::<syn::Token![,]>()?;
                    }
                }
            } else if name == "limits" {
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
                    "real" | "real_ord" | "real_trig" => {
                        let slot = match name.as_str() {
                            "real" => &mut args.real,
                            "real_ord" => &mut args.real_ord,
                            _ => &mut args.real_trig,
                        };
                        if slot.is_some() {
                            return Err(syn::Error::new(key.span(), format!("`{name}` is given twice")));
                        }
                        *slot = Some(input.parse()?);
                        if !input.is_empty() {
                            input.parse::<syn::Token![,]>()?;
                        }
                        continue;
                    }
                    "jacobian" => {
                        if args.jacobian.is_some() {
                            return Err(syn::Error::new(key.span(), "`jacobian` is given twice"));
                        }
                        let content;
                        syn::bracketed!(content in input);
                        let ids = content.parse_terminated(
                            |p: ParseStream| {
                                let id: syn::Ident = p.parse()?;
                                let claim = if p.peek(syn::Token![=]) {
                                    p.parse::<syn::Token![=]>()?;
                                    Some(p.parse::<syn::LitStr>()?)
                                } else {
                                    None
                                };
                                Ok((id, claim))
                            },
                            syn::Token![,],
                        )?;
                        if ids.is_empty() {
                            return Err(syn::Error::new(
                                key.span(),
                                "`jacobian = []` names no parameter: list the parameters to differentiate by, `jacobian = [q, v]`",
                            ));
                        }
                        args.jacobian = Some((key, ids.into_iter().collect()));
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
                                "unknown argument `{name}`; the arguments are claim, branches, derivation, form, layout, jacobian, real, real_ord, real_trig, bind(…), limits(…){}",
                                did_you_mean(&name, ARGUMENTS.iter().copied(), ("`", "`"))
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

/// The argument names.
const ARGUMENTS: &[&str] = &[
    "claim",
    "branches",
    "derivation",
    "form",
    "layout",
    "jacobian",
    "real",
    "real_ord",
    "real_trig",
    "bind",
    "limits",
];

/// Every spelling `form = "…"` accepts, as the error for an unknown one lists them.
pub(crate) const FORM_NAMES: &[&str] =
    &["homogeneous", "unit", "normalised", "normalized", "pivot", "select"];

/// What the macro was asked for: its arguments, the declared function, the form and the limits.
pub(crate) struct Request {
    pub args: KernelArgs,
    pub func: syn::ForeignItemFn,
    pub form: Form,
    pub limits: Limits,
}

/// Parses and cross-checks the arguments and the item: one of `claim` and `branches`, a form
/// that fits it, known limits, and a bodiless signature.
pub(crate) fn read(args: TokenStream, item: TokenStream) -> syn::Result<Request> {
    let args: KernelArgs = syn::parse2(args)?;
    let func = function(item)?;
    match (&args.claim, &args.branches) {
        (Some(c), Some(_)) => {
            return Err(syn::Error::new(
                c.span(),
                "give either `claim` or `branches`: a pivoting kernel is built from its branch claims alone",
            ));
        }
        (None, None) => {
            return Err(syn::Error::new(
                Span::call_site(),
                "missing `claim = \"(A.38)\"`: the label of the verified claim to build from (or `branches = [\"(S.20)\", …]` for a pivoting kernel)",
            ));
        }
        _ => {}
    }
    if let (Some((key, _)), Some(_)) = (&args.jacobian, &args.branches) {
        return Err(syn::Error::new(
            key.span(),
            "`jacobian` differentiates one claim's value: a pivoting kernel (`branches`) branches, and its \
             derivative is not one polynomial",
        ));
    }
    let mut limits = Limits::default();
    for (k, v) in &args.limits {
        let value: u64 = v.base10_parse()?;
        limits.set(&k.to_string(), value).map_err(|m| {
            let names = Limits::NAMES.iter().map(|(n, _)| *n);
            syn::Error::new(k.span(), format!("{m}{}", did_you_mean(&k.to_string(), names, ("`", "`"))))
        })?;
    }
    let form = match &args.form {
        None if args.branches.is_some() => Form::Pivot,
        None => Form::Homogeneous,
        Some(f) => Form::parse(&f.value()).ok_or_else(|| {
            syn::Error::new(
                f.span(),
                format!(
                    "unknown form \"{}\"; the forms are \"homogeneous\", \"unit\", \"normalised\" (or \"normalized\"), \"pivot\" and \"select\"{}",
                    f.value(),
                    did_you_mean(&f.value(), FORM_NAMES.iter().copied(), ("\"", "\""))
                ),
            )
        })?,
    };
    match (&args.form, matches!(form, Form::Pivot | Form::Select), args.branches.is_some()) {
        (Some(f), true, false) => Err(syn::Error::new(
            f.span(),
            format!(
                "form \"{}\" chooses between branch claims: give them as `branches = [\"(S.20)\", \"(S.21)\", \"(S.22)\", \"(S.23)\"]` instead of `claim`",
                form.name()
            ),
        )),
        (Some(f), false, true) => Err(syn::Error::new(
            f.span(),
            format!(
                "`branches` builds a pivoting kernel: its form is \"pivot\" or \"select\", not \"{}\"",
                f.value()
            ),
        )),
        _ => Ok(Request { args, func, form, limits }),
    }
}

/// The item: a function signature ending in `;`.
fn function(item: TokenStream) -> syn::Result<syn::ForeignItemFn> {
    syn::parse2(item.clone()).map_err(|e| {
        if let Ok(f) = syn::parse2::<syn::ItemFn>(item) {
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
    })
}
