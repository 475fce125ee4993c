//! # versor-engine
//!
//! The exact symbolic engine behind versor. One pipeline, one direction:
//!
//! ```text
//! text ──syntax──▶ syntax tree (spans) ──lower──▶ typed expressions ──eval──▶ exact polynomials
//!      ──check──▶ verdicts ──report──▶ text / JSON / Markdown
//!                          ──kernel/codegen──▶ straight-line program ──▶ Rust tokens
//! ```
//!
//! It is a plain library so that the proc-macro (`versor-derive`), the runtime crate's CLI and the
//! tests all run the very same code.

pub mod algebra;
pub mod diag;
pub mod limits;
pub mod syntax;

pub use diag::{Diagnostic, Severity, Span};
pub use limits::Limits;
