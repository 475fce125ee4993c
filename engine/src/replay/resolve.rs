//! Name resolution for a replay: symbols (reserved and look-alike names, angles), the file's
//! convention, definitions in dependency order (cycles are errors), patterns, and
//! `let … such that`.

use super::*;

impl<'s> Replayer<'s> {
    pub(super) fn reserved(&mut self, id: &ast::Ident) -> bool {
        if let Some((_, what)) = lower::CONSTANTS.iter().find(|(n, _)| *n == id.name) {
            self.diags.push(
                Diagnostic::error(
                    "name",
                    id.span,
                    format!("`{}` is {} and cannot be redefined", id.name, what),
                )
                .with_label("reserved name"),
            );
            return true;
        }
        if id.name != "I" && lower::shape::identity_size(&id.name).is_some() {
            self.diags.push(
                Diagnostic::error(
                    "name",
                    id.span,
                    format!("`{}` is reserved for the identity matrix Iₙ and cannot be redefined", id.name),
                )
                .with_label("reserved name"),
            );
            return true;
        }
        if lower::FUNCTIONS.iter().any(|f| f.0 == id.name) || lower::trig::is_trig(&id.name) {
            self.diags.push(
                Diagnostic::error(
                    "name",
                    id.span,
                    format!("`{}` is a builtin function and cannot be redefined", id.name),
                )
                .with_label("reserved name"),
            );
            return true;
        }
        false
    }

    /// Warns when `id` looks like an earlier name (same skeleton) but is a different one:
    /// `qо` with a Cyrillic о is not `qo`.
    pub(super) fn look_alike(&mut self, id: &ast::Ident) {
        let key = syntax::skeleton(&id.name);
        match self.skeletons.get(&key) {
            Some((other, at)) if *other != id.name => {
                let d = Diagnostic::warning(
                    "confusable",
                    id.span,
                    format!("`{}` looks like `{other}` but is a different name", id.name),
                )
                .with_label("a second name that prints like the first")
                .with_secondary(*at, "the name it looks like");
                self.diags.push(d);
            }
            Some(_) => {}
            None => {
                self.skeletons.insert(key, (id.name.clone(), id.span));
            }
        }
    }

    /// All `symbols` statements, in file order, become variables.
    pub(super) fn declare_symbols(&mut self, file: &ast::File) {
        let angles = lower::trig::scan(file);
        let mut first: HashMap<String, Span> = HashMap::new();
        let mut over = false;
        for stmt in all_stmts(file) {
            let ast::StmtKind::Symbols(ids) = &stmt.kind else { continue };
            for id in ids {
                if self.reserved(id) {
                    continue;
                }
                self.look_alike(id);
                if let Some(&prev) = first.get(&id.name) {
                    self.diags.push(
                        Diagnostic::error("name", id.span, format!("`{}` is declared twice", id.name))
                            .with_label("declared again here")
                            .with_secondary(prev, "first declared here"),
                    );
                    continue;
                }
                first.insert(id.name.clone(), id.span);
                if self.env.vars.len() >= self.limits.max_symbols.min(32_768) {
                    if !over {
                        over = true;
                        self.diags.push(
                            Diagnostic::error(
                                "limit",
                                id.span,
                                format!(
                                    "more than {} symbols are declared, the limit `max_symbols`",
                                    self.limits.max_symbols
                                ),
                            )
                            .with_label("one symbol too many")
                            .with_note(Limits::how_to_raise("max_symbols")),
                        );
                    }
                    // Uses of the names past the limit are not reported again.
                    self.env.names.insert(id.name.clone(), Binding::Poisoned);
                    continue;
                }
                if let Some(&(denom, first_use)) = angles.get(&id.name) {
                    self.declare_angle(id, denom, first_use);
                    continue;
                }
                let var = Var(self.env.vars.len() as u16);
                self.env.vars.push(id.name.clone());
                let node = self.prog.add(Op::Sym(var), Shape::Scalar, id.span);
                self.env.names.insert(id.name.clone(), Binding::Node(node));
            }
        }
        self.checker.set_nvars(self.env.vars.len());
        self.assume_angles();
    }

    /// An angle symbol (see [`lower::trig`]): two variables, cos and sin of its finest fraction.
    pub(super) fn declare_angle(&mut self, id: &ast::Ident, denom: u32, first_use: Span) {
        let [c, s] = lower::trig::atom_names(&id.name, denom);
        let mut atom = |name: String| {
            let var = Var(self.env.vars.len() as u16);
            self.env.vars.push(name);
            (var, self.prog.add(Op::Sym(var), Shape::Scalar, id.span))
        };
        let (cos, sin) = (atom(c), atom(s));
        let angle = lower::trig::Angle { denom, cos, sin, first_use };
        // Uses outside cos, sin and tan are errors (the lowering finds the angle first); the
        // name stays taken, so it cannot also be defined.
        self.env.names.insert(id.name.clone(), Binding::Poisoned);
        self.env.angles.insert(id.name.clone(), angle);
    }

    /// The built-in hypothesis cos² + sin² = 1 of each angle, in force from the start of the file.
    pub(super) fn assume_angles(&mut self) {
        let mut angles: Vec<(&String, &lower::trig::Angle)> = self.env.angles.iter().collect();
        angles.sort_by_key(|(_, a)| a.cos.0);
        let hyps: Vec<Hypothesis> = angles
            .into_iter()
            .map(|(name, a)| Hypothesis {
                label: lower::trig::hypothesis_label(name, a.denom),
                generators: vec![lower::trig::pythagoras(a)],
                divisors: Vec::new(),
                saturating: Vec::new(),
                // In force from the start of the file (a kernel's claim may rest on it wherever it is).
                span: Span::new(0, 0),
            })
            .collect();
        for h in hyps {
            if let Err(why) = self.checker.assume(h) {
                self.diags.push(Diagnostic::error("limit", Span::new(0, 0), why));
            }
        }
    }

    /// The file's `convention` statement: one per file (a second is an error, and one that
    /// disagrees leaves `⊗` meaning nothing), in force everywhere in it.
    pub(super) fn convention(&mut self, file: &ast::File) {
        let mut first: Option<(ast::Conventions, Span)> = None;
        let mut conflict = false;
        for stmt in all_stmts(file) {
            let ast::StmtKind::Convention(c) = stmt.kind else { continue };
            match first {
                None => first = Some((c, stmt.span)),
                Some((prev, at)) => {
                    conflict |= prev != c;
                    self.diags.push(
                        Diagnostic::error("convention", stmt.span, "the file states its convention twice")
                            .with_label("stated again here")
                            .with_secondary(at, "first stated here")
                            .with_note("a file writes `⊗` in one convention; state it once"),
                    );
                }
            }
        }
        let stated = first.filter(|_| !conflict).map(|(c, _)| c);
        self.env.convention = stated.and_then(|c| c.product);
        self.env.order = stated.map(|c| c.order()).unwrap_or_default();
    }

    /// Orders the definitions by what they use and lowers them, so that a definition may come
    /// after its first use; a cycle is an error on each definition in it.
    pub(super) fn define(&mut self, file: &ast::File) {
        let mut defs: Vec<Def> = Vec::new();
        let mut site: HashMap<String, (usize, Span)> = HashMap::new();
        for stmt in all_stmts(file) {
            let names: Vec<&ast::Ident> = match &stmt.kind {
                ast::StmtKind::Let { pattern, .. } => pattern_names(pattern),
                ast::StmtKind::LetSuchThat { name, .. } => vec![name],
                _ => continue,
            };
            let mut ok = Vec::new();
            for id in names {
                if self.reserved(id) {
                    continue;
                }
                self.look_alike(id);
                if let Some(&(_, prev)) = site.get(&id.name) {
                    self.diags.push(
                        Diagnostic::error("name", id.span, format!("`{}` is defined twice", id.name))
                            .with_label("defined again here")
                            .with_secondary(prev, "first defined here")
                            .with_note(
                                "a derivation names each object once; state other forms as claims `name = …`",
                            ),
                    );
                    continue;
                }
                if self.env.names.contains_key(&id.name) {
                    self.diags.push(
                        Diagnostic::error(
                            "name",
                            id.span,
                            format!("`{}` is a symbol and cannot also be defined", id.name),
                        )
                        .with_label("already a symbol"),
                    );
                    continue;
                }
                site.insert(id.name.clone(), (defs.len(), id.span));
                ok.push(id.name.clone());
            }
            if !ok.is_empty() {
                defs.push(Def { stmt, names: ok });
            }
        }
        // Dependencies: the definitions whose names each definition's expressions mention.
        let deps: Vec<Vec<usize>> = defs
            .iter()
            .enumerate()
            .map(|(me, d)| {
                let mut out = Vec::new();
                for e in def_exprs(d.stmt) {
                    // What the functions it applies use, it uses too.
                    let mut through = Vec::new();
                    lower::visit(e, &mut |e| {
                        if let ast::ExprKind::Call { func, .. } = &e.kind {
                            if let Some(Some(f)) = self.env.functions.get(&func.name) {
                                functions::body_names(f, &self.env, &mut Default::default(), &mut through);
                            }
                        }
                    });
                    for n in &through {
                        if let Some(&(k, _)) = site.get(n) {
                            if !out.contains(&k) {
                                out.push(k);
                            }
                        }
                    }
                    lower::visit(e, &mut |e| {
                        if let ast::ExprKind::Name(id) = &e.kind {
                            if let Some(&(k, _)) = site.get(&id.name) {
                                // `let R such that 𝐱 = R 𝐯` names R on its right; anything else
                                // that mentions itself is circular.
                                let such_that = matches!(d.stmt.kind, ast::StmtKind::LetSuchThat { .. });
                                if (k != me || !such_that) && !out.contains(&k) {
                                    out.push(k);
                                }
                            }
                        }
                    });
                }
                out
            })
            .collect();
        // Kahn's algorithm, in file order among the ready ones.
        let mut pending: Vec<usize> = deps.iter().map(Vec::len).collect();
        let mut users: Vec<Vec<usize>> = vec![Vec::new(); defs.len()];
        for (i, ds) in deps.iter().enumerate() {
            for &d in ds {
                users[d].push(i);
            }
        }
        let mut ready: std::collections::BTreeSet<usize> =
            (0..defs.len()).filter(|&i| pending[i] == 0).collect();
        let mut done = vec![false; defs.len()];
        while let Some(i) = ready.pop_first() {
            done[i] = true;
            self.lower_def(&defs[i]);
            for &u in &users[i] {
                pending[u] -= 1;
                if pending[u] == 0 {
                    ready.insert(u);
                }
            }
        }
        for (i, d) in defs.iter().enumerate() {
            if !done[i] {
                let span = pattern_span(d.stmt);
                self.diags.push(
                    Diagnostic::error(
                        "name",
                        span,
                        format!("the definition of `{}` depends on itself", d.names.join("`, `")),
                    )
                    .with_label("circular definition"),
                );
                for n in &d.names {
                    self.env.names.insert(n.clone(), Binding::Poisoned);
                }
            }
        }
    }

    pub(super) fn lower_def(&mut self, def: &Def) {
        let poison = |me: &mut Self| {
            for n in &def.names {
                me.env.names.insert(n.clone(), Binding::Poisoned);
            }
        };
        match &def.stmt.kind {
            ast::StmtKind::Let { pattern, chain } => {
                let e = &chain[0];
                if self.refuse_chains(&[e], e.span, "a definition") {
                    return poison(self);
                }
                let Some(id) = self.lower_alone(e) else { return poison(self) };
                self.bind(pattern, id, &def.names);
            }
            ast::StmtKind::LetSuchThat { name, lhs, rhs } => {
                if self.refuse_chains(&[lhs, rhs], lhs.span.to(rhs.span), "a definition") {
                    return poison(self);
                }
                let Some(id) = self.such_that(name, lhs, rhs) else { return poison(self) };
                self.env.names.insert(name.name.clone(), Binding::Node(id));
            }
            _ => unreachable!("only definitions are collected"),
        }
    }

    pub(super) fn bind(&mut self, pattern: &ast::Pattern, id: Id, allowed: &[String]) {
        match pattern {
            ast::Pattern::Name(n) => {
                if allowed.contains(&n.name) {
                    self.env.names.insert(n.name.clone(), Binding::Node(id));
                }
            }
            ast::Pattern::Quat { scalar, vector, span } => {
                if self.prog.shape(id) != Shape::Quaternion {
                    return self.pattern_mismatch(*span, "a quaternion (s, 𝐯)", id, pattern, allowed);
                }
                let s = self.prog.add(Op::ScalarPart(id), Shape::Scalar, scalar.span());
                let v = self.prog.add(Op::VecPart(id), Shape::VEC3, vector.span());
                self.bind(scalar, s, allowed);
                self.bind(vector, v, allowed);
            }
            ast::Pattern::Vector { items, span } => {
                if self.prog.shape(id) != Shape::Vector(items.len() as u32) {
                    return self.pattern_mismatch(
                        *span,
                        &format!("a vector of {} components", items.len()),
                        id,
                        pattern,
                        allowed,
                    );
                }
                for (k, it) in items.iter().enumerate() {
                    let c = self.prog.add(Op::Component(id, k as u32), Shape::Scalar, it.span());
                    self.bind(it, c, allowed);
                }
            }
        }
    }

    pub(super) fn pattern_mismatch(
        &mut self,
        span: Span,
        expected: &str,
        id: Id,
        pattern: &ast::Pattern,
        allowed: &[String],
    ) {
        self.diags.push(
            Diagnostic::error(
                "type",
                span,
                format!(
                    "this pattern takes apart {expected}, but the value is {}",
                    self.prog.shape(id).article()
                ),
            )
            .with_label("pattern does not fit"),
        );
        for n in pattern_names(pattern) {
            if allowed.contains(&n.name) {
                self.env.names.insert(n.name.clone(), Binding::Poisoned);
            }
        }
    }

    /// `let R such that lhs = R v`: R is the matrix of the linear map v ↦ lhs.
    pub(super) fn such_that(&mut self, name: &ast::Ident, lhs: &ast::Expr, rhs: &ast::Expr) -> Option<Id> {
        let shape_err = |me: &mut Self| {
            me.diags.push(
                Diagnostic::error(
                    "type",
                    rhs.span,
                    format!(
                        "`let {} such that` needs the form `𝐲 = {} 𝐯`, with 𝐯 a vector of symbols",
                        name.name, name.name
                    ),
                )
                .with_label("expected `R 𝐯`"),
            );
            None
        };
        let ast::ExprKind::Binary { op: ast::BinOp::Juxt | ast::BinOp::Star, lhs: r_name, rhs: v, .. } =
            &rhs.kind
        else {
            return shape_err(self);
        };
        if !matches!(&r_name.kind, ast::ExprKind::Name(n) if n.name == name.name) {
            return shape_err(self);
        }
        let y = self.lower_alone(lhs);
        let v_id = self.lower_alone(v)?;
        let y = y?;
        if self.prog.shape(v_id) != Shape::VEC3 {
            return shape_err(self);
        }
        // The vector's entries must be distinct symbols (𝐱' = vec(x') is): evaluate to see.
        let bounds = self.bounds();
        let val = self.prog.eval(v_id, bounds).ok()?;
        let mut vars = Vec::new();
        for p in &val.num {
            match p.vars().as_slice() {
                [x] if *p == Poly::var(*x) && !vars.contains(x) && val.has_unit_den() => vars.push(*x),
                _ => return shape_err(self),
            }
        }
        if self.prog.shape(y) != Shape::VEC3 {
            self.diags.push(
                Diagnostic::error(
                    "type",
                    lhs.span,
                    format!(
                        "`{}` must be a vector to define a matrix by `{}`",
                        self.text(lhs.span),
                        self.text(rhs.span)
                    ),
                )
                .with_label(format!("this is {}", self.prog.shape(y).article())),
            );
            return None;
        }
        let span = name.span.to(rhs.span);
        let id =
            self.prog.add(Op::LinearMap { expr: y, vars: [vars[0], vars[1], vars[2]] }, Shape::MAT3, span);
        let bounds = self.bounds();
        if let Err(e) = self.prog.eval(id, bounds) {
            self.diags.push(self.eval_diag(&e));
            return None;
        }
        Some(id)
    }
}

pub(super) fn pattern_names(p: &ast::Pattern) -> Vec<&ast::Ident> {
    match p {
        ast::Pattern::Name(n) => vec![n],
        ast::Pattern::Quat { scalar, vector, .. } => {
            let mut v = pattern_names(scalar);
            v.extend(pattern_names(vector));
            v
        }
        ast::Pattern::Vector { items, .. } => items.iter().flat_map(pattern_names).collect(),
    }
}

pub(super) fn pattern_span(stmt: &ast::Stmt) -> Span {
    match &stmt.kind {
        ast::StmtKind::Let { pattern, .. } => pattern.span(),
        ast::StmtKind::LetSuchThat { name, .. } => name.span,
        _ => stmt.span,
    }
}

/// The expressions a definition's value depends on.
pub(super) fn def_exprs(stmt: &ast::Stmt) -> Vec<&ast::Expr> {
    match &stmt.kind {
        ast::StmtKind::Let { chain, .. } => vec![&chain[0]],
        ast::StmtKind::LetSuchThat { lhs, rhs, .. } => vec![lhs, rhs],
        _ => vec![],
    }
}

/// Statements of the file, with the reading of each erratum in place of the erratum.
pub(super) fn all_stmts(file: &ast::File) -> impl Iterator<Item = &ast::Stmt> {
    file.stmts.iter().map(|s| match &s.kind {
        ast::StmtKind::Erratum(e) => &e.reading,
        _ => s,
    })
}

/// Names of `let NAME = …` / `let NAME such that …` statements on lines with a syntax error: the
/// parser left those statements out.
pub(super) fn broken_definitions(source: &str, diags: &[Diagnostic]) -> Vec<String> {
    let mut out = Vec::new();
    for d in diags.iter().filter(|d| d.is_error()) {
        let start = source[..(d.span.start as usize).min(source.len())].rfind('\n').map_or(0, |i| i + 1);
        // The statement may have begun a few lines up (an unclosed bracket): look at its lines.
        for line in source[..start].lines().rev().take(8).chain(source[start..].lines().take(1)) {
            let rest = line.trim_start();
            let rest = match rest.strip_prefix('(') {
                Some(r) => r.split_once(')').map_or(rest, |(_, after)| after.trim_start()),
                None => rest,
            };
            if let Some(after) = rest.strip_prefix("let ") {
                let name: String = after
                    .trim_start()
                    .chars()
                    .take_while(|c| !c.is_whitespace() && !matches!(c, '=' | '('))
                    .collect();
                if !name.is_empty() && !name.starts_with(['(', '<', '⟨']) {
                    out.push(name);
                }
            }
        }
    }
    out
}
