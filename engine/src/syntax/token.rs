//! Tokens: what the lexer produces and the parser reads — brackets, keywords, the token
//! kinds with their payloads, and a token with its span and whitespace flags.

use crate::diag::{Diagnostic, Span};

/// The four kinds of bracket that must balance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Bracket {
    /// `( )`
    Paren,
    /// `[ ]`
    Square,
    /// `< >`
    Angle,
    /// `⟨ ⟩`
    Math,
}

impl Bracket {
    pub(crate) fn open_str(self) -> &'static str {
        match self {
            Bracket::Paren => "(",
            Bracket::Square => "[",
            Bracket::Angle => "<",
            Bracket::Math => "⟨",
        }
    }

    pub(crate) fn close_str(self) -> &'static str {
        match self {
            Bracket::Paren => ")",
            Bracket::Square => "]",
            Bracket::Angle => ">",
            Bracket::Math => "⟩",
        }
    }
}

/// Reserved words. `dot` and `cross` are operators (and builtin functions when a `(` follows
/// directly); the others introduce or structure statements.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kw {
    Symbols,
    Symbol,
    Let,
    Such,
    That,
    Assume,
    Printed,
    Reading,
    Erratum,
    Dot,
    Cross,
    Convention,
}

impl Kw {
    pub(crate) fn from_word(word: &str) -> Option<Kw> {
        Some(match word {
            "symbols" => Kw::Symbols,
            "symbol" => Kw::Symbol,
            "let" => Kw::Let,
            "such" => Kw::Such,
            "that" => Kw::That,
            "assume" => Kw::Assume,
            "printed" => Kw::Printed,
            "reading" => Kw::Reading,
            "erratum" => Kw::Erratum,
            "dot" => Kw::Dot,
            "convention" => Kw::Convention,
            "cross" => Kw::Cross,
            _ => return None,
        })
    }

    pub(crate) fn as_str(self) -> &'static str {
        match self {
            Kw::Symbols => "symbols",
            Kw::Symbol => "symbol",
            Kw::Let => "let",
            Kw::Such => "such",
            Kw::That => "that",
            Kw::Assume => "assume",
            Kw::Printed => "printed",
            Kw::Reading => "reading",
            Kw::Erratum => "erratum",
            Kw::Dot => "dot",
            Kw::Convention => "convention",
            Kw::Cross => "cross",
        }
    }

    /// Keywords that can only begin a statement: a line starting with one of them is a new
    /// statement even inside an unclosed bracket.
    pub(crate) fn starts_statement(self) -> bool {
        !matches!(self, Kw::Dot | Kw::Cross | Kw::Such | Kw::That)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Tok {
    /// A name that is not a keyword, in canonical spelling (see [`super::ast::Ident`]).
    Name(String),
    Kw(Kw),
    /// Digits with an optional fraction, as written.
    Num(String),
    /// A string literal, escapes resolved.
    Str(String),
    /// `(A.38)` at the start of a line: the text between the parentheses.
    Label(String),
    Plus,
    /// `-` or `−`.
    Minus,
    Star,
    /// `∘`
    Compose,
    /// `⊗`
    Otimes,
    /// `∂` (also the mathematical italic `𝜕`): a partial derivative, `∂(e)/∂x`.
    Partial,
    /// `•`, `·`, `⋅` or `.` (the keyword `dot` is [`Kw::Dot`]).
    DotOp,
    /// `×` (the keyword `cross` is [`Kw::Cross`]).
    CrossOp,
    Slash,
    Caret,
    Eq,
    Comma,
    Semi,
    Bar,
    Open(Bracket),
    Close(Bracket),
    /// Superscript digits, optionally after `⁻`: an exponent.
    Super(i64),
    /// `ᵀ`
    Transpose,
    /// A combining overline (U+0305) or macron (U+0304).
    Overline,
    /// Something that could not be lexed; the diagnostic says what.
    Error(Box<Diagnostic>),
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Token {
    pub kind: Tok,
    pub span: Span,
    /// Whitespace, a comment, a line break or the start of the input comes right before.
    pub space_before: bool,
    /// Whitespace, a comment, a line break or the end of the input comes right after.
    pub space_after: bool,
    /// The first token of its line.
    pub line_start: bool,
    /// A line holding nothing but whitespace lies between the previous token and this one.
    pub blank_before: bool,
    /// Made up by the parser to close a bracket the text left open (never produced by the lexer).
    pub virtual_: bool,
}

impl Tok {
    /// The binary operators written as symbols (`dot` and `cross` are keywords, apart): the one
    /// list of them, for lines that end in one and lines that start with one.
    pub(crate) fn is_operator_symbol(&self) -> bool {
        matches!(
            self,
            Tok::Plus
                | Tok::Minus
                | Tok::Star
                | Tok::Compose
                | Tok::Otimes
                | Tok::DotOp
                | Tok::CrossOp
                | Tok::Slash
        )
    }
}

impl Token {
    /// True for the tokens after which a line break does not end the statement.
    pub(crate) fn continues_line(&self) -> bool {
        self.kind.is_operator_symbol()
            || matches!(self.kind, Tok::Eq | Tok::Comma | Tok::Kw(Kw::Dot | Kw::Cross))
    }
}

/// Shown with "`let` is a keyword" errors.
pub(crate) const KEYWORD_NOTE: &str = "the keywords are symbols, symbol, let, such, that, assume, printed, \
                            reading, erratum, convention, dot and cross";
