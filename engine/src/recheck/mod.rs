//! The independent re-checker (the de Bruijn criterion): every verdict the engine gives can be
//! re-checked here by a small program that shares no code with the engine's algebra, typed
//! pipeline or checker — only the syntax tree.
//!
//! Symbols are real numbers, and a verdict is about the real points where every divisor met is
//! nonzero (the divisors of the claim, and for hypotheses theirs). A hypothesis `(L) assume a = b`
//! contributes the generators `a_num·b_den − b_num·a_den` (one per entry, zero ones dropped) and,
//! for each of its divisors `d`, the Rabinowitsch generator `t·d − 1` with a fresh name
//! [`rabinowitsch_name`], so it holds only where its divisors are nonzero.
//!
//! - *holds*: every residual `lhs_num·rhs_den − rhs_num·lhs_den` is the zero polynomial;
//! - *holds under (L…)*: every nonzero residual has an [`IdealCertificate`] over exactly those
//!   hypotheses' generators, proposed by an [`Oracle`] and verified here exactly;
//! - *fails*: a point where every hypothesis in force holds (its divisors nonzero), every divisor
//!   of the claim is nonzero, and the two sides of the entry differ, all evaluated exactly.

pub mod cert;
pub mod diff;
pub mod eval;
pub mod func;
pub mod npoly;
pub mod oracle;
pub mod quad;
pub mod rat;
pub mod shape;
pub mod trig;
pub mod val;

use std::cell::RefCell;
use std::collections::{HashMap, HashSet};

use rustc_hash::FxHashMap;
use std::rc::Rc;

use num_rational::BigRational;

pub use cert::{Fact, IdealCertificate, Oracle, verify};
use eval::{Eval, Evaluated, Kind, Lookup, Names, Val};
pub use npoly::NPoly;
use npoly::{Monomial, Q, Sym};

use crate::syntax::ast;

/// The verdict to re-check.
#[derive(Clone, Debug, PartialEq)]
pub enum Claimed {
    Holds,
    /// Holds under the hypotheses with these labels (as written, without parentheses).
    HoldsUnder(Vec<String>),
    /// Entry `entry` of the two sides differs at `point` (values of the user's symbols, each
    /// a + b√d for the one `radicand` d; b = 0 and no radicand for a rational point).
    Fails {
        entry: usize,
        point: Vec<(String, quad::Elem)>,
        radicand: Option<BigRational>,
    },
}

/// What the re-check established.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum Certificate {
    /// Every residual is zero. `divisors` are the claim's divisors; `vacuous` says one of them is
    /// the zero polynomial, so no point is covered and the verdict says nothing.
    Identity { divisors: Vec<NPoly>, vacuous: bool },
    /// Each nonzero residual entry with its verified certificate.
    Ideal { divisors: Vec<NPoly>, entries: Vec<(usize, IdealCertificate)> },
    /// The point (the user's symbols and the Rabinowitsch values computed from it), and the two
    /// different values of the entry there.
    Point { entry: usize, point: Vec<(String, String)>, lhs: String, rhs: String },
}

/// The fresh name of the `n`-th (1-based) Rabinowitsch variable of hypothesis `label`: `⟨t:L:n⟩`
/// (no user name contains `⟨`).
pub fn rabinowitsch_name(label: &str, n: usize) -> String {
    format!("⟨t:{label}:{n}⟩")
}

/// Where a name is defined: the statement, and the path into its pattern.
#[derive(Clone, Debug)]
struct Site {
    stmt: usize,
    /// Steps from the whole value to the name: 0 scalar part, 1 vector part, `2 + k` component k.
    path: Vec<usize>,
}

/// A hypothesis in force, evaluated.
#[derive(Debug)]
struct Hypothesis {
    label: String,
    lhs: Val,
    rhs: Val,
    /// The nonzero residual entries, then the Rabinowitsch generators.
    generators: Vec<NPoly>,
    divisors: Vec<NPoly>,
    /// `(name, divisor)` of each Rabinowitsch variable.
    ts: Vec<(String, NPoly)>,
}

/// A file prepared for re-checking: its symbols, definitions and statements.
pub struct Context<'f> {
    /// The statements that count: an erratum's reading in place of the erratum.
    stmts: Vec<&'f ast::Stmt>,
    /// The label of each statement of the file (an erratum's own, else its reading's).
    labels: Vec<Option<String>>,
    symbols: rustc_hash::FxHashSet<String>,
    convention: Option<ast::Convention>,
    /// The order of a quaternion's 4-vector (`col`, `quat`).
    order: ast::Order,
    /// The angles (symbols used in cos, sin, tan) with their finest denominators, and their
    /// built-in hypotheses, in force everywhere.
    angles: HashMap<String, num_bigint::BigInt>,
    angle_hyps: Vec<Rc<Hypothesis>>,
    defs: FxHashMap<String, Result<Site, String>>,
    /// The functions (`let R(q) = …`): the statement defining each.
    functions: FxHashMap<String, Result<usize, String>>,
    memo: RefCell<FxHashMap<usize, Result<Rc<Evaluated>, String>>>,
    busy: RefCell<Vec<usize>>,
    hyps: RefCell<FxHashMap<usize, Result<Rc<Hypothesis>, String>>>,
}

fn pattern_sites(p: &ast::Pattern, path: &mut Vec<usize>, out: &mut Vec<(String, Vec<usize>)>) {
    match p {
        ast::Pattern::Name(id) => out.push((id.name.clone(), path.clone())),
        ast::Pattern::Quat { scalar, vector, .. } => {
            for (step, part) in [(0, scalar), (1, vector)] {
                path.push(step);
                pattern_sites(part, path, out);
                path.pop();
            }
        }
        ast::Pattern::Vector { items, .. } => {
            for (k, it) in items.iter().enumerate() {
                path.push(2 + k);
                pattern_sites(it, path, out);
                path.pop();
            }
        }
    }
}

/// Follows a pattern path into a value, checking the kinds (and that a vector pattern has three
/// names).
fn destructure(v: &Val, path: &[usize], pattern_len: impl Fn(usize) -> usize) -> Result<Val, String> {
    let mut cur = v.clone();
    for (depth, &step) in path.iter().enumerate() {
        cur = match (step, cur.kind) {
            (0, Kind::Quaternion) => {
                Val { kind: Kind::Scalar, num: vec![cur.num[0].clone()], den: cur.den.clone() }
            }
            (1, Kind::Quaternion) => {
                Val { kind: Kind::Vector(3), num: cur.num[1..].to_vec(), den: cur.den.clone() }
            }
            (k, Kind::Vector(n)) if k >= 2 && k - 2 < n && pattern_len(depth) == n => {
                Val { kind: Kind::Scalar, num: vec![cur.num[k - 2].clone()], den: cur.den.clone() }
            }
            (_, kind) => return Err(format!("the pattern does not fit a value of kind {kind:?}")),
        };
    }
    Ok(cur)
}

/// The residual entries `a_num·b_den − b_num·a_den`.
/// The sides of an equation with a scalar read as the quaternion (s, 0) when the other side is a
/// quaternion (`i ∘ j ∘ k = −1`).
fn lift_sides(l: Val, r: Val) -> (Val, Val) {
    match (l.kind, r.kind) {
        (Kind::Scalar, Kind::Quaternion) => (l.into_quaternion(), r),
        (Kind::Quaternion, Kind::Scalar) => (l, r.into_quaternion()),
        _ => (l, r),
    }
}

fn residual(a: &Val, b: &Val) -> Vec<NPoly> {
    a.num.iter().zip(&b.num).map(|(x, y)| x.mul(&b.den).sub(&y.mul(&a.den))).collect()
}

impl<'f> Context<'f> {
    /// Prepares `file` (parsed from `source`) for re-checking. Errors of individual definitions
    /// (defined twice, a reserved name) are kept and reported when the name is used.
    pub fn new(file: &'f ast::File, source: &str) -> Result<Context<'f>, String> {
        if file.stmts.iter().any(|s| s.span.end as usize > source.len()) {
            return Err("the syntax tree does not belong to this source (a span is past its end)".into());
        }
        let stmts: Vec<&ast::Stmt> = file
            .stmts
            .iter()
            .map(|s| match &s.kind {
                ast::StmtKind::Erratum(e) => &e.reading,
                _ => s,
            })
            .collect();
        let labels = file
            .stmts
            .iter()
            .zip(&stmts)
            .map(|(s, r)| s.label.as_ref().or(r.label.as_ref()).map(|l| l.text.clone()))
            .collect();
        let mut symbols = rustc_hash::FxHashSet::default();
        let mut convention = None;
        let mut defs: FxHashMap<String, Result<Site, String>> = FxHashMap::default();
        let mut functions: FxHashMap<String, Result<usize, String>> = FxHashMap::default();
        for (i, s) in stmts.iter().enumerate() {
            let mut names = Vec::new();
            match &s.kind {
                ast::StmtKind::Function { name, .. } => {
                    let site = match functions.contains_key(&name.name) || eval::is_reserved(&name.name) {
                        true => Err(format!("the function `{}` is defined twice or is a builtin", name.name)),
                        false => Ok(i),
                    };
                    functions.insert(name.name.clone(), site);
                }
                ast::StmtKind::Symbols(ids) => symbols.extend(ids.iter().map(|id| id.name.clone())),
                // One per file; a second one that disagrees leaves ⊗ meaning nothing.
                ast::StmtKind::Convention(c) => {
                    convention = match convention {
                        None => Some(Ok(*c)),
                        Some(Ok(prev)) if prev == *c => Some(Ok(prev)),
                        _ => Some(Err(())),
                    }
                }
                ast::StmtKind::Let { pattern, .. } => pattern_sites(pattern, &mut Vec::new(), &mut names),
                ast::StmtKind::LetSuchThat { name, .. } => names.push((name.name.clone(), Vec::new())),
                _ => {}
            }
            for (name, path) in names {
                let site = if defs.contains_key(&name) {
                    Err(format!("`{name}` is defined twice"))
                } else {
                    Ok(Site { stmt: i, path })
                };
                defs.insert(name, site);
            }
        }
        let angles = trig::angles(file, &symbols);
        let mut names: Vec<&String> = angles.keys().collect();
        names.sort();
        let angle_hyps = names
            .into_iter()
            .map(|a| {
                let d = &angles[a];
                let (c, s) = trig::atoms(a, d);
                let sq = |n: &str| Val {
                    kind: Kind::Scalar,
                    num: vec![NPoly::var(n).mul(&NPoly::var(n))],
                    den: NPoly::one(),
                };
                let (c2, s2) = (sq(&c), sq(&s));
                Rc::new(Hypothesis {
                    label: trig::label(a, d),
                    lhs: Val { kind: Kind::Scalar, num: vec![c2.num[0].add(&s2.num[0])], den: NPoly::one() },
                    rhs: Val { kind: Kind::Scalar, num: vec![NPoly::one()], den: NPoly::one() },
                    generators: vec![trig::generator(a, d)],
                    divisors: Vec::new(),
                    ts: Vec::new(),
                })
            })
            .collect();
        Ok(Context {
            stmts,
            labels,
            symbols,
            // Stated or not, the order is scalar first unless the statement says `scalar-last`.
            convention: convention.and_then(Result::ok).and_then(|c: ast::Conventions| c.product),
            order: match convention.and_then(Result::ok).and_then(|c| c.order) {
                Some(ast::Order::ScalarLast) => ast::Order::ScalarLast,
                _ => ast::Order::ScalarFirst,
            },
            angles,
            angle_hyps,
            defs,
            functions,
            memo: RefCell::default(),
            busy: RefCell::default(),
            hyps: RefCell::default(),
        })
    }

    /// The value of the definition in statement `stmt` (its whole pattern's value).
    fn definition(&self, stmt: usize) -> Result<Rc<Evaluated>, String> {
        if let Some(done) = self.memo.borrow().get(&stmt) {
            return done.clone();
        }
        if self.busy.borrow().contains(&stmt) {
            return Err("a definition depends on itself".into());
        }
        self.busy.borrow_mut().push(stmt);
        let result = self.evaluate_definition(self.stmts[stmt]).map(Rc::new);
        self.busy.borrow_mut().retain(|&s| s != stmt);
        self.memo.borrow_mut().insert(stmt, result.clone());
        result
    }

    fn evaluate_definition(&self, s: &ast::Stmt) -> Result<Evaluated, String> {
        match &s.kind {
            ast::StmtKind::Let { chain, .. } => {
                let mut ev = Eval::new(self, None);
                let value = ev.expr(chain.first().ok_or("a `let` without a value")?)?;
                Ok(Evaluated { value, divisors: ev.divisors })
            }
            ast::StmtKind::LetSuchThat { name, lhs, rhs } => self.such_that(&name.name, lhs, rhs),
            _ => Err("not a definition".into()),
        }
    }

    /// `let R such that 𝐲 = R 𝐯`: R is the coefficient matrix of 𝐲, linear in the symbols of 𝐯.
    fn such_that(&self, name: &str, lhs: &ast::Expr, rhs: &ast::Expr) -> Result<Evaluated, String> {
        let ast::ExprKind::Binary { op: ast::BinOp::Juxt | ast::BinOp::Star, lhs: r, rhs: v, .. } = &rhs.kind
        else {
            return Err(format!("`let {name} such that` needs the form `𝐲 = {name} 𝐯`"));
        };
        if !matches!(&r.kind, ast::ExprKind::Name(n) if n.name == name) {
            return Err(format!("`let {name} such that` needs the form `𝐲 = {name} 𝐯`"));
        }
        let mut ev = Eval::new(self, None);
        let y = ev.expr(lhs)?;
        let v = ev.expr(v)?;
        let mut vars: Vec<Sym> = Vec::new();
        for p in &v.num {
            let syms = p.syms();
            let [x] = syms.as_slice() else {
                return Err("𝐯 must be a vector of distinct symbols".into());
            };
            if *p != NPoly::from_term(Monomial::from_factors([(*x, 1)]), Q::one())
                || vars.contains(x)
                || v.kind != Kind::Vector(3)
                || v.den != NPoly::one()
            {
                return Err("𝐯 must be a vector of distinct symbols".into());
            }
            vars.push(*x);
        }
        if y.kind != Kind::Vector(3) || vars.len() != 3 {
            return Err(format!("`let {name} such that 𝐲 = {name} 𝐯` needs vectors 𝐲 and 𝐯"));
        }
        if y.den.syms().iter().any(|n| vars.contains(n)) {
            return Err("the left side's denominator depends on 𝐯: the map is not linear".into());
        }
        let mut num = vec![NPoly::zero(); 9];
        for (row, p) in y.num.iter().enumerate() {
            for (m, c) in p.terms() {
                let m = m.factors();
                let hits: Vec<usize> =
                    m.iter().filter_map(|(n, _)| vars.iter().position(|w| w == n)).collect();
                let [col] = hits.as_slice() else {
                    return Err(format!("component {} is not linear in 𝐯", row + 1));
                };
                let rest: Vec<(Sym, u32)> =
                    m.iter().filter(|(n, e)| *n != vars[*col] || *e != 1).copied().collect();
                if rest.len() + 1 != m.len() {
                    return Err(format!("component {} has a power of a symbol of 𝐯", row + 1));
                }
                num[3 * row + col] =
                    num[3 * row + col].add(&NPoly::from_term(Monomial::from_factors(rest), c.clone()));
            }
        }
        Ok(Evaluated { value: Val { kind: Kind::Matrix(3, 3), num, den: y.den }, divisors: ev.divisors })
    }

    /// The hypotheses in force before statement `stmt`: `(statement, label)` in file order.
    fn in_force(&self, stmt: usize) -> Vec<(usize, String)> {
        (0..stmt)
            .filter(|&i| matches!(self.stmts[i].kind, ast::StmtKind::Assume { .. }))
            .filter_map(|i| Some((i, self.labels[i].clone()?)))
            .collect()
    }

    fn hypothesis(&self, stmt: usize, label: &str) -> Result<Rc<Hypothesis>, String> {
        if let Some(h) = self.hyps.borrow().get(&stmt) {
            return h.clone();
        }
        let result = (|| {
            let ast::StmtKind::Assume { lhs, rhs } = &self.stmts[stmt].kind else {
                return Err("not a hypothesis".to_string());
            };
            let mut ev = Eval::new(self, None);
            let (l, r) = lift_sides(ev.expr(lhs)?, ev.expr(rhs)?);
            if l.kind != r.kind {
                return Err(format!("the sides are a {:?} and a {:?}", l.kind, r.kind));
            }
            let mut generators: Vec<NPoly> = residual(&l, &r).into_iter().filter(|p| !p.is_zero()).collect();
            let mut ts = Vec::new();
            for d in &ev.divisors {
                let t = rabinowitsch_name(label, ts.len() + 1);
                generators.push(NPoly::var(&t).mul(d).sub(&NPoly::one()));
                ts.push((t, d.clone()));
            }
            Ok(Rc::new(Hypothesis {
                label: label.to_string(),
                lhs: l,
                rhs: r,
                generators,
                divisors: ev.divisors,
                ts,
            }))
        })()
        .map_err(|e| format!("hypothesis ({label}): {e}"));
        self.hyps.borrow_mut().insert(stmt, result.clone());
        result
    }

    /// The two sides of link `window` of statement `stmt` under `picks`, and the claim's divisors.
    pub fn link(
        &self,
        stmt: usize,
        window: usize,
        picks: &[usize],
    ) -> Result<(Val, Val, Vec<NPoly>), String> {
        let s = self.stmts.get(stmt).ok_or_else(|| format!("there is no statement {stmt}"))?;
        let chain = match &s.kind {
            ast::StmtKind::Claim(chain) | ast::StmtKind::Let { chain, .. } => chain,
            _ => return Err(format!("statement {stmt} is not a claim")),
        };
        let (Some(a), Some(b)) = (chain.get(window), chain.get(window + 1)) else {
            return Err(format!("statement {stmt} has no link {window}"));
        };
        let (na, nb) = (eval::count_chains(a), eval::count_chains(b));
        if picks.len() != na + nb {
            return Err(format!(
                "the link has {} unbracketed × chains, {} groupings given",
                na + nb,
                picks.len()
            ));
        }
        let mut ea = Eval::new(self, Some(&picks[..na]));
        let mut l = ea.expr(a)?;
        let mut eb = Eval::new(self, Some(&picks[na..]));
        let mut r = eb.expr(b)?;
        if l.kind != r.kind {
            if eval::is_zero_literal(b) {
                r = Val::zero(l.kind);
            } else if eval::is_zero_literal(a) {
                l = Val::zero(r.kind);
            } else {
                (l, r) = lift_sides(l, r);
                if l.kind != r.kind {
                    return Err(format!("the two sides are a {:?} and a {:?}", l.kind, r.kind));
                }
            }
        }
        let mut divisors = ea.divisors;
        for d in eb.divisors {
            if !divisors.contains(&d) {
                divisors.push(d);
            }
        }
        Ok((l, r, divisors))
    }

    /// Re-checks the verdict `claimed` for link `window` (`chain[window] = chain[window+1]`) of
    /// statement `stmt` (an index into the file's statements) under the grouping `picks` of its
    /// unbracketed × chains, against the hypotheses in force before it.
    pub fn check_link(
        &self,
        stmt: usize,
        window: usize,
        picks: &[usize],
        claimed: &Claimed,
        oracle: &mut dyn Oracle,
    ) -> Result<Certificate, String> {
        let (l, r, divisors) = self.link(stmt, window, picks)?;
        let res = residual(&l, &r);
        match claimed {
            Claimed::Holds => {
                if let Some((e, p)) = res.iter().enumerate().find(|(_, p)| !p.is_zero()) {
                    return Err(format!("not an identity: the residual of entry {e} is {p}"));
                }
                let vacuous = divisors.iter().any(NPoly::is_zero);
                Ok(Certificate::Identity { divisors, vacuous })
            }
            Claimed::HoldsUnder(labels) => {
                let in_force = self.in_force(stmt);
                let mut generators = Vec::new();
                for label in labels {
                    if let Some(h) = self.angle_hyps.iter().find(|h| h.label == *label) {
                        generators.extend(h.generators.iter().cloned());
                        continue;
                    }
                    let found: Vec<&(usize, String)> = in_force.iter().filter(|(_, l)| l == label).collect();
                    let [(i, _)] = found.as_slice() else {
                        return Err(format!(
                            "({label}) is not one hypothesis in force here ({} found)",
                            found.len()
                        ));
                    };
                    generators.extend(self.hypothesis(*i, label)?.generators.iter().cloned());
                }
                let mut entries = Vec::new();
                for (e, target) in res.iter().enumerate().filter(|(_, p)| !p.is_zero()) {
                    let cert = oracle
                        .prove(&generators, target)
                        .ok_or_else(|| format!("no certificate for entry {e}"))?;
                    verify(&generators, target, &cert).map_err(|m| format!("entry {e}: {m}"))?;
                    entries.push((e, cert));
                }
                Ok(Certificate::Ideal { divisors, entries })
            }
            Claimed::Fails { entry, point, radicand } => {
                let field = quad::Field::new(radicand.as_ref())?;
                self.check_point(stmt, &l, &r, &divisors, *entry, point, &field)
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn check_point(
        &self,
        stmt: usize,
        l: &Val,
        r: &Val,
        divisors: &[NPoly],
        entry: usize,
        point: &[(String, quad::Elem)],
        k: &quad::Field,
    ) -> Result<Certificate, String> {
        if entry >= l.kind.len() {
            return Err(format!("entry {entry} does not exist in a {:?}", l.kind));
        }
        let mut at: HashMap<String, quad::Elem> = HashMap::new();
        let atoms: HashSet<String> = self
            .angles
            .iter()
            .flat_map(|(a, d)| {
                let (c, s) = trig::atoms(a, d);
                [c, s]
            })
            .collect();
        for (name, x) in point {
            if (!self.symbols.contains(name) || self.angles.contains_key(name)) && !atoms.contains(name) {
                return Err(format!("`{name}` in the point is not a symbol"));
            }
            if at.insert(name.clone(), x.clone()).is_some() {
                return Err(format!("`{name}` is given twice in the point"));
            }
        }
        let mut hyps = self.angle_hyps.clone();
        for (i, label) in self.in_force(stmt) {
            hyps.push(self.hypothesis(i, &label)?);
        }
        // Every symbol mentioned must have a value (not only those that a zero would hide).
        let mut polys: Vec<&NPoly> = [l, r].iter().flat_map(|v| v.num.iter().chain([&v.den])).collect();
        polys.extend(divisors);
        for h in &hyps {
            polys.extend([&h.lhs, &h.rhs].iter().flat_map(|v| v.num.iter().chain([&v.den])));
            polys.extend(&h.divisors);
        }
        for name in polys.iter().flat_map(|p| p.names()) {
            if !at.contains_key(&*name) {
                return Err(format!("the point gives no value for `{name}`"));
            }
        }
        for h in &hyps {
            for (t, d) in &h.ts {
                let dv = d.eval_in(k, &at)?;
                let Some(inv) = k.recip(&dv) else {
                    return Err(format!("a divisor of ({}), {d}, is zero at the point", h.label));
                };
                at.insert(t.clone(), inv);
            }
            for g in &h.generators {
                if !g.eval_in(k, &at)?.is_zero() {
                    return Err(format!("the point is not on ({}): {g} is not zero there", h.label));
                }
            }
        }
        for d in divisors.iter().chain([&l.den, &r.den]) {
            if d.eval_in(k, &at)?.is_zero() {
                return Err(format!("the claim's divisor {d} is zero at the point"));
            }
        }
        let side = |v: &Val| -> Result<quad::Elem, String> {
            let den = k.recip(&v.den.eval_in(k, &at)?).ok_or("a side's denominator is zero at the point")?;
            Ok(k.mul(&v.num[entry].eval_in(k, &at)?, &den))
        };
        let (a, b) = (side(l)?, side(r)?);
        if a == b {
            return Err(format!("the two sides of entry {entry} agree at the point (both {})", k.show(&a)));
        }
        let mut shown: Vec<(String, String)> = at.iter().map(|(n, x)| (n.clone(), k.show(x))).collect();
        shown.sort();
        Ok(Certificate::Point { entry, point: shown, lhs: k.show(&a), rhs: k.show(&b) })
    }
}

impl Names for Context<'_> {
    fn convention(&self) -> Option<ast::Convention> {
        self.convention
    }

    fn order(&self) -> ast::Order {
        self.order
    }

    fn angle(&self, name: &str) -> Option<num_bigint::BigInt> {
        self.angles.get(name).cloned()
    }

    fn function(&self, name: &str) -> Option<Result<eval::FnSite<'_>, String>> {
        let site = self.functions.get(name)?;
        Some(site.clone().and_then(|i| {
            if self.symbols.contains(name) || self.defs.contains_key(name) {
                return Err(format!("`{name}` is a function and also a symbol or definition"));
            }
            let s = self.stmts[i];
            let ast::StmtKind::Function { params, body, .. } = &s.kind else {
                return Err("a function site that is not a function".into());
            };
            Ok(eval::FnSite { params, body, start: s.span.start, end: s.span.end })
        }))
    }

    fn lookup(&self, name: &str) -> Result<Lookup, String> {
        if eval::is_reserved(name) {
            return Err(format!("`{name}` is a builtin name"));
        }
        if self.angles.contains_key(name) {
            return Err(format!("`{name}` is an angle: it may appear only inside cos, sin and tan"));
        }
        match (self.symbols.contains(name), self.defs.get(name)) {
            (true, Some(_)) => Err(format!("`{name}` is both a symbol and a definition")),
            (true, None) => Ok(Lookup::Symbol),
            (false, None) => Err(format!("unknown name `{name}`")),
            (false, Some(Err(e))) => Err(e.clone()),
            (false, Some(Ok(site))) => {
                let whole = self.definition(site.stmt)?;
                if site.path.is_empty() {
                    return Ok(Lookup::Value(whole));
                }
                let ast::StmtKind::Let { pattern, .. } = &self.stmts[site.stmt].kind else {
                    return Err("a pattern outside a `let`".into());
                };
                let lens = pattern_lengths(pattern, &site.path);
                let value = destructure(&whole.value, &site.path, |d| lens[d])?;
                Ok(Lookup::Value(Rc::new(Evaluated { value, divisors: whole.divisors.clone() })))
            }
        }
    }
}

/// The number of items of the pattern at each depth along `path` (3 for a vector pattern of
/// three names; 0 where the step is not into a vector pattern).
fn pattern_lengths(p: &ast::Pattern, path: &[usize]) -> Vec<usize> {
    let mut out = Vec::new();
    let mut cur = p;
    for &step in path {
        match cur {
            ast::Pattern::Quat { scalar, vector, .. } => {
                out.push(0);
                cur = if step == 0 { scalar } else { vector };
            }
            ast::Pattern::Vector { items, .. } => {
                out.push(items.len());
                cur = &items[step - 2];
            }
            ast::Pattern::Name(_) => out.push(0),
        }
    }
    out
}
