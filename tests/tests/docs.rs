//! The generated documentation is checked in and must be current.

const CHECKED_IN: &str = include_str!("../../docs/derivation.md");

#[test]
fn derivation_md_is_current() {
    if let Err(e) = versor_cli::docgen::check_current(CHECKED_IN) {
        panic!("{e}");
    }
}

#[test]
fn a_stale_copy_is_detected_and_names_the_command() {
    let stale = CHECKED_IN.replacen("holds under (A.4)", "holds", 1);
    assert_ne!(stale, CHECKED_IN, "the document should contain a verdict to alter");
    let err = versor_cli::docgen::check_current(&stale).expect_err("a stale copy must be rejected");
    assert!(err.contains(versor_cli::docgen::DOC_COMMAND), "{err}");
    assert!(err.contains("line "), "{err}");
}

#[test]
fn the_document_shows_verdicts_errata_and_kernels() {
    let doc = versor_cli::docgen::annex_document();
    for needle in [
        "**(A.38)**",
        "✅ **holds under (A.4), (A.7)**",
        "## Errata",
        "| (A.23) |",
        "## Generated kernels",
        "`rotation_unit`",
        "Expanded entries compared",
        "\\begin{bmatrix}",
    ] {
        assert!(doc.contains(needle), "missing {needle:?}");
    }
    // Every display-math block is closed.
    assert_eq!(doc.matches("$$").count() % 2, 0);
}
