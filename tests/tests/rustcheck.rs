//! `#[versor::verify]` / `versor check` (`versor_engine::rustcheck`): the shipped kernels' own
//! generated code proves against its claim (a round trip), every single-token mutation of a
//! hand-written rotation body is refused unless it is equivalent, and glam's scalar-path
//! `Mat3::from_quat` and `Quat::mul_vec3` are proved from the source cargo downloaded.

use versor_engine::rustcheck::{self, Outcome, Proof};

fn check_item(args: &str, item: &str) -> Result<Proof, String> {
    let file = syn::parse_file(item).map_err(|e| e.to_string())?;
    let name = file
        .items
        .iter()
        .find_map(|i| if let syn::Item::Fn(f) = i { Some(f.sig.ident.to_string()) } else { None })
        .ok_or("no function")?;
    check_named(args, &file, &name, &[])
}

fn check_named(args: &str, file: &syn::File, name: &str, binds: &[(&str, &str)]) -> Result<Proof, String> {
    let f = rustcheck::find_function(file, name)?;
    let binds: Vec<(String, String)> = binds.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect();
    rustcheck::check(args.parse().unwrap(), &f, &binds, None).map(|(p, _)| p).map_err(|e| e.error.to_string())
}

/// (a) Every shipped straight-line kernel, as the macro generates it, proves against its own
/// claim in its own form; a generated body with one entry negated does not.
#[test]
fn generated_kernels_prove_against_their_own_claims() {
    let mut proved = 0;
    let mut pivoting = 0;
    let mut angles = 0;
    let mut jacobians = 0;
    for (source, base) in versor_cli::docgen::kernel_sources() {
        for (name, args, _) in versor_engine::kernel::declared_kernels(source).unwrap() {
            let args_text = args.to_string();
            if args_text.contains("branches") {
                pivoting += 1; // pivoting kernels take square roots: not straight-line code
                continue;
            }
            if args_text.contains("jacobian") {
                // The checker proves values, not Jacobians: it refuses the argument, never
                // checks the value and ignores the rest.
                let k = versor_engine::kernel::generate(args.clone(), item_of(source, &name), base)
                    .unwrap_or_else(|e| panic!("{name}: {}", e.error));
                let text = versor_engine::kernel::pretty(&k.item).unwrap();
                let e = check_item(&args_text, &text).err().unwrap_or_default();
                assert!(e.contains("does not check Jacobians"), "{name}: {e}");
                jacobians += 1;
                continue;
            }
            let k = versor_engine::kernel::generate(args.clone(), item_of(source, &name), base)
                .unwrap_or_else(|e| panic!("{name}: {}", e.error));
            let text = versor_engine::kernel::pretty(&k.item).unwrap();
            if k.ops.sin_cos > 0 {
                // Kernels over angles call sin_cos, which the checker does not read: it refuses
                // their angle parameters rather than read them as something else.
                let e = check_item(&args_text, &text).err().unwrap_or_default();
                assert!(e.contains("is an angle of the derivation"), "{name}: {e}");
                angles += 1;
                continue;
            }
            let p = check_item(&args_text, &text).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
            assert!(p.proved(), "{name}: {}\n{text}", p.text());
            assert_eq!(p.form, k.form, "{name}");
            // The same body with its first output negated is refused.
            let file: syn::File = syn::parse_str(&text).unwrap();
            let syn::Item::Fn(mut f) = file.items[0].clone() else { panic!() };
            let tail = f.block.stmts.pop().unwrap();
            let syn::Stmt::Expr(e, None) = tail else { panic!("{name}: no tail") };
            let negated = negate_first(e);
            f.block.stmts.push(syn::Stmt::Expr(negated, None));
            let bad = quote::quote!(#f).to_string();
            let p = check_item(&args_text, &bad).unwrap();
            assert!(matches!(p.outcome, Outcome::Refuted(_)), "{name} negated: {}", p.text());
            proved += 1;
        }
    }
    eprintln!(
        "round trip: {proved} generated kernels proved, {pivoting} pivoting, {angles} angle and {jacobians} Jacobian kernels skipped"
    );
    assert!(proved >= 5, "{proved}");
    assert_eq!(angles, 4, "the four angle kernels of core/src/angles.rs");
    assert_eq!(jacobians, 5, "the five kernels of core/src/jacobians.rs");
}

fn item_of(source: &str, name: &str) -> proc_macro2::TokenStream {
    versor_engine::kernel::declared_kernels(source)
        .unwrap()
        .into_iter()
        .find(|(n, _, _)| n == name)
        .map(|(_, _, item)| item)
        .unwrap()
}

/// `-(first scalar)` of an array, a nested array, or a scalar.
fn negate_first(e: syn::Expr) -> syn::Expr {
    match e {
        syn::Expr::Array(mut a) => {
            let first = a.elems.first().cloned().unwrap();
            *a.elems.first_mut().unwrap() = negate_first(first);
            syn::Expr::Array(a)
        }
        other => syn::parse_quote!(-(#other)),
    }
}

// (b) The mutation suite.

/// The unit rotation matrix of (A.38), written as a user would, every token separated by a space
/// so that a mutation is one token.
const ENTRIES: [&str; 9] = [
    "1.0 - 2.0 * ( q[2] * q[2] + q[3] * q[3] )",
    "2.0 * ( q[1] * q[2] - q[0] * q[3] )",
    "2.0 * ( q[0] * q[2] + q[1] * q[3] )",
    "2.0 * ( q[1] * q[2] + q[0] * q[3] )",
    "1.0 - 2.0 * ( q[1] * q[1] + q[3] * q[3] )",
    "2.0 * ( q[2] * q[3] - q[0] * q[1] )",
    "2.0 * ( q[1] * q[3] - q[0] * q[2] )",
    "2.0 * ( q[0] * q[1] + q[2] * q[3] )",
    "1.0 - 2.0 * ( q[1] * q[1] + q[2] * q[2] )",
];

fn body(entries: &[String]) -> String {
    format!(
        "fn rot(q: [f64; 4]) -> [[f64; 3]; 3] {{ [[{}, {}, {}], [{}, {}, {}], [{}, {}, {}]] }}",
        entries[0],
        entries[1],
        entries[2],
        entries[3],
        entries[4],
        entries[5],
        entries[6],
        entries[7],
        entries[8]
    )
}

/// Every single-token mutation of one entry: each operator swapped for each other one, each
/// literal changed, each index changed, each term dropped (a `+`/`-` and the operand after it).
fn mutations(entry: &str) -> Vec<String> {
    let toks: Vec<&str> = entry.split(' ').collect();
    let join = |v: &[String]| v.join(" ");
    let mut out = Vec::new();
    for (i, t) in toks.iter().enumerate() {
        let mut with = |alt: &str| {
            let mut v: Vec<String> = toks.iter().map(|s| s.to_string()).collect();
            v[i] = alt.to_string();
            out.push(join(&v));
        };
        match *t {
            "+" | "-" | "*" | "/" => {
                for alt in ["+", "-", "*", "/"].iter().filter(|a| *a != t) {
                    with(alt);
                }
            }
            "1.0" | "2.0" => {
                for alt in ["0.0", "1.0", "2.0", "4.0"].iter().filter(|a| *a != t) {
                    with(alt);
                }
            }
            _ if t.starts_with("q[") => {
                for k in 0..4 {
                    let alt = format!("q[{k}]");
                    if alt != *t {
                        with(&alt);
                    }
                }
            }
            _ => {}
        }
        // Drop the term after a `+`/`-`: the operator and the operand up to the next `+`/`-`
        // or `)` at the same depth.
        if matches!(*t, "+" | "-") {
            let mut j = i + 1;
            let mut depth = 0;
            while j < toks.len() {
                match toks[j] {
                    "(" => depth += 1,
                    ")" if depth == 0 => break,
                    ")" => depth -= 1,
                    "+" | "-" if depth == 0 => break,
                    _ => {}
                }
                j += 1;
            }
            let v: Vec<String> = toks[..i].iter().chain(&toks[j..]).map(|s| s.to_string()).collect();
            out.push(join(&v));
        }
    }
    out
}

/// An independent evaluator of the entries' little language in f64, to show an accepted mutant
/// equivalent at unit quaternions.
fn eval(entry: &str, q: [f64; 4]) -> f64 {
    fn expr(t: &[&str], i: &mut usize, q: &[f64; 4]) -> f64 {
        let mut v = term(t, i, q);
        while *i < t.len() && matches!(t[*i], "+" | "-") {
            let op = t[*i];
            *i += 1;
            let r = term(t, i, q);
            v = if op == "+" { v + r } else { v - r };
        }
        v
    }
    fn term(t: &[&str], i: &mut usize, q: &[f64; 4]) -> f64 {
        let mut v = atom(t, i, q);
        while *i < t.len() && matches!(t[*i], "*" | "/") {
            let op = t[*i];
            *i += 1;
            let r = atom(t, i, q);
            v = if op == "*" { v * r } else { v / r };
        }
        v
    }
    fn atom(t: &[&str], i: &mut usize, q: &[f64; 4]) -> f64 {
        let tok = t[*i];
        *i += 1;
        if tok == "(" {
            let v = expr(t, i, q);
            *i += 1;
            return v;
        }
        if let Some(k) = tok.strip_prefix("q[") {
            return q[k[..1].parse::<usize>().unwrap()];
        }
        tok.parse().unwrap()
    }
    let toks: Vec<&str> = entry.split(' ').collect();
    expr(&toks, &mut 0, &q)
}

#[test]
fn every_single_token_mutation_of_a_rotation_body_is_refused_or_equivalent() {
    let original: Vec<String> = ENTRIES.iter().map(|s| s.to_string()).collect();
    let unit = r#"claim = "(A.38)", form = "unit""#;
    let p = check_item(unit, &body(&original)).unwrap();
    assert!(p.proved(), "{}", p.text());
    let mut rng = versor_tests::Rng::new(17);
    let points: Vec<[f64; 4]> = (0..16).map(|_| rng.unit_quat()).collect();
    let (mut total, mut refuted, mut errors, mut undecided, mut equivalent) = (0, 0, 0, 0, 0);
    for k in 0..9 {
        for m in mutations(ENTRIES[k]) {
            total += 1;
            let mut entries = original.clone();
            entries[k] = m.clone();
            match check_item(unit, &body(&entries)) {
                Err(_) => errors += 1,
                Ok(p) => match p.outcome {
                    Outcome::Refuted(_) => refuted += 1,
                    Outcome::Undecided(_) => undecided += 1,
                    Outcome::Proved => {
                        // Accepted: it must agree with the original at unit quaternions.
                        for q in &points {
                            let (a, b) = (eval(&m, *q), eval(ENTRIES[k], *q));
                            assert!(
                                (a - b).abs() < 1e-12,
                                "accepted non-equivalent mutant of entry {k}: {m} ({a} vs {b})"
                            );
                        }
                        equivalent += 1;
                    }
                },
            }
        }
    }
    eprintln!(
        "mutants: {total}: {refuted} refuted, {errors} errors (unreadable), {undecided} undecided, {equivalent} accepted and equivalent"
    );
    assert!(total >= 200, "{total}");
    assert!(refuted >= total * 9 / 10, "{refuted} of {total}");
}

// (d) glam, read where cargo put it.

fn glam_dir() -> Option<std::path::PathBuf> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let out = std::process::Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--offline"])
        .current_dir(&root)
        .output()
        .ok()?;
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).ok()?;
    let pkg = meta["packages"]
        .as_array()?
        .iter()
        .find(|p| p["name"] == "glam" && p["version"].as_str().is_some_and(|v| v.starts_with("0.34.")))?;
    let manifest = std::path::PathBuf::from(pkg["manifest_path"].as_str()?);
    Some(manifest.parent()?.to_path_buf())
}

#[test]
fn glam_from_quat_is_the_unit_form_and_mul_vec3_the_homogeneous_form() {
    let Some(dir) = glam_dir() else {
        eprintln!("SKIPPED: glam's source was not found through `cargo metadata`");
        return;
    };
    let read = |rel: &str| -> syn::File {
        let text = std::fs::read_to_string(dir.join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"));
        syn::parse_file(&text).unwrap()
    };
    for (rel, ty) in [("src/f32/mat3.rs", "Mat3"), ("src/f64/dmat3.rs", "DMat3")] {
        let file = read(rel);
        let name = format!("{ty}::from_quat");
        let unit =
            check_named(r#"claim = "(A.38)", form = "unit""#, &file, &name, &[("rotation", "q")]).unwrap();
        assert!(unit.proved(), "{rel}: {}", unit.text());
        assert_eq!(unit.hypotheses, vec!["A.4".to_string()]);
        assert_eq!(unit.skipped.len(), 1, "the glam_assert");
        // Not the homogeneous form: 1 − 2(y² + z²) is not |q|² − 2(y² + z²).
        let hom = check_named(r#"claim = "(A.38)""#, &file, &name, &[("rotation", "q")]).unwrap();
        assert!(matches!(hom.outcome, Outcome::Refuted(_)), "{}", hom.text());
        eprintln!("glam {rel} {name}: {}", unit.statement());
    }
    for (rel, ty) in [("src/f32/scalar/quat.rs", "Quat"), ("src/f64/dquat.rs", "DQuat")] {
        let file = read(rel);
        let name = format!("{ty}::mul_vec3");
        let binds = [("self", "q"), ("rhs", "v")];
        let args = r#"derivation = "versor:rotate-vector", claim = "(RV.2)", form = "homogeneous""#;
        let hom = check_named(args, &file, &name, &binds).unwrap();
        assert!(hom.proved(), "{rel}: {}", hom.text());
        // (RV.8), the two-cross-product form, is valid for unit q only: glam computes it too
        // there, but it is not (RV.2)'s homogeneous value for other q.
        let unit = check_named(
            r#"derivation = "versor:rotate-vector", claim = "(RV.8)", form = "unit""#,
            &file,
            &name,
            &binds,
        )
        .unwrap();
        assert!(unit.proved(), "{}", unit.text());
        eprintln!("glam {rel} {name}: {}", hom.statement());
    }
}
