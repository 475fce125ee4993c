//! The kernel macro at its edges, through its entry point (`versor_engine::kernel::generate`, what
//! the proc-macro calls): inputs that must each give one clean error on the user's tokens, never
//! a panic, a hang or a huge function. (The trybuild cases in `tests/ui/` show the same errors as
//! the compiler prints them.)

use std::path::PathBuf;

use proc_macro2::TokenStream;
use versor_engine::kernel::{KernelError, generate};

/// A fresh scratch directory for this test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("versor-macro-edges-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tokens(s: &str) -> TokenStream {
    s.parse().unwrap()
}

fn error(args: &str, item: &str, base: Option<&std::path::Path>) -> String {
    match generate(tokens(args), tokens(item), base) {
        Ok(k) => panic!("expected an error, got a kernel of {} operations", k.ops),
        Err(KernelError { error, .. }) => error.to_string(),
    }
}

const ROT: &str = "pub fn rot(q: [f64; 4]) -> [[f64; 3]; 3];";

#[test]
fn a_kernel_over_the_operation_limit_is_refused_with_the_limit_named() {
    // The unit form of (A.38) takes 23 operations.
    let e = error(r#"claim = "(A.38)", form = "unit", limits(max_kernel_ops = 20)"#, ROT, None);
    assert!(e.contains("23 operations") && e.contains("max_kernel_ops` = 20"), "{e}");
    assert!(e.contains("limits(max_kernel_ops = N)"), "says how to raise it: {e}");
    // At the limit it is generated.
    let k = generate(
        tokens(r#"claim = "(A.38)", form = "unit", limits(max_kernel_ops = 23)"#),
        tokens(ROT),
        None,
    );
    assert_eq!(k.map(|k| k.ops.total()).ok(), Some(23));
}

#[test]
fn a_valid_derivation_whose_kernel_would_be_huge_is_a_clean_error() {
    // Normalised, (q0 + q1 + q2 + q3)^24 / |q|² is expanded: thousands of terms of degree 24.
    let dir = scratch("huge");
    std::fs::write(
        dir.join("huge.versor"),
        "symbols q0 q1 q2 q3\nlet q = (q0, ⟨q1 q2 q3⟩)\n(H.1) (q0 + q1 + q2 + q3)^24 = (q0 + q1 + q2 + q3)^24\n",
    )
    .unwrap();
    let e = error(
        r#"derivation = "huge.versor", claim = "(H.1)", form = "normalised""#,
        "pub fn f(q: [f64; 4]) -> f64;",
        Some(&dir),
    );
    assert!(e.contains("max_kernel_ops` = 4096"), "{e}");
}

#[test]
fn an_enormous_derivation_file_is_refused_before_it_is_read_whole() {
    let dir = scratch("enormous");
    let line = "# a comment line that makes the file large\n";
    std::fs::write(dir.join("big.versor"), line.repeat((1 << 20) / line.len() + 1)).unwrap();
    let e = error(r#"derivation = "big.versor", claim = "(A.38)""#, ROT, Some(&dir));
    assert!(e.contains("max_file_bytes") && e.contains("bytes"), "{e}");
    // Raised, the same file reads (and then has no such claim).
    let e = error(
        r#"derivation = "big.versor", claim = "(A.38)", limits(max_file_bytes = 2000000)"#,
        ROT,
        Some(&dir),
    );
    assert!(e.contains("no claim labelled (A.38)"), "{e}");
}

#[test]
fn unreadable_paths_are_clean_errors() {
    let dir = scratch("paths");
    // A path with a NUL byte is invalid on every platform.
    let e = error(r#"derivation = "bad\u{0}name.versor", claim = "(A.38)""#, ROT, Some(&dir));
    assert!(e.contains("bad") && e.contains("relative to the crate's Cargo.toml"), "{e}");
    let e = error(r#"derivation = "nowhere/at/all.versor", claim = "(A.38)""#, ROT, Some(&dir));
    assert!(e.contains("nowhere/at/all.versor"), "{e}");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let path = dir.join("locked.versor");
        std::fs::write(&path, "symbols a\n").unwrap();
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o000)).unwrap();
        // Root reads it anyway; everyone else gets an error naming the file.
        if std::fs::read(&path).is_err() {
            let e = error(r#"derivation = "locked.versor", claim = "(A.38)""#, ROT, Some(&dir));
            assert!(e.contains("locked.versor"), "{e}");
        }
    }
}

/// The unit-norm rotation of the x axis, the first column of (A.38): (C.2) holds identically,
/// (C.3) only under the unit norm (C.1); (C.4) is stated after both and must play no part in
/// either kernel.
const CONTRACT: &str = "symbols q0 q1 q2 q3
let q = (q0, ⟨q1 q2 q3⟩)
(C.1) assume q0² + q1² + q2² + q3² = 1
(C.2) vec(q ∘ (0, ⟨1 0 0⟩) ∘ q̄) = ⟨q0² + q1² − q2² − q3²  2(q1q2 + q0q3)  2(q1q3 − q0q2)⟩
(C.3) ⟨1 − 2(q2² + q3²)  2(q1q2 + q0q3)  2(q1q3 − q0q2)⟩ = vec(q ∘ (0, ⟨1 0 0⟩) ∘ q̄)
(C.4) assume q3 = 0
";

const COLUMN: &str = "pub fn column(q: [f64; 4]) -> [f64; 3];";

fn contract_dir() -> PathBuf {
    let dir = scratch("contract");
    std::fs::write(dir.join("contract.versor"), CONTRACT).unwrap();
    dir
}

fn kernel(args: &str, item: &str, base: Option<&std::path::Path>) -> versor_engine::kernel::Kernel {
    generate(tokens(args), tokens(item), base).unwrap_or_else(|e| panic!("{}", e.error))
}

fn code(k: &versor_engine::kernel::Kernel) -> String {
    versor_engine::kernel::pretty(&k.item).unwrap()
}

#[test]
fn a_hypothesis_stated_after_the_claim_plays_no_part() {
    let dir = contract_dir();
    for claim in ["(C.2)", "(C.3)"] {
        let k = kernel(
            &format!(r#"derivation = "contract.versor", claim = "{claim}", form = "unit""#),
            COLUMN,
            Some(&dir),
        );
        assert_eq!(k.hypotheses, ["C.1"], "{claim}: only the unit norm");
        let body = code(&k);
        let body = body.split_once('{').unwrap().1;
        // (C.4) would drop every q3 term: the entries 1 − 2(q2² + q3²) and 2(q1q3 − q0q2) need q3.
        assert!(body.matches("q3").count() >= 3, "{claim} keeps its q3 terms:\n{body}");
        assert!(!code(&k).contains("C.4"), "the docs do not cite (C.4)");
    }
    let k = kernel(r#"derivation = "contract.versor", claim = "(C.2)""#, COLUMN, Some(&dir));
    assert!(k.hypotheses.is_empty());
}

#[test]
fn a_claim_that_needs_a_hypothesis_is_refused_in_the_forms_that_promise_any_input() {
    let dir = contract_dir();
    for form in ["homogeneous", "normalised", "normalized"] {
        let e = error(
            &format!(r#"derivation = "contract.versor", claim = "(C.3)", form = "{form}""#),
            COLUMN,
            Some(&dir),
        );
        assert!(e.contains("promises its result for every input"), "{e}");
        assert!(e.contains("(C.1) `q0² + q1² + q2² + q3² = 1`"), "names the hypothesis: {e}");
        assert!(e.contains("form \"unit\""), "points at the unit form: {e}");
    }
}

#[test]
fn the_unit_form_refuses_any_hypothesis_but_the_unit_norm() {
    let dir = scratch("other-hypothesis");
    std::fs::write(
        dir.join("h.versor"),
        "symbols q0 q1 q2 q3\nlet q = (q0, ⟨q1 q2 q3⟩)\n(H.1) assume q0² + q1² + q2² + q3² = 1\n(H.2) assume q3 = 0\n\
         (H.3) ⟨q0 q1 q3 + q2⟩ = ⟨q0 q1 q2⟩\n",
    )
    .unwrap();
    let e = error(r#"derivation = "h.versor", claim = "(H.3)", form = "unit""#, COLUMN, Some(&dir));
    assert!(e.contains("(H.2) `q3 = 0`") && !e.contains("(H.1)"), "names only the other one: {e}");
}

#[test]
fn the_unit_norm_is_recognised_exactly() {
    // Norm 2 is not the unit norm; neither is a norm of other symbols.
    let dir = scratch("not-unit");
    for (i, hyp) in
        ["q0² + q1² + q2² + q3² = 2", "q0² + q1² + q2² = 1", "a² + q1² + q2² + q3² = 1"].iter().enumerate()
    {
        let file = format!("n{i}.versor");
        std::fs::write(
            dir.join(&file),
            format!(
                "symbols q0 q1 q2 q3 a\nlet q = (q0, ⟨q1 q2 q3⟩)\n(N.1) assume {hyp}\n(N.2) vec(q ∘ (0, ⟨1 0 0⟩) ∘ q̄) = ⟨q0² + q1² − q2² − q3²  2(q1q2 + q0q3)  2(q1q3 − q0q2)⟩\n"
            ),
        )
        .unwrap();
        let e =
            error(&format!(r#"derivation = "{file}", claim = "(N.2)", form = "unit""#), COLUMN, Some(&dir));
        assert!(e.contains("states none for `q`"), "{hyp}: {e}");
    }
    // Written the other way round it is the unit norm.
    std::fs::write(
        dir.join("flipped.versor"),
        "symbols q0 q1 q2 q3\nlet q = (q0, ⟨q1 q2 q3⟩)\n(N.1) assume 1 = q0² + q1² + q2² + q3²\n(N.2) vec(q ∘ (0, ⟨1 0 0⟩) ∘ q̄) = ⟨q0² + q1² − q2² − q3²  2(q1q2 + q0q3)  2(q1q3 − q0q2)⟩\n",
    )
    .unwrap();
    let k = kernel(r#"derivation = "flipped.versor", claim = "(N.2)", form = "unit""#, COLUMN, Some(&dir));
    assert_eq!(k.hypotheses, ["N.1"]);
}

#[test]
fn the_docs_say_what_is_computed_and_on_what_it_rests() {
    let dir = contract_dir();
    let k = kernel(r#"derivation = "contract.versor", claim = "(C.3)", form = "unit""#, COLUMN, Some(&dir));
    let doc = code(&k);
    for want in [
        "the left side `⟨1 − 2(q2² + q3²) 2(q1q2 + q0q3) 2(q1q3 − q0q2)⟩` of (C.3)",
        "(C.3) holds under (C.1)",
        "Hypotheses used: (C.1) `q0² + q1² + q2² + q3² = 1`",
        "Side conditions: none",
        "at which every divisor is nonzero",
        &format!("Cost: {}", k.ops),
    ] {
        assert!(doc.contains(want), "missing {want:?} in\n{doc}");
    }
    let k = kernel(r#"claim = "(A.38)", form = "normalised""#, ROT, None);
    let doc = code(&k);
    for want in [
        "the left side `R` of (A.38)",
        "divided by the squared norm of the first quaternion parameter",
        "Hypotheses used: none",
        "Side conditions: `|q|² = q0² + q1² + q2² + q3² ≠ 0`",
        "Cost: 31 operations",
    ] {
        assert!(doc.contains(want), "missing {want:?} in\n{doc}");
    }
}

#[test]
fn the_errors_of_a_file_are_reported_once_per_crate() {
    let dir = scratch("once");
    std::fs::write(
        dir.join("typos.versor"),
        "symbols q0 q1 q2 q3\nlet q = (q0, ⟨q1 q2 q3⟩)\n(T.1) q = (q0, ⟨q1 q2 q3⟩\n(T.2) q + = q\n",
    )
    .unwrap();
    let item = |n: usize| format!("pub fn k{n}(q: [f64; 4]) -> [f64; 4];");
    let first = error(r#"derivation = "typos.versor", claim = "(T.1)""#, &item(0), Some(&dir));
    assert!(first.contains("has 2 errors:") && first.contains("typos.versor:3"), "{first}");
    for n in 1..5 {
        let e = error(r#"derivation = "typos.versor", claim = "(T.2)""#, &item(n), Some(&dir));
        assert_eq!(
            e,
            "the derivation `typos.versor` has 2 errors, reported once, on `k0` (the first kernel built from it)"
        );
    }
    // The first kernel expanded again (as an IDE does) still shows them.
    assert_eq!(error(r#"derivation = "typos.versor", claim = "(T.1)""#, &item(0), Some(&dir)), first);
    // Another content is another report.
    std::fs::write(dir.join("typos.versor"), "symbols q0\n(T.1) q0 = \n").unwrap();
    let e = error(r#"derivation = "typos.versor", claim = "(T.1)""#, &item(3), Some(&dir));
    assert!(e.contains("has 1 error:"), "{e}");
}

#[test]
fn misspellings_get_suggestions() {
    let e = error(r#"claim = "(A.38)", form = "unti""#, ROT, None);
    assert!(e.contains("did you mean \"unit\"?") && e.contains("\"normalized\""), "{e}");
    let e =
        error(r#"claim = "(A.38)", layout = "colum-major""#, "pub fn rot(q: [f64; 4]) -> [f64; 9];", None);
    assert!(e.contains("did you mean \"column-major\"?"), "{e}");
    let e = error(r#"claim = "(A.83)""#, ROT, None);
    assert!(e.contains("did you mean (A.38) or") && e.contains("its claims are (A.2), (A.3)"), "{e}");
    let e = error(r#"claim = "(A.38)""#, "pub fn rot(qq: [f64; 4]) -> [[f64; 3]; 3];", None);
    assert!(e.contains("did you mean `q`?"), "{e}");
    let e = error(r#"claim = "(A.38)", limits(max_kernel_op = 3)"#, ROT, None);
    assert!(e.contains("did you mean `max_kernel_ops`?"), "{e}");
    let e = error(r#"claims = "(A.38)""#, ROT, None);
    assert!(e.contains("did you mean `claim`?"), "{e}");
    let e = error(r#"derivation = "versor:shepherd", claim = "(S.20)""#, ROT, None);
    assert!(e.contains("did you mean \"versor:shepperd\"?") && e.contains("\"versor:annex-a\""), "{e}");
}

#[test]
fn an_unsupported_return_type_is_a_shape_error() {
    let e = error(r#"claim = "(A.38)""#, "pub fn rot(q: [f64; 4]) -> nalgebra::Matrix3<f64>;", None);
    assert!(e.starts_with("unsupported return type `nalgebra::Matrix3<f64>`"), "{e}");
    assert!(!e.contains("one element type"), "{e}");
    // A wrong element inside an array is still the element error.
    let e = error(r#"claim = "(A.38)""#, "pub fn rot(q: [f64; 4]) -> [[f32; 3]; 3];", None);
    assert!(e.contains("one element type"), "{e}");
}

#[test]
fn shipped_derivations_by_name() {
    let by_name = kernel(
        r#"derivation = "versor:shepperd", branches = ["(S.20)", "(S.21)", "(S.22)", "(S.23)"]"#,
        "pub fn from_rotation(m: [[f64; 3]; 3]) -> [f64; 4];",
        None,
    );
    assert_eq!(by_name.derivation, "versor:shepperd");
    assert!(!by_name.item.to_string().contains("include_bytes"), "embedded: nothing to track");
    let annex = kernel(r#"derivation = "versor:annex-a", claim = "(A.38)", form = "unit""#, ROT, None);
    let default = kernel(r#"claim = "(A.38)", form = "unit""#, ROT, None);
    assert_eq!(annex.item.to_string(), default.item.to_string());
    for (name, _) in versor_engine::kernel::SHIPPED {
        let e = error(&format!(r#"derivation = "versor:{name}", claim = "(NO.1)""#), ROT, None);
        assert!(e.contains("has no claim labelled (NO.1)"), "{name}: {e}");
    }
}
