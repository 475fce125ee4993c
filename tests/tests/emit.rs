//! The generated kernels under review: `versor emit` output as a snapshot, and the macro's entry
//! point producing exactly what `versor emit` shows.

use quote::ToTokens;

const KERNELS_RS: &str = include_str!("../../core/src/kernels.rs");

fn emitted() -> String {
    let kernels = versor_engine::kernel::kernels_in(KERNELS_RS, None).expect("kernels.rs parses");
    let mut out = String::new();
    for k in kernels {
        let k = k.unwrap_or_else(|e| panic!("{}", e.error));
        out.push_str(&format!("// {} form of ({}): {}\n", k.form.name(), k.claim, k.ops));
        out.push_str(&versor_engine::kernel::pretty(&k.item).expect("valid Rust"));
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
        let by_macro = versor_engine::kernel::expand(list.tokens.clone(), f.to_token_stream());
        let by_emit = versor_engine::kernel::generate(list.tokens.clone(), f.to_token_stream(), None)
            .unwrap_or_else(|e| panic!("{}", e.error))
            .item;
        assert_eq!(by_macro.to_string(), by_emit.to_string());
        n += 1;
    }
    assert_eq!(n, 3, "core declares three kernels");
}

#[test]
fn op_counts_meet_the_goals() {
    let kernels = versor_engine::kernel::kernels_in(KERNELS_RS, None).unwrap();
    for k in kernels.into_iter().map(|k| k.unwrap_or_else(|e| panic!("{}", e.error))) {
        let total = k.ops.total();
        match k.form {
            // 10 mul + 16 add is the best known by hand; wrenfold emits 38, SymForce 31.
            versor_engine::kernel::Form::Homogeneous => assert!(total <= 26, "{}", k.ops),
            // Eigen's hand-written form: 12 mul + 12 add.
            versor_engine::kernel::Form::Unit => assert!(total <= 24, "{}", k.ops),
            versor_engine::kernel::Form::Normalised => assert!(k.ops.div <= 1 && total <= 34, "{}", k.ops),
        }
    }
}
