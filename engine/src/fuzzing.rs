//! What the fuzz targets check, shared with the test that replays their corpus
//! (`engine/tests/fuzz_corpus.rs`), so the two cannot drift apart. Not a stable API.

use crate::Limits;

/// The parser on any text: no panic, and every diagnostic's span inside the text on character
/// boundaries.
pub fn parse_target(src: &str) {
    let (_, diags) = crate::syntax::parse(src, &Limits::default());
    for d in &diags {
        assert!(d.span.start <= d.span.end && d.span.end as usize <= src.len());
        assert!(src.is_char_boundary(d.span.start as usize) && src.is_char_boundary(d.span.end as usize));
    }
}

/// Parse + check under tight limits, and both reports render, without a panic.
pub fn replay_target(src: &str) {
    let limits = Limits {
        max_terms: 20_000,
        max_degree: 24,
        max_groebner_steps: 20_000,
        max_exponent: 12,
        ..Limits::default()
    };
    let r = crate::replay("fuzz.versor", src, &limits);
    assert!(!crate::report::text::render(&r, true).is_empty());
    assert!(!crate::report::json::render(&r).is_empty());
}
