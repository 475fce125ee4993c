//! Straight-line program → the statements of a Rust function body.
//!
//! ```text
//! let [q0, q1, q2, q3] = q;
//! let t4 = q1 + q1;
//! let t5 = t4 * q2;
//! …
//! [[t20, t21, t22], [t23, t24, t25], [t26, t27, t28]]
//! ```
//! Every intermediate is a `let` of one operation, so the op count in the doc comment can be
//! checked by reading the code.

use proc_macro2::{Ident, Span, TokenStream};
use quote::{format_ident, quote};

use super::slp::{NodeId, SNode, Slp};
use crate::algebra::Rational;

/// How constants are written: literals of a concrete float type, or through a trait for a
/// generic type parameter.
#[derive(Clone)]
pub enum Scalar {
    /// `f32` or `f64`.
    Float(Ident),
    /// A type parameter `T` and the path of the trait that converts constants (`T::constant(n, d)`).
    Generic { ty: Ident, real: syn::Path },
}

/// The output's arrangement of the program's outputs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Output {
    /// A single value.
    Scalar,
    /// `[T; n]`, outputs in the given order.
    Flat(Vec<usize>),
    /// `[[T; 3]; 3]`, rows of entries.
    Rows,
    /// Tuples and arrays of outputs, nested (a value with its Jacobians).
    Nested(Nest),
}

/// A nested arrangement of the program's outputs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Nest {
    /// Output `k`.
    Leaf(usize),
    /// `[a, b, …]`
    Array(Vec<Nest>),
    /// `(a, b, …)`
    Tuple(Vec<Nest>),
}

impl Nest {
    fn render(&self, outs: &[TokenStream]) -> TokenStream {
        match self {
            Nest::Leaf(k) => outs[*k].clone(),
            Nest::Array(items) => {
                let items = items.iter().map(|n| n.render(outs));
                quote!([#(#items),*])
            }
            Nest::Tuple(items) => {
                let items = items.iter().map(|n| n.render(outs));
                quote!((#(#items),*))
            }
        }
    }
}

/// Local names for the inputs: derivation names made into identifiers (`x'1` → `xp1`).
pub fn input_ident(name: &str) -> Ident {
    let mut s = String::new();
    for c in name.chars() {
        match c {
            '\'' => s.push('p'),
            c if c.is_ascii_alphanumeric() || c == '_' => s.push(c),
            c if c.is_alphanumeric() => s.push_str(&format!("u{:x}", c as u32)),
            _ => s.push('_'),
        }
    }
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, 'v');
    }
    format_ident!("{}", s)
}

/// A constant as the element type writes it: `0.5f32`, or `<T as Real>::constant(1, 2)`.
pub fn constant(c: &Rational, scalar: &Scalar) -> TokenStream {
    match scalar {
        Scalar::Float(ty) => {
            let v = c.to_f64();
            let lit = if ty == "f32" {
                proc_macro2::Literal::f32_suffixed(v as f32)
            } else {
                proc_macro2::Literal::f64_suffixed(v)
            };
            quote!(#lit)
        }
        Scalar::Generic { ty, real } => {
            let (n, d) = c.numer_denom();
            let n = proc_macro2::Literal::i64_unsuffixed(n.try_into().unwrap_or(i64::MAX));
            let d = proc_macro2::Literal::i64_unsuffixed(d.try_into().unwrap_or(i64::MAX));
            quote!(<#ty as #real>::constant(#n, #d))
        }
    }
}

/// How a node is referred to: an input's local name, a constant, or its `t{id}` temporary.
pub fn operand(slp: &Slp, id: NodeId, inputs: &[Ident], scalar: &Scalar) -> TokenStream {
    match slp.node(id) {
        SNode::Input(i) => {
            let n = &inputs[*i];
            quote!(#n)
        }
        SNode::Const(c) => constant(c, scalar),
        _ => {
            let t = format_ident!("t{}", id.0);
            quote!(#t)
        }
    }
}

/// One `let t{i} = a op b;` per operation node selected by `mask`, in node order (operands
/// before their uses), so a caller can emit a program in parts: `let t4 = r22 + r33; …`.
pub fn statements(slp: &Slp, inputs: &[Ident], scalar: &Scalar, mask: &[bool]) -> Vec<TokenStream> {
    let name = |id: NodeId| operand(slp, id, inputs, scalar);
    let mut stmts = Vec::new();
    for (i, n) in slp.nodes().iter().enumerate() {
        if !mask[i] {
            continue;
        }
        let t = format_ident!("t{}", i);
        let e = match n {
            SNode::Input(_) | SNode::Const(_) => continue,
            SNode::Add(a, b) => {
                let (a, b) = (name(*a), name(*b));
                quote!(#a + #b)
            }
            SNode::Sub(a, b) => {
                let (a, b) = (name(*a), name(*b));
                quote!(#a - #b)
            }
            SNode::Mul(a, b) => {
                let (a, b) = (name(*a), name(*b));
                quote!(#a * #b)
            }
            SNode::Div(a, b) => {
                let (a, b) = (name(*a), name(*b));
                quote!(#a / #b)
            }
            SNode::Neg(a) => {
                let a = name(*a);
                quote!(-#a)
            }
        };
        stmts.push(quote!(let #t = #e;));
    }
    stmts
}

/// The function body: bindings of the inputs (done by the caller), one `let` per operation, and
/// the output expression.
pub fn body(slp: &Slp, inputs: &[Ident], scalar: &Scalar, output: &Output) -> TokenStream {
    let stmts = statements(slp, inputs, scalar, &slp.live());
    let outs: Vec<TokenStream> = slp.outputs.iter().map(|&o| operand(slp, o, inputs, scalar)).collect();
    let result = match output {
        Output::Scalar => outs[0].clone(),
        Output::Flat(order) => {
            let o = order.iter().map(|&i| &outs[i]);
            quote!([#(#o),*])
        }
        Output::Rows => {
            let rows = (0..3).map(|r| {
                let row = &outs[r * 3..r * 3 + 3];
                quote!([#(#row),*])
            });
            quote!([#(#rows),*])
        }
        Output::Nested(n) => n.render(&outs),
    };
    quote! {
        #(#stmts)*
        #result
    }
}

/// A span-less identifier helper for tests.
pub fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}
