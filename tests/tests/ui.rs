//! The `#[versor::kernel]` macro as its users meet it: each file under `ui/fail/<topic>/` must fail
//! to compile with exactly the one error of the `.stderr` beside it, on the offending tokens; the
//! files under `ui/pass/` must build and run.
//!
//! Derivation paths in these files are relative to trybuild's generated crate,
//! `target/tests/trybuild/versor-tests/`, hence their `../../../../tests/ui/…`: the suite assumes
//! the workspace's default target directory. The README's examples (`ui/pass/readme.rs`) name a
//! user's file as a user writes it, `math/rotation.versor`: it is copied there first.
//!
//! Regenerate the expected output with `TRYBUILD=overwrite cargo test -p versor-tests --test ui`,
//! then review every `.stderr`.

use std::path::Path;

#[test]
fn ui() {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let crate_dir = here.join("../target/tests/trybuild/versor-tests/math");
    std::fs::create_dir_all(&crate_dir).unwrap();
    std::fs::copy(here.join("ui/pass/math/rotation.versor"), crate_dir.join("rotation.versor")).unwrap();
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/fail/*/*.rs");
    t.pass("ui/pass/*.rs");
}

/// Every Rust example of the README is in `ui/pass/readme.rs`, verbatim, so it compiles exactly as
/// a user's crate writes it.
#[test]
fn the_readme_examples_are_compiled() {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(here.join("../README.md")).unwrap();
    let pass = std::fs::read_to_string(here.join("ui/pass/readme.rs")).unwrap();
    let mut n = 0;
    let mut rest = readme.as_str();
    while let Some(start) = rest.find("```rust") {
        let block = &rest[start..];
        let body_start = block.find('\n').unwrap() + 1;
        let end = block[body_start..].find("```").unwrap();
        let body = &block[body_start..body_start + end];
        assert!(pass.contains(body), "README example not in ui/pass/readme.rs:\n{body}");
        n += 1;
        rest = &block[body_start + end + 3..];
    }
    assert!(n >= 2, "the README's macro examples: {n}");
}

/// The example of docs/verifying-code.md is `ui/pass/verify.rs`, verbatim, so it compiles and runs.
#[test]
fn the_verifying_code_example_is_compiled() {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(here.join("../docs/verifying-code.md")).unwrap();
    let pass = std::fs::read_to_string(here.join("ui/pass/verify.rs")).unwrap();
    let start = doc.find("```rust").expect("a rust example");
    let block = &doc[start..];
    let body_start = block.find('\n').unwrap() + 1;
    let body = &block[body_start..body_start + block[body_start..].find("```").unwrap()];
    assert!(body.contains("#[verify("), "{body}");
    assert!(pass.contains(body), "docs/verifying-code.md example not in ui/pass/verify.rs:\n{body}");
}
