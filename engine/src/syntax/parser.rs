//! Parser: tokens → [`File`], one statement at a time.
//!
//! The work is done in three steps, each in its own place:
//!
//! 1. [`split`](split::split) cuts the tokens into statements (a newline at bracket depth 0
//!    ends one, unless the line ends in an operator and no blank line follows, or the next one
//!    starts with `=` or a binary operator);
//! 2. [`balance`](split::balance) matches the brackets of a statement, reporting and repairing
//!    any that do not match;
//! 3. recursive descent builds the statement ([`Parser::statement`]) and its expressions
//!    (`expr.rs`: operands by recursive descent, binary operators grouped by precedence).
//!
//! A statement with any error is reported and left out; the next statement is parsed normally.
//! After the statements, two passes over the whole file: a label used twice is an error (the
//! second statement is left out), and a name with a look-alike letter of another script gets a
//! `confusable` warning (see `chars.rs`).
//! The `printed` line of an erratum block is parsed on its own by the same machinery, and what it
//! reports goes into the erratum rather than into the file's diagnostics.

mod expr;
pub(crate) use expr::SPACE_NOTE;
mod split;
mod stmt;

use super::ast::{Convention, Conventions, Erratum, File, Ident, Label, Order, Pattern, Stmt, StmtKind};
use super::lexer::{Kw, Tok, Token, lex};
use crate::diag::{Diagnostic, Span};
use crate::limits::Limits;
use split::{SegKind, Segment, balance, split};

/// Parses a whole derivation file. Never fails as a whole: statements that could not be parsed
/// are left out of the [`File`] and every error found is in the returned list (sorted by
/// position).
pub fn parse(source: &str, limits: &Limits) -> (File, Vec<Diagnostic>) {
    let toks = lex(source, 0..source.len(), limits, true);
    let segs = split(source, &toks);
    let functions = function_names(&toks, &segs);
    let mut fp = FileParser {
        src: source,
        toks: &toks,
        segs: &segs,
        limits,
        functions: &functions,
        stmts: Vec::new(),
        diags: Vec::new(),
    };
    let mut i = 0;
    while i < segs.len() {
        i = fp.segment(i);
    }
    let mut stmts = fp.stmts;
    let mut diags = fp.diags;
    duplicate_labels(&toks, &segs, &mut stmts, &mut diags);
    confusable_names(&toks, &segs, &mut diags);
    diags.sort_by_key(|d| (d.span.start, d.span.end));
    (File { stmts }, diags)
}

/// A warning at the first use of each name that holds a letter looking like a Latin letter of
/// another script (`cоs` with a Cyrillic `о`): such names are silently different symbols.
/// Prose is not read, so it is not looked at.
fn confusable_names(toks: &[Token], segs: &[Segment], diags: &mut Vec<Diagnostic>) {
    let mut seen = std::collections::HashSet::new();
    for seg in segs.iter().filter(|s| s.kind != SegKind::Prose) {
        for t in &toks[seg.start..seg.end] {
            let Tok::Name(name) = &t.kind else { continue };
            if name.is_ascii() || !seen.insert(name.as_str()) {
                continue;
            }
            if let Some(msg) = super::chars::confusable(name) {
                diags.push(
                    Diagnostic::warning("confusable", t.span, msg)
                        .with_label("look-alike letter")
                        .with_note("retype the name with the letters it is meant to have"),
                );
            }
        }
    }
}

/// Every label names one statement: a second statement with the same label is an error, and is
/// left out (the first is kept). The labels are taken from the segments, so a label reused after
/// a statement that did not parse is caught too.
fn duplicate_labels(toks: &[Token], segs: &[Segment], stmts: &mut Vec<Stmt>, diags: &mut Vec<Diagnostic>) {
    let mut first: std::collections::HashMap<&str, Span> = std::collections::HashMap::new();
    let mut dropped = std::collections::HashSet::new();
    for seg in segs {
        let Some(Token { kind: Tok::Label(text), span, .. }) = toks.get(seg.start) else { continue };
        match first.get(text.as_str()) {
            None => {
                first.insert(text, *span);
            }
            Some(&at) => {
                diags.push(
                    syntax(*span, format!("the label `({text})` is used twice"))
                        .with_label("used again here")
                        .with_secondary(at, "first used here")
                        .with_note("every label names one statement: reports, errata and kernels find claims by label"),
                );
                dropped.insert(*span);
            }
        }
    }
    if !dropped.is_empty() {
        stmts.retain(|s| s.label.as_ref().is_none_or(|l| !dropped.contains(&l.span)));
    }
}

/// Walks the statements of one file.
struct FileParser<'a> {
    src: &'a str,
    toks: &'a [Token],
    segs: &'a [Segment],
    limits: &'a Limits,
    /// The names the file defines as functions (`let R(q) = …`): `R(` is an application of them.
    functions: &'a Names,
    stmts: Vec<Stmt>,
    diags: Vec<Diagnostic>,
}

type Names = rustc_hash::FxHashSet<String>;

/// The names of `let NAME(` with the `(` attached, anywhere outside prose: the file's functions.
/// Found before any statement is parsed, so that `R(p)` is an application wherever it stands
/// (as `conj(q)` is), while a name that is not a function keeps `x0(…)` a product.
fn function_names(toks: &[Token], segs: &[Segment]) -> Names {
    let mut out = Names::default();
    for seg in segs.iter().filter(|s| s.kind != SegKind::Prose) {
        let ts = &toks[seg.start..seg.end];
        for w in ts.windows(3) {
            if let (Tok::Kw(Kw::Let), Tok::Name(n), Tok::Open(super::lexer::Bracket::Paren)) =
                (&w[0].kind, &w[1].kind, &w[2].kind)
            {
                if !w[2].space_before {
                    out.insert(n.clone());
                }
            }
        }
    }
    out
}

/// Splits a leading label off a statement's tokens.
fn take_label(toks: &[Token]) -> (Option<Label>, &[Token]) {
    match toks.first() {
        Some(Token { kind: Tok::Label(text), span, .. }) => {
            (Some(Label { text: text.clone(), span: *span }), &toks[1..])
        }
        _ => (None, toks),
    }
}

fn lex_errors(toks: &[Token]) -> impl Iterator<Item = Diagnostic> + '_ {
    toks.iter().filter_map(|t| match &t.kind {
        Tok::Error(d) => Some((**d).clone()),
        _ => None,
    })
}

/// The lexer's errors for control and invisible characters (code `control`), which are errors
/// even on lines whose tokens are otherwise not read (prose, `printed`).
fn control_errors(toks: &[Token]) -> impl Iterator<Item = Diagnostic> + '_ {
    lex_errors(toks).filter(|d| d.code == "control")
}

/// From the first to the last real token.
fn span_of(toks: &[Token]) -> Option<Span> {
    let first = toks.first()?;
    let last = toks.iter().rev().find(|t| !t.virtual_)?;
    Some(first.span.to(last.span))
}

fn syntax(span: Span, message: impl Into<String>) -> Diagnostic {
    Diagnostic::error("syntax", span, message)
}

const BLOCK_NOTE: &str = "an erratum block is a `printed …` line, then a `reading …` statement, then \
                          an `erratum \"…\"` line";

/// Parses `toks` (no label) as a statement body: anything but prose and erratum blocks. Every
/// problem goes into `diags`; returns the statement if it could be built, possibly after
/// recovering from errors (the caller decides whether a recovered statement is kept).
fn parse_body(
    src: &str,
    toks: &[Token],
    end: u32,
    (limits, functions): (&Limits, &Names),
    diags: &mut Vec<Diagnostic>,
) -> Option<StmtKind> {
    diags.extend(lex_errors(toks));
    if let Some(d) = ambiguous_sign_line(src, toks) {
        diags.push(d);
        return None;
    }
    let balanced = balance(toks, limits);
    diags.extend(balanced.diags);
    if balanced.too_deep {
        return None;
    }
    let mut p = Parser::new(src, balanced.toks, end, limits, functions);
    let kind = p.statement().ok();
    diags.extend(p.diags);
    kind
}

/// A line that continues the statement only because it starts with `+` or `−`, and that holds an
/// `=` of its own, reads just as well as a new claim (`a = b` then `−c = d`): an error rather than
/// a guess.
fn ambiguous_sign_line(src: &str, toks: &[Token]) -> Option<Diagnostic> {
    let mut depth = 0usize;
    for k in 0..toks.len() {
        let t = &toks[k];
        if k > 0 && t.line_start && depth == 0 && matches!(t.kind, Tok::Plus | Tok::Minus) {
            let prev = &toks[k - 1];
            if !prev.continues_line() {
                let mut local = 0usize;
                for u in toks[k + 1..].iter().take_while(|u| !u.line_start) {
                    match u.kind {
                        Tok::Open(_) => local += 1,
                        Tok::Close(_) => local = local.saturating_sub(1),
                        Tok::Eq if local == 0 => {
                            let sign = &src[t.span.range()];
                            return Some(
                                syntax(
                                    t.span,
                                    format!(
                                        "this line starts with `{sign}`, so it continues the statement above, \
                                         but it also reads as a claim of its own"
                                    ),
                                )
                                .with_label("continues the line above?")
                                .with_secondary(u.span, "a new claim?")
                                .with_note(format!(
                                    "to continue the statement, end the line above with `{sign}`; to start \
                                     a new claim, give it a label or a bracket: `({sign}…) = …`"
                                )),
                            );
                        }
                        _ => {}
                    }
                }
            }
        }
        match t.kind {
            Tok::Open(_) => depth += 1,
            Tok::Close(_) => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    None
}

impl<'a> FileParser<'a> {
    fn seg_toks(&self, i: usize) -> &'a [Token] {
        &self.toks[self.segs[i].start..self.segs[i].end]
    }

    /// Handles segment `i`; returns the index of the next segment to handle.
    fn segment(&mut self, i: usize) -> usize {
        match self.segs[i].kind {
            SegKind::Prose => {
                self.prose(i);
                i + 1
            }
            SegKind::Printed => self.erratum_block(i),
            SegKind::Normal => {
                self.normal(i);
                i + 1
            }
        }
    }

    fn prose(&mut self, i: usize) {
        let toks = self.seg_toks(i);
        // The words of prose are not tokens, but a control character is an error anywhere.
        let before = self.diags.len();
        self.diags.extend(control_errors(toks));
        if self.diags.len() > before {
            return;
        }
        let (label, rest) = take_label(toks);
        let gt = rest[0].span;
        if let Some(label) = label {
            self.diags.push(
                syntax(label.span, "a label cannot be put on prose")
                    .with_label("remove this label")
                    .with_secondary(gt, "this `>` starts a line of prose"),
            );
            return;
        }
        // Strip the `>` and one space after it; keep the rest of the line as written.
        let (from, to) = self.segs[i].raw;
        let raw = &self.src[from..to];
        let (skip, rest) = match raw.strip_prefix(' ') {
            Some(rest) => (1, rest),
            None => (0, raw),
        };
        let text = rest.trim_end();
        let text_end = from + skip + text.len();
        self.stmts.push(Stmt {
            label: None,
            kind: StmtKind::Prose(text.to_string()),
            span: Span::new(gt.start as usize, text_end.max(gt.end as usize)),
        });
    }

    fn normal(&mut self, i: usize) {
        let toks = self.seg_toks(i);
        let (label, body) = take_label(toks);
        let end = toks.last().map_or(0, |t| t.span.end);
        if let Some(d) = self.nothing_to_continue(i) {
            self.diags.push(d);
            self.diags.extend(lex_errors(body));
            return;
        }
        if let Some(t @ Token { kind: Tok::Kw(kw @ (Kw::Reading | Kw::Erratum)), .. }) = body.first() {
            let msg = format!("`{}` must follow a `printed` line", kw.as_str());
            self.diags
                .push(syntax(t.span, msg).with_label("no `printed` line before this").with_note(BLOCK_NOTE));
            self.diags.extend(lex_errors(body));
            return;
        }
        if let (Some(label), true) = (&label, body.is_empty()) {
            let end = Span { start: label.span.end, end: label.span.end };
            let msg = format!(
                "expected a statement after the label `{}`, found end of line",
                self.src[label.span.range()].trim()
            );
            self.diags.push(syntax(end, msg).with_label("the statement goes on the same line as its label"));
            return;
        }
        let before = self.diags.len();
        let kind = parse_body(self.src, body, end, (self.limits, self.functions), &mut self.diags);
        // A warning (`1/2 x`) keeps the statement; an error leaves it out.
        if let (Some(kind), true) = (kind, !self.diags[before..].iter().any(Diagnostic::is_error)) {
            let span = span_of(toks).unwrap_or_default();
            self.stmts.push(Stmt { label, kind, span });
        }
    }

    /// Segment `i` starts with a binary operator, which continues the statement above, but the
    /// line above is a `printed` line (one line), prose, or nothing. A leading `+` or `−` after
    /// prose or at the start of the file is a sign, and begins a claim like any other.
    fn nothing_to_continue(&self, i: usize) -> Option<Diagnostic> {
        let start = self.segs[i].start;
        let t = &self.toks[start];
        if !split::leads_continuation(self.toks, start) {
            return None;
        }
        let sign = matches!(t.kind, Tok::Plus | Tok::Minus);
        let above = match i.checked_sub(1).map(|k| self.segs[k].kind) {
            Some(SegKind::Printed) => "the line above is a `printed` line, and a printed form is one line",
            Some(SegKind::Prose) if !sign => "the line above is prose",
            None if !sign => "there is no statement above",
            _ => return None,
        };
        let op = &self.src[t.span.range()];
        Some(
            syntax(
                t.span,
                format!("this line starts with `{op}`, so it continues the statement above, but {above}"),
            )
            .with_label("nothing to continue")
            .with_note("a line that starts with a binary operator continues the statement on the line above"),
        )
    }

    /// The tokens of segment `i` if it is an ordinary statement line starting with `kw`.
    fn line_starting_with(&self, i: usize, kw: Kw) -> Option<&'a [Token]> {
        if self.segs.get(i)?.kind != SegKind::Normal {
            return None;
        }
        let toks = self.seg_toks(i);
        (toks[0].kind == Tok::Kw(kw)).then_some(toks)
    }

    /// Reports a missing `reading` or `erratum` line of the block at `block`.
    fn missing_line(&mut self, block: Span, next: usize, after: u32, message: &str, expected: &str) {
        let at = match self.segs.get(next) {
            Some(s) => self.toks[s.start].span,
            None => Span { start: after, end: after },
        };
        self.diags.push(
            syntax(block, message)
                .with_label("in this erratum block")
                .with_secondary(at, format!("expected {expected} here"))
                .with_note(BLOCK_NOTE),
        );
    }

    /// `printed …` / `reading …` / `erratum "…"` starting at segment `i`; returns the segment
    /// after the block. A block with any error is left out, like any other statement.
    fn erratum_block(&mut self, i: usize) -> usize {
        let toks = self.seg_toks(i);
        let (label, rest) = take_label(toks);
        let printed_kw = rest[0].span;
        let block_start = toks[0].span;
        let before = self.diags.len();
        // What parsing the printed form finds is evidence, but a control character is an error.
        self.diags.extend(control_errors(toks));

        // The printed form: the raw rest of the line, up to a comment, trimmed.
        let (from, to) = self.segs[i].raw;
        let raw = &self.src[from..to];
        let raw = &raw[..raw.find('#').unwrap_or(raw.len())];
        let lead = raw.len() - raw.trim_start().len();
        let printed_text = raw.trim();
        let printed_span = Span::new(from + lead, from + lead + printed_text.len());
        if printed_text.is_empty() {
            let msg = "expected the printed form after `printed`, found end of line";
            self.diags.push(syntax(printed_kw, msg).with_label("nothing printed"));
        }
        let (printed, printed_diagnostics) = self.parse_printed(printed_span);
        let block_head = block_start.to(printed_span).to(printed_kw);

        let Some(reading_toks) = self.line_starting_with(i + 1, Kw::Reading) else {
            let msg = "expected a `reading` line after the `printed` line";
            self.missing_line(block_head, i + 1, block_head.end, msg, "`reading …`");
            return i + 1;
        };
        let reading = self.reading(reading_toks, &label);

        let Some(erratum_toks) = self.line_starting_with(i + 2, Kw::Erratum) else {
            let after = reading_toks.last().map_or(block_head.end, |t| t.span.end);
            let msg = "expected an `erratum \"…\"` line after the `reading` statement";
            self.missing_line(block_head, i + 2, after, msg, "`erratum \"…\"`");
            return i + 2;
        };
        let reason = self.reason(erratum_toks);

        if let (Some(reading), Some((reason, reason_span)), true) =
            (reading, reason, !self.diags[before..].iter().any(Diagnostic::is_error))
        {
            let erratum = Erratum {
                printed_text: printed_text.to_string(),
                printed_span,
                printed,
                printed_diagnostics,
                reading,
                reason,
                reason_span,
            };
            self.stmts.push(Stmt {
                label,
                kind: StmtKind::Erratum(Box::new(erratum)),
                span: block_start.to(reason_span),
            });
        }
        i + 3
    }

    /// `reading BODY`: an ordinary statement, given the label of its block.
    fn reading(&mut self, toks: &[Token], label: &Option<Label>) -> Option<Stmt> {
        let body = &toks[1..];
        match body.first() {
            None => {
                let msg = "expected a statement after `reading`, found end of line";
                self.diags.push(syntax(toks[0].span, msg).with_label("the corrected statement goes here"));
                None
            }
            Some(t @ Token { kind: Tok::Kw(Kw::Printed | Kw::Reading | Kw::Erratum), .. }) => {
                let found = &self.src[t.span.range()];
                let msg = format!("expected the corrected statement after `reading`, found `{found}`");
                self.diags.push(syntax(t.span, msg).with_note(BLOCK_NOTE));
                self.diags.extend(lex_errors(body));
                None
            }
            Some(_) => {
                let end = toks[toks.len() - 1].span.end;
                let kind = parse_body(self.src, body, end, (self.limits, self.functions), &mut self.diags)?;
                Some(Stmt { label: label.clone(), kind, span: span_of(body).unwrap_or_default() })
            }
        }
    }

    /// `erratum "reason"`: the reason and the span of its string literal.
    fn reason(&mut self, toks: &[Token]) -> Option<(String, Span)> {
        let rest = &toks[1..];
        if let [Token { kind: Tok::Str(s), span, .. }] = rest {
            return Some((s.clone(), *span));
        }
        let errors: Vec<Diagnostic> = lex_errors(rest).collect();
        if !errors.is_empty() {
            self.diags.extend(errors);
            return None;
        }
        let text = |t: &Token| &self.src[t.span.range()];
        let d = match rest {
            [] => syntax(toks[0].span, "expected a string `\"…\"` after `erratum`, found end of line"),
            [Token { kind: Tok::Str(_), .. }, extra, ..] => syntax(
                extra.span,
                format!("expected the end of the line after the reason, found `{}`", text(extra)),
            ),
            [t, ..] => {
                syntax(t.span, format!("expected a string `\"…\"` after `erratum`, found `{}`", text(t)))
            }
        };
        self.diags.push(d.with_label("the reason is one string, e.g. `erratum \"x₀ is printed for x′₀\"`"));
        None
    }

    /// Parses the text of a `printed` line (at `span` in the file) as a statement body. Its
    /// diagnostics are returned, not reported: they are the evidence for the erratum.
    fn parse_printed(&self, span: Span) -> (Option<Stmt>, Vec<Diagnostic>) {
        let mut diags = Vec::new();
        if span.start == span.end {
            return (None, diags);
        }
        let toks = lex(self.src, span.range(), self.limits, false);
        let segs = split(self.src, &toks);
        // The text is one line, so it is one segment (prose and `printed` take the whole line).
        let Some(seg) = segs.first() else { return (None, diags) };
        let body = &toks[seg.start..];
        let refuse = match (seg.kind, &body[0].kind) {
            (SegKind::Prose, _) => Some("the printed form must be a statement, not prose"),
            (_, Tok::Kw(Kw::Printed | Kw::Reading | Kw::Erratum)) => {
                Some("the printed form must be an ordinary statement, not part of an erratum block")
            }
            _ => None,
        };
        if let Some(msg) = refuse {
            diags.push(syntax(body[0].span, msg));
            return (None, diags);
        }
        let stmt = parse_body(self.src, body, span.end, (self.limits, self.functions), &mut diags)
            .map(|kind| Stmt { label: None, kind, span: span_of(body).unwrap_or(span) });
        (stmt, diags)
    }
}

/// The statement failed; its diagnostics have been recorded (or were already carried by a lexer
/// error token).
#[derive(Debug)]
pub(super) struct Fail;

pub(super) type PResult<T> = Result<T, Fail>;

/// Recursive-descent parser over the (bracket-balanced) tokens of one statement body.
pub(super) struct Parser<'a> {
    src: &'a str,
    toks: Vec<Token>,
    pos: usize,
    /// Where the statement ends: "end of line" is reported here.
    end: u32,
    limits: &'a Limits,
    diags: Vec<Diagnostic>,
    /// Brackets and `|` entered and not yet left; guards the recursion.
    nest: usize,
    /// The file's functions ([`function_names`]).
    functions: &'a Names,
}

impl<'a> Parser<'a> {
    fn new(src: &'a str, toks: Vec<Token>, end: u32, limits: &'a Limits, functions: &'a Names) -> Parser<'a> {
        Parser { src, toks, pos: 0, end, limits, diags: Vec::new(), nest: 0, functions }
    }

    // ---- cursor -------------------------------------------------------------------------

    fn peek(&self) -> Option<&Token> {
        self.toks.get(self.pos)
    }

    fn peek_kind(&self) -> Option<&Tok> {
        self.peek().map(|t| &t.kind)
    }

    fn nth(&self, n: usize) -> Option<&Token> {
        self.toks.get(self.pos + n)
    }

    fn is(&self, kind: &Tok) -> bool {
        self.peek_kind() == Some(kind)
    }

    fn bump(&mut self) -> Token {
        let t = self.toks[self.pos].clone();
        self.pos += 1;
        t
    }

    /// Moves past the current token and takes its text (a name, number, string or label; empty
    /// for any other) without copying it. The cursor never moves back, and what looks behind it
    /// (an overline after a name) reads only the kind of token, which stays.
    fn bump_text(&mut self) -> String {
        let t = &mut self.toks[self.pos];
        self.pos += 1;
        match &mut t.kind {
            Tok::Name(s) | Tok::Num(s) | Tok::Str(s) | Tok::Label(s) => std::mem::take(s),
            _ => String::new(),
        }
    }

    /// The span of the token consumed last.
    fn prev_span(&self) -> Span {
        self.pos.checked_sub(1).and_then(|i| self.toks.get(i)).map_or(self.here(), |t| t.span)
    }

    fn eat(&mut self, kind: &Tok) -> Option<Span> {
        self.is(kind).then(|| self.bump().span)
    }

    /// The span of the current token, or an empty span at the end of the statement.
    fn here(&self) -> Span {
        match self.peek() {
            Some(t) if !t.virtual_ => t.span,
            _ => Span { start: self.end, end: self.end },
        }
    }

    fn describe(&self, t: Option<&Token>) -> String {
        match t {
            Some(t) if !t.virtual_ => format!("`{}`", &self.src[t.span.range()]),
            _ => "end of line".to_string(),
        }
    }

    /// "`x`" for the token just consumed.
    fn prev_text(&self) -> Option<String> {
        self.pos.checked_sub(1).map(|i| self.describe(self.toks.get(i)))
    }

    // ---- errors -------------------------------------------------------------------------

    fn fail(&mut self, d: Diagnostic) -> Fail {
        self.diags.push(d);
        Fail
    }

    /// "expected WHAT, found X" at the current token. A lexer error token has already said what
    /// is wrong there, so it is not reported twice.
    fn expected(&mut self, what: &str) -> Fail {
        if matches!(self.peek_kind(), Some(Tok::Error(_))) {
            return Fail;
        }
        let found = self.describe(self.peek());
        let d = syntax(self.here(), format!("expected {what}, found {found}"))
            .with_label(format!("expected {what}"));
        self.fail(d)
    }

    fn keyword_as_name(&mut self, kw: Kw) -> Fail {
        let d = syntax(self.here(), format!("`{}` is a keyword and cannot be used as a name", kw.as_str()))
            .with_label("keyword")
            .with_note(super::lexer::KEYWORD_NOTE);
        self.fail(d)
    }

    fn too_deep(&mut self, span: Span) -> Fail {
        let max = self.limits.max_nesting;
        let msg = format!("this expression is nested more than {max} levels deep (limit `max_nesting`)");
        let d = super::lexer::limit_diag("max_nesting", span, msg)
            .with_note("every bracket, prefix `−`, postfix and operator of a chain counts as one level");
        self.fail(d)
    }

    fn enter(&mut self, span: Span) -> PResult<()> {
        self.nest += 1;
        if self.nest > self.limits.max_nesting {
            return Err(self.too_deep(span));
        }
        Ok(())
    }

    fn leave(&mut self) {
        self.nest -= 1;
    }

    fn expect_end(&mut self, what: &str) -> PResult<()> {
        if self.peek().is_none() {
            return Ok(());
        }
        if self.is(&Tok::Comma) {
            let d = syntax(self.here(), format!("expected {what}, found `,`"))
                .with_label("unexpected `,`")
                .with_note("a quaternion `(s, 𝐯)` needs its parentheses");
            return Err(self.fail(d));
        }
        Err(self.expected(what))
    }

    // ---- statements ---------------------------------------------------------------------
}
