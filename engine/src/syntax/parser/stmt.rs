//! Statements: `symbols`, `let` (patterns, `such that`, functions), `assume`, `convention` and
//! claims, each as one [`StmtKind`] from the tokens of its segment.

use super::*;

impl Parser<'_> {
    /// A statement body: `symbols`, `let`, `assume` or a claim.
    pub(super) fn statement(&mut self) -> PResult<StmtKind> {
        match self.peek_kind() {
            None => Err(self.expected("a statement")),
            Some(Tok::Kw(Kw::Symbols | Kw::Symbol)) => self.symbols(),
            Some(Tok::Kw(Kw::Let)) => self.let_(),
            Some(Tok::Kw(Kw::Assume)) => self.assume(),
            Some(Tok::Kw(Kw::Convention)) => self.convention(),
            Some(Tok::Kw(kw @ (Kw::Printed | Kw::Reading | Kw::Erratum | Kw::Such | Kw::That))) => {
                let kw = *kw;
                let mut d = syntax(self.here(), format!("expected a statement, found `{}`", kw.as_str()))
                    .with_label(format!("`{}` cannot start a statement here", kw.as_str()));
                d = match kw {
                    Kw::Such | Kw::That => {
                        d.with_note("`such that` goes on the line of its `let`: `let R such that …`")
                    }
                    _ => d.with_note(BLOCK_NOTE),
                };
                Err(self.fail(d))
            }
            Some(_) => self.claim(),
        }
    }

    pub(super) fn ident(&mut self) -> PResult<Ident> {
        match self.peek_kind() {
            Some(Tok::Name(_)) => {
                let t = self.bump();
                let Tok::Name(name) = t.kind else { unreachable!() };
                Ok(Ident { name, span: t.span })
            }
            Some(Tok::Kw(kw)) => {
                let kw = *kw;
                Err(self.keyword_as_name(kw))
            }
            _ => Err(self.expected("a name")),
        }
    }

    /// `convention PRODUCT [ORDER]` or `convention ORDER`: the product is `hamilton` or `jpl`
    /// (either case, `JPL`), the order `scalar-first` or `scalar-last` (also `scalar first`,
    /// `scalar last`; it lexes as the names `scalar`, `first`/`last`, with or without a `-`).
    pub(super) fn convention(&mut self) -> PResult<StmtKind> {
        let kw = self.bump();
        let product = match self.peek_kind() {
            Some(Tok::Name(n)) => match n.to_lowercase().as_str() {
                "hamilton" => Some(Convention::Hamilton),
                "jpl" => Some(Convention::Jpl),
                _ => None,
            },
            _ => None,
        };
        if product.is_some() {
            self.bump();
        }
        let order = self.order()?;
        if product.is_none() && order.is_none() {
            let d = syntax(
                self.here(),
                "expected `hamilton` or `jpl` (the product) or `scalar-first` or `scalar-last` (the order) \
                 after `convention`",
            )
            .with_label("the product `⊗` stands for, or the order of a quaternion's 4-vector")
            .with_secondary(kw.span, "this statement says what `⊗` means and how a quaternion is a 4-vector")
            .with_note(
                "`convention hamilton`: q ⊗ p is Hamilton's product q ∘ p (Solà); `convention jpl`: \
                 q ⊗ p = p ∘ q, the JPL product (Trawny and Roumeliotis); then optionally \
                 `scalar-first` (col(q) = (q0, q1, q2, q3), the default) or `scalar-last` \
                 (col(q) = (q1, q2, q3, q0), Trawny's [𝐪; q4]), e.g. `convention jpl scalar-last`",
            );
            return Err(self.fail(d));
        }
        self.expect_end(
            "the end of the statement (`convention` takes a product, `hamilton` or `jpl`, then an order, \
             `scalar-first` or `scalar-last`)",
        )?;
        Ok(StmtKind::Convention(Conventions { product, order }))
    }

    /// `scalar-first`, `scalar-last` (or without the `-`), if the statement goes on with `scalar`.
    fn order(&mut self) -> PResult<Option<Order>> {
        match self.peek_kind() {
            Some(Tok::Name(n)) if n.eq_ignore_ascii_case("scalar") => {}
            _ => return Ok(None),
        }
        let scalar = self.bump();
        self.eat(&Tok::Minus);
        let order = match self.peek_kind() {
            Some(Tok::Name(n)) => match n.to_lowercase().as_str() {
                "first" => Some(Order::ScalarFirst),
                "last" => Some(Order::ScalarLast),
                _ => None,
            },
            _ => None,
        };
        let Some(order) = order else {
            let d = syntax(self.here(), "expected `scalar-first` or `scalar-last`")
                .with_label("`first` or `last`")
                .with_secondary(scalar.span, "the order of a quaternion's 4-vector")
                .with_note(
                    "`scalar-first`: col(q) = (q0, q1, q2, q3) (Solà's [qw qx qy qz]ᵀ); `scalar-last`: \
                     col(q) = (q1, q2, q3, q0) (Trawny's [q1 q2 q3 q4]ᵀ = [𝐪; q4])",
                );
            return Err(self.fail(d));
        };
        self.bump();
        Ok(Some(order))
    }

    /// `symbols a b c` (commas between the names are allowed too).
    pub(super) fn symbols(&mut self) -> PResult<StmtKind> {
        let kw = self.bump();
        let mut names = Vec::new();
        while self.peek().is_some() {
            if !names.is_empty() && self.eat(&Tok::Comma).is_some() && self.peek().is_none() {
                return Err(self.expected("a name after `,`"));
            }
            names.push(self.ident()?);
        }
        if names.is_empty() {
            let what = format!("a name after `{}`", &self.src[kw.span.range()]);
            return Err(self.expected(&what));
        }
        Ok(StmtKind::Symbols(names))
    }

    /// `let PATTERN = e1 = e2 …` or `let NAME such that LHS = RHS`.
    pub(super) fn let_(&mut self) -> PResult<StmtKind> {
        self.bump();
        let is_function = matches!(self.peek_kind(), Some(Tok::Name(_)))
            && self.nth(1).is_some_and(|t| {
                t.kind == Tok::Open(crate::syntax::lexer::Bracket::Paren) && !t.space_before
            });
        if is_function {
            return self.function();
        }
        let pattern = self.pattern()?;
        if self.eat(&Tok::Kw(Kw::Such)).is_some() {
            if self.eat(&Tok::Kw(Kw::That)).is_none() {
                return Err(self.expected("`that` after `such`"));
            }
            let Pattern::Name(name) = pattern else {
                let d = syntax(pattern.span(), "`let … such that` defines a single name, not a pattern")
                    .with_label("write one name here");
                return Err(self.fail(d));
            };
            let lhs = self.expr_top()?;
            if self.eat(&Tok::Eq).is_none() {
                return Err(self.expected("`=` in `let … such that lhs = rhs`"));
            }
            let rhs = self.expr_top()?;
            if self.is(&Tok::Eq) {
                let d =
                    syntax(self.here(), "`let … such that` takes exactly one `=`").with_label("second `=`");
                return Err(self.fail(d));
            }
            self.expect_end("the end of the statement")?;
            return Ok(StmtKind::LetSuchThat { name, lhs, rhs });
        }
        if self.eat(&Tok::Eq).is_none() {
            let what = if matches!(pattern, Pattern::Name(_)) {
                "`=` or `such that` after the name"
            } else {
                "`=` after the pattern"
            };
            return Err(self.expected(what));
        }
        let chain = self.chain()?;
        Ok(StmtKind::Let { pattern, chain })
    }

    /// `let R(p, …) = body` (after `let`): the parameters are patterns, the body one expression.
    pub(super) fn function(&mut self) -> PResult<StmtKind> {
        use crate::syntax::lexer::Bracket;
        let name = self.ident()?;
        let open = self.bump().span;
        self.enter(open)?;
        let mut params = Vec::new();
        loop {
            params.push(self.pattern()?);
            if self.eat(&Tok::Comma).is_none() {
                break;
            }
        }
        if self.eat(&Tok::Close(Bracket::Paren)).is_none() {
            return Err(self.expected("`,` or `)` after a parameter"));
        }
        self.leave();
        if self.eat(&Tok::Eq).is_none() {
            return Err(self.expected("`=` after the parameters"));
        }
        let body = self.expr_top()?;
        if self.is(&Tok::Eq) {
            let d = syntax(self.here(), "a function definition has one right side")
                .with_label("second `=`")
                .with_note(format!(
                    "state claims about `{}` on their own lines, applied to arguments: `{}(p) = …`",
                    name.name, name.name
                ));
            return Err(self.fail(d));
        }
        self.expect_end("the end of the function definition")?;
        Ok(StmtKind::Function { name, params, body })
    }

    /// `e1 = e2 = …` to the end of the statement.
    pub(super) fn chain(&mut self) -> PResult<Vec<crate::syntax::ast::Expr>> {
        let mut chain = vec![self.expr_top()?];
        while self.eat(&Tok::Eq).is_some() {
            chain.push(self.expr_top()?);
        }
        self.expect_end("`=` or the end of the statement")?;
        Ok(chain)
    }

    /// `assume lhs = rhs`, exactly one `=`.
    pub(super) fn assume(&mut self) -> PResult<StmtKind> {
        self.bump();
        let lhs = self.expr_top()?;
        if self.eat(&Tok::Eq).is_none() {
            return Err(self.expected("`=` in `assume lhs = rhs`"));
        }
        let rhs = self.expr_top()?;
        if self.is(&Tok::Eq) {
            let d = syntax(self.here(), "`assume` takes exactly one `=`: `assume lhs = rhs`")
                .with_label("second `=`")
                .with_note("to assume several equalities, write one `assume` line for each");
            return Err(self.fail(d));
        }
        self.expect_end("the end of the statement")?;
        Ok(StmtKind::Assume { lhs, rhs })
    }

    /// `e1 = e2 [= e3 …]`.
    pub(super) fn claim(&mut self) -> PResult<StmtKind> {
        let chain = self.chain()?;
        if chain.len() == 1 {
            let d = syntax(chain[0].span, "a statement needs `=`: write a claim `a = b`, or `let name = …`")
                .with_label("an expression on its own says nothing");
            return Err(self.fail(d));
        }
        Ok(StmtKind::Claim(chain))
    }

    // ---- patterns -----------------------------------------------------------------------

    /// A name, `(p, p)` or `<p p p>` / `⟨p, p, p⟩`.
    pub(super) fn pattern(&mut self) -> PResult<Pattern> {
        use crate::syntax::lexer::Bracket;
        match self.peek_kind() {
            Some(Tok::Name(_) | Tok::Kw(_)) => Ok(Pattern::Name(self.ident()?)),
            Some(Tok::Open(Bracket::Paren)) => {
                let open = self.bump();
                self.enter(open.span)?;
                let scalar = self.pattern()?;
                if self.eat(&Tok::Comma).is_none() {
                    return Err(self.expected("`,` in the quaternion pattern `(s, 𝐯)`"));
                }
                let vector = self.pattern()?;
                let Some(close) = self.eat(&Tok::Close(Bracket::Paren)) else {
                    if matches!(self.peek_kind(), Some(Tok::Error(_))) {
                        return Err(Fail);
                    }
                    let found = self.describe(self.peek());
                    let d = syntax(
                        self.here(),
                        format!(
                            "a quaternion pattern `(s, 𝐯)` has exactly two parts: expected `)`, found {found}"
                        ),
                    )
                    .with_label("expected `)`")
                    .with_note("to split the vector part too, write `(s, <a b c>)`");
                    return Err(self.fail(d));
                };
                self.leave();
                Ok(Pattern::Quat {
                    scalar: Box::new(scalar),
                    vector: Box::new(vector),
                    span: open.span.to(close),
                })
            }
            Some(Tok::Open(b @ (Bracket::Angle | Bracket::Math))) => {
                let b = *b;
                let open = self.bump();
                self.enter(open.span)?;
                let mut items = Vec::new();
                let mut after_comma = false;
                let close = loop {
                    if let Some(close) = self.eat(&Tok::Close(b)) {
                        if after_comma {
                            self.pos -= 1;
                            return Err(self.expected("a name after `,`"));
                        }
                        if items.is_empty() {
                            let d = syntax(open.span.to(close), "empty vector pattern")
                                .with_label("expected names between the brackets");
                            return Err(self.fail(d));
                        }
                        break close;
                    }
                    // `<q0q1>` lexes as two names, but reads as one: insist on a separator.
                    if !items.is_empty() && !after_comma && !self.peek().is_some_and(|t| t.space_before) {
                        let d = syntax(
                            self.here(),
                            "a vector pattern needs its names separated by spaces or commas",
                        )
                        .with_label("put a space or a comma before this");
                        return Err(self.fail(d));
                    }
                    items.push(self.pattern()?);
                    after_comma = self.eat(&Tok::Comma).is_some();
                };
                self.leave();
                Ok(Pattern::Vector { items, span: open.span.to(close) })
            }
            _ => Err(self.expected("a name, `(s, 𝐯)` or `⟨a, b, c⟩`")),
        }
    }
}
