//! The generated kernels under review: `versor emit` output as a snapshot, and the macro's entry
//! point producing exactly what `versor emit` shows.

use quote::ToTokens;

const KERNELS_RS: &str = include_str!("../../core/src/kernels.rs");

/// The directory `kernels.rs`'s derivation paths are relative to (core's manifest directory).
fn core_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../core")
}

fn emitted() -> String {
    let kernels =
        versor_engine::kernel::kernels_in(KERNELS_RS, Some(&core_dir())).expect("kernels.rs parses");
    let mut out = String::new();
    for k in kernels {
        let k = k.unwrap_or_else(|e| panic!("{}", e.error));
        out.push_str(&format!("// {} form of ({}): {}\n", k.form.name(), k.claim, k.ops));
        // The tracked derivation path is absolute: show it relative to the workspace.
        let pretty = versor_engine::kernel::pretty(&k.item).expect("valid Rust");
        out.push_str(&pretty.replace(&core_dir().display().to_string(), "core"));
        out.push('\n');
    }
    out
}

#[test]
fn emitted_kernels_snapshot() {
    insta::assert_snapshot!(emitted());
}

#[test]
fn the_macro_expands_to_what_emit_shows() {
    let file = syn::parse_file(KERNELS_RS).unwrap();
    let mut n = 0;
    for item in file.items {
        let tokens = match item {
            syn::Item::Verbatim(t) => t,
            other => other.into_token_stream(),
        };
        let Ok(mut f) = syn::parse2::<syn::ForeignItemFn>(tokens) else { continue };
        let pos = f
            .attrs
            .iter()
            .position(|a| a.path().segments.last().is_some_and(|s| s.ident == "kernel"))
            .unwrap();
        let attr = f.attrs.remove(pos);
        let syn::Meta::List(list) = &attr.meta else { panic!("kernel(…)") };
        // The macro resolves derivation paths against CARGO_MANIFEST_DIR, here the tests crate,
        // a sibling of core: so `generate` gets that directory too.
        let by_macro = versor_engine::kernel::expand(list.tokens.clone(), f.to_token_stream());
        let here = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let by_emit = versor_engine::kernel::generate(list.tokens.clone(), f.to_token_stream(), Some(here))
            .unwrap_or_else(|e| panic!("{}", e.error))
            .item;
        assert_eq!(by_macro.to_string(), by_emit.to_string());
        n += 1;
    }
    assert_eq!(n, 5, "core declares five kernels");
}

#[test]
fn op_counts_meet_the_goals() {
    let kernels = versor_engine::kernel::kernels_in(KERNELS_RS, Some(&core_dir())).unwrap();
    let (mut pivots, mut selects) = (0, 0);
    for k in kernels.into_iter().map(|k| k.unwrap_or_else(|e| panic!("{}", e.error))) {
        let total = k.ops.total();
        match k.form {
            // 10 mul + 16 add is the best known by hand; wrenfold emits 38, SymForce 31.
            versor_engine::kernel::Form::Homogeneous => assert!(total <= 26, "{}", k.ops),
            // Eigen's hand-written form: 12 mul + 12 add.
            versor_engine::kernel::Form::Unit => assert!(total <= 24, "{}", k.ops),
            versor_engine::kernel::Form::Normalised => assert!(k.ops.div <= 1 && total <= 34, "{}", k.ops),
            // Shepperd's method by hand (nalgebra's, Eigen's): 4 pivots from the diagonal in
            // 8 add/sub, 3 comparisons, then per branch 3 add/sub, 1 sqrt, 1 div, 4 mul — 23
            // operations on the worst path; versor's pivots cost one more (a neg).
            versor_engine::kernel::Form::Pivot => {
                pivots += 1;
                let o = k.ops;
                assert_eq!((o.sqrt, o.div, o.cmp, o.mul), (1, 1, 3, 4), "{o}");
                assert!(o.add_sub + o.neg <= 12 && total <= 24, "{o}");
            }
            // Without branches: the pivots, the six off-diagonal sums and differences the four
            // branches share, one sqrt and div, the 12 scaled entries and the pivot entry.
            versor_engine::kernel::Form::Select => {
                selects += 1;
                let o = k.ops;
                assert_eq!((o.sqrt, o.div, o.cmp, o.mul), (1, 1, 3, 13), "{o}");
                assert!(o.add_sub + o.neg <= 15, "{o}");
            }
        }
    }
    assert_eq!(pivots, 1, "quaternion_from_rotation is the one pivoting kernel");
    assert_eq!(selects, 1, "quaternion_from_rotation_select is the one branch-free one");
}

/// Per branch, the pivoting kernel computes only what that branch needs: the pivots before the
/// `match`, three sums or differences and the scaling in each arm.
#[test]
fn the_pivoting_kernel_computes_each_branch_apart() {
    let kernels = versor_engine::kernel::kernels_in(KERNELS_RS, Some(&core_dir())).unwrap();
    let k = kernels
        .into_iter()
        .map(|k| k.unwrap_or_else(|e| panic!("{}", e.error)))
        .find(|k| k.name == "quaternion_from_rotation")
        .expect("the kernel");
    let code = versor_engine::kernel::pretty(&k.item).unwrap();
    let (before, after) = code.split_once("match ").expect("a match on the pivot");
    assert_eq!(before.matches("sqrt(").count(), 0, "no root before the choice");
    assert_eq!(after.matches("RealOrd>::sqrt(").count(), 4, "one root per branch");
    assert_eq!(after.matches(" / root").count(), 4, "one division per branch");
    for claim in ["(S.20)", "(S.21)", "(S.22)", "(S.23)", "(S.9)", "(S.19)", "sum to 4"] {
        assert!(code.contains(claim), "the docs name {claim}");
    }
}
