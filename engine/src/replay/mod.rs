//! The replay of a derivation file: the one place where the whole pipeline runs, top to bottom.
//!
//! ```text
//! parse ─▶ declare symbols ─▶ order definitions ─▶ lower definitions ─▶ for each statement:
//!     hypothesis → generators;  claim link → readings → values → residuals → verdict
//!     erratum → evidence against the printed form + the verdict of the reading
//! ```
//!
//! Definitions (`let`) are items, visible in the whole file (the annex names R in (A.5) and gives
//! it in (A.38)); hypotheses are in force from where they are stated on; symbols are declared in
//! file order, which is also the variable order of the polynomials (the first symbol is the
//! largest, so `q0²` is what (A.4) rewrites).

use std::collections::HashMap;
use std::rc::Rc;

use crate::algebra::{Poly, Rational, Var};
use crate::check::{Checker, Consistency, Hypothesis, Verdict};
use crate::diag::{Diagnostic, Severity, Span};
use crate::limits::Limits;
use crate::lower::{self, Binding, Env, Lowering};
use crate::syntax::{self, ast};
use crate::typed::{EvalError, Id, Op, Program};
use crate::value::{Bounds, Shape, Value};

mod claims;
mod errata;
mod functions;
mod resolve;

use errata::reading_text;
use resolve::{broken_definitions, pattern_names};

/// The outcome of replaying one derivation file.
pub struct Replay {
    pub file_name: String,
    /// The syntax tree: `file.stmts[i]` is the statement of `items[i]`.
    pub file: ast::File,
    pub source: String,
    pub items: Vec<Item>,
    /// Every error and warning of the file, in source order (erratum evidence is not here).
    pub diagnostics: Vec<Diagnostic>,
    /// `vars[i]` names `Var(i)`.
    pub vars: Vec<String>,
    pub(crate) prog: Program,
    pub(crate) env: Env,
    pub(crate) hypotheses: Vec<Hypothesis>,
    pub(crate) limits: Limits,
}

/// One statement of the file and what became of it.
pub struct Item {
    pub label: Option<String>,
    pub span: Span,
    pub kind: ItemKind,
    /// The checked links of the statement (for an erratum, of its reading).
    pub links: Vec<Link>,
    pub erratum: Option<ErratumReport>,
    /// The statement had errors (reported in [`Replay::diagnostics`]) and was not fully checked.
    pub has_errors: bool,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ItemKind {
    Prose(String),
    Symbols(Vec<String>),
    /// `let …`: the names it defines (its chain links, if any, are claims).
    Definition(Vec<String>),
    Hypothesis,
    Claim,
    /// `convention …`: what `⊗` means in the file, and the order of a quaternion's 4-vector.
    Convention(ast::Conventions),
}

/// One link `lhs = rhs` of a claim.
pub struct Link {
    /// Which link of the statement's chain this is: `chain[window] = chain[window + 1]`.
    pub window: usize,
    pub lhs_span: Span,
    pub rhs_span: Span,
    /// The worst verdict over all readings.
    pub verdict: Verdict,
    /// Unbracketed `×` chains in the link, and whether their groupings agree.
    pub chains: Vec<ChainReport>,
    /// One verdict per reading, when there is more than one.
    pub readings: Vec<(String, Verdict)>,
    /// The grouping picked for each unbracketed × chain, per reading (one entry per reading
    /// checked, in the order of `readings`; one entry when there is a single reading).
    pub picks: Vec<Vec<usize>>,
    /// Some *holds under* needed the real argument of a vanishing sum of squares.
    pub over_reals: bool,
    /// The independent checker's certificate for each reading's verdict (in the order of
    /// `picks`), `None` for an undecided one ([`crate::certify`]).
    pub certificates: Vec<Option<crate::recheck::Certificate>>,
    /// Denominators the claim divides by, which must not vanish (`|q|² ≠ 0`).
    pub side_conditions: Vec<String>,
    /// The values compared (first reading): what the docs show as the expanded entries.
    pub values: Option<(Rc<Value>, Rc<Value>)>,
    /// The typed nodes of the two sides (first reading), for code generation as written.
    pub nodes: Option<(Id, Id)>,
}

/// An unbracketed chain `a × b × c` and its readings.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ChainReport {
    pub span: Span,
    pub text: String,
    pub groupings: Vec<String>,
    /// All groupings give the same value, identically.
    pub agree: bool,
}

/// What was found against the printed form of an erratum.
pub struct ErratumReport {
    pub printed: String,
    /// The reading in force, as written (without its label).
    pub reading: String,
    pub printed_span: Span,
    pub reason: String,
    /// Why the printed form cannot be taken as written: syntax, name and type errors, ambiguous
    /// chains, failing links. Empty means the erratum is not confirmed.
    pub evidence: Vec<Evidence>,
}

#[derive(Clone, Debug)]
pub enum Evidence {
    Diagnostic(Diagnostic),
    Ambiguous(ChainReport),
    Fails { link: usize, verdict: Verdict },
}

impl ErratumReport {
    pub fn confirmed(&self) -> bool {
        !self.evidence.is_empty()
    }
}

/// Tallies for the summary line.
#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Summary {
    pub claims: usize,
    pub holds: usize,
    pub holds_under: usize,
    pub fails: usize,
    pub undecided: usize,
    pub errata: usize,
    pub errors: usize,
    pub warnings: usize,
}

impl Replay {
    pub fn summary(&self) -> Summary {
        let mut s = Summary::default();
        for item in &self.items {
            if item.erratum.is_some() {
                s.errata += 1;
            }
            for link in &item.links {
                s.claims += 1;
                match link.verdict {
                    Verdict::Holds => s.holds += 1,
                    Verdict::HoldsUnder(_) => s.holds_under += 1,
                    Verdict::Fails(_) => s.fails += 1,
                    Verdict::Undecided(_) => s.undecided += 1,
                }
            }
        }
        s.errors = self.diagnostics.iter().filter(|d| d.severity == Severity::Error).count();
        s.warnings = self.diagnostics.iter().filter(|d| d.severity == Severity::Warning).count();
        s
    }

    /// Every claim holds (possibly under hypotheses) and the file has no errors.
    ///
    /// A file that states no claim verifies nothing, so it is not *verified* either.
    pub fn verified(&self) -> bool {
        let s = self.summary();
        s.claims > 0 && s.errors == 0 && s.fails == 0 && s.undecided == 0
    }

    pub fn item(&self, label: &str) -> Option<&Item> {
        self.items.iter().find(|i| i.label.as_deref() == Some(label))
    }

    pub fn text(&self, span: Span) -> &str {
        self.source.get(span.range()).unwrap_or("")
    }

    pub fn var_name(&self, v: Var) -> &str {
        &self.vars[v.0 as usize]
    }

    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    pub fn hypotheses(&self) -> &[Hypothesis] {
        &self.hypotheses
    }

    /// The value of a defined name or symbol.
    pub fn value_of(&mut self, name: &str) -> Option<Rc<Value>> {
        match self.env.names.get(name)? {
            Binding::Node(id) => {
                let id = *id;
                self.prog.eval(id, bounds(&self.limits)).ok()
            }
            Binding::Poisoned => None,
        }
    }

    /// The typed node bound to a name.
    pub fn node_of(&self, name: &str) -> Option<(Id, Shape)> {
        match self.env.names.get(name)? {
            Binding::Node(id) => Some((*id, self.prog.shape(*id))),
            Binding::Poisoned => None,
        }
    }

    /// If `name` is bound to a value whose entries are distinct symbols (such as
    /// `q = (q0, ⟨q1 q2 q3⟩)`), those symbols in entry order.
    pub fn symbols_of(&mut self, name: &str) -> Option<Vec<Var>> {
        let v = self.value_of(name)?;
        if !v.has_unit_den() {
            return None;
        }
        let mut vars = Vec::new();
        for p in &v.num {
            let vs = p.vars();
            let [x] = vs.as_slice() else { return None };
            if *p != Poly::var(*x) || vars.contains(x) {
                return None;
            }
            vars.push(*x);
        }
        Some(vars)
    }

    /// Names that are defined or declared, sorted.
    pub fn names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.env.names.keys().cloned().collect();
        v.sort();
        v
    }
}

fn bounds(limits: &Limits) -> Bounds {
    limits.bounds()
}

/// The verdict of a claim that a focused replay did not check.
pub const NOT_CHECKED: &str = "not checked: this replay checked only the claims a kernel is built from";

/// The replay without the independent re-check of its verdicts: [`crate::replay_focused`] runs
/// [`crate::certify`] after it, and the benches measure what the re-check costs with it
/// (`benches/engine.rs`). Nothing that reports a verdict may use it alone.
#[doc(hidden)]
pub fn replay_unchecked(file_name: &str, source: &str, limits: &Limits, focus: Option<&[String]>) -> Replay {
    let mut r = Replayer {
        source,
        limits,
        prog: Program::default(),
        env: Env::default(),
        checker: Checker::with_limits(limits.max_groebner_steps, limits.max_hypotheses, 0),
        diags: Vec::new(),
        items: Vec::new(),
        checking: true,
        skeletons: HashMap::new(),
    };
    // Every computation of this replay charges the file's allowance; the re-check after it
    // has bounds of its own.
    let _work = crate::work::FileScope::new(limits.max_file_work);
    if source.len() > limits.max_file_bytes {
        r.diags.push(
            Diagnostic::error(
                "limit",
                Span::new(0, 0),
                format!(
                    "the file has {} bytes, more than the limit `max_file_bytes` = {}",
                    source.len(),
                    limits.max_file_bytes
                ),
            )
            .with_note(Limits::how_to_raise("max_file_bytes")),
        );
        return r.finish(file_name, ast::File::default());
    }
    let (mut file, parse_diags) = syntax::parse(source, limits);
    let broken = broken_definitions(source, &parse_diags);
    let declared = syntax::juxtapose::declared_names(&file, &broken);
    syntax::juxtapose::split_names(&mut file, source, &declared);
    r.diags.extend(parse_diags);
    r.declare_symbols(&file);
    r.convention(&file);
    r.functions(&file);
    r.define(&file);
    // A definition that did not parse is reported once, not again at every use.
    for name in broken {
        r.env.names.entry(name).or_insert(Binding::Poisoned);
    }
    for stmt in &file.stmts {
        r.checking = focus.is_none_or(|f| stmt.label.as_ref().is_some_and(|l| f.contains(&l.text)));
        let item = r.statement(stmt);
        r.items.push(item);
    }
    r.finish(file_name, file)
}

struct Replayer<'s> {
    source: &'s str,
    limits: &'s Limits,
    prog: Program,
    env: Env,
    checker: Checker,
    diags: Vec<Diagnostic>,
    items: Vec<Item>,
    /// Whether the claims of the current statement are checked (see [`crate::replay_focused`]).
    checking: bool,
    /// The first name of each look-alike skeleton declared or defined so far.
    skeletons: HashMap<String, (String, Span)>,
}

/// A definition site: the statement and which part of its pattern a name is.
struct Def<'f> {
    stmt: &'f ast::Stmt,
    names: Vec<String>,
}

impl<'s> Replayer<'s> {
    fn finish(mut self, file_name: &str, file: ast::File) -> Replay {
        self.diags.sort_by_key(|d| (d.span.start, d.span.end));
        self.diags.dedup();
        Replay {
            file_name: file_name.to_string(),
            file,
            source: self.source.to_string(),
            items: self.items,
            diagnostics: self.diags,
            vars: self.env.vars.clone(),
            prog: self.prog,
            hypotheses: self.checker.hypotheses().to_vec(),
            env: self.env,
            limits: self.limits.clone(),
        }
    }

    fn text(&self, span: Span) -> &'s str {
        self.source.get(span.range()).unwrap_or("")
    }

    fn bounds(&self) -> Bounds {
        bounds(self.limits)
    }

    fn statement(&mut self, stmt: &ast::Stmt) -> Item {
        let label = stmt.label.as_ref().map(|l| l.text.clone());
        let errors_before = self.diags.iter().filter(|d| d.is_error()).count();
        let mut item = Item {
            label,
            span: stmt.span,
            kind: ItemKind::Claim,
            links: Vec::new(),
            erratum: None,
            has_errors: false,
        };
        match &stmt.kind {
            ast::StmtKind::Prose(t) => item.kind = ItemKind::Prose(t.clone()),
            ast::StmtKind::Symbols(ids) => {
                item.kind = ItemKind::Symbols(ids.iter().map(|i| i.name.clone()).collect())
            }
            ast::StmtKind::Let { pattern, chain } => {
                item.kind =
                    ItemKind::Definition(pattern_names(pattern).iter().map(|i| i.name.clone()).collect());
                item.links = self.links(chain, &mut Vec::new(), true);
            }
            ast::StmtKind::LetSuchThat { name, .. } | ast::StmtKind::Function { name, .. } => {
                item.kind = ItemKind::Definition(vec![name.name.clone()])
            }
            ast::StmtKind::Assume { lhs, rhs } => {
                item.kind = ItemKind::Hypothesis;
                self.assume(stmt, lhs, rhs);
            }
            ast::StmtKind::Claim(chain) => item.links = self.links(chain, &mut Vec::new(), true),
            ast::StmtKind::Convention(c) => item.kind = ItemKind::Convention(*c),
            ast::StmtKind::Erratum(e) => {
                let reading = self.statement(&e.reading);
                item.kind = reading.kind;
                item.links = reading.links;
                item.erratum = Some(self.printed(e));
            }
        }
        item.has_errors = self.diags.iter().filter(|d| d.is_error()).count() > errors_before;
        item
    }
}
