use super::*;

fn run(args: &str, src: &str) -> Result<Proof, String> {
    let f: syn::ItemFn = syn::parse_str(src).map_err(|e| e.to_string())?;
    let func = Function { sig: &f.sig, block: &f.block, self_ty: None, callees: Vec::new() };
    check(args.parse().unwrap(), &func, &[], None).map(|(p, _)| p).map_err(|e| e.error.to_string())
}

const UNIT: &str = r#"claim = "(A.38)", form = "unit""#;
const HOMOGENEOUS: &str = r#"claim = "(A.38)""#;

const ROT_UNIT: &str = "fn rot(q: [f64; 4]) -> [[f64; 3]; 3] {
    let [w, x, y, z] = q;
    let (x2, y2, z2) = (x + x, y + y, z + z);
    [
        [1.0 - (y * y2 + z * z2), x * y2 - w * z2, x * z2 + w * y2],
        [x * y2 + w * z2, 1.0 - (x * x2 + z * z2), y * z2 - w * x2],
        [x * z2 - w * y2, y * z2 + w * x2, 1.0 - (x * x2 + y * y2)],
    ]
}";

#[test]
fn a_unit_rotation_is_proved_in_the_unit_form_only() {
    let p = run(UNIT, ROT_UNIT).unwrap();
    assert!(p.proved(), "{}", p.text());
    assert_eq!(p.hypotheses, vec!["A.4".to_string()]);
    // Homogeneous promises |q|²·R for every q: 1 − 2(q2² + q3²) is not that.
    let e = run(HOMOGENEOUS, ROT_UNIT).unwrap();
    let Outcome::Refuted(r) = &e.outcome else { panic!("{}", e.text()) };
    assert_eq!(r.entry, "entry (1,1)");
    assert!(r.point.contains("q0 = "), "{}", r.point);
}

#[test]
fn a_flipped_sign_is_refuted_with_the_entry_and_a_point() {
    let bad = ROT_UNIT.replace("x * y2 - w * z2", "x * y2 + w * z2");
    let p = run(UNIT, &bad).unwrap();
    let Outcome::Refuted(r) = &p.outcome else { panic!("{}", p.text()) };
    assert_eq!(r.entry, "entry (1,2)");
    assert_ne!(r.function_value, r.claim_value);
    assert!(p.text().contains("counterexample"), "{}", p.text());
}

#[test]
fn homogeneous_with_mul_add_powi_and_branches() {
    let src = "fn rot(q: [f64; 4]) -> [[f64; 3]; 3] {
        let (a, b, c, d) = (q[0], q[1], q[2], q[3]);
        let aa = a.powi(2);
        let m11 = if a > b { aa + b * b - c * c - d * d } else { a.mul_add(a, b * b) - (c * c + d * d) };
        [
            [m11, 2.0 * (b * c - a * d), 2.0 * (a * c + b * d)],
            [2.0 * (b * c + a * d), aa - b * b + c * c - d * d, 2.0 * (c * d - a * b)],
            [2.0 * (b * d - a * c), 2.0 * (a * b + c * d), aa - b * b - c * c + d * d],
        ]
    }";
    let p = run(HOMOGENEOUS, src).unwrap();
    assert!(p.proved(), "{}", p.text());
    assert_eq!(p.paths, 2);
    // A wrong else branch is found on path 2.
    let bad = src.replace("- (c * c + d * d)", "- (c * c - d * d)");
    let p = run(HOMOGENEOUS, &bad).unwrap();
    let Outcome::Refuted(r) = &p.outcome else { panic!("{}", p.text()) };
    assert_eq!((r.path, r.paths), (2, 2));
}

#[test]
fn divisions_are_side_conditions() {
    let src = "fn rot(q: [f64; 4]) -> [[f64; 3]; 3] {
        let [a, b, c, d] = q;
        let n = a * a + b * b + c * c + d * d;
        let s = 2.0 / n;
        [
            [1.0 - s * (c * c + d * d), s * (b * c - a * d), s * (a * c + b * d)],
            [s * (b * c + a * d), 1.0 - s * (b * b + d * d), s * (c * d - a * b)],
            [s * (b * d - a * c), s * (a * b + c * d), 1.0 - s * (b * b + c * c)],
        ]
    }";
    let p = run(r#"claim = "(A.38)", form = "normalised""#, src).unwrap();
    assert!(p.proved(), "{}", p.text());
    assert!(p.side_conditions.iter().any(|c| c.contains("≠ 0")), "{:?}", p.side_conditions);
    assert!(p.statement().contains("≠ 0"), "{}", p.statement());
}

#[test]
fn unreadable_constructs_are_located_errors() {
    for (src, what) in [
        ("fn r(q: [f64; 4]) -> f64 { let mut s = 0.0; for x in q { s = s + x; } s }", "mut"),
        ("fn r(q: [f64; 4]) -> [[f64; 3]; 3] { let a = 0.1; [[a; 3]; 3] }", "0.1"),
        (
            "fn r(q: [f64; 4]) -> [[f64; 3]; 3] { let a = q[0].sqrt(); [[a, a, a], [a, a, a], [a, a, a]] }",
            "sqrt",
        ),
        ("fn r(q: [f64; 4]) -> [[f64; 3]; 3] { let a = foo(q); a }", "foo"),
        (
            "fn r(q: [f64; 4]) -> [[f64; 3]; 3] { let a = q[0] as f32; [[a, a, a], [a, a, a], [a, a, a]] }",
            "as",
        ),
        (
            "fn r(q: [f64; 4]) -> [[f64; 3]; 3] { let a = q[0] / (q[1] - q[1]); [[a, a, a], [a, a, a], [a, a, a]] }",
            "zero",
        ),
        ("fn r(q: [f64; 4]) -> [[f64; 3]; 3] { println!(\"hi\"); [[q[0]; 3]; 3] }", "println"),
        ("fn r(q: [f64; 4]) -> [f64; 3] { [q[0], q[1], q[4]] }", "out of bounds"),
        ("fn r(p: [f64; 4]) -> [[f64; 3]; 3] { [[p[0]; 3]; 3] }", "`p`"),
    ] {
        let e = run(UNIT, src).unwrap_err();
        assert!(e.contains(what), "{src}: {e}");
    }
}

#[test]
fn a_wrong_shape_is_an_error_not_a_verdict() {
    let e = run(UNIT, "fn r(q: [f64; 4]) -> [f64; 3] { [q[0], q[1], q[2]] }").unwrap_err();
    assert!(e.contains("matrix"), "{e}");
}

#[test]
fn exact_binary_literals_are_read() {
    let src = "fn s(q: [f64; 4]) -> [[f64; 3]; 3] {
        let [a, b, c, d] = q;
        let h = 0.5;
        let t = 4e0 * h;
        [
            [a * a + b * b - c * c - d * d, t * (b * c - a * d), t * (a * c + b * d)],
            [t * (b * c + a * d), a * a - b * b + c * c - d * d, t * (c * d - a * b)],
            [t * (b * d - a * c), t * (a * b + c * d), a * a - b * b - c * c + d * d],
        ]
    }";
    assert!(run(HOMOGENEOUS, src).unwrap().proved());
}

#[test]
fn hostile_bodies_hit_named_limits_not_the_machine() {
    // Nesting beyond `max_nesting`.
    let deep = format!("fn r(q: [f64; 4]) -> f64 {{ {}q[0]{} }}", "(".repeat(140), ")".repeat(140));
    let e = run(UNIT, &deep).unwrap_err();
    assert!(e.contains("max_nesting"), "{e}");
    // Degree blow-up by repeated squaring: the degree bound, before the product is expanded.
    let mut body = String::from("let a0 = q[0] + q[1] + q[2] + q[3];");
    for i in 1..12 {
        body.push_str(&format!(" let a{i} = a{} * a{};", i - 1, i - 1));
    }
    let src = format!("fn r(q: [f64; 4]) -> [[f64; 3]; 3] {{ {body} [[a11; 3]; 3] }}");
    let e = run(UNIT, &src.replace("[[a11; 3]; 3]", "[[a11, a11, a11], [a11, a11, a11], [a11, a11, a11]]"))
        .unwrap_err();
    assert!(e.contains("max_degree") || e.contains("max_terms"), "{e}");
    // A large exponent is refused by `max_exponent`.
    let e = run(UNIT, "fn r(q: [f64; 4]) -> f64 { q[0].powi(100000) }").unwrap_err();
    assert!(e.contains("max_exponent"), "{e}");
    // Seven `if`s in a row make 128 paths: more than are checked.
    let mut body = String::new();
    for i in 0..7 {
        body.push_str(&format!(" let b{i} = if q[0] < q[1] {{ q[2] }} else {{ q[3] }};"));
    }
    let src =
        format!("fn r(q: [f64; 4]) -> [[f64; 3]; 3] {{ {body} [[b0, b1, b2], [b3, b4, b5], [b6, b0, b1]] }}");
    let e = run(UNIT, &src).unwrap_err();
    assert!(e.contains("paths"), "{e}");
    // A literal longer than `max_number_digits`.
    let e = run(UNIT, &format!("fn r(q: [f64; 4]) -> f64 {{ {}.0 }}", "1".repeat(100))).unwrap_err();
    assert!(e.contains("max_number_digits"), "{e}");
}

#[test]
fn a_branch_defined_nowhere_is_an_error_and_branch_divisors_are_stated() {
    // Each branch divides by something different; both are the homogeneous matrix.
    let src = "fn rot(q: [f64; 4]) -> [[f64; 3]; 3] {
        let [a, b, c, d] = q;
        let t = if a > b { (2.0 * a) / a } else { (b + b) / b };
        [
            [a * a + b * b - c * c - d * d, t * (b * c - a * d), t * (a * c + b * d)],
            [t * (b * c + a * d), a * a - b * b + c * c - d * d, t * (c * d - a * b)],
            [t * (b * d - a * c), t * (a * b + c * d), a * a - b * b - c * c + d * d],
        ]
    }";
    let p = run(HOMOGENEOUS, src).unwrap();
    assert!(p.proved(), "{}", p.text());
    assert!(p.side_conditions.contains(&"q0 ≠ 0".to_string()), "{:?}", p.side_conditions);
    assert!(p.side_conditions.contains(&"q1 ≠ 0".to_string()), "{:?}", p.side_conditions);
    // In the unit form, a branch dividing by |q|² − 1 is defined at no unit quaternion.
    let nowhere = ROT_UNIT.replace(
        "let [w, x, y, z] = q;",
        "let [w, x, y, z] = q; let k = if w > x { 1.0 } else { 1.0 / (w * w + x * x + y * y + z * z - 1.0) };",
    )
    .replace("[1.0 - (y * y2", "[k - (y * y2");
    let e = run(UNIT, &nowhere).unwrap_err();
    assert!(e.contains("path 2 of 2") && e.contains("defined at no real input"), "{e}");
}

#[test]
fn forms_keep_the_kernel_contract() {
    // (A.10) holds only under hypotheses other than the unit norm: refused as for a kernel.
    let e = run(r#"claim = "(A.38)", form = "pivot""#, ROT_UNIT).unwrap_err();
    assert!(e.contains("branches") || e.contains("verify"), "{e}");
    let e = run(r#"claim = "(A.38)", layout = "column-major""#, ROT_UNIT).unwrap_err();
    assert!(e.contains("layout"), "{e}");
}

fn run_in_file(args: &str, src: &str, name: &str) -> Result<Proof, String> {
    let file = syn::parse_file(src).map_err(|e| e.to_string())?;
    let f = find_function(&file, name)?;
    check(args.parse().unwrap(), &f, &[], None).map(|(p, _)| p).map_err(|e| e.error.to_string())
}

#[test]
fn calls_of_the_files_functions_and_kernels_are_read_from_their_bodies() {
    let src = format!(
        "{ROT_UNIT}
        fn twice(a: f64) -> f64 {{ a + a }}
        fn halved(q: [f64; 4]) -> [[f64; 3]; 3] {{
            let [[a, b, c], [d, e, f], [g, h, i]] = rot(q);
            let _ = twice(a);
            [[a, b, c], [d, e, f], [g, h, i]]
        }}
        #[versor::kernel(claim = \"(A.38)\", form = \"unit\")]
        fn generated(q: [f64; 4]) -> [[f64; 3]; 3];
        fn via_kernel(q: [f64; 4]) -> [[f64; 3]; 3] {{ generated(q) }}
        fn wrong(q: [f64; 4]) -> [[f64; 3]; 3] {{
            let m = rot(q);
            [[twice(m[0][0]), m[0][1], m[0][2]], m[1], m[2]]
        }}
        fn looping(q: [f64; 4]) -> [[f64; 3]; 3] {{ looping(q) }}"
    );
    assert!(run_in_file(UNIT, &src, "halved").unwrap().proved());
    assert!(run_in_file(UNIT, &src, "via_kernel").unwrap().proved());
    let p = run_in_file(UNIT, &src, "wrong").unwrap();
    let Outcome::Refuted(r) = &p.outcome else { panic!("{}", p.text()) };
    assert_eq!(r.entry, "entry (1,1)");
    let e = run_in_file(UNIT, &src, "looping").unwrap_err();
    assert!(e.contains("recursion"), "{e}");
    // The macro sees only its own item: a call is an error there.
    let e = run(UNIT, "fn r(q: [f64; 4]) -> [[f64; 3]; 3] { rot(q) }").unwrap_err();
    assert!(e.contains("the call `rot(…)` is not read"), "{e}");
}
