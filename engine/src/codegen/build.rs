//! Verified polynomial entries → an optimised straight-line program.
//!
//! The passes, in order (each short and greedy, deterministic):
//! 1. **denominator**: an entry `P / d` is split as `Q + r · (1/d)` by division by `d`, so the
//!    normalised form `R / |q|²` becomes `I + (2/|q|²)·…` rather than nine divisions;
//! 2. **scale folding**: terms that share a factor (the 2 of `2 q1 q2`, or `2/|q|²`) get it
//!    folded into a few *scaled operands* (`x2 = x + x`), chosen as a small hitting set of the
//!    monomials' variables, so `2 q1 q2` costs one multiplication, not two;
//! 3. **products**: monomials become multiplications of atoms, sharing repeated pairs;
//! 4. **sums**: signed sums share repeated pairs up to sign (`a − b` in one entry, `b − a` in
//!    another), then become chains in which signs are folded into subtractions.
//!
//! With these, (A.38) takes 10 mul + 16 add/sub, and its unit form 9 mul + 15 add/sub.

use std::collections::{BTreeMap, HashMap};

use super::slp::{NodeId, SNode, Slp};
use crate::algebra::{Monomial, Poly, Rational, Var};

/// A term: sign, and the atoms whose product it is.
#[derive(Clone, Debug)]
struct Term {
    negative: bool,
    atoms: Vec<NodeId>,
}

/// Builds the program computing `entries[i] / den` from the inputs (`inputs[k]` is the variable
/// bound to input `k`). Errs when an entry uses a variable that is not an input.
pub fn build(inputs: &[(Var, String)], entries: &[Poly], den: &Poly) -> Result<Slp, String> {
    let index: HashMap<Var, usize> = inputs.iter().enumerate().map(|(k, (v, _))| (*v, k)).collect();
    for p in entries.iter().chain([den]) {
        if let Some(v) = p.vars().into_iter().find(|v| !index.contains_key(v)) {
            return Err(format!("the entries depend on variable #{} which is not an input", v.0));
        }
    }
    let mut slp = Slp::new(inputs.iter().map(|(_, n)| n.clone()).collect());
    let nin = inputs.len();

    // 1. Denominator: a constant one scales the entries; otherwise Q + r·inv.
    let (quotients, remainders, den) = match den.as_constant() {
        Some(c) => {
            let inv = c.recip().ok_or("the denominator is zero")?;
            (
                entries.iter().map(|p| p.scale(&inv)).collect::<Vec<_>>(),
                vec![Poly::zero(); entries.len()],
                None,
            )
        }
        None => {
            let (q, r): (Vec<Poly>, Vec<Poly>) = entries.iter().map(|p| divide(p, den)).unzip();
            (q, r, Some(den.clone()))
        }
    };
    let den_node = den.as_ref().map(|d| polynomial(&mut slp, d, &index));

    // Each output: terms (coefficient, exponents over inputs, power of 1/den).
    type Raw = (Rational, Vec<u8>, u8);
    let raw: Vec<Vec<Raw>> = quotients
        .iter()
        .zip(&remainders)
        .map(|(q, r)| {
            let mut v = Vec::new();
            for (p, inv) in [(q, 0u8), (r, 1u8)] {
                for (m, c) in p.terms() {
                    v.push((c.clone(), dense(m, &index, nin), inv));
                }
            }
            v
        })
        .collect();

    // 2. Scale folding, per group of terms sharing |coefficient| and power of 1/den.
    let mut groups: BTreeMap<(Rational, u8), Vec<Vec<u8>>> = BTreeMap::new();
    for terms in &raw {
        for (c, e, inv) in terms {
            let key = (c.abs(), *inv);
            if key != (Rational::one(), 0) && e.iter().any(|&x| x > 0) {
                let list = groups.entry(key).or_default();
                if !list.contains(e) {
                    list.push(e.clone());
                }
            }
        }
    }
    // For each folded group: the scaled operand of each variable in its hitting set.
    let mut folded: HashMap<(Rational, u8), Vec<Option<NodeId>>> = HashMap::new();
    for (key, monos) in &groups {
        let cover = hitting_set(monos, nin);
        let setup = usize::from(key.0 != Rational::from_i64(2) || key.1 != 0);
        if cover.len() + setup >= monos.len() {
            continue; // folding would not save anything
        }
        let factor = scale_factor(&mut slp, &key.0, key.1, den_node);
        let mut scaled = vec![None; nin];
        for v in cover {
            let x = slp.input(v);
            scaled[v] = Some(match factor {
                None => slp.add(SNode::Add(x, x)),
                Some(f) => slp.add(SNode::Mul(f, x)),
            });
        }
        folded.insert(key.clone(), scaled);
    }
    let inv_node = den_node.map(|d| {
        let one = slp.constant(Rational::one());
        slp.add(SNode::Div(one, d))
    });

    // Terms as atoms.
    let mut outputs: Vec<Vec<Term>> = Vec::with_capacity(raw.len());
    for terms in &raw {
        let mut out = Vec::new();
        for (c, e, inv) in terms {
            let key = (c.abs(), *inv);
            let mut e = e.clone();
            let mut atoms = Vec::new();
            match folded.get(&key) {
                Some(scaled) => {
                    // Fold the factor into the first covered variable of the monomial.
                    let v = (0..nin)
                        .find(|&v| e[v] > 0 && scaled[v].is_some())
                        .expect("the cover hits every monomial");
                    atoms.push(scaled[v].expect("covered"));
                    e[v] -= 1;
                }
                None => {
                    if !c.abs().is_one() {
                        atoms.push(slp.constant(c.abs()));
                    }
                    for _ in 0..*inv {
                        atoms.push(inv_node.expect("a power of 1/den needs a denominator"));
                    }
                }
            }
            for (v, &x) in e.iter().enumerate() {
                for _ in 0..x {
                    atoms.push(slp.input(v));
                }
            }
            if atoms.is_empty() {
                atoms.push(slp.constant(Rational::one()));
            }
            out.push(Term { negative: c.is_negative(), atoms });
        }
        outputs.push(out);
    }

    // 3. Products, sharing repeated pairs of atoms.
    share_products(&mut slp, &mut outputs);
    let mut sums: Vec<Vec<(bool, NodeId)>> = outputs
        .iter()
        .map(|terms| terms.iter().map(|t| (t.negative, product(&mut slp, &t.atoms))).collect())
        .collect();

    // 4. Sums, sharing repeated pairs up to sign, then chains.
    share_sums(&mut slp, &mut sums);
    slp.outputs = sums.iter().map(|s| chain(&mut slp, s)).collect();
    Ok(slp)
}

/// Multivariate division by one polynomial: `p = q·d + r` where no term of `r` is divisible by
/// the leading monomial of `d`.
pub fn divide(p: &Poly, d: &Poly) -> (Poly, Poly) {
    let (lm, lc) = match d.leading() {
        Some((m, c)) => (m.clone(), c.clone()),
        None => return (Poly::zero(), p.clone()),
    };
    let mut q = Poly::zero();
    let mut r = Poly::zero();
    let mut rest = p.clone();
    // Each step removes the leading term of `rest` (to q or to r), so this terminates.
    while let Some((m, c)) = rest.leading().map(|(m, c)| (m.clone(), c.clone())) {
        match m.div(&lm) {
            Some(t) => {
                let coeff = c.checked_div(&lc).expect("leading coefficient is nonzero");
                q = q.add(&Poly::from_terms(vec![(t.clone(), coeff.clone())]));
                rest = rest.sub(&d.mul_monomial(&t, &coeff));
            }
            None => {
                let lt = Poly::from_terms(vec![(m, c)]);
                r = r.add(&lt);
                rest = rest.sub(&lt);
            }
        }
    }
    (q, r)
}

fn dense(m: &Monomial, index: &HashMap<Var, usize>, nin: usize) -> Vec<u8> {
    let mut e = vec![0u8; nin];
    for (v, x) in m.vars() {
        e[index[&v]] = x;
    }
    e
}

/// A small set of variables such that every monomial contains one (greedy: most monomials hit
/// first, lowest index on ties).
fn hitting_set(monos: &[Vec<u8>], nin: usize) -> Vec<usize> {
    let mut left: Vec<&Vec<u8>> = monos.iter().collect();
    let mut chosen = Vec::new();
    while !left.is_empty() {
        let best = (0..nin)
            .max_by_key(|&v| (left.iter().filter(|m| m[v] > 0).count(), std::cmp::Reverse(v)))
            .expect("inputs exist");
        chosen.push(best);
        left.retain(|m| m[best] == 0);
    }
    chosen.sort();
    chosen
}

/// The node for `c · (1/den)^inv`, or `None` when it is a plain doubling (`x + x`).
fn scale_factor(slp: &mut Slp, c: &Rational, inv: u8, den: Option<NodeId>) -> Option<NodeId> {
    if inv == 0 && *c == Rational::from_i64(2) {
        return None;
    }
    let cn = slp.constant(c.clone());
    if inv == 0 {
        return Some(cn);
    }
    let d = den.expect("a power of 1/den needs a denominator");
    let mut dp = d;
    for _ in 1..inv {
        dp = slp.add(SNode::Mul(dp, d));
    }
    Some(slp.add(SNode::Div(cn, dp)))
}

/// A plain polynomial (used for the denominator), with the same product and sum sharing.
fn polynomial(slp: &mut Slp, p: &Poly, index: &HashMap<Var, usize>) -> NodeId {
    let nin = slp.inputs.len();
    let mut terms = vec![Vec::new()];
    for (m, c) in p.terms() {
        let mut atoms = Vec::new();
        if !c.abs().is_one() {
            atoms.push(slp.constant(c.abs()));
        }
        for (v, &x) in dense(m, index, nin).iter().enumerate() {
            for _ in 0..x {
                atoms.push(slp.input(v));
            }
        }
        if atoms.is_empty() {
            atoms.push(slp.constant(Rational::one()));
        }
        terms[0].push(Term { negative: c.is_negative(), atoms });
    }
    share_products(slp, &mut terms);
    let sum: Vec<(bool, NodeId)> = terms[0].iter().map(|t| (t.negative, product(slp, &t.atoms))).collect();
    chain(slp, &sum)
}

/// Replaces pairs of atoms that occur in two or more distinct terms by one product node.
fn share_products(slp: &mut Slp, outputs: &mut [Vec<Term>]) {
    loop {
        let mut count: BTreeMap<(NodeId, NodeId), usize> = BTreeMap::new();
        let mut seen: Vec<Vec<NodeId>> = Vec::new();
        for t in outputs.iter().flatten() {
            let mut a = t.atoms.clone();
            a.sort();
            if a.len() < 3 || seen.contains(&a) {
                continue; // a pair alone is one multiplication whatever we do
            }
            for i in 0..a.len() {
                for j in i + 1..a.len() {
                    if j > i + 1 && a[j] == a[j - 1] {
                        continue;
                    }
                    *count.entry((a[i], a[j])).or_default() += 1;
                }
            }
            seen.push(a);
        }
        let Some((&(x, y), &n)) = count.iter().max_by_key(|(k, n)| (**n, std::cmp::Reverse(**k))) else {
            break;
        };
        if n < 2 {
            break;
        }
        let node = slp.add(SNode::Mul(x, y));
        for t in outputs.iter_mut().flatten() {
            if let (Some(i), true) = (t.atoms.iter().position(|&a| a == x), t.atoms.len() >= 3) {
                let mut rest = t.atoms.clone();
                rest.remove(i);
                if let Some(j) = rest.iter().position(|&a| a == y) {
                    rest.remove(j);
                    rest.push(node);
                    t.atoms = rest;
                }
            }
        }
    }
}

fn product(slp: &mut Slp, atoms: &[NodeId]) -> NodeId {
    let mut a = atoms.to_vec();
    a.sort();
    let mut acc = a[0];
    for &x in &a[1..] {
        acc = slp.add(SNode::Mul(acc, x));
    }
    acc
}

/// Replaces pairs of terms that occur, up to an overall sign, in two or more sums.
fn share_sums(slp: &mut Slp, sums: &mut [Vec<(bool, NodeId)>]) {
    loop {
        // (a, b, same sign?) → number of sums holding a ± b.
        let mut count: BTreeMap<(NodeId, NodeId, bool), usize> = BTreeMap::new();
        for s in sums.iter() {
            let mut t = s.clone();
            t.sort_by_key(|x| x.1);
            for i in 0..t.len() {
                for j in i + 1..t.len() {
                    if t.len() > 2 {
                        *count.entry((t[i].1, t[j].1, t[i].0 == t[j].0)).or_default() += 1;
                    }
                }
            }
        }
        let Some((&(a, b, same), &n)) = count.iter().max_by_key(|(k, n)| (**n, std::cmp::Reverse(**k)))
        else {
            break;
        };
        if n < 2 {
            break;
        }
        let node = slp.add(if same { SNode::Add(a, b) } else { SNode::Sub(a, b) });
        for s in sums.iter_mut() {
            if s.len() <= 2 {
                continue;
            }
            let ia = s.iter().position(|x| x.1 == a);
            let ib = s.iter().position(|x| x.1 == b);
            if let (Some(ia), Some(ib)) = (ia, ib) {
                if (s[ia].0 == s[ib].0) == same {
                    // a ± b with a's sign: the new node carries a's sign.
                    let neg = s[ia].0;
                    s.retain(|x| x.1 != a && x.1 != b);
                    s.push((neg, node));
                }
            }
        }
    }
}

/// A signed sum as a chain of additions and subtractions, positive terms first.
fn chain(slp: &mut Slp, terms: &[(bool, NodeId)]) -> NodeId {
    let mut t = terms.to_vec();
    t.sort_by_key(|&(neg, id)| (neg, id));
    let Some(&(neg0, first)) = t.first() else { return slp.constant(Rational::zero()) };
    let mut acc = if neg0 { slp.add(SNode::Neg(first)) } else { first };
    for &(neg, x) in &t[1..] {
        acc = slp.add(if neg { SNode::Sub(acc, x) } else { SNode::Add(acc, x) });
    }
    acc
}
