//! The Jacobian kernels (`versor::jacobians`): each Jacobian against forward-mode dual numbers run
//! through the verified *value-only* kernels (an independent path: the value kernels were built
//! without `jacobian`), against central finite differences, at edge inputs, and the contract
//! of the macro: what it refuses.

// Index loops over rows and columns read as the matrices they walk.
#![allow(clippy::needless_range_loop)]

use versor::jacobians::{
    mul_with_jacobians, rotate_unit_with_jacobians, rotate_with_jacobians, rotation_unit_with_jacobian,
    rotation_with_jacobian,
};
use versor_tests::Rng;

/// A dual number a + b ε (ε² = 0): a value and its derivative in one seeded direction.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Dual(f64, f64);

impl std::ops::Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual(self.0 + o.0, self.1 + o.1)
    }
}
impl std::ops::Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual(self.0 - o.0, self.1 - o.1)
    }
}
impl std::ops::Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual(self.0 * o.0, self.0 * o.1 + self.1 * o.0)
    }
}
impl std::ops::Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        Dual(self.0 / o.0, (self.1 * o.0 - self.0 * o.1) / (o.0 * o.0))
    }
}
impl std::ops::Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual(-self.0, -self.1)
    }
}
impl versor::Real for Dual {
    fn constant(num: i64, den: i64) -> Dual {
        Dual(num as f64 / den as f64, 0.0)
    }
}

/// `x` with direction `k` seeded (`e_k`), or none.
fn seeded<const N: usize>(x: [f64; N], k: Option<usize>) -> [Dual; N] {
    std::array::from_fn(|i| Dual(x[i], if Some(i) == k { 1.0 } else { 0.0 }))
}

/// Agreement to a few ulps of the magnitudes involved (inputs are in [−1, 1]).
fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-13, "{what}: {a} vs {b}");
}

fn quats(seed: u64) -> Vec<[f64; 4]> {
    let mut rng = Rng::new(seed);
    let mut out: Vec<[f64; 4]> = (0..200).map(|_| rng.unit_quat()).collect();
    out.extend((0..200).map(|_| rng.scaled_quat()));
    // 180° turns, the identity, and a zero component pattern.
    out.extend([[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, 0.0], [0.5, -0.5, 0.5, -0.5]]);
    out
}

fn vec3(rng: &mut Rng) -> [f64; 3] {
    [rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)]
}

#[test]
fn the_rotation_jacobians_are_the_derivatives_of_the_value_kernels() {
    let mut rng = Rng::new(7);
    for q in quats(1) {
        let v = vec3(&mut rng);
        for (name, jac, value) in [
            (
                "unit",
                rotate_unit_with_jacobians::<f64>
                    as fn([f64; 4], [f64; 3]) -> ([f64; 3], [[f64; 4]; 3], [[f64; 3]; 3]),
                versor::rotate::rotate_unit::<Dual> as fn([Dual; 4], [Dual; 3]) -> [Dual; 3],
            ),
            ("homogeneous", rotate_with_jacobians::<f64>, versor::rotate::rotate::<Dual>),
        ] {
            let (r, dq, dv) = jac(q, v);
            let plain = value(seeded(q, None), seeded(v, None));
            for i in 0..3 {
                close(r[i], plain[i].0, &format!("{name} value {i}"));
            }
            for k in 0..4 {
                let d = value(seeded(q, Some(k)), seeded(v, None));
                for i in 0..3 {
                    close(dq[i][k], d[i].1, &format!("{name} ∂r{i}/∂q{k} at {q:?}"));
                }
            }
            for k in 0..3 {
                let d = value(seeded(q, None), seeded(v, Some(k)));
                for i in 0..3 {
                    close(dv[i][k], d[i].1, &format!("{name} ∂r{i}/∂v{k}"));
                }
            }
        }
    }
}

#[test]
fn the_matrix_jacobians_are_the_derivatives_of_the_matrix_kernels() {
    for q in quats(2) {
        for (name, jac, value) in [
            (
                "unit",
                rotation_unit_with_jacobian::<f64> as fn([f64; 4]) -> ([[f64; 3]; 3], [[[f64; 3]; 3]; 4]),
                versor::kernels::rotation_unit::<Dual> as fn([Dual; 4]) -> [[Dual; 3]; 3],
            ),
            ("homogeneous", rotation_with_jacobian::<f64>, versor::kernels::rotation_homogeneous::<Dual>),
        ] {
            let (m, dm) = jac(q);
            let plain = value(seeded(q, None));
            for k in 0..4 {
                let d = value(seeded(q, Some(k)));
                for i in 0..3 {
                    for j in 0..3 {
                        close(m[i][j], plain[i][j].0, &format!("{name} R{i}{j}"));
                        close(dm[k][i][j], d[i][j].1, &format!("{name} ∂R{i}{j}/∂q{k} at {q:?}"));
                    }
                }
            }
        }
    }
}

/// The Hamilton product written out by hand, scalar first: the reference for `mul_with_jacobians`.
fn hamilton<T: versor::Real>(a: [T; 4], b: [T; 4]) -> [T; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

#[test]
fn the_product_jacobians_are_the_left_and_right_multiplication_matrices() {
    let qs = quats(3);
    for (q, p) in qs.iter().zip(qs.iter().rev()) {
        let (r, dq, dp) = mul_with_jacobians(*q, *p);
        let plain = hamilton(*q, *p);
        for k in 0..4 {
            close(r[k], plain[k], "q ∘ p");
            let a = hamilton(seeded(*q, Some(k)), seeded(*p, None));
            let b = hamilton(seeded(*q, None), seeded(*p, Some(k)));
            for i in 0..4 {
                // Linear in each factor: the entries are ±components, exactly.
                assert_eq!(dq[i][k], a[i].1, "∂(q∘p){i}/∂q{k}");
                assert_eq!(dp[i][k], b[i].1, "∂(q∘p){i}/∂p{k}");
            }
        }
    }
}

#[test]
fn central_differences_agree() {
    let mut rng = Rng::new(11);
    let h = 1e-6;
    for q in quats(4).into_iter().step_by(7) {
        let v = vec3(&mut rng);
        let (_, dq, _) = rotate_unit_with_jacobians(q, v);
        for k in 0..4 {
            let (mut a, mut b) = (q, q);
            a[k] += h;
            b[k] -= h;
            let (ra, _, _) = rotate_unit_with_jacobians(a, v);
            let (rb, _, _) = rotate_unit_with_jacobians(b, v);
            for i in 0..3 {
                let fd = (ra[i] - rb[i]) / (2.0 * h);
                // The value is quadratic in q: the central difference has no truncation error,
                // only the rounding of the two values (≈ 1e-16 · |r| / h).
                assert!(
                    (fd - dq[i][k]).abs() < 1e-7 * (1.0 + dq[i][k].abs()),
                    "∂r{i}/∂q{k}: {fd} vs {}",
                    dq[i][k]
                );
            }
        }
    }
}

#[test]
fn unit_and_homogeneous_q_jacobians_differ_by_two_v_q_transpose_on_the_sphere() {
    // The unit form is the homogeneous one plus (1 − |q|²) v, so at |q| = 1 their values agree
    // and ∂/∂q differ by −2 v qᵀ: two correct derivatives of two different polynomials.
    let mut rng = Rng::new(5);
    for _ in 0..100 {
        let q = rng.unit_quat();
        let v = vec3(&mut rng);
        let (ru, du, _) = rotate_unit_with_jacobians(q, v);
        let (rh, dh, _) = rotate_with_jacobians(q, v);
        let mut differs = false;
        for i in 0..3 {
            close(ru[i], rh[i], "values on the sphere");
            for k in 0..4 {
                close(du[i][k], dh[i][k] - 2.0 * v[i] * q[k], "∂/∂q");
                differs |= (du[i][k] - dh[i][k]).abs() > 1e-3;
            }
        }
        assert!(differs, "the two Jacobians must not coincide off the tangent space");
    }
}

#[test]
fn nan_and_infinite_inputs_propagate_and_never_panic() {
    let (r, dq, dv) = rotate_unit_with_jacobians([f64::NAN, 0.0, 0.0, 0.0], [1.0, 2.0, 3.0]);
    assert!(r.iter().any(|x| x.is_nan()));
    assert!(dq.iter().flatten().any(|x| x.is_nan()) && dv.iter().flatten().any(|x| x.is_nan()));
    let (m, dm) = rotation_with_jacobian([f64::INFINITY, 0.0, 0.0, 0.0]);
    assert!(m.iter().flatten().any(|x| !x.is_finite()));
    assert!(dm.iter().flatten().flatten().any(|x| !x.is_finite()));
    let (p, _, _) = mul_with_jacobians([f64::NAN; 4], [1.0, 0.0, 0.0, 0.0]);
    assert!(p.iter().all(|x| x.is_nan()));
}

#[test]
fn f32_kernels_match_f64_to_single_precision() {
    let mut rng = Rng::new(9);
    for _ in 0..100 {
        let q = rng.unit_quat();
        let v = vec3(&mut rng);
        let (r, dq, dv) = rotate_unit_with_jacobians(q, v);
        let (r32, dq32, dv32) = rotate_unit_with_jacobians(q.map(|x| x as f32), v.map(|x| x as f32));
        for i in 0..3 {
            assert!((r[i] - f64::from(r32[i])).abs() < 1e-5);
            for k in 0..4 {
                assert!((dq[i][k] - f64::from(dq32[i][k])).abs() < 1e-5);
            }
            for k in 0..3 {
                assert!((dv[i][k] - f64::from(dv32[i][k])).abs() < 1e-5);
            }
        }
    }
}

#[test]
fn the_nalgebra_versions_order_columns_scalar_first() {
    use nalgebra::{Quaternion, Vector3};
    let mut rng = Rng::new(13);
    for _ in 0..50 {
        let q = rng.unit_quat();
        let v = vec3(&mut rng);
        let nq = Quaternion::new(q[0], q[1], q[2], q[3]);
        let (r, dq, dv) = versor::jacobians::na::rotate_unit_with_jacobians(&nq, &Vector3::from(v));
        let (ra, dqa, dva) = rotate_unit_with_jacobians(q, v);
        for i in 0..3 {
            assert_eq!(r[i], ra[i]);
            for k in 0..4 {
                assert_eq!(dq[(i, k)], dqa[i][k]);
            }
            for k in 0..3 {
                assert_eq!(dv[(i, k)], dva[i][k]);
            }
        }
        // nalgebra's own rotation agrees with the value.
        let nr = nalgebra::UnitQuaternion::new_unchecked(nq) * Vector3::from(v);
        for i in 0..3 {
            close(nr[i], r[i], "nalgebra's rotation");
        }
        let (m, d) = versor::jacobians::na::rotation_unit_with_jacobian(&nq);
        let (ma, da) = rotation_unit_with_jacobian(q);
        for k in 0..4 {
            for i in 0..3 {
                for j in 0..3 {
                    assert_eq!(m[(i, j)], ma[i][j]);
                    assert_eq!(d[k][(i, j)], da[k][i][j]);
                }
            }
        }
        let p = rng.unit_quat();
        let np = Quaternion::new(p[0], p[1], p[2], p[3]);
        let (x, _, dp) = versor::jacobians::na::mul_with_jacobians(&nq, &np);
        let (xa, _, dpa) = mul_with_jacobians(q, p);
        let prod = nq * np;
        close(prod.w, xa[0], "nalgebra's product");
        for i in 0..4 {
            assert_eq!(x[i], xa[i]);
            for k in 0..4 {
                assert_eq!(dp[(i, k)], dpa[i][k]);
            }
        }
    }
}

// ---- the macro's contract -----------------------------------------------------------------

mod contract {
    use proc_macro2::TokenStream;
    use versor_engine::kernel::{KernelError, generate};

    fn tokens(s: &str) -> TokenStream {
        s.parse().unwrap()
    }

    fn error(args: &str, item: &str, base: Option<&std::path::Path>) -> String {
        match generate(tokens(args), tokens(item), base) {
            Ok(k) => panic!("expected an error, got a kernel of {} operations", k.ops),
            Err(KernelError { error, .. }) => error.to_string(),
        }
    }

    const RV: &str = "pub fn rv(q: [f64; 4], v: [f64; 3]) -> ([f64; 3], [[f64; 4]; 3], [[f64; 3]; 3]);";

    /// A derivation file in a fresh directory.
    fn file(name: &str, text: &str) -> std::path::PathBuf {
        let dir =
            std::env::temp_dir().join(format!("versor-jacobian-contract-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("d.versor"), text).unwrap();
        dir
    }

    const ROTATE: &str = "symbols q0 q1 q2 q3 v1 v2 v3
let q = (q0, ⟨q1 q2 q3⟩)
let 𝐪 = vec(q)
let v = ⟨v1 v2 v3⟩
(H.1) assume q0² + q1² + q2² + q3² = 1
(X.1) v + 2 q0 (𝐪 × v) + 2 (𝐪 × (𝐪 × v)) = vec(q ∘ (0, v) ∘ q̄)
(X.2) jacobian(v + 2 q0 (𝐪 × v) + 2 (𝐪 × (𝐪 × v)), v) = (q0² − 𝐪 • 𝐪) I + 2 q0 skew(𝐪) + 2 outer(𝐪, 𝐪)
(X.3) jacobian(v + 2 q0 (𝐪 × v) + 2 (𝐪 × (𝐪 × v)), v) = I + 2 q0 skew(𝐪) + 2 (outer(𝐪, 𝐪) − (𝐪 • 𝐪) I)
(X.4) jacobian(v + 2 q0 (𝐪 × v) + 2 (𝐪 × (𝐪 × v)), q) = [(2 (𝐪 × v))  (2 ((𝐪 • v) I − skew(q0 v + 𝐪 × v) − outer(v, 𝐪)))]
";

    #[test]
    fn a_jacobian_claim_that_holds_only_on_the_sphere_is_not_computed() {
        // (X.2) holds under (H.1): the homogeneous matrix equals the unit one on the sphere. But
        // it is not the derivative of (X.1)'s left side in ℝ³ × ℝ⁴, so no kernel computes it.
        let dir = file("sphere", ROTATE);
        let e = error(
            r#"derivation = "d.versor", claim = "(X.1)", form = "unit", jacobian = [q = "(X.4)", v = "(X.2)"]"#,
            RV,
            Some(&dir),
        );
        assert!(e.contains("not the derivative"), "{e}");
        // A parameter without a claim where another names one: no half-written program.
        let e = error(
            r#"derivation = "d.versor", claim = "(X.1)", form = "unit", jacobian = [q, v = "(X.3)"]"#,
            RV,
            Some(&dir),
        );
        assert!(e.contains("`q` has no claim"), "{e}");
        // With the exact derivatives the kernel is built, and is cheaper than the expansion.
        let written = generate(
            tokens(r#"derivation = "d.versor", claim = "(X.1)", form = "unit", jacobian = [q = "(X.4)", v = "(X.3)"]"#),
            tokens(RV),
            Some(&dir),
        )
        .map_err(|e| e.error.to_string())
        .unwrap();
        let expanded = generate(
            tokens(r#"derivation = "d.versor", claim = "(X.1)", form = "unit", jacobian = [q, v]"#),
            tokens(RV),
            Some(&dir),
        )
        .map_err(|e| e.error.to_string())
        .unwrap();
        assert!(written.ops.total() < expanded.ops.total(), "{} vs {}", written.ops, expanded.ops);
    }

    #[test]
    fn a_later_assume_does_not_change_a_jacobian_kernel() {
        // The contract of a kernel is fixed by the hypotheses in force at its claim: an `assume`
        // after it must not enter the value or, through it, the derivatives.
        let later = format!("{ROTATE}(H.2) assume q3 = 0\n");
        let a = file("before", ROTATE);
        let b = file("after", &later);
        let args = r#"derivation = "d.versor", claim = "(X.1)", form = "unit", jacobian = [q, v]"#;
        let ka = generate(tokens(args), tokens(RV), Some(&a)).map_err(|e| e.error.to_string()).unwrap();
        let kb = generate(tokens(args), tokens(RV), Some(&b)).map_err(|e| e.error.to_string()).unwrap();
        // The items differ only in the file they track.
        let (sa, sb) = (ka.item.to_string(), kb.item.to_string());
        let strip = |s: &str, d: &std::path::Path| s.replace(&d.display().to_string(), "DIR");
        assert_eq!(strip(&sa, &a), strip(&sb, &b));
        assert!(!sa.contains("q3 = 0"), "the later hypothesis is not in the docs");
    }

    #[test]
    fn forms_types_and_parameters_are_checked() {
        let jac = r#"derivation = "versor:jacobians", claim = "(JA.1)""#;
        // normalised divides by |q|²: refused.
        let e = error(&format!("{jac}, form = \"normalised\", jacobian = [q, v]"), RV, None);
        assert!(e.contains("polynomial entries") && e.contains("normalised"), "{e}");
        // A misspelt parameter, with a suggestion.
        let e = error(
            &format!("{jac}, jacobian = [qq]"),
            "pub fn rv(q: [f64; 4], v: [f64; 3]) -> ([f64; 3], [[f64; 4]; 3]);",
            None,
        );
        assert!(e.contains("`qq`") && e.contains("did you mean `q`"), "{e}");
        // Named twice.
        let e = error(&format!("{jac}, jacobian = [q, q]"), RV, None);
        assert!(e.contains("named twice"), "{e}");
        // The transposed Jacobian type.
        let e = error(
            &format!("{jac}, jacobian = [q, v]"),
            "pub fn rv(q: [f64; 4], v: [f64; 3]) -> ([f64; 3], [[f64; 3]; 4], [[f64; 3]; 3]);",
            None,
        );
        assert!(e.contains("[[T; 4]; 3]"), "{e}");
        // Not a tuple.
        let e = error(
            &format!("{jac}, jacobian = [q]"),
            "pub fn rv(q: [f64; 4], v: [f64; 3]) -> [f64; 3];",
            None,
        );
        assert!(e.contains("returns the value and each Jacobian"), "{e}");
        // Too few items.
        let e = error(
            &format!("{jac}, jacobian = [q, v]"),
            "pub fn rv(q: [f64; 4], v: [f64; 3]) -> ([f64; 3], [[f64; 4]; 3]);",
            None,
        );
        assert!(e.contains("tuple of 3 items"), "{e}");
        // Empty list.
        let e = error(&format!("{jac}, jacobian = []"), RV, None);
        assert!(e.contains("names no parameter"), "{e}");
        // With branches.
        let e = error(
            r#"derivation = "versor:shepperd", branches = ["(S.20)", "(S.21)", "(S.22)", "(S.23)"], jacobian = [m]"#,
            "pub fn f(m: [[f64; 3]; 3]) -> ([f64; 4], [[f64; 3]; 4]);",
            None,
        );
        assert!(e.contains("pivoting"), "{e}");
        // Over angles.
        let e = error(
            r#"derivation = "versor:euler-zyx-angles", claim = "(EZ.2)", jacobian = [roll]"#,
            "pub fn f(roll: f64, pitch: f64, yaw: f64) -> ([f64; 4], [f64; 4]);",
            None,
        );
        assert!(e.contains("not angles"), "{e}");
    }

    #[test]
    fn the_docs_state_what_is_differentiated() {
        let k = generate(
            tokens(r#"derivation = "versor:jacobians", claim = "(JA.20)", form = "unit", jacobian = [q = "(JA.21)", v = "(JA.22)"]"#),
            tokens(RV),
            None,
        )
        .map_err(|e| e.error.to_string())
        .unwrap();
        let docs = k.item.to_string();
        assert!(docs.contains("not a derivative along the sphere"), "{docs}");
        assert!(docs.contains("forward differentiation"), "{docs}");
        assert!(k.ops.total() < 84, "{} operations", k.ops.total());
    }
}
