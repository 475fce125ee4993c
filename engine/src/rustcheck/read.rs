//! A Rust function body (syn) → the checker's language ([`super::ir`]). Everything this does not
//! list is an error on the construct: loops, unknown calls and methods, macros other than
//! assertions, casts, compound assignment, `let` without a value, items, closures, references.

use proc_macro2::Span;
use quote::ToTokens;
use syn::spanned::Spanned;

use super::ir::{BinOp, Block, Ctor, Expr, Kind, Let, Method, Pat};
use crate::algebra::Rational;

/// Statement macros that can only stop the function, never change what it returns: they are
/// skipped (and listed in the result).
pub const ASSERTIONS: &[&str] = &[
    "assert",
    "assert_eq",
    "assert_ne",
    "debug_assert",
    "debug_assert_eq",
    "debug_assert_ne",
    "glam_assert",
];

/// What the reader needs to know about the function.
pub(crate) struct Context<'a> {
    /// Significand bits of the element type (24 for f32, 53 for f64 and generic types): a float
    /// literal must be an exact binary fraction with at most this many.
    pub mantissa: u32,
    /// The glam type `Self` is, in a method of an `impl` of it.
    pub self_ctor: Option<Ctor>,
    pub max_nesting: usize,
    pub max_digits: usize,
    /// Assertions skipped, as written.
    pub skipped: Vec<String>,
    /// Functions a call may name (the file's, for `versor check`; none in the macro, which sees
    /// only its own item).
    pub callees: &'a [syn::ItemFn],
    /// The calls being read, innermost last: recursion is refused.
    pub stack: Vec<String>,
}

type R<T> = Result<T, syn::Error>;

fn err<T>(span: Span, msg: impl Into<String>) -> R<T> {
    Err(syn::Error::new(span, msg.into()))
}

fn err_on<T>(t: &dyn ToTokens, msg: impl Into<String>) -> R<T> {
    Err(syn::Error::new_spanned(t.to_token_stream(), msg.into()))
}

impl Context<'_> {
    pub(crate) fn block(&mut self, b: &syn::Block, depth: usize) -> R<Block> {
        self.deep(b.span(), depth)?;
        let mut lets = Vec::new();
        let n = b.stmts.len();
        let mut tail = None;
        for (i, s) in b.stmts.iter().enumerate() {
            let last = i + 1 == n;
            match s {
                syn::Stmt::Local(l) => {
                    if let Some(ty) = l.pat.to_token_stream().to_string().strip_prefix("mut ") {
                        return err_on(
                            &l.pat,
                            format!("`mut {ty}`: the checker reads bindings that are never reassigned"),
                        );
                    }
                    let Some(init) = &l.init else {
                        return err_on(l, "a `let` without a value is not read: bind each name to its value");
                    };
                    if let Some((_, d)) = &init.diverge {
                        return err_on(&**d, "`let … else` is not read by the checker");
                    }
                    let pat = self.pat(&l.pat, depth + 1)?;
                    let init = self.expr(&init.expr, depth + 1)?;
                    lets.push(Let { pat, init });
                }
                syn::Stmt::Expr(e, None) if last => tail = Some(self.expr(e, depth + 1)?),
                syn::Stmt::Expr(syn::Expr::Return(r), _) if last => match &r.expr {
                    Some(e) => tail = Some(self.expr(e, depth + 1)?),
                    None => {
                        return err_on(r, "`return` without a value: the function must return its result");
                    }
                },
                syn::Stmt::Expr(syn::Expr::Return(r), _) => {
                    return err_on(
                        r,
                        "an early `return` is not read: return only at the end (use `if`/`else` for branches)",
                    );
                }
                syn::Stmt::Expr(syn::Expr::Macro(m), _) => self.statement_macro(&m.mac)?,
                syn::Stmt::Macro(m) => self.statement_macro(&m.mac)?,
                syn::Stmt::Expr(e, _) => {
                    return err_on(
                        e,
                        format!(
                            "this statement is not read by the checker ({}): a checked body is `let` bindings and a final value",
                            what(e)
                        ),
                    );
                }
                syn::Stmt::Item(it) => {
                    return err_on(it, "items inside the body are not read by the checker");
                }
            }
        }
        match tail {
            Some(tail) => Ok(Block { lets, tail }),
            None => err(b.span(), "this block has no value: end it with the result expression"),
        }
    }

    fn statement_macro(&mut self, m: &syn::Macro) -> R<()> {
        let name = m.path.segments.last().map(|s| s.ident.to_string()).unwrap_or_default();
        if m.path.segments.len() == 1 && ASSERTIONS.contains(&name.as_str()) {
            self.skipped.push(m.to_token_stream().to_string());
            return Ok(());
        }
        err_on(
            m,
            format!(
                "the macro `{}!` is not read by the checker (only assertions, which cannot change the result, are skipped: {})",
                m.path.to_token_stream().to_string().replace(' ', ""),
                ASSERTIONS.iter().map(|a| format!("`{a}!`")).collect::<Vec<_>>().join(", ")
            ),
        )
    }

    fn deep(&self, span: Span, depth: usize) -> R<()> {
        if depth > self.max_nesting {
            return err(
                span,
                format!(
                    "this body nests deeper than the limit `max_nesting` = {}; {}",
                    self.max_nesting,
                    crate::Limits::how_to_raise("max_nesting")
                ),
            );
        }
        Ok(())
    }

    fn pat(&mut self, p: &syn::Pat, depth: usize) -> R<Pat> {
        self.deep(p.span(), depth)?;
        match p {
            syn::Pat::Ident(i) if i.by_ref.is_none() && i.mutability.is_none() && i.subpat.is_none() => {
                Ok(Pat::Name(i.ident.to_string()))
            }
            syn::Pat::Wild(_) => Ok(Pat::Wild),
            syn::Pat::Type(t) => self.pat(&t.pat, depth + 1),
            syn::Pat::Paren(t) => self.pat(&t.pat, depth + 1),
            syn::Pat::Tuple(t) => {
                if t.elems.iter().any(|e| matches!(e, syn::Pat::Rest(_))) {
                    return err_on(t, "`..` in a pattern is not read: name every element");
                }
                let v = t.elems.iter().map(|e| self.pat(e, depth + 1)).collect::<R<Vec<_>>>()?;
                Ok(Pat::Tuple(v, t.span()))
            }
            syn::Pat::Slice(t) => {
                if t.elems.iter().any(|e| matches!(e, syn::Pat::Rest(_))) {
                    return err_on(t, "`..` in a pattern is not read: name every element");
                }
                let v = t.elems.iter().map(|e| self.pat(e, depth + 1)).collect::<R<Vec<_>>>()?;
                Ok(Pat::Array(v, t.span()))
            }
            other => err_on(other, "this pattern is not read: use a name, `_`, a tuple or an array of them"),
        }
    }

    pub(crate) fn expr(&mut self, e: &syn::Expr, depth: usize) -> R<Expr> {
        self.deep(e.span(), depth)?;
        let d = depth + 1;
        let span = e.span();
        let boxed = |me: &mut Self, x: &syn::Expr| me.expr(x, d).map(Box::new);
        let kind = match e {
            syn::Expr::Paren(p) => return self.expr(&p.expr, d),
            syn::Expr::Group(g) => return self.expr(&g.expr, d),
            syn::Expr::Lit(l) => Kind::Num(self.literal(&l.lit)?),
            syn::Expr::Path(p) => match p.path.get_ident() {
                Some(id) if p.qself.is_none() => Kind::Var(id.to_string()),
                _ => {
                    return err_on(
                        p,
                        "this path is not read by the checker: only local names and parameters (constants are not looked up)",
                    );
                }
            },
            syn::Expr::Binary(b) => {
                let op = match b.op {
                    syn::BinOp::Add(_) => BinOp::Add,
                    syn::BinOp::Sub(_) => BinOp::Sub,
                    syn::BinOp::Mul(_) => BinOp::Mul,
                    syn::BinOp::Div(_) => BinOp::Div,
                    _ => {
                        return err_on(
                            &b.op,
                            format!(
                                "the operator `{}` is not read here: the checker reads `+ - * /` (and comparisons in `if` conditions)",
                                b.op.to_token_stream()
                            ),
                        );
                    }
                };
                Kind::Bin(op, boxed(self, &b.left)?, boxed(self, &b.right)?)
            }
            syn::Expr::Unary(u) => match u.op {
                syn::UnOp::Neg(_) => Kind::Neg(boxed(self, &u.expr)?),
                _ => return err_on(&u.op, "only unary minus is read by the checker"),
            },
            syn::Expr::Tuple(t) => Kind::Tuple(t.elems.iter().map(|x| self.expr(x, d)).collect::<R<_>>()?),
            syn::Expr::Array(a) => Kind::Array(a.elems.iter().map(|x| self.expr(x, d)).collect::<R<_>>()?),
            syn::Expr::Index(i) => {
                let k = index_literal(&i.index)?;
                Kind::Index(boxed(self, &i.expr)?, k)
            }
            syn::Expr::Field(f) => match &f.member {
                syn::Member::Unnamed(i) => Kind::Index(boxed(self, &f.base)?, i.index as usize),
                syn::Member::Named(n) => {
                    let name = n.to_string();
                    let c = match name.as_str() {
                        "x" => 'x',
                        "y" => 'y',
                        "z" => 'z',
                        "w" => 'w',
                        _ => {
                            return err_on(
                                n,
                                format!(
                                    "the field `{name}` is not read: the checker reads `.x .y .z .w` of glam vectors and quaternions"
                                ),
                            );
                        }
                    };
                    Kind::Field(boxed(self, &f.base)?, c)
                }
            },
            syn::Expr::MethodCall(m) => self.method(m, d)?,
            syn::Expr::Call(c) => {
                let syn::Expr::Path(p) = &*c.func else {
                    return err_on(&c.func, "only calls of named glam constructors are read by the checker");
                };
                let segs: Vec<String> = p.path.segments.iter().map(|s| s.ident.to_string()).collect();
                // `<T as versor::Real>::constant(n, d)`, as generated kernels write n/d.
                if segs.last().is_some_and(|s| s == "constant") && (p.qself.is_some() || segs.len() == 2) {
                    let [n, d] = [0, 1].map(|i| c.args.get(i).map(int_literal));
                    let (Some(Ok(n)), Some(Ok(d)), 2) = (n, d, c.args.len()) else {
                        return err_on(
                            c,
                            "`Real::constant` is read with two integer literals, `constant(n, d)` = n/d",
                        );
                    };
                    let v = Rational::new(i64::from(n), i64::from(d))
                        .ok_or_else(|| syn::Error::new(c.span(), "`constant(n, 0)` divides by zero"))?;
                    exact_binary(&v, self.mantissa, c.span(), &c.to_token_stream().to_string())?;
                    return Ok(Expr { kind: Kind::Num(v), span });
                }
                let ctor = match segs.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
                    ["vec3" | "dvec3"] => Some((Ctor::Vec3, 3)),
                    [t, "new"] if matches!(*t, "Vec3" | "DVec3" | "Vec3A") => Some((Ctor::Vec3, 3)),
                    [t, "from_xyzw"] if matches!(*t, "Quat" | "DQuat") => Some((Ctor::Quat, 4)),
                    [t, "from_cols"] if matches!(*t, "Mat3" | "DMat3" | "Mat3A") => Some((Ctor::Mat3Cols, 3)),
                    ["Self", f] => match (self.self_ctor, *f) {
                        (Some(Ctor::Vec3), "new") => Some((Ctor::Vec3, 3)),
                        (Some(Ctor::Quat), "from_xyzw") => Some((Ctor::Quat, 4)),
                        (Some(Ctor::Mat3Cols), "from_cols") => Some((Ctor::Mat3Cols, 3)),
                        _ => None,
                    },
                    _ => None,
                };
                if let (None, Some(id)) = (ctor, p.path.get_ident()) {
                    if let Some(callee) = self.callees.iter().find(|f| f.sig.ident == *id) {
                        return self.call(c, callee, d);
                    }
                }
                let Some((ctor, n)) = ctor else {
                    return err_on(
                        &c.func,
                        format!(
                            "the call `{}(…)` is not read by the checker: it reads the glam constructors `Vec3::new`, `Quat::from_xyzw` and `Mat3::from_cols` (and `Self::…` in their impls), and with `versor check` the functions of the same file (and the kernels it declares), not other functions",
                            p.to_token_stream().to_string().replace(' ', "")
                        ),
                    );
                };
                if c.args.len() != n {
                    return err_on(c, format!("this constructor takes {n} arguments"));
                }
                Kind::Ctor(ctor, c.args.iter().map(|x| self.expr(x, d)).collect::<R<_>>()?)
            }
            syn::Expr::If(i) => {
                let mut operands = Vec::new();
                self.condition(&i.cond, d, &mut operands)?;
                let then = self.block(&i.then_branch, d)?;
                let Some((_, other)) = &i.else_branch else {
                    return err_on(
                        i,
                        "an `if` without `else` has no value: the checker reads `if … { … } else { … }`",
                    );
                };
                let other = match &**other {
                    syn::Expr::Block(b) => self.block(&b.block, d)?,
                    // `else if`: a block whose value is the inner `if`.
                    e => Block { lets: Vec::new(), tail: self.expr(e, d)? },
                };
                Kind::If(operands, Box::new(then), Box::new(other))
            }
            syn::Expr::Block(b) if b.label.is_none() => Kind::Block(Box::new(self.block(&b.block, d)?)),
            syn::Expr::Cast(c) => {
                return err_on(c, "`as` casts are not read: the checker cannot model the conversion exactly");
            }
            other => {
                return err_on(other, format!("{} is not read by the checker", what(other)));
            }
        };
        Ok(Expr { kind, span })
    }

    /// A call of a function of the file: read from its body, with its parameters as patterns.
    fn call(&mut self, c: &syn::ExprCall, callee: &syn::ItemFn, d: usize) -> R<Expr> {
        let name = callee.sig.ident.to_string();
        if self.stack.contains(&name) {
            return err_on(
                c,
                format!("`{name}` calls itself (through {}): recursion is not read", self.stack.join(" → ")),
            );
        }
        if c.args.len() != callee.sig.inputs.len() {
            return err_on(c, format!("`{name}` takes {} arguments", callee.sig.inputs.len()));
        }
        let mut pats = Vec::new();
        for a in &callee.sig.inputs {
            match a {
                syn::FnArg::Typed(pt) => pats.push(self.pat(&pt.pat, d)?),
                syn::FnArg::Receiver(r) => return err_on(r, "a called function must take no `self`"),
            }
        }
        let args = c.args.iter().map(|x| self.expr(x, d)).collect::<R<Vec<_>>>()?;
        self.stack.push(name);
        let body = self.block(&callee.block, d);
        self.stack.pop();
        Ok(Expr { kind: Kind::Call(pats, Box::new(body?), args), span: c.span() })
    }

    fn method(&mut self, m: &syn::ExprMethodCall, d: usize) -> R<Kind> {
        let name = m.method.to_string();
        if m.turbofish.is_some() {
            return err_on(m, "method calls with type arguments are not read by the checker");
        }
        let arity = |n: usize| -> R<()> {
            if m.args.len() == n {
                Ok(())
            } else {
                err_on(m, format!("`{name}` takes {n} argument{}", if n == 1 { "" } else { "s" }))
            }
        };
        let recv = Box::new(self.expr(&m.receiver, d)?);
        let method = match name.as_str() {
            "powi" => {
                arity(1)?;
                let n = int_literal(&m.args[0])?;
                return Ok(Kind::Powi(recv, n));
            }
            "mul_add" => {
                arity(2)?;
                Method::MulAdd
            }
            "add" | "sub" | "mul" | "div" => {
                arity(1)?;
                Method::Op(match name.as_str() {
                    "add" => BinOp::Add,
                    "sub" => BinOp::Sub,
                    "mul" => BinOp::Mul,
                    _ => BinOp::Div,
                })
            }
            "neg" => {
                arity(0)?;
                Method::Neg
            }
            "dot" => {
                arity(1)?;
                Method::Dot
            }
            "cross" => {
                arity(1)?;
                Method::Cross
            }
            _ => {
                return err_on(
                    &m.method,
                    format!(
                        "the method `{name}` is not read by the checker: it reads `mul_add`, `powi` (literal exponent), `add`/`sub`/`mul`/`div`/`neg`, and `dot`/`cross` of glam vectors"
                    ),
                );
            }
        };
        let args = m.args.iter().map(|x| self.expr(x, d)).collect::<R<Vec<_>>>()?;
        Ok(Kind::Method(recv, method, args))
    }

    /// The operands of the comparisons of a condition (`a < b && !(c >= d)`).
    fn condition(&mut self, c: &syn::Expr, d: usize, out: &mut Vec<Expr>) -> R<()> {
        self.deep(c.span(), d)?;
        match c {
            syn::Expr::Paren(p) => self.condition(&p.expr, d + 1, out),
            syn::Expr::Unary(syn::ExprUnary { op: syn::UnOp::Not(_), expr, .. }) => {
                self.condition(expr, d + 1, out)
            }
            syn::Expr::Binary(b) => match b.op {
                syn::BinOp::And(_) | syn::BinOp::Or(_) => {
                    self.condition(&b.left, d + 1, out)?;
                    self.condition(&b.right, d + 1, out)
                }
                syn::BinOp::Lt(_)
                | syn::BinOp::Le(_)
                | syn::BinOp::Gt(_)
                | syn::BinOp::Ge(_)
                | syn::BinOp::Eq(_)
                | syn::BinOp::Ne(_) => {
                    out.push(self.expr(&b.left, d + 1)?);
                    out.push(self.expr(&b.right, d + 1)?);
                    Ok(())
                }
                _ => err_on(c, "an `if` condition is read only as comparisons joined by `&&`, `||` and `!`"),
            },
            _ => err_on(c, "an `if` condition is read only as comparisons joined by `&&`, `||` and `!`"),
        }
    }

    /// An integer literal, or a float literal that is an exact binary fraction of at most
    /// `mantissa` significant bits (anything else is an error naming the literal).
    fn literal(&self, l: &syn::Lit) -> R<Rational> {
        match l {
            syn::Lit::Int(i) => {
                let digits = i.base10_digits();
                if digits.len() > self.max_digits {
                    return err(i.span(), self.too_long(digits.len()));
                }
                let v = Rational::parse_decimal(digits)
                    .ok_or_else(|| syn::Error::new(i.span(), "unreadable literal"))?;
                let bits = match i.suffix() {
                    "f32" => 24,
                    "f64" => 53,
                    _ => self.mantissa,
                };
                exact_binary(&v, bits, i.span(), digits)?;
                Ok(v)
            }
            syn::Lit::Float(f) => {
                let digits = f.base10_digits();
                if digits.len() > self.max_digits {
                    return err(f.span(), self.too_long(digits.len()));
                }
                let v = parse_float(digits).ok_or_else(|| {
                    syn::Error::new(f.span(), format!("the literal `{digits}` is not read by the checker"))
                })?;
                let bits = match f.suffix() {
                    "f32" => 24,
                    "f64" => 53,
                    _ => self.mantissa,
                };
                exact_binary(&v, bits, f.span(), digits)?;
                Ok(v)
            }
            other => err_on(other, "only integer and float literals are read by the checker"),
        }
    }

    fn too_long(&self, n: usize) -> String {
        format!(
            "this literal has {n} digits, more than the limit `max_number_digits` = {}; {}",
            self.max_digits,
            crate::Limits::how_to_raise("max_number_digits")
        )
    }
}

/// `1.5`, `2.`, `1e-3`, `2.5E4` (no sign: unary minus is an operator) as an exact rational.
fn parse_float(s: &str) -> Option<Rational> {
    let s = s.replace('_', "");
    let (mant, exp) = match s.find(['e', 'E']) {
        Some(i) => (&s[..i], s[i + 1..].parse::<i32>().ok()?),
        None => (s.as_str(), 0),
    };
    if exp.unsigned_abs() > 400 {
        return None;
    }
    let mant = mant.strip_suffix('.').unwrap_or(mant);
    let v = Rational::parse_decimal(mant)?;
    let ten = Rational::from(10i64);
    let p = ten.pow(exp.unsigned_abs());
    if exp >= 0 { Some(&v * &p) } else { v.checked_div(&p) }
}

/// Refuses a value that the float type would round: its denominator must be a power of two and
/// its numerator (odd part) have at most `bits` bits.
fn exact_binary(v: &Rational, bits: u32, span: Span, written: &str) -> R<()> {
    let (n, d) = v.numer_denom();
    let d_pow2 = d.magnitude().count_ones() == 1;
    let n = num_traits::Signed::abs(&n);
    let odd_bits = if n == num_bigint::BigInt::from(0) {
        0
    } else {
        let tz = n.trailing_zeros().unwrap_or(0);
        n.bits() - tz
    };
    let exp_ok = d.bits() <= 1000 && n.bits() <= 1000;
    if d_pow2 && odd_bits <= u64::from(bits) && exp_ok {
        return Ok(());
    }
    let why = if d_pow2 {
        format!("it needs {odd_bits} significant bits, more than the {bits} of the float type")
    } else {
        format!("{v} is not a binary fraction: its denominator is not a power of two")
    };
    err(
        span,
        format!(
            "the literal `{written}` is not exactly representable ({why}), so the code computes a rounded constant the checker cannot compare exactly; write a constant that is an exact binary fraction (such as 0.5 or 0.125), or scale the computation"
        ),
    )
}

fn index_literal(e: &syn::Expr) -> R<usize> {
    match e {
        syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Int(i), .. }) => {
            i.base10_parse::<usize>().map_err(|_| syn::Error::new(i.span(), "this index is too large"))
        }
        other => err_on(other, "only literal indices are read by the checker (`a[2]`, not `a[i]`)"),
    }
}

fn int_literal(e: &syn::Expr) -> R<i32> {
    let (neg, inner) = match e {
        syn::Expr::Unary(syn::ExprUnary { op: syn::UnOp::Neg(_), expr, .. }) => (true, &**expr),
        e => (false, e),
    };
    match inner {
        syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Int(i), .. }) => {
            let n = i
                .base10_parse::<i32>()
                .map_err(|_| syn::Error::new(i.span(), "this exponent is too large"))?;
            Ok(if neg { -n } else { n })
        }
        other => err_on(other, "`powi` is read only with a literal exponent"),
    }
}

/// A short name for an expression the checker does not read.
fn what(e: &syn::Expr) -> &'static str {
    match e {
        syn::Expr::ForLoop(_) | syn::Expr::While(_) | syn::Expr::Loop(_) => "a loop",
        syn::Expr::Assign(_) => "an assignment",
        syn::Expr::Binary(_) => "a compound assignment or operator",
        syn::Expr::Closure(_) => "a closure",
        syn::Expr::Match(_) => "a `match`",
        syn::Expr::Macro(_) => "a macro",
        syn::Expr::Reference(_) => "a reference",
        syn::Expr::Unsafe(_) => "an `unsafe` block",
        syn::Expr::Call(_) => "a call",
        syn::Expr::MethodCall(_) => "a method call",
        syn::Expr::Struct(_) => "a struct literal",
        syn::Expr::Range(_) => "a range",
        syn::Expr::Repeat(_) => "an array repeat expression",
        syn::Expr::Try(_) => "the `?` operator",
        syn::Expr::Let(_) => "a `let` expression",
        _ => "this expression",
    }
}
