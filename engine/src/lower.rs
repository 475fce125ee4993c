//! Syntax tree → typed expressions: resolves names, checks the kind of every operand, and picks
//! one reading of each unbracketed `×` chain.
//!
//! Every operation on the wrong kinds is an error at that span, never a guess: `q × x'` with `q` a
//! quaternion, `R x'` with `x'` a quaternion, a vector of two components. The messages quote the
//! user's text and say what would be meant instead.

// FxHash: names are short strings, hashed at every use; SipHash showed in the profile.
use rustc_hash::FxHashMap as HashMap;

use crate::algebra::{Rational, Var};
use crate::diag::{Diagnostic, Span};
use crate::limits::Limits;
use crate::syntax::ast::{BinOp, Expr, ExprKind, Order};
use crate::typed::{Id, Op, Program};
use crate::value::Shape;

mod chain;
mod diff;
pub mod entry;
pub mod func;
mod power;
pub mod promote;
pub mod shape;
pub mod trig;

pub use chain::{Grouping, catalan, chains, groupings, render_grouping};

/// Builtin constants: they cannot be declared or defined.
pub const CONSTANTS: &[(&str, &str)] = &[
    ("i", "the quaternion unit i"),
    ("j", "the quaternion unit j"),
    ("k", "the quaternion unit k"),
    ("I", "the 3×3 identity matrix (Iₙ is the n×n one)"),
];

/// Builtin functions with their arity and a one-line meaning (for errors and docs).
pub const FUNCTIONS: &[(&str, usize, &str)] = &[
    ("conj", 1, "the conjugate q̄ of a quaternion"),
    ("vec", 1, "the vector part of a quaternion"),
    ("scalar", 1, "the scalar part of a quaternion"),
    ("dot", 2, "the dot product of two vectors"),
    ("cross", 2, "the cross product of two vectors"),
    ("skew", 1, "the cross-product matrix [v]× of a vector"),
    ("transpose", 1, "the transpose of a matrix or vector"),
    ("norm2", 1, "the squared norm |x|² of a quaternion, vector or scalar"),
    ("inv", 1, "the inverse of a scalar or quaternion"),
    ("outer", 2, "the outer product a bᵀ of two vectors"),
    ("trace", 1, "the trace of a matrix"),
    ("det", 1, "the determinant of a 3×3 matrix"),
    (
        "col",
        1,
        "the 4-vector of a quaternion, in the file's order: (q0, q1, q2, q3) scalar first, (q1, q2, q3, q0) scalar last",
    ),
    ("quat", 1, "the quaternion of a 4-vector read in the file's order (the inverse of col)"),
    ("jacobian", 2, "the Jacobian ∂f/∂q of f by the entries of a vector or quaternion q"),
];

/// What a name stands for.
#[derive(Clone, Copy, Debug)]
pub enum Binding {
    /// A defined object or a symbol, lowered to this node.
    Node(Id),
    /// A definition that has errors: uses of it are not reported again.
    Poisoned,
}

/// Names in scope: symbols (with their polynomial variables) and definitions.
#[derive(Default)]
pub struct Env {
    /// `vars[i]` is the name of `Var(i)`.
    pub vars: Vec<String>,
    pub names: HashMap<String, Binding>,
    /// What `⊗` means here (the file's `convention` statement), if the file says.
    pub convention: Option<crate::syntax::ast::Convention>,
    /// The order of a quaternion's 4-vector form (`col`, `quat`): the file's, else scalar first.
    pub order: crate::syntax::ast::Order,
    /// The angles of the file (symbols used in cos, sin, tan) and their atoms.
    pub angles: HashMap<String, trig::Angle>,
    /// The file's functions (`let R(q) = …`); `None` for one whose definition has errors (its
    /// applications are not reported again).
    pub functions: HashMap<String, Option<std::rc::Rc<func::Function>>>,
    /// Where each name defined by `let` is defined (its statement's start): a function body may
    /// use only the definitions made before the function.
    pub let_at: HashMap<String, u32>,
}

impl Env {
    pub fn var_name(&self, v: Var) -> &str {
        &self.vars[v.0 as usize]
    }

    /// Names close to `name`, for "did you mean" hints: the same letters and digits with other
    /// primes, or one edit away.
    pub fn similar(&self, name: &str) -> Vec<String> {
        let strip = |s: &str| s.replace('\'', "");
        let mut out: Vec<String> = self
            .names
            .keys()
            .filter(|n| n.as_str() != name && (strip(n) == strip(name) || edit_distance(n, name) == 1))
            .cloned()
            .collect();
        out.sort();
        out.truncate(3);
        out
    }
}

fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut prev = row[0];
        row[0] = i;
        for j in 1..=b.len() {
            let cur = row[j];
            row[j] = (row[j] + 1).min(row[j - 1] + 1).min(prev + usize::from(a[i - 1] != b[j - 1]));
            prev = cur;
        }
    }
    row[b.len()]
}

/// Pre-order, left to right: the order in which [`Lowering::expr`] meets nodes.
pub fn visit(e: &Expr, f: &mut dyn FnMut(&Expr)) {
    f(e);
    e.for_each_child(|c| visit(c, f));
}

/// One lowering pass over expressions, with the groupings to use for the chains it meets.
pub struct Lowering<'a> {
    pub prog: &'a mut Program,
    pub env: &'a Env,
    pub source: &'a str,
    pub limits: &'a Limits,
    /// `picks[n]` is the grouping index of the n-th chain met.
    pub picks: &'a [usize],
    next_pick: usize,
    pub diags: Vec<Diagnostic>,
    /// Nonzero denominators this reading relies on: `(span, text)` of each divisor.
    pub divisors: Vec<(Span, Id)>,
    /// The parameters of the function body being expanded (empty outside one).
    scope: func::Scope,
    /// Syntax nodes of function bodies expanded so far (bounded by `max_expansion`).
    expanded: usize,
    /// The application written outside any function body that is being expanded.
    call_site: Option<Span>,
    /// `max_expansion` was reached (reported once).
    over_expansion: bool,
}

type L = Option<Id>;

impl<'a> Lowering<'a> {
    pub fn new(
        prog: &'a mut Program,
        env: &'a Env,
        source: &'a str,
        limits: &'a Limits,
        picks: &'a [usize],
    ) -> Lowering<'a> {
        Lowering {
            prog,
            env,
            source,
            limits,
            picks,
            next_pick: 0,
            diags: Vec::new(),
            divisors: Vec::new(),
            scope: func::Scope::default(),
            expanded: 0,
            call_site: None,
            over_expansion: false,
        }
    }

    fn text(&self, span: Span) -> &str {
        self.source.get(span.range()).unwrap_or("…")
    }

    fn err(&mut self, code: &'static str, span: Span, msg: String, label: &str) -> L {
        self.diags.push(Diagnostic::error(code, span, msg).with_label(label));
        None
    }

    fn shape(&self, id: Id) -> Shape {
        self.prog.shape(id)
    }

    fn node(&mut self, op: Op, shape: Shape, span: Span) -> Id {
        self.prog.add(op, shape, span)
    }

    /// "`q` is a quaternion" for messages.
    fn describe(&self, e: &Expr, id: Id) -> String {
        format!("`{}` is {}", self.text(e.span), self.shape(id).article())
    }

    pub fn expr(&mut self, e: &Expr) -> L {
        let span = e.span;
        match &e.kind {
            ExprKind::Num(text) => {
                // `n/d` is a vulgar fraction as the lexer spells it (`½` is `1/2`).
                let parsed = match text.split_once('/') {
                    Some((n, d)) => Rational::parse_decimal(n)
                        .zip(Rational::parse_decimal(d))
                        .and_then(|(n, d)| n.checked_div(&d)),
                    None => Rational::parse_decimal(text),
                };
                let Some(c) = parsed else {
                    return self.err("syntax", span, format!("`{text}` is not a number"), "here");
                };
                Some(self.node(Op::Const(c), Shape::Scalar, span))
            }
            ExprKind::Name(id) => self.name(&id.name, span),
            ExprKind::Paren(a) => self.expr(a),
            ExprKind::Neg(a) => {
                let a = self.expr(a)?;
                let s = self.shape(a);
                Some(self.node(Op::Neg(a), s, span))
            }
            ExprKind::Binary { op: BinOp::Juxt, lhs, rhs, .. } if shape::looks_like_entry(lhs, rhs) => {
                self.entry_written_as_call(lhs, rhs, span)
            }
            ExprKind::Binary { op, op_span, lhs, rhs } => {
                let (l, r) = (self.expr(lhs), self.expr(rhs));
                self.binary(*op, *op_span, span, (lhs, l?), (rhs, r?))
            }
            ExprKind::CrossChain { items, op_spans } => self.chain(items, op_spans),
            ExprKind::Call { func, args } => self.call(&func.name, func.span, args, span),
            ExprKind::Tuple(items) => self.tuple(items, span),
            ExprKind::VecLit(items) => self.vector_literal(items, span),
            ExprKind::MatLit(rows) => self.matrix_literal(rows, span),
            ExprKind::Pow { base, exp, exp_span } => self.pow(base, *exp, *exp_span, span),
            ExprKind::Transpose(a) => {
                let id = self.expr(a)?;
                let s = match self.shape(id).dims() {
                    Some((r, c)) if self.shape(id).is_array() => Shape::of_dims(c, r),
                    _ => {
                        let d = self.describe(a, id);
                        return self.err(
                            "type",
                            span,
                            format!("ᵀ transposes a matrix or vector; {d}"),
                            "no transpose",
                        );
                    }
                };
                Some(self.node(Op::Transpose(id), s, span))
            }
            ExprKind::Conj(a) => {
                let id = self.expr(a)?;
                match self.shape(id) {
                    Shape::Quaternion => Some(self.node(Op::Conj(id), Shape::Quaternion, span)),
                    Shape::Scalar => Some(id),
                    _ => {
                        let d = self.describe(a, id);
                        self.err(
                            "type",
                            span,
                            format!("the bar conjugates a quaternion; {d}"),
                            "not a quaternion",
                        )
                    }
                }
            }
            ExprKind::Index { base, index, index_span } => self.index(base, index, *index_span, span),
            ExprKind::Diff { expr, wrt, notation } => self.diff(expr, wrt, *notation, span),
            ExprKind::Abs(_) => self.err(
                "type",
                span,
                format!(
                    "`{}` is not a polynomial: write it squared, `|…|²`, or use norm2(…)",
                    self.text(span)
                ),
                "a norm needs an even power",
            ),
        }
    }

    fn scalars(&mut self, items: &[Expr], what: &str) -> Option<Vec<Id>> {
        let mut ids = Vec::with_capacity(items.len());
        let mut ok = true;
        for it in items {
            match self.expr(it) {
                Some(id) if self.shape(id) == Shape::Scalar => ids.push(id),
                Some(id) => {
                    let d = self.describe(it, id);
                    self.err("type", it.span, format!("{what} must be a scalar; {d}"), "not a scalar");
                    ok = false;
                }
                None => ok = false,
            }
        }
        ok.then_some(ids)
    }

    fn name(&mut self, name: &str, span: Span) -> L {
        // A parameter of the function body being expanded hides every other meaning.
        if let Some(&id) = self.scope.names.get(name) {
            return Some(id);
        }
        match name {
            "i" => return Some(self.node(Op::Unit(1), Shape::Quaternion, span)),
            "j" => return Some(self.node(Op::Unit(2), Shape::Quaternion, span)),
            "k" => return Some(self.node(Op::Unit(3), Shape::Quaternion, span)),
            _ if shape::identity_size(name).is_some() => return self.identity(name, span),
            _ => {}
        }
        if let Some(angle) = self.env.angles.get(name) {
            self.diags.push(trig::angle_as_variable(name, span, angle));
            return None;
        }
        if self.env.functions.contains_key(name) {
            return self.function_as_value(name, span);
        }
        if self.later_definition(name, span).is_some() {
            return None;
        }
        match self.env.names.get(name) {
            Some(Binding::Node(id)) => {
                let id = *id;
                self.subscript_ambiguity(name, span)?;
                Some(id)
            }
            Some(Binding::Poisoned) => None,
            None => {
                if let Some(entry) = self.subscripted(name, span) {
                    return entry;
                }
                let mut d = Diagnostic::error("name", span, format!("unknown name `{name}`"))
                    .with_label("not declared or defined");
                let known = |n: &str| self.env.names.contains_key(n);
                let readings = crate::syntax::juxtapose::readings(name, &known, 3);
                let similar = self.env.similar(name);
                if readings.len() > 1 {
                    let list: Vec<String> = readings.iter().map(|r| format!("`{}`", r.join(" "))).collect();
                    d = d.with_note(format!(
                        "it reads as declared names side by side in more than one way: {}; put spaces \
                         between the names",
                        list.join(" or ")
                    ));
                } else if !similar.is_empty() {
                    let list: Vec<String> = similar.iter().map(|s| format!("`{s}`")).collect();
                    d = d.with_note(format!("did you mean {}?", list.join(" or ")));
                } else {
                    d = d.with_note("declare it with `symbols …` or define it with `let …`");
                }
                self.diags.push(d);
                None
            }
        }
    }

    fn binary(
        &mut self,
        op: BinOp,
        op_span: Span,
        span: Span,
        (le, l): (&Expr, Id),
        (re, r): (&Expr, Id),
    ) -> L {
        use Shape::*;
        let (ls, rs) = (self.shape(l), self.shape(r));
        match op {
            BinOp::Add | BinOp::Sub => self.sum(op, op_span, span, (le, l), (re, r)),
            BinOp::Otimes if self.env.convention.is_none() => {
                let d = Diagnostic::error(
                    "convention",
                    op_span,
                    "`⊗` is used, but the file states no convention",
                )
                .with_label("Hamilton's product or the JPL product?")
                .with_note(
                    "texts differ: write `convention hamilton` (q ⊗ p = q ∘ p, as Solà) or `convention jpl` \
                         (q ⊗ p = p ∘ q, as Trawny and Roumeliotis) once in the file",
                );
                self.diags.push(d);
                None
            }
            BinOp::Juxt | BinOp::Star | BinOp::Compose | BinOp::Otimes => {
                self.product(op, op_span, span, (le, l), (re, r))
            }
            BinOp::Dot => {
                if !matches!((ls, rs), (Vector(m), Vector(n)) if m == n) {
                    let d = Diagnostic::error(
                        "type",
                        op_span,
                        format!(
                            "the dot product needs two vectors of one length, not {} and {}",
                            ls.article(),
                            rs.article()
                        ),
                    )
                    .with_label(format!("{ls} • {rs}"))
                    .with_secondary(le.span, self.describe(le, l))
                    .with_secondary(re.span, self.describe(re, r));
                    let d = if (ls, rs) == (Scalar, Scalar) {
                        d.with_note("`·` and `•` are the dot product; multiply scalars with `*` or by juxtaposition (`a b`)")
                    } else {
                        d
                    };
                    self.diags.push(d);
                    return None;
                }
                Some(self.node(Op::Dot(l, r), Scalar, span))
            }
            BinOp::Cross => self.cross((le, l), (re, r), op_span, span),
            BinOp::Div => {
                if rs != Scalar {
                    let d = self.describe(re, r);
                    return self.err(
                        "type",
                        op_span,
                        format!("division is by a scalar; {d}"),
                        "not a scalar divisor",
                    );
                }
                if matches!(ls, Row(_)) {
                    let d = self.describe(le, l);
                    return self.err("type", op_span, format!("cannot divide a row vector; {d}"), "here");
                }
                self.divisors.push((re.span, r));
                Some(self.node(Op::Div(l, r), ls, span))
            }
        }
    }

    /// `a + b`, `a − b`: of one shape, or a scalar and a quaternion (the scalar promoted).
    fn sum(&mut self, op: BinOp, op_span: Span, span: Span, (le, l): (&Expr, Id), (re, r): (&Expr, Id)) -> L {
        use Shape::*;
        let (ls, rs) = (self.shape(l), self.shape(r));
        let sym = op.symbol();
        // A scalar added to a quaternion is the real quaternion (s, 0), as in (A.3).
        if matches!((ls, rs), (Scalar, Quaternion) | (Quaternion, Scalar)) {
            let (l, r) = promote::sides(self.prog, (l, le.span), (r, re.span));
            let op = if op == BinOp::Add { Op::Add(l, r) } else { Op::Sub(l, r) };
            return Some(self.node(op, Quaternion, span));
        }
        if ls != rs {
            let mut d = Diagnostic::error(
                "type",
                op_span,
                format!(
                    "cannot {} {} and {}",
                    if op == BinOp::Add { "add" } else { "subtract" },
                    ls.article(),
                    rs.article()
                ),
            )
            .with_label(format!("{ls} {sym} {rs}"))
            .with_secondary(le.span, self.describe(le, l))
            .with_secondary(re.span, self.describe(re, r));
            if matches!((ls, rs), (Quaternion, Shape::VEC3) | (Shape::VEC3, Quaternion)) {
                d = d.with_note("write (0, v) for the pure quaternion of a vector v");
            }
            if matches!((ls, rs), (Quaternion, Vector(4)) | (Vector(4), Quaternion)) {
                d = d.with_note(shape::COL_NOTE);
            }
            self.diags.push(d);
            return None;
        }
        let op = if op == BinOp::Add { Op::Add(l, r) } else { Op::Sub(l, r) };
        Some(self.node(op, ls, span))
    }

    /// Juxtaposition, `*`, `∘` and `⊗`: scalar multiples, Hamilton (or JPL) products, and products
    /// of arrays whose sizes agree; anything else is an error that says what would be meant.
    fn product(
        &mut self,
        op: BinOp,
        op_span: Span,
        span: Span,
        (le, l): (&Expr, Id),
        (re, r): (&Expr, Id),
    ) -> L {
        use Shape::*;
        let (ls, rs) = (self.shape(l), self.shape(r));
        let sym = op.symbol();
        let jpl = op == BinOp::Otimes && self.env.convention == Some(crate::syntax::ast::Convention::Jpl);
        let product = match (ls, rs) {
            // `∘` and `⊗` expect quaternions: a scalar operand is the quaternion (s, 0).
            // The JPL product negates the cross term: q ⊗ p = p ∘ q.
            (Scalar | Quaternion, Scalar | Quaternion) if matches!(op, BinOp::Compose | BinOp::Otimes) => {
                let l = promote::as_quaternion(self.prog, l, le.span);
                let r = promote::as_quaternion(self.prog, r, re.span);
                let (l, r) = if jpl { (r, l) } else { (l, r) };
                Some((Op::Hamilton(l, r), Quaternion))
            }
            (Quaternion, Quaternion) => Some((Op::Hamilton(l, r), Quaternion)),
            _ if matches!(op, BinOp::Compose | BinOp::Otimes) => None,
            (Scalar, s) => Some((Op::Scale(l, r), s)),
            (s, Scalar) => Some((Op::Scale(r, l), s)),
            (a, b) if a.is_array() && b.is_array() => {
                let ((ar, ac), (br, bc)) = (a.dims()?, b.dims()?);
                if ac == br {
                    if !self.within_entries((ar as u64).saturating_mul(bc as u64), span, "this product") {
                        return None;
                    }
                    Some((Op::MatMul(l, r), Shape::of_dims(ar, bc)))
                } else {
                    None
                }
            }
            _ => None,
        };
        if let Some((op, shape)) = product {
            return Some(self.node(op, shape, span));
        }
        let what =
            if op == BinOp::Juxt { "a product (juxtaposition)".to_string() } else { format!("`{sym}`") };
        let mut d = Diagnostic::error(
            "type",
            if op == BinOp::Juxt { span } else { op_span },
            format!("{what} of {} and {} is not defined", ls.article(), rs.article()),
        )
        .with_label(format!("{ls} {} {rs}", if op == BinOp::Juxt { "·" } else { sym }))
        .with_secondary(le.span, self.describe(le, l))
        .with_secondary(re.span, self.describe(re, r));
        d = match (op, ls, rs) {
            (BinOp::Compose, _, _) => d.with_note("∘ is the Hamilton product of two quaternions; write (0, v) for the pure quaternion of a vector v"),
            (BinOp::Otimes, _, _) => d.with_note("⊗ is the quaternion product of the file's convention; write (0, v) for the pure quaternion of a vector v"),
            (_, Vector(_), Vector(_)) => d.with_note("write • for the dot product or × for the cross product"),
            (_, Matrix(_, 4), Quaternion) | (_, Row(4), Quaternion) => d.with_note(shape::COL_NOTE),
            (_, Matrix(..), Quaternion) => d.with_note("a matrix acts on vectors: apply it to the vector part, (0, R vec(x))"),
            (_, a, b) if a.is_array() && b.is_array() => {
                let (a, b) = (a.dims().unwrap_or((1, 1)), b.dims().unwrap_or((1, 1)));
                d.with_note(format!(
                    "a product of arrays needs the columns of the left ({}) to match the rows of the right ({})",
                    a.1, b.0
                ))
            }
            _ => d,
        };
        self.diags.push(d);
        None
    }

    fn tuple(&mut self, items: &[Expr], span: Span) -> L {
        if items.len() != 2 {
            return self.err(
                "type",
                span,
                format!("a quaternion is written (scalar, vector); this tuple has {} parts", items.len()),
                "expected (s, v)",
            );
        }
        let (s, v) = (self.expr(&items[0]), self.expr(&items[1]));
        let (s, v) = (s?, v?);
        if self.shape(s) != Shape::Scalar || self.shape(v) != Shape::VEC3 {
            let (ds, dv) = (self.describe(&items[0], s), self.describe(&items[1], v));
            return self.err(
                "type",
                span,
                format!("a quaternion is written (scalar, vector): {ds}, {dv}"),
                "expected (s, v)",
            );
        }
        Some(self.node(Op::MakeQuat(s, v), Shape::Quaternion, span))
    }

    fn call(&mut self, func: &str, func_span: Span, args: &[Expr], span: Span) -> L {
        if let Some(f) = self.env.functions.get(func) {
            let f = f.clone()?;
            return self.apply(&f, args, span);
        }
        if trig::is_trig(func) {
            return self.trig(func, args, span);
        }
        let Some(&(_, arity, meaning)) = FUNCTIONS.iter().find(|f| f.0 == func) else {
            // A function whose definition did not parse: reported there.
            if matches!(self.env.names.get(func), Some(Binding::Poisoned)) {
                return None;
            }
            return self.err(
                "name",
                func_span,
                format!("unknown function `{func}`"),
                "not a builtin function",
            );
        };
        if args.len() != arity {
            return self.err(
                "type",
                span,
                format!(
                    "`{func}` takes {arity} argument{} ({meaning}), not {}",
                    if arity == 1 { "" } else { "s" },
                    args.len()
                ),
                "wrong number of arguments",
            );
        }
        let ids: Vec<L> = args.iter().map(|a| self.expr(a)).collect();
        let mut ids: Vec<Id> = ids.into_iter().collect::<Option<_>>()?;
        // These expect a quaternion: a scalar argument is the quaternion (s, 0).
        if matches!(func, "conj" | "vec" | "scalar") {
            ids[0] = promote::as_quaternion(self.prog, ids[0], args[0].span);
        }
        let shapes: Vec<Shape> = ids.iter().map(|&i| self.shape(i)).collect();
        use Shape::*;
        let result = match (func, shapes.as_slice()) {
            ("conj", [Quaternion]) => Some((Op::Conj(ids[0]), Quaternion)),
            ("vec", [Quaternion]) => Some((Op::VecPart(ids[0]), Shape::VEC3)),
            ("scalar", [Quaternion]) => Some((Op::ScalarPart(ids[0]), Scalar)),
            ("dot", [Vector(m), Vector(n)]) if m == n => Some((Op::Dot(ids[0], ids[1]), Scalar)),
            ("cross", [Shape::VEC3, Shape::VEC3]) => Some((Op::Cross(ids[0], ids[1]), Shape::VEC3)),
            ("skew", [Shape::VEC3]) => Some((Op::Skew(ids[0]), Shape::MAT3)),
            ("transpose", [a]) if a.is_array() => {
                let (r, c) = a.dims().unwrap_or((1, 1));
                Some((Op::Transpose(ids[0]), Shape::of_dims(c, r)))
            }
            ("norm2", [Scalar | Vector(_) | Quaternion | Row(_)]) => Some((Op::Norm2(ids[0]), Scalar)),
            ("inv", [Scalar | Quaternion]) => {
                self.divisors.push((args[0].span, ids[0]));
                Some((Op::Inverse(ids[0]), shapes[0]))
            }
            ("outer", [Vector(m), Vector(n)]) => {
                if !self.within_entries(u64::from(*m) * u64::from(*n), span, "this outer product") {
                    return None;
                }
                let t = self.node(Op::Transpose(ids[1]), Row(*n), args[1].span);
                Some((Op::MatMul(ids[0], t), Shape::of_dims(*m as usize, *n as usize)))
            }
            ("trace", [Matrix(r, c)]) if r == c => Some((Op::Trace(ids[0]), Scalar)),
            ("det", [Shape::MAT3]) => Some((Op::Det(ids[0]), Scalar)),
            ("col", [Quaternion]) if self.env.order == Order::ScalarFirst => {
                Some((Op::Column(ids[0]), Vector(4)))
            }
            // Scalar last: (q1, q2, q3, q0).
            ("col", [Quaternion]) => {
                let entries = [1, 2, 3, 0].map(|k| self.node(Op::Component(ids[0], k), Scalar, args[0].span));
                Some((Op::MakeVec(entries.to_vec()), Vector(4)))
            }
            // The inverse of col: the scalar is entry 0 (scalar first) or 3 (scalar last).
            ("quat", [Vector(4)]) => {
                let (s, v) = match self.env.order {
                    Order::ScalarFirst => (0, [1, 2, 3]),
                    Order::ScalarLast => (3, [0, 1, 2]),
                };
                let at = args[0].span;
                let s = self.node(Op::Component(ids[0], s), Scalar, at);
                let v = v.map(|k| self.node(Op::Component(ids[0], k), Scalar, at));
                let v = self.node(Op::MakeVec(v.to_vec()), Shape::VEC3, at);
                Some((Op::MakeQuat(s, v), Quaternion))
            }
            _ => None,
        };
        match result {
            Some((op, shape)) => Some(self.node(op, shape, span)),
            None => {
                let got: Vec<String> = args.iter().zip(&ids).map(|(a, &i)| self.describe(a, i)).collect();
                self.err(
                    "type",
                    span,
                    format!("`{func}` is {meaning}; {}", got.join(", ")),
                    "wrong kind of argument",
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn catalan_counts_groupings() {
        for n in 1..7 {
            assert_eq!(groupings(0, n).len(), catalan(n), "n = {n}");
        }
        assert_eq!(catalan(3), 2);
        assert_eq!(catalan(4), 5);
    }

    #[test]
    fn groupings_render_left_nested_first() {
        let items = ["a", "b", "c"];
        let r: Vec<String> = groupings(0, 3).iter().map(|g| render_grouping(g, &items, true)).collect();
        assert_eq!(r, ["(a × b) × c", "a × (b × c)"]);
    }

    #[test]
    fn edit_distance_is_levenshtein() {
        assert_eq!(edit_distance("x0", "x'0"), 1);
        assert_eq!(edit_distance("abc", "abc"), 0);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}
