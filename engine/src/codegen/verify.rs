//! The exact re-check of a straight-line program: evaluated over exact rational functions of its
//! inputs, each output must equal the entry it was built for. Nothing is emitted that fails it.

use crate::algebra::{Poly, Var};
use crate::codegen::slp::{NodeId, SNode, Slp};
use crate::value::Value;

/// Output `k` of the program must be `entries.num[k] / entries.den`; otherwise a message naming
/// the first entry that differs.
pub fn program(slp: &Slp, inputs: &[(Var, String)], entries: &Value) -> Result<(), String> {
    outputs(slp, inputs, &entries.num, &entries.den).map_err(|k| {
        format!("the generated program differs from the verified {}", entries.shape.entry_name(k))
    })
}

/// Output `k` of the program must be `num[k] / den`; otherwise the first `k` that differs.
pub fn outputs(slp: &Slp, inputs: &[(Var, String)], num: &[Poly], den: &Poly) -> Result<(), usize> {
    outputs_of(slp, &values(slp, inputs), num, den)
}

/// [`outputs`] with the nodes' exact values ([`values`]) already computed.
pub fn outputs_of(slp: &Slp, vals: &[(Poly, Poly)], num: &[Poly], den: &Poly) -> Result<(), usize> {
    if slp.outputs.len() != num.len() {
        return Err(slp.outputs.len().min(num.len()));
    }
    for (k, o) in slp.outputs.iter().enumerate() {
        let (n, d) = &vals[o.0 as usize];
        if n.mul(den) != num[k].mul(d) {
            return Err(k);
        }
    }
    Ok(())
}

/// Every node's exact value as a fraction of polynomials in the inputs (not reduced).
pub fn values(slp: &Slp, inputs: &[(Var, String)]) -> Vec<(Poly, Poly)> {
    let mut vals: Vec<(Poly, Poly)> = Vec::with_capacity(slp.nodes().len());
    for n in slp.nodes() {
        let get = |id: NodeId| vals[id.0 as usize].clone();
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
    vals
}

/// The derivative outputs of a program that computes a value and its Jacobians, re-checked by
/// forward differentiation of the program itself: for each `(k, i, v)`, output `k` must equal
/// the derivative by the input variable `v` of output `i`, computed node by node with the sum
/// and product rules over exact polynomials. This shares nothing with how the Jacobian entries
/// were derived (the polynomials' own derivative) or built, so an error in either shows here.
/// Programs that divide are refused (`Err(None)`); otherwise the first check that fails.
/// `vals` are the nodes' exact values ([`values`]).
pub fn derivatives(
    slp: &Slp,
    inputs: &[(Var, String)],
    vals: &[(Poly, Poly)],
    checks: &[(usize, usize, Var)],
) -> Result<(), Option<usize>> {
    if vals.iter().any(|(_, d)| d != &Poly::one()) {
        return Err(None);
    }
    let mut by: Vec<Var> = checks.iter().map(|c| c.2).collect();
    by.sort();
    by.dedup();
    for v in by {
        let mut dv: Vec<Poly> = Vec::with_capacity(slp.nodes().len());
        for n in slp.nodes() {
            let d = |id: &NodeId| &dv[id.0 as usize];
            let x = |id: &NodeId| &vals[id.0 as usize].0;
            let e = match n {
                SNode::Input(i) => {
                    if inputs[*i].0 == v {
                        Poly::one()
                    } else {
                        Poly::zero()
                    }
                }
                SNode::Const(_) => Poly::zero(),
                SNode::Add(a, b) => d(a).add(d(b)),
                SNode::Sub(a, b) => d(a).sub(d(b)),
                SNode::Neg(a) => d(a).neg(),
                SNode::Mul(a, b) => d(a).mul(x(b)).add(&x(a).mul(d(b))),
                SNode::Div(..) => return Err(None),
            };
            dv.push(e);
        }
        for (n, &(k, i, w)) in checks.iter().enumerate() {
            if w != v {
                continue;
            }
            let (out, of) = (slp.outputs[k], slp.outputs[i]);
            if vals[out.0 as usize].0 != dv[of.0 as usize] {
                return Err(Some(n));
            }
        }
    }
    Ok(())
}
