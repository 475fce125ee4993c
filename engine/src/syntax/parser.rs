//! Parser (to be written).
use super::ast::File;
use crate::diag::Diagnostic;
use crate::limits::Limits;

pub fn parse(_source: &str, _limits: &Limits) -> (File, Vec<Diagnostic>) {
    (File::default(), Vec::new())
}
