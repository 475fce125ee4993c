//! The `#[versor::kernel]` macro as its users meet it: each file under `ui/fail/<topic>/` must fail
//! to compile with exactly the one error of the `.stderr` beside it, on the offending tokens; the
//! files under `ui/pass/` must build and run.
//!
//! Derivation paths in these files are relative to trybuild's generated crate,
//! `target/tests/trybuild/versor-tests/`, hence their `../../../../tests/ui/…`: the suite assumes
//! the workspace's default target directory.
//!
//! Regenerate the expected output with `TRYBUILD=overwrite cargo test -p versor-tests --test ui`,
//! then review every `.stderr`.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/fail/*/*.rs");
    t.pass("ui/pass/*.rs");
}
