//! Lexer: source text → tokens with byte spans and whitespace flags.
//!
//! The lexer knows nothing about statements or brackets; it only needs one bit of context, "is
//! this the first token of its line", to recognise equation labels like `(A.38)`. Everything
//! else that depends on position (statement ends, the whitespace rule inside vectors and
//! matrices) is decided by the parser from the flags on each token.
//!
//! Control, bidi and invisible characters are refused wherever they are, comments and strings
//! included (code `control`), and a byte-order mark at the start of the file is skipped.
//!
//! Bad input never stops the lexer: an unexpected character, an unterminated string or a number
//! that is too long becomes a [`Tok::Error`] token carrying its diagnostic, so the parser can
//! drop just the statement it is in (or, on a `printed` or prose line, discard it unseen, but for
//! a `control` error, which is reported there too).

use super::chars::{
    self, bold, is_bold, is_letter, is_prime, subscript_digit, subscript_letter, superscript_digit,
    vulgar_fraction,
};
use crate::diag::{Diagnostic, Span};
use crate::limits::Limits;

pub(crate) use super::token::{Bracket, KEYWORD_NOTE, Kw, Tok, Token};

pub(crate) fn limit_diag(name: &str, span: Span, message: String) -> Diagnostic {
    Diagnostic::error("limit", span, message)
        .with_label(format!("limit `{name}`"))
        .with_note(Limits::how_to_raise(name))
}

struct Lexer<'a> {
    src: &'a str,
    pos: usize,
    /// Lexing stops here (the end of the range being lexed).
    end: usize,
    limits: &'a Limits,
    labels: bool,
    toks: Vec<Token>,
    /// Whitespace (or the start of input) since the last token.
    space: bool,
    /// No token yet on the current line.
    line_start: bool,
    /// The current line has a token or a comment (so it is not blank).
    line_has_content: bool,
    /// A blank line since the last token.
    blank: bool,
}

/// Splits `src[range]` into tokens, with spans that are offsets into the whole of `src` (so the
/// text of a `printed` line, lexed on its own, still gets file positions). `labels`: recognise
/// `(A.38)` at line starts (off for the text of a `printed` line, which is a statement body).
pub(crate) fn lex(src: &str, range: std::ops::Range<usize>, limits: &Limits, labels: bool) -> Vec<Token> {
    // A byte-order mark at the very start of the file is not text (spans stay offsets into
    // `src`, so they simply start after it).
    let bom = range.start == 0 && src[..range.end].starts_with('\u{feff}');
    let mut lx = Lexer {
        src,
        pos: range.start + if bom { '\u{feff}'.len_utf8() } else { 0 },
        end: range.end,
        limits,
        labels,
        // About one token per four bytes in derivations as written; growing past that is rare.
        toks: Vec::with_capacity(range.len() / 4 + 1),
        space: true,
        line_start: true,
        line_has_content: false,
        blank: false,
    };
    lx.run();
    let mut toks = lx.toks;
    for i in 0..toks.len() {
        toks[i].space_after = toks.get(i + 1).is_none_or(|t| t.space_before);
    }
    toks
}

impl<'a> Lexer<'a> {
    /// The unlexed rest of the range.
    fn rest(&self) -> &'a str {
        &self.src[self.pos..self.end]
    }

    fn peek(&self) -> Option<char> {
        // Most of a derivation is ASCII: read it as a byte, without slicing and decoding.
        match self.src.as_bytes().get(self.pos) {
            _ if self.pos >= self.end => None,
            Some(&b) if b.is_ascii() => Some(char::from(b)),
            _ => self.rest().chars().next(),
        }
    }

    fn peek_at(&self, pos: usize) -> Option<char> {
        self.src.get(pos..self.end).and_then(|s| s.chars().next())
    }

    fn push(&mut self, kind: Tok, start: usize) {
        self.toks.push(Token {
            kind,
            span: Span::new(start, self.pos),
            space_before: self.space,
            space_after: false,
            line_start: self.line_start,
            blank_before: self.blank,
            virtual_: false,
        });
        self.space = false;
        self.line_start = false;
        self.blank = false;
        self.line_has_content = true;
    }

    fn error(&mut self, start: usize, diag: Diagnostic) {
        self.push(Tok::Error(Box::new(diag)), start);
    }

    fn run(&mut self) {
        while let Some(c) = self.peek() {
            let start = self.pos;
            if c == '\n' {
                if !self.line_has_content {
                    self.blank = true;
                }
                self.pos += 1;
                self.space = true;
                self.line_start = true;
                self.line_has_content = false;
                continue;
            }
            if self.forbidden_at(self.pos) {
                self.forbidden_run(start);
                continue;
            }
            if c.is_whitespace() {
                self.pos += c.len_utf8();
                self.space = true;
                continue;
            }
            if c == '#' {
                self.comment();
                continue;
            }
            let label = (c == '(' && self.line_start && self.labels).then(|| self.label()).flatten();
            if let Some((text, end)) = label {
                self.pos = end;
                self.push(Tok::Label(text), start);
                continue;
            }
            if !c.is_ascii() && chars::superscript_letter(c) {
                self.pos += c.len_utf8();
                let span = Span::new(start, self.pos);
                let d = Diagnostic::error(
                    "syntax",
                    span,
                    format!("superscript letter `{c}` (U+{:04X}) cannot be read", c as u32),
                )
                .with_label("prints as an exponent")
                .with_note(
                    "an exponent is an integer (`x²`, `x^2`), and a name is plain letters, primes and a \
                     subscript; `ᵀ` is the only superscript letter (the transpose)",
                );
                self.error(start, d);
                continue;
            }
            if !c.is_ascii() && subscript_letter(c).is_some() {
                self.pos += c.len_utf8();
                let span = Span::new(start, self.pos);
                let msg = format!("subscript letter `{c}` with no name before it");
                let d = Diagnostic::error("syntax", span, msg)
                    .with_label("a subscript must follow a name")
                    .with_note("write the subscript against its name, as in `qₓ` (the same name as `q_x`)");
                self.error(start, d);
                continue;
            }
            if is_letter(c) {
                self.name(start);
                continue;
            }
            if let Some((n, d)) = vulgar_fraction(c) {
                // A vulgar fraction is one number, `n/d`, exactly.
                self.pos += c.len_utf8();
                self.push(Tok::Num(format!("{n}/{d}")), start);
                continue;
            }
            if let Some(end) = (c == '*').then(|| self.bold_name_end(start)).flatten() {
                self.bold_name(start, end);
                continue;
            }
            if c.is_ascii_digit() {
                self.number(start);
                continue;
            }
            if c == '"' {
                self.string(start);
                continue;
            }
            if superscript_digit(c).is_some() || c == '⁻' {
                self.superscript(start);
                continue;
            }
            self.pos += c.len_utf8();
            if let Some(kind) = single_char(c) {
                self.push(kind, start);
                continue;
            }
            // One error for a run of stray characters, not one per character.
            while let Some(d) = self.peek().filter(|&d| is_stray(d)) {
                if self.forbidden_at(self.pos) {
                    break;
                }
                self.pos += d.len_utf8();
            }
            let span = Span::new(start, self.pos);
            let mut d = Diagnostic::error("syntax", span, unexpected_message(&self.src[span.range()]))
                .with_label("not part of the language");
            if let Some(note) = chars::operator_lookalike(c) {
                d = d.with_note(note);
            } else if matches!(c, '″' | '‴' | '⁗') {
                d = d.with_note("write a double prime as two primes, `x''` or `x′′`");
            } else if matches!(c, '’' | '‘' | '`' | '´') {
                d = d.with_note("a prime is `'` or `′` (U+2032), directly after a name");
            } else if is_prime(c) {
                d = d.with_note("a prime must directly follow a name, as in `x'`");
            } else if c == '_' {
                d = d.with_note("`_` may only join letters (`x_y`) or start a subscript (`x_0`)");
            }
            self.error(start, d);
        }
    }

    /// Is the character at `pos` one that may not appear in a derivation at all (a control,
    /// bidi or invisible character, or a carriage return not followed by a line feed)?
    fn forbidden_at(&self, pos: usize) -> bool {
        match self.src.as_bytes().get(pos) {
            None => false,
            Some(b'\r') => self.src.as_bytes().get(pos + 1) != Some(&b'\n'),
            Some(&b) if b.is_ascii() => b != b'\t' && b != b'\n' && b.is_ascii_control(),
            _ => self.peek_at(pos).is_some_and(chars::forbidden),
        }
    }

    /// One error for a run of forbidden characters starting at `start`, naming the first.
    fn forbidden_run(&mut self, start: usize) {
        let first = self.peek_at(start).unwrap_or('\0');
        let mut n = 0;
        while self.pos < self.end && self.forbidden_at(self.pos) {
            self.pos += self.peek_at(self.pos).map_or(1, char::len_utf8);
            n += 1;
        }
        let mut msg = chars::forbidden_message(first);
        if n > 1 {
            msg.push_str(&format!(" (nor are the {} characters after it)", n - 1));
        }
        let d = Diagnostic::error("control", Span::new(start, self.pos), msg)
            .with_label("invisible or control character")
            .with_note("such characters can make text display differently from what is read; delete them");
        self.error(start, d);
        // Not whitespace: the statement it is in (or the line it is on) is not read past it.
    }

    /// `# …` to the end of the line; a forbidden character in it is still an error (a bidi
    /// override in a comment can reorder how the code before it is displayed).
    fn comment(&mut self) {
        let stop = self.pos + self.rest().find('\n').unwrap_or(self.end - self.pos);
        while self.pos < stop {
            if self.forbidden_at(self.pos) {
                let at = self.pos;
                let end = self.end;
                self.end = stop;
                self.forbidden_run(at);
                self.end = end;
            } else {
                self.pos += self.peek_at(self.pos).map_or(1, char::len_utf8);
            }
        }
        self.space = true;
        self.line_has_content = true;
    }

    /// `(LETTER [A-Za-z0-9]* . DIGITS [A-Za-z0-9']*)` followed by whitespace, a comment or the end.
    fn label(&self) -> Option<(String, usize)> {
        let s = &self.src[self.pos + 1..self.end];
        let b = s.as_bytes();
        let mut i = 0;
        if !b.first()?.is_ascii_alphabetic() {
            return None;
        }
        while i < b.len() && b[i].is_ascii_alphanumeric() {
            i += 1;
        }
        if b.get(i) != Some(&b'.') {
            return None;
        }
        i += 1;
        let digits = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i == digits {
            return None;
        }
        while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'\'') {
            i += 1;
        }
        if b.get(i) != Some(&b')') {
            return None;
        }
        let end = self.pos + 1 + i + 1;
        match self.peek_at(end) {
            None => {}
            Some(c) if c.is_whitespace() || c == '#' => {}
            Some(_) => return None,
        }
        Some((s[..i].to_string(), end))
    }

    /// A name: letters (and `_`+letter), primes, an optional subscript, primes. A switch between
    /// bold and plain letters ends the name: `R𝐱'` is `R 𝐱'` (a matrix times a vector), as
    /// printed, never one name.
    fn name(&mut self, start: usize) {
        // Room for the usual name, `x'0` or `𝐪`, with its primes and subscript: one allocation.
        let mut letters = String::with_capacity(12);
        let bold = self.peek().is_some_and(is_bold);
        let same = |c: char| {
            // ASCII letters first: most of a derivation, and no table lookup.
            if c.is_ascii() {
                return c.is_ascii_alphabetic() && !bold;
            }
            is_letter(c)
                && !chars::superscript_letter(c)
                && subscript_letter(c).is_none()
                && is_bold(c) == bold
        };
        while let Some(c) = self.peek() {
            if same(c) {
                letters.push(c);
                self.pos += c.len_utf8();
            } else if c == '_' && self.peek_at(self.pos + 1).is_some_and(same) {
                letters.push('_');
                self.pos += 1;
            } else {
                break;
            }
        }
        let bare = self.primes_and_subscript(&mut letters);
        match bare.then(|| Kw::from_word(&letters)).flatten() {
            Some(kw) => self.push(Tok::Kw(kw), start),
            None => self.push(Tok::Name(letters), start),
        }
    }

    /// Where the `**letters**` starting at `start` ends, if it is one.
    fn bold_name_end(&self, start: usize) -> Option<usize> {
        let inner = self.src[start..self.end].strip_prefix("**")?;
        let n = inner.bytes().take_while(u8::is_ascii_alphabetic).count();
        (n > 0 && inner[n..].starts_with("**")).then_some(start + 2 + n + 2)
    }

    fn bold_name(&mut self, start: usize, end: usize) {
        let mut letters: String = self.src[start + 2..end - 2].chars().map(bold).collect();
        self.pos = end;
        self.primes_and_subscript(&mut letters);
        self.push(Tok::Name(letters), start);
    }

    /// Reads the primes, subscript and primes after a name's letters, appending the canonical
    /// spelling (primes as `'`, then ASCII digits) to `name`. True if there were none.
    fn primes_and_subscript(&mut self, name: &mut String) -> bool {
        let before = self.pos;
        let primes = self.primes();
        name.extend(std::iter::repeat_n('\'', primes));
        // The subscript goes straight into `name`; primes written after it move before it.
        let digits_at = name.len();
        // Subscript letters are the name's `_` and letters: `qₓ` is `q_x`, `qₘₐₓ` is `q_max`.
        if self.peek().and_then(subscript_letter).is_some() {
            name.push('_');
            while let Some(l) = self.peek().and_then(subscript_letter) {
                name.push(l);
                self.pos += self.peek().map_or(1, char::len_utf8);
            }
        }
        match self.peek() {
            Some(c) if c.is_ascii_digit() => self.ascii_digits(name),
            Some('_') if self.peek_at(self.pos + 1).is_some_and(|c| c.is_ascii_digit()) => {
                self.pos += 1;
                self.ascii_digits(name);
            }
            Some(c) if subscript_digit(c).is_some() => {
                while let Some(d) = self.peek().and_then(subscript_digit) {
                    name.push(d);
                    self.pos += '₀'.len_utf8();
                }
            }
            _ => {}
        }
        let late = self.primes();
        if late > 0 {
            name.insert_str(digits_at, &"'".repeat(late));
        }
        self.pos == before
    }

    fn primes(&mut self) -> usize {
        let mut n = 0;
        while let Some(c) = self.peek().filter(|&c| is_prime(c)) {
            self.pos += c.len_utf8();
            n += 1;
        }
        n
    }

    fn ascii_digits(&mut self, out: &mut String) {
        let n = self.rest().bytes().take_while(u8::is_ascii_digit).count();
        out.push_str(&self.src[self.pos..self.pos + n]);
        self.pos += n;
    }

    /// Digits, then `.` and digits if a digit follows the `.`.
    fn number(&mut self, start: usize) {
        let mut text = String::new();
        self.ascii_digits(&mut text);
        if self.peek() == Some('.') && self.peek_at(self.pos + 1).is_some_and(|c| c.is_ascii_digit()) {
            text.push('.');
            self.pos += 1;
            self.ascii_digits(&mut text);
        }
        let digits = text.len() - usize::from(text.contains('.'));
        if digits > self.limits.max_number_digits {
            let span = Span::new(start, self.pos);
            let msg = format!(
                "this number has {digits} digits, more than the limit `max_number_digits` ({})",
                self.limits.max_number_digits
            );
            self.error(start, limit_diag("max_number_digits", span, msg));
        } else {
            self.push(Tok::Num(text), start);
        }
    }

    /// `"…"` with the escapes `\"` and `\\`; never runs past the end of the line.
    fn string(&mut self, start: usize) {
        self.pos += 1;
        let mut value = String::new();
        let mut bad_escape: Option<Span> = None;
        let mut control: Option<(Span, char)> = None;
        loop {
            if control.is_none() && self.forbidden_at(self.pos) {
                let c = self.peek_at(self.pos).unwrap_or('\0');
                if c != '\n' {
                    control = Some((Span::new(self.pos, self.pos + c.len_utf8()), c));
                }
            }
            match self.peek() {
                None | Some('\n') if control.is_none() => {
                    let span = Span::new(start, self.pos);
                    let d = Diagnostic::error("syntax", span, "unterminated string")
                        .with_label("this string has no closing `\"` on its line");
                    self.error(start, d);
                    return;
                }
                // The control character is the error to report (and the string ends here).
                None | Some('\n') => break,
                Some('"') => {
                    self.pos += 1;
                    break;
                }
                Some('\\') => {
                    self.pos += 1;
                    if control.is_none() && self.forbidden_at(self.pos) {
                        let c = self.peek_at(self.pos).unwrap_or('\0');
                        control = Some((Span::new(self.pos, self.pos + c.len_utf8()), c));
                    }
                    match self.peek() {
                        Some(c @ ('"' | '\\')) => {
                            value.push(c);
                            self.pos += 1;
                        }
                        Some(c) if c != '\n' => {
                            bad_escape.get_or_insert(Span::new(self.pos - 1, self.pos + c.len_utf8()));
                            self.pos += c.len_utf8();
                        }
                        _ => {}
                    }
                }
                Some(c) => {
                    value.push(c);
                    self.pos += c.len_utf8();
                }
            }
        }
        if let Some((span, c)) = control {
            let d = Diagnostic::error("control", span, chars::forbidden_message(c))
                .with_label("invisible or control character in a string");
            return self.error(start, d);
        }
        match bad_escape {
            Some(span) => {
                let text = &self.src[span.range()];
                let d = Diagnostic::error("syntax", span, format!("unknown escape `{text}` in a string"))
                    .with_label("unknown escape")
                    .with_note("the only escapes are `\\\"` for `\"` and `\\\\` for `\\`");
                self.error(start, d);
            }
            None => self.push(Tok::Str(value), start),
        }
    }

    /// Superscript digits (an exponent), optionally after `⁻`.
    fn superscript(&mut self, start: usize) {
        let negative = self.peek() == Some('⁻');
        if negative {
            self.pos += '⁻'.len_utf8();
        }
        let mut digits = String::new();
        while let Some(c) = self.peek() {
            let Some(d) = superscript_digit(c) else { break };
            digits.push(char::from(b'0' + d));
            self.pos += c.len_utf8();
        }
        let span = Span::new(start, self.pos);
        if digits.is_empty() {
            let d = Diagnostic::error("syntax", span, "expected superscript digits after `⁻`")
                .with_label("a negative exponent is written `⁻¹`, `⁻²`, …");
            return self.error(start, d);
        }
        if digits.len() > self.limits.max_number_digits {
            let msg = format!(
                "this exponent has {} digits, more than the limit `max_number_digits` ({})",
                digits.len(),
                self.limits.max_number_digits
            );
            return self.error(start, limit_diag("max_number_digits", span, msg));
        }
        let signed = if negative { format!("-{digits}") } else { digits };
        match signed.parse::<i64>() {
            Ok(n) => self.push(Tok::Super(n), start),
            Err(_) => self.error(start, exponent_too_large(span)),
        }
    }
}

/// The tokens that are one character.
fn single_char(c: char) -> Option<Tok> {
    Some(match c {
        '+' => Tok::Plus,
        '-' | '−' => Tok::Minus,
        '*' => Tok::Star,
        '∘' => Tok::Compose,
        '⊗' => Tok::Otimes,
        '∂' | '𝜕' => Tok::Partial,
        '•' | '·' | '⋅' | '.' => Tok::DotOp,
        '×' => Tok::CrossOp,
        '/' => Tok::Slash,
        '^' => Tok::Caret,
        '=' => Tok::Eq,
        ',' => Tok::Comma,
        ';' => Tok::Semi,
        '|' => Tok::Bar,
        '(' => Tok::Open(Bracket::Paren),
        ')' => Tok::Close(Bracket::Paren),
        '[' => Tok::Open(Bracket::Square),
        ']' => Tok::Close(Bracket::Square),
        '<' => Tok::Open(Bracket::Angle),
        '>' => Tok::Close(Bracket::Angle),
        '⟨' => Tok::Open(Bracket::Math),
        '⟩' => Tok::Close(Bracket::Math),
        'ᵀ' => Tok::Transpose,
        '\u{305}' | '\u{304}' => Tok::Overline,
        _ => return None,
    })
}

/// A character that cannot begin any token.
fn is_stray(c: char) -> bool {
    !(c.is_whitespace()
        || c == '#'
        || c == '"'
        || c == '⁻'
        || c.is_ascii_digit()
        || is_letter(c)
        || superscript_digit(c).is_some()
        || single_char(c).is_some())
}

pub(crate) fn exponent_too_large(span: Span) -> Diagnostic {
    limit_diag(
        "max_exponent",
        span,
        "this exponent is too large: it does not fit in a 64-bit integer (limit `max_exponent`)".to_string(),
    )
}

fn unexpected_message(text: &str) -> String {
    let show = |c: char| {
        if c.is_ascii_graphic() {
            format!("`{c}`")
        } else if c.is_control() {
            format!("U+{:04X}", c as u32)
        } else {
            format!("`{c}` (U+{:04X})", c as u32)
        }
    };
    let mut chars = text.chars();
    match (chars.next(), chars.next()) {
        (Some(c), None) => format!("unexpected character {}", show(c)),
        _ => {
            let shown: String = text
                .chars()
                .take(20)
                .map(|c| if c.is_control() { c.escape_default().to_string() } else { c.to_string() })
                .collect();
            let more = if text.chars().count() > 20 { "…" } else { "" };
            format!("unexpected characters `{shown}{more}`")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(src: &str) -> Vec<Tok> {
        lex(src, 0..src.len(), &Limits::default(), true).into_iter().map(|t| t.kind).collect()
    }

    fn name(s: &str) -> Tok {
        Tok::Name(s.to_string())
    }

    #[test]
    fn is_letter_agrees_with_unicode() {
        for c in (0..=0x10FFFF).filter_map(char::from_u32) {
            assert_eq!(is_letter(c), c.is_alphabetic() && c != 'ᵀ', "{c:?} (U+{:04X})", c as u32);
        }
    }

    #[test]
    fn peek_stops_at_the_end_of_the_range() {
        // A range that ends before the text does: the lexer must not read past it, ASCII or not.
        for src in ["a b", "𝐪 𝐱"] {
            let end = src.find(' ').unwrap();
            let toks = lex(src, 0..end, &Limits::default(), true);
            assert_eq!(toks.len(), 1, "{src}");
            assert_eq!(toks[0].span.end as usize, end);
        }
    }

    #[test]
    fn names_are_canonical() {
        for (src, canon) in [
            ("q0", "q0"),
            ("q₀", "q0"),
            ("q_0", "q0"),
            ("x′₁", "x'1"),
            ("x'_1", "x'1"),
            ("x_1'", "x'1"),
            ("x'1", "x'1"),
            ("**x**'", "𝐱'"),
            ("**Q**", "𝐐"),
            ("𝐪", "𝐪"),
            ("θ", "θ"),
            ("such_that", "such_that"),
            ("qₓ", "q_x"),
            ("q_x", "q_x"),
            ("qₘₐₓ", "q_max"),
            ("qₓ₁", "q_x1"),
            ("q_x1", "q_x1"),
            ("θᵢ", "θ_i"),
            ("x'ₜ", "x'_t"),
        ] {
            assert_eq!(kinds(src), vec![name(canon)], "{src}");
        }
    }

    #[test]
    fn a_subscript_ends_the_name() {
        assert_eq!(kinds("q0q3"), vec![name("q0"), name("q3")]);
        assert_eq!(kinds("2q1q2"), vec![Tok::Num("2".into()), name("q1"), name("q2")]);
        // Bold and plain letters do not mix in one name.
        assert_eq!(kinds("R𝐱'"), vec![name("R"), name("𝐱'")]);
        assert_eq!(kinds("𝐪x 𝐚𝐛"), vec![name("𝐪"), name("x"), name("𝐚𝐛")]);
    }

    #[test]
    fn letter_subscripts_and_fractions() {
        assert_eq!(kinds("qₓqᵧ"), vec![name("q_x"), name("q_γ")]);
        assert_eq!(kinds("½ x"), vec![Tok::Num("1/2".into()), name("x")]);
        assert_eq!(kinds("⅔⅞"), vec![Tok::Num("2/3".into()), Tok::Num("7/8".into())]);
        // A subscript letter alone is an error, never a name of its own.
        assert!(matches!(kinds("ₓ")[..], [Tok::Error(_)]), "{:?}", kinds("ₓ"));
    }

    #[test]
    fn keywords_only_when_bare() {
        assert_eq!(kinds("dot dot'"), vec![Tok::Kw(Kw::Dot), name("dot'")]);
        assert_eq!(kinds("let"), vec![Tok::Kw(Kw::Let)]);
    }

    #[test]
    fn postfix_tokens() {
        assert_eq!(
            kinds("q̄ᵀ²⁻¹"),
            vec![name("q"), Tok::Overline, Tok::Transpose, Tok::Super(2), Tok::Super(-1)]
        );
    }

    #[test]
    fn labels_only_at_line_start() {
        assert_eq!(kinds("(A.38u) x")[0], Tok::Label("A.38u".into()));
        assert_eq!(kinds("x (A.38) x")[1], Tok::Open(Bracket::Paren));
        assert_eq!(kinds("(A.38)x")[0], Tok::Open(Bracket::Paren));
        assert_eq!(kinds("(A.38)")[0], Tok::Label("A.38".into()));
    }

    #[test]
    fn numbers_and_dots() {
        assert_eq!(kinds("0.5"), vec![Tok::Num("0.5".into())]);
        assert_eq!(kinds("2.x"), vec![Tok::Num("2".into()), Tok::DotOp, name("x")]);
    }

    #[test]
    fn flags() {
        let t = lex("a -b\n  c", 0..8, &Limits::default(), true);
        assert!(t[1].space_before && !t[1].space_after);
        assert!(t[2].space_after && !t[2].space_before);
        assert!(t[3].line_start && !t[3].blank_before);
        let t = lex("a\n\n# c\nb", 0..8, &Limits::default(), true);
        assert!(t[1].blank_before);
    }

    #[test]
    fn strings() {
        assert_eq!(kinds(r#""a \"b\" \\""#), vec![Tok::Str(r#"a "b" \"#.into())]);
        assert!(matches!(&kinds("\"abc\nx")[..], [Tok::Error(_), Tok::Name(_)]));
    }

    #[test]
    fn errors_are_tokens() {
        match &kinds("a @ b")[1] {
            Tok::Error(d) => assert_eq!(d.message, "unexpected character `@`"),
            t => panic!("{t:?}"),
        }
        // A run of stray characters is one error.
        assert_eq!(kinds("a @$' b").len(), 3);
        match &kinds("@$")[0] {
            Tok::Error(d) => assert_eq!(d.message, "unexpected characters `@$`"),
            t => panic!("{t:?}"),
        }
    }
}
