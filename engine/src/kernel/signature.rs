//! The signature: each parameter bound to an object of the derivation, the element type, and the
//! result's shape and layout.

use proc_macro2::{Span, TokenStream};
use quote::{ToTokens, quote};
use syn::spanned::Spanned;

use super::suggest::did_you_mean;
use super::{Errs, KernelError};
use crate::algebra::Var;
use crate::codegen::emit::{self, Output, Scalar};
use crate::replay::Replay;
use crate::value::Shape;

/// Parameters of the signature, bound to the derivation's symbols.
pub(crate) struct Input {
    pub ident: syn::Ident,
    pub vars: Vec<Var>,
    pub shape: Shape,
    /// An angle of the derivation (a `T` in radians): its `vars` are the atoms cos and sin of its
    /// finest fraction 1/`denom` ([`crate::lower::trig`]), which the kernel computes by `sin_cos`.
    pub angle: Option<AngleParam>,
}

/// An angle parameter: the angle's name in the derivation and its finest fraction 1/`denom`.
#[derive(Clone, Debug)]
pub(crate) struct AngleParam {
    pub name: String,
    pub denom: u32,
}

/// The parameters and the result type of a kernel's signature, bound to the derivation's objects.
pub(crate) struct Signature {
    pub inputs: Vec<Input>,
    /// The scalar type of every parameter and of the result.
    pub element: syn::Type,
    pub ret: syn::Type,
}

/// Reads the signature: each parameter is an object of the derivation made of distinct symbols
/// (a scalar `T`, a vector `[T; 3]`, a quaternion `[T; 4]` or a matrix `[[T; 3]; 3]` of rows),
/// or an angle `T`. `binds` (the `bind(axis = "𝐧")` argument) names the object a parameter is
/// where its Rust name is not that object's.
pub(crate) fn read(
    r: &mut Replay,
    func: &syn::ForeignItemFn,
    name: &str,
    binds: &[(syn::Ident, syn::LitStr)],
    errs: &Errs,
) -> Result<Signature, KernelError> {
    let sig = &func.sig;
    let params: Vec<String> = sig
        .inputs
        .iter()
        .filter_map(|a| match a {
            syn::FnArg::Typed(pt) => match &*pt.pat {
                syn::Pat::Ident(pi) => Some(pi.ident.to_string()),
                _ => None,
            },
            syn::FnArg::Receiver(_) => None,
        })
        .collect();
    for (i, (p, _)) in binds.iter().enumerate() {
        if !params.contains(&p.to_string()) {
            return Err(errs.at(
                p.span(),
                format!(
                    "`bind` names `{p}`, which is not a parameter of `{}`{}",
                    sig.ident,
                    did_you_mean(&p.to_string(), params.iter().map(String::as_str), ("`", "`"))
                ),
            ));
        }
        if binds[..i].iter().any(|(q, _)| q == p) {
            return Err(errs.at(p.span(), format!("`{p}` is bound twice")));
        }
    }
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
        let pname =
            binds.iter().find(|(p, _)| *p == pi.ident).map_or(pi.ident.to_string(), |(_, o)| o.value());
        inputs.push(bind(r, &pi.ident, pname, n, &pt.ty, name, errs)?);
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
    let same = |t: &syn::Type| t.to_token_stream().to_string() == element.to_token_stream().to_string();
    match array_of(&ret) {
        Some((Some(_), elem)) => {
            let inner = array_of(&elem).map_or(elem.clone(), |(_, e)| e);
            let leaf = array_of(&inner).map_or(inner.clone(), |(_, e)| e);
            if !same(&leaf) {
                return Err(errs.on(
                    &leaf,
                    format!(
                        "all parameters and the result must have one element type: the parameters are `{}`",
                        element.to_token_stream()
                    ),
                ));
            }
        }
        _ if same(&ret) => {}
        // (value, Jacobians…): `kernel/jacobian.rs` checks each item.
        _ if matches!(ret, syn::Type::Tuple(_)) => {}
        _ => {
            return Err(errs.on(
                &ret,
                format!(
                    "unsupported return type `{}`: a kernel returns plain arrays of its element type: `[[{e}; 3]; 3]` (rows) or `[{e}; 9]` for a matrix, `[{e}; 4]` for a quaternion, `[{e}; 3]` for a vector, `{e}` for a scalar (wrap the function to return other types)",
                    ret.to_token_stream().to_string().replace(' ', ""),
                    e = element.to_token_stream()
                ),
            ));
        }
    }
    Ok(Signature { inputs, element, ret })
}

/// Binds one parameter (`ident`, typed as `n`; `ty` for errors) to the object `pname` of the
/// derivation, which must be made of distinct symbols and have the parameter's shape. A name that
/// is not an object is tried as `emit` spells names (`xp` for `x'`) and, for matrices, in lower
/// case (`m` binds `M`).
pub(crate) fn bind(
    r: &mut Replay,
    ident: &syn::Ident,
    pname: String,
    n: ParamType,
    ty: &dyn ToTokens,
    name: &str,
    errs: &Errs,
) -> Result<Input, KernelError> {
    // A derivation name that is not a Rust identifier (`x'`) is written as `emit` spells it (`xp`).
    let mut pname = pname;
    if r.symbols_of(&pname).is_none() {
        if let Some(n) = r.names().into_iter().find(|n| emit::input_ident(n) == pname.as_str()) {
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
    if let Some(angle) = r.env.angles.get(&pname) {
        // An angle is a real number in radians; the kernel works on its atoms cos, sin of θ/D.
        if n != ParamType::Scalar {
            return Err(errs.on(
                ty,
                format!("`{pname}` is an angle of the derivation (it appears in cos, sin or tan), so its type is `T`, in radians"),
            ));
        }
        let angle_param = AngleParam { name: pname.clone(), denom: angle.denom };
        return Ok(Input {
            ident: ident.clone(),
            vars: vec![angle.cos.0, angle.sin.0],
            shape: Shape::Scalar,
            angle: Some(angle_param),
        });
    }
    let Some(vars) = r.symbols_of(&pname) else {
        let len = match n {
            ParamType::Scalar => 1,
            ParamType::Array(k) => k,
            ParamType::Rows => 9,
        };
        return Err(errs.at(ident.span(), unknown_parameter(r, &pname, name, len)));
    };
    let shape = match vars.len() {
        1 => Shape::Scalar,
        3 => Shape::VEC3,
        4 => Shape::Quaternion,
        9 => Shape::MAT3,
        _ => return Err(errs.at(ident.span(), format!("`{pname}` has {} components", vars.len()))),
    };
    let (want, written) = match shape {
        Shape::Scalar => (ParamType::Scalar, "`T`".to_string()),
        Shape::MAT3 => (ParamType::Rows, "`[[T; 3]; 3]` (rows)".to_string()),
        s => (ParamType::Array(s.len()), format!("`[T; {}]`", s.len())),
    };
    if n != want {
        return Err(errs.on(
            ty,
            format!("`{pname}` is {} of the derivation, so its type is {written}", shape.article()),
        ));
    }
    Ok(Input { ident: ident.clone(), vars, shape, angle: None })
}

/// The error for a parameter that names no object of distinct symbols: the closest names that
/// do (of `len` components first), and the file's objects when they are few.
fn unknown_parameter(r: &mut Replay, pname: &str, file: &str, len: usize) -> String {
    let mut objects: Vec<(String, usize)> = Vec::new();
    for n in r.names() {
        if let Some(v) = r.symbols_of(&n).filter(|v| matches!(v.len(), 1 | 3 | 4 | 9)) {
            objects.push((emit::input_ident(&n).to_string(), v.len()));
        }
    }
    // Objects of the parameter's size first, then any.
    let fitting = objects.iter().filter(|(_, k)| *k == len).map(|(n, _)| n.as_str());
    let mut suggestion = did_you_mean(pname, fitting, ("`", "`"));
    if suggestion.is_empty() {
        suggestion = did_you_mean(pname, objects.iter().map(|(n, _)| n.as_str()), ("`", "`"));
    }
    // Scalars are every symbol: list only the vectors, quaternions and matrices.
    let big: Vec<String> = objects.iter().filter(|(_, k)| *k > 1).map(|(n, _)| format!("`{n}`")).collect();
    let listed = match big.len() {
        0 => String::new(),
        1..=12 => format!("; its vectors, quaternions and matrices are {}", big.join(", ")),
        _ => String::new(),
    };
    format!(
        "`{pname}` is not an object of `{file}` made of distinct symbols (such as q = (q0, ⟨q1 q2 q3⟩)){listed}{suggestion}"
    )
}

/// Local names for the inputs' symbols, and the statements that bind them from the parameters:
/// `let [q0, q1, q2, q3] = q;`, `let [[r11, r12, r13], [r21, …], […]] = m;`, `let s = s;`; for
/// an angle `roll` of finest fraction 1/2, `let (sin_half_roll, cos_half_roll) = sin_cos(roll · ½)`
/// through `trig` (the scalar and the trait with `sin_cos`), which angle inputs need.
pub(crate) fn bindings(
    inputs: &[Input],
    named: &[(Var, String)],
    trig: Option<(&super::angles::Trig, &[bool])>,
) -> (Vec<syn::Ident>, Vec<TokenStream>) {
    let mut locals: Vec<syn::Ident> = named.iter().map(|(_, n)| emit::input_ident(n)).collect();
    let mut k = 0;
    let mut bind = Vec::new();
    for inp in inputs {
        let at = k;
        k += inp.vars.len();
        if let (Some(angle), Some((trig, live))) = (&inp.angle, trig) {
            // The program's inputs are `named` in order, node k for input k.
            let [c, s] = super::angles::atom_locals(&inp.ident, angle.denom, &locals);
            let used = [live[at].then_some(&c), live[at + 1].then_some(&s)];
            bind.push(trig.sin_cos(&inp.ident, angle.denom, used));
            locals[at] = c.clone();
            locals[at + 1] = s.clone();
            continue;
        }
        let id = &inp.ident;
        let names = &locals[at..k];
        bind.push(match inp.shape {
            Shape::Scalar => quote!(let #(#names)* = #id;),
            Shape::MAT3 => {
                let rows = names.chunks(3).map(|row| quote!([#(#row),*]));
                quote!(let [#(#rows),*] = #id;)
            }
            _ => quote!(let [#(#names),*] = #id;),
        });
    }
    (locals, bind)
}

/// How a parameter is typed: `T`, `[T; n]`, or `[[T; 3]; 3]` (a matrix as rows).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ParamType {
    Scalar,
    Array(usize),
    Rows,
}

/// A parameter's type and its element type; `None` for a type no parameter can have.
pub(crate) fn param_type(ty: &syn::Type) -> Option<(ParamType, syn::Type)> {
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
pub(crate) fn array_of(ty: &syn::Type) -> Option<(Option<usize>, syn::Type)> {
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
pub(crate) fn scalar_kind(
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

pub(crate) fn output_kind(
    ret: &syn::Type,
    shape: Shape,
    layout: Option<&syn::LitStr>,
) -> Result<Output, (Span, String)> {
    let want = match shape {
        Shape::MAT3 => "`[[T; 3]; 3]` (rows) or `[T; 9]`",
        Shape::VEC3 | Shape::ROW3 => "`[T; 3]`",
        Shape::Quaternion => "`[T; 4]`",
        Shape::Scalar => "`T`",
        _ => {
            return Err((
                ret.span(),
                format!(
                    "the claim's value is {}: kernels return scalars, 3-vectors, quaternions and 3×3 \
                     matrices only",
                    shape.article()
                ),
            ));
        }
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
                    format!(
                        "unknown layout \"{v}\"; the layouts are \"row-major\" and \"column-major\"{}",
                        did_you_mean(v, ["row-major", "column-major"], ("\"", "\""))
                    ),
                ));
            }
        },
    };
    let (n, elem) = array_of(ret).ok_or_else(bad)?;
    let nested = matches!(&elem, syn::Type::Array(_));
    match (shape, n, nested) {
        (Shape::Scalar, None, _) => Ok(Output::Scalar),
        (Shape::MAT3, Some(3), true) => {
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
        (Shape::MAT3, Some(9), false) => Ok(Output::Flat(if column_major {
            (0..9).map(|i| (i % 3) * 3 + i / 3).collect()
        } else {
            (0..9).collect()
        })),
        (s, Some(n), false) if s != Shape::MAT3 && s != Shape::Scalar && n == s.len() => {
            Ok(Output::Flat((0..n).collect()))
        }
        _ => Err(bad()),
    }
}
