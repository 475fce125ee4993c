//! Declared names written side by side with no space: `qxqy` is `qx qy` when the file declares
//! `qx` and `qy` but no `qxqy`, the way `q0q3` is already `q0 q3` (a digit subscript ends a name).
//!
//! Texts print products of subscripted names this way (Solà's `qxqy`). A name is split only when
//! it is declared nowhere in the file (as a symbol, a definition, or a definition that did not
//! parse) and it reads in exactly one way as two or more declared names; a name that reads in
//! several ways (`abc` with `a`, `ab`, `bc` and `c` declared) is left whole, and the "unknown
//! name" error lists its readings ([`readings`]). Builtin constants (`i`, `j`, `k`, `I`) are not
//! split off: `xi` is never `x i`.
//!
//! This runs on the syntax tree before names are resolved, so that the engine's lowering and the
//! independent re-checker read the same product.

use rustc_hash::FxHashSet as HashSet;

use super::ast::{BinOp, Expr, ExprKind, File, Pattern, StmtKind};
use crate::diag::Span;

/// Names longer than this (in bytes) are never split: the search is quadratic in the length.
const MAX_SPLIT_LEN: usize = 64;

/// Up to `limit` ways of reading `name` as two or more names for which `known` holds, each as the
/// list of parts, in the order a greedy reader finds them (longest first part first).
pub fn readings<'n>(name: &'n str, known: &dyn Fn(&str) -> bool, limit: usize) -> Vec<Vec<&'n str>> {
    if name.len() > MAX_SPLIT_LEN || known(name) {
        return Vec::new();
    }
    let cuts: Vec<usize> = name.char_indices().map(|(i, _)| i).skip(1).collect();
    // ways[i]: can name[i..] be read as one or more known names (memoised, so the search is
    // O(n²) lookups however many readings there are).
    let n = name.len();
    let mut tail_ok = vec![false; n + 1];
    tail_ok[n] = true;
    let starts: Vec<usize> = std::iter::once(0).chain(cuts.iter().copied()).collect();
    for &i in starts.iter().rev() {
        tail_ok[i] =
            starts.iter().chain(std::iter::once(&n)).any(|&j| j > i && tail_ok[j] && known(&name[i..j]));
    }
    let mut out = Vec::new();
    let mut parts = Vec::new();
    collect(name, 0, known, &tail_ok, &mut parts, &mut out, limit);
    out
}

fn collect<'n>(
    name: &'n str,
    at: usize,
    known: &dyn Fn(&str) -> bool,
    tail_ok: &[bool],
    parts: &mut Vec<&'n str>,
    out: &mut Vec<Vec<&'n str>>,
    limit: usize,
) {
    if out.len() >= limit {
        return;
    }
    if at == name.len() {
        if parts.len() >= 2 {
            out.push(parts.clone());
        }
        return;
    }
    let ends: Vec<usize> = name[at..].char_indices().map(|(i, c)| at + i + c.len_utf8()).collect();
    for &end in ends.iter().rev() {
        // The whole name is not a part of itself.
        if (at == 0 && end == name.len()) || !tail_ok[end] || !known(&name[at..end]) {
            continue;
        }
        parts.push(&name[at..end]);
        collect(name, end, known, tail_ok, parts, out, limit);
        parts.pop();
    }
}

/// The names a file declares or defines anywhere, plus `also` (definitions that did not parse).
pub fn declared_names(file: &File, also: &[String]) -> HashSet<String> {
    let mut out: HashSet<String> = also.iter().cloned().collect::<HashSet<_>>();
    for stmt in &file.stmts {
        let stmt = match &stmt.kind {
            StmtKind::Erratum(e) => &e.reading,
            _ => stmt,
        };
        match &stmt.kind {
            StmtKind::Symbols(ids) => out.extend(ids.iter().map(|id| id.name.clone())),
            StmtKind::Let { pattern, .. } => pattern_names(pattern, &mut out),
            StmtKind::LetSuchThat { name, .. } | StmtKind::Function { name, .. } => {
                out.insert(name.name.clone());
            }
            _ => {}
        }
    }
    out
}

fn pattern_names(p: &Pattern, out: &mut HashSet<String>) {
    match p {
        Pattern::Name(id) => {
            out.insert(id.name.clone());
        }
        Pattern::Quat { scalar, vector, .. } => {
            pattern_names(scalar, out);
            pattern_names(vector, out);
        }
        Pattern::Vector { items, .. } => items.iter().for_each(|i| pattern_names(i, out)),
    }
}

/// Rewrites every name of the file's expressions that is not in `known` and reads in exactly one
/// way as declared names into the product of those names (left-nested juxtaposition). The
/// printed forms of errata are rewritten too, so that they are judged as the reading is.
///
/// In a function's body its parameters count as declared too (`let f(a, b) = ab` is `a b`).
pub fn split_names(file: &mut File, source: &str, known: &HashSet<String>) {
    for stmt in &mut file.stmts {
        stmt_exprs(&mut stmt.kind, source, known);
    }
}

fn rewrite(e: &mut Expr, source: &str, known: &dyn Fn(&str) -> bool) {
    let ExprKind::Name(id) = &e.kind else { return };
    let found = readings(&id.name, known, 2);
    let [parts] = &found[..] else { return };
    let product = product(parts, id.span, &source[id.span.range()]);
    *e = product;
}

fn stmt_exprs(kind: &mut StmtKind, source: &str, known: &HashSet<String>) {
    let is_known = |n: &str| known.contains(n);
    let f = &mut |e: &mut Expr| rewrite(e, source, &is_known);
    match kind {
        StmtKind::Function { params, body, .. } => {
            let mut local = HashSet::default();
            params.iter().for_each(|p| pattern_names(p, &mut local));
            let is_known = |n: &str| known.contains(n) || local.contains(n);
            walk(body, &mut |e: &mut Expr| rewrite(e, source, &is_known));
        }
        StmtKind::Prose(_) | StmtKind::Symbols(_) | StmtKind::Convention(_) => {}
        StmtKind::Let { chain, .. } | StmtKind::Claim(chain) => chain.iter_mut().for_each(|e| walk(e, f)),
        StmtKind::LetSuchThat { lhs, rhs, .. } | StmtKind::Assume { lhs, rhs } => {
            walk(lhs, f);
            walk(rhs, f);
        }
        StmtKind::Erratum(e) => {
            stmt_exprs(&mut e.reading.kind, source, known);
            if let Some(p) = &mut e.printed {
                stmt_exprs(&mut p.kind, source, known);
            }
        }
    }
}

/// Calls `f` on every name of `e`, innermost first. The parser bounds the depth of every tree,
/// so the recursion is bounded too.
fn walk(e: &mut Expr, f: &mut dyn FnMut(&mut Expr)) {
    match &mut e.kind {
        ExprKind::Num(_) => {}
        ExprKind::Name(_) => f(e),
        ExprKind::Paren(a)
        | ExprKind::Neg(a)
        | ExprKind::Pow { base: a, .. }
        | ExprKind::Transpose(a)
        | ExprKind::Conj(a)
        | ExprKind::Index { base: a, .. }
        | ExprKind::Abs(a) => walk(a, f),
        ExprKind::Binary { lhs, rhs, .. } | ExprKind::Diff { expr: lhs, wrt: rhs, .. } => {
            walk(lhs, f);
            walk(rhs, f);
        }
        ExprKind::CrossChain { items, .. }
        | ExprKind::Call { args: items, .. }
        | ExprKind::Tuple(items)
        | ExprKind::VecLit(items) => items.iter_mut().for_each(|e| walk(e, f)),
        ExprKind::MatLit(rows) => rows.iter_mut().flatten().for_each(|e| walk(e, f)),
    }
}

/// `a b c` as a left-nested juxtaposition. Where the name is written as its canonical spelling
/// (`qxqy`), each part gets its own span; otherwise (`x′y` written for `x'y`) each part spans the
/// whole name.
fn product(parts: &[&str], span: Span, written: &str) -> Expr {
    let exact = written == parts.concat();
    let mut at = span.start as usize;
    let mut names = parts.iter().map(|p| {
        let s = if exact { Span::new(at, at + p.len()) } else { span };
        at += p.len();
        Expr { kind: ExprKind::Name(super::ast::Ident { name: p.to_string(), span: s }), span: s }
    });
    let first = names.next().unwrap_or_else(|| unreachable!("a reading has two or more parts"));
    names.fold(first, |e, n| {
        let op_span = Span { start: n.span.start, end: n.span.start };
        let whole = e.span.to(n.span);
        Expr {
            kind: ExprKind::Binary { op: BinOp::Juxt, op_span, lhs: Box::new(e), rhs: Box::new(n) },
            span: whole,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn known<'a>(names: &'a [&'a str]) -> impl Fn(&str) -> bool + 'a {
        move |n| names.contains(&n)
    }

    #[test]
    fn one_reading_is_found() {
        let k = known(&["qx", "qy", "qz", "qw"]);
        assert_eq!(readings("qxqy", &k, 3), vec![vec!["qx", "qy"]]);
        assert_eq!(readings("qwqxqy", &k, 3), vec![vec!["qw", "qx", "qy"]]);
        assert!(readings("qxqv", &k, 3).is_empty());
        // A declared name is never split.
        assert!(readings("qx", &k, 3).is_empty());
    }

    #[test]
    fn every_reading_is_found_when_there_are_several() {
        let k = known(&["a", "ab", "b", "bc", "c"]);
        let r = readings("abc", &k, 10);
        assert_eq!(r, vec![vec!["ab", "c"], vec!["a", "bc"], vec!["a", "b", "c"]]);
        assert_eq!(readings("abc", &k, 2).len(), 2);
    }

    #[test]
    fn letters_are_not_cut_inside_a_character() {
        let k = known(&["θ", "φ"]);
        assert_eq!(readings("θφ", &k, 3), vec![vec!["θ", "φ"]]);
        assert!(readings("θψ", &k, 3).is_empty());
    }

    #[test]
    fn long_names_are_left_alone() {
        let k = |_: &str| true;
        assert!(readings(&"x".repeat(MAX_SPLIT_LEN + 1), &|n| n.len() == 1 && k(n), 2).is_empty());
        assert_eq!(readings(&"x".repeat(8), &|n| n == "x", 2).len(), 1);
    }
}
