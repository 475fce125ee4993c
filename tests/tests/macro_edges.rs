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
