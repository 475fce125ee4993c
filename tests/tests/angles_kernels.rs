//! The kernels over angles (`versor::angles`): against nalgebra's and glam's own Euler ZYX and
//! axis-angle constructors on many random and edge angles, round trips through the hand-written
//! inverse (with the gimbal lock), NaN, f32 accuracy; and the macro's rules for angle
//! parameters (what it refuses, what it emits).

use std::f64::consts::{FRAC_PI_2, PI};

use glam::{DQuat, DVec3, EulerRot, Quat};
use nalgebra::{Rotation3, Unit, UnitQuaternion, Vector3};
use versor::angles::{
    axis_angle_to_quaternion, euler_zyx_to_quaternion, quaternion_to_euler_zyx, rotation_from_axis_angle,
    rotation_from_euler_zyx,
};
use versor_tests::Rng;

/// The largest difference between q and ±p (both quaternions of one rotation).
fn quat_gap(q: [f64; 4], p: [f64; 4]) -> f64 {
    let d = |s: f64| (0..4).map(|i| (q[i] - s * p[i]).abs()).fold(0.0, f64::max);
    d(1.0).min(d(-1.0))
}

fn mat_gap(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> f64 {
    (0..9).map(|k| (a[k / 3][k % 3] - b[k / 3][k % 3]).abs()).fold(0.0, f64::max)
}

fn na_rows(m: &Rotation3<f64>) -> [[f64; 3]; 3] {
    let m = m.matrix();
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[(i, j)]))
}

/// nalgebra's `[i, j, k, w]` storage as scalar-first `[w, x, y, z]`.
fn na_wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    let c = &q.as_ref().coords;
    [c[3], c[0], c[1], c[2]]
}

fn glam_wxyz(q: DQuat) -> [f64; 4] {
    let [x, y, z, w] = q.to_array();
    [w, x, y, z]
}

/// Random angles, then the edges: 0, ±90° pitch, 180° turns, ±π, large angles.
fn angles() -> Vec<[f64; 3]> {
    let mut rng = Rng::new(0xA11E);
    let mut v: Vec<[f64; 3]> = (0..20_000)
        .map(|_| [rng.range(-PI, PI), rng.range(-FRAC_PI_2, FRAC_PI_2), rng.range(-PI, PI)])
        .collect();
    v.extend((0..2_000).map(|_| [rng.range(-1e3, 1e3), rng.range(-1e3, 1e3), rng.range(-1e3, 1e3)]));
    let edges = [0.0, FRAC_PI_2, -FRAC_PI_2, PI, -PI, 2.0 * PI, 1e-300, -0.0];
    for a in edges {
        for b in edges {
            for c in edges {
                v.push([a, b, c]);
            }
        }
    }
    v
}

#[test]
fn euler_to_quaternion_is_nalgebras_and_glams() {
    let mut worst = (0.0f64, 0.0f64);
    for [roll, pitch, yaw] in angles() {
        let q = euler_zyx_to_quaternion(roll, pitch, yaw);
        let n = na_wxyz(&UnitQuaternion::from_euler_angles(roll, pitch, yaw));
        // glam takes yaw first for EulerRot::ZYX.
        let g = glam_wxyz(DQuat::from_euler(EulerRot::ZYX, yaw, pitch, roll));
        worst = (worst.0.max(quat_gap(q, n)), worst.1.max(quat_gap(q, g)));
        let norm: f64 = q.iter().map(|c| c * c).sum();
        assert!((norm - 1.0).abs() < 1e-15, "({roll}, {pitch}, {yaw}): |q|² = {norm}");
    }
    assert!(worst.0 < 4e-16 && worst.1 < 4e-16, "worst differences from nalgebra, glam: {worst:?}");
}

#[test]
fn euler_to_matrix_is_nalgebras_and_the_quaternions_matrix() {
    let mut worst = (0.0f64, 0.0f64);
    for [roll, pitch, yaw] in angles() {
        let m = rotation_from_euler_zyx(roll, pitch, yaw);
        let n = na_rows(&Rotation3::from_euler_angles(roll, pitch, yaw));
        let via_q = versor::kernels::rotation_unit(euler_zyx_to_quaternion(roll, pitch, yaw));
        worst = (worst.0.max(mat_gap(m, n)), worst.1.max(mat_gap(m, via_q)));
    }
    assert!(worst.0 < 2e-15 && worst.1 < 2e-15, "worst differences from nalgebra, R(q): {worst:?}");
}

#[test]
fn axis_angle_is_nalgebras_and_glams() {
    let mut rng = Rng::new(0xA715);
    let mut worst = [0.0f64; 3];
    let mut cases: Vec<([f64; 3], f64)> = (0..20_000)
        .map(|_| {
            let q = rng.unit_quat();
            let n = (q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
            ([q[1] / n, q[2] / n, q[3] / n], rng.range(-10.0, 10.0))
        })
        .collect();
    for axis in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]] {
        for angle in [0.0, PI, -PI, FRAC_PI_2, 2.0 * PI, 1e3] {
            cases.push((axis, angle));
        }
    }
    for (axis, angle) in cases {
        let u = Unit::new_unchecked(Vector3::from(axis));
        let q = axis_angle_to_quaternion(axis, angle);
        let n = na_wxyz(&UnitQuaternion::from_axis_angle(&u, angle));
        let g = glam_wxyz(DQuat::from_axis_angle(DVec3::from_array(axis), angle));
        let m = rotation_from_axis_angle(axis, angle);
        let nm = na_rows(&Rotation3::from_axis_angle(&u, angle));
        worst[0] = worst[0].max(quat_gap(q, n));
        worst[1] = worst[1].max(quat_gap(q, g));
        worst[2] = worst[2].max(mat_gap(m, nm));
        // The matrix is the quaternion's.
        assert!(mat_gap(m, versor::kernels::rotation_unit(q)) < 2e-15, "{axis:?} {angle}");
    }
    assert!(worst[0] < 4e-16 && worst[1] < 4e-16 && worst[2] < 2e-15, "worst: {worst:?}");
}

#[test]
fn half_turns_and_identities_are_exact() {
    // 180° about x: q = (0, 1, 0, 0) up to the rounding of cos(π/2).
    let q = axis_angle_to_quaternion([1.0, 0.0, 0.0], PI);
    assert!(q[0].abs() < 1e-16 && q[1] == 1.0 && q[2] == 0.0 && q[3] == 0.0, "{q:?}");
    let m = rotation_from_axis_angle([0.0, 0.0, 1.0], PI);
    assert!(mat_gap(m, [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]) < 1e-15, "{m:?}");
    assert_eq!(euler_zyx_to_quaternion(0.0, 0.0, 0.0), [1.0, 0.0, 0.0, 0.0]);
    assert_eq!(rotation_from_euler_zyx(0.0, 0.0, 0.0), [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    assert_eq!(quaternion_to_euler_zyx([1.0, 0.0, 0.0, 0.0]), [0.0, 0.0, 0.0]);
}

#[test]
fn nan_in_nan_out() {
    for a in [[f64::NAN, 0.1, 0.2], [0.1, f64::NAN, 0.2], [0.1, 0.2, f64::NAN], [f64::INFINITY, 0.0, 0.0]] {
        let q = euler_zyx_to_quaternion(a[0], a[1], a[2]);
        assert!(q.iter().all(|c| c.is_nan()), "{a:?}: {q:?}");
        let m = rotation_from_euler_zyx(a[0], a[1], a[2]);
        assert!(m.iter().flatten().any(|c| c.is_nan()), "{a:?}: {m:?}");
    }
    assert!(axis_angle_to_quaternion([0.0, 0.0, 1.0], f64::NAN).iter().all(|c| c.is_nan()));
    assert!(rotation_from_axis_angle([0.0, 0.0, 1.0], f64::NAN).iter().flatten().any(|c| c.is_nan()));
    let e = quaternion_to_euler_zyx([f64::NAN, 0.0, 0.0, 0.0]);
    assert!(e.iter().any(|c| c.is_nan()), "{e:?}");
}

#[test]
fn euler_round_trips_away_from_gimbal_lock() {
    let mut rng = Rng::new(0xE0E0);
    let mut worst = 0.0f64;
    for _ in 0..20_000 {
        let a = [rng.range(-3.1, 3.1), rng.range(-1.5, 1.5), rng.range(-3.1, 3.1)];
        let back = quaternion_to_euler_zyx(euler_zyx_to_quaternion(a[0], a[1], a[2]));
        worst = worst.max((0..3).map(|i| (back[i] - a[i]).abs()).fold(0.0, f64::max));
        // nalgebra reads the same angles back.
        let (r, p, y) = UnitQuaternion::from_euler_angles(a[0], a[1], a[2]).euler_angles();
        assert!((r - back[0]).abs() + (p - back[1]).abs() + (y - back[2]).abs() < 1e-12, "{a:?}");
    }
    // |cos pitch| ≥ cos 1.5 ≈ 0.07: a few ulps over that.
    assert!(worst < 1e-13, "worst angle error {worst}");
}

#[test]
fn gimbal_lock_gives_yaw_zero_and_the_same_rotation() {
    for &pitch in &[FRAC_PI_2, -FRAC_PI_2] {
        for &(roll, yaw) in &[(0.3, 0.0), (0.3, 0.7), (-2.0, 1.0), (PI, -PI)] {
            let q = euler_zyx_to_quaternion(roll, pitch, yaw);
            let [r, p, y] = quaternion_to_euler_zyx(q);
            assert_eq!(y, 0.0, "({roll}, {pitch}, {yaw})");
            assert!((p - pitch).abs() < 1e-7, "pitch {p} for {pitch}");
            // Only roll − sin(pitch)·yaw is determined: the rotations agree.
            let back = rotation_from_euler_zyx(r, p, y);
            let want = rotation_from_euler_zyx(roll, pitch, yaw);
            assert!(mat_gap(back, want) < 1e-7, "({roll}, {pitch}, {yaw}) → ({r}, {p}, {y})");
        }
    }
    // Just off the lock, the ordinary branch still returns a rotation close to the input's.
    let q = euler_zyx_to_quaternion(0.4, FRAC_PI_2 - 1e-6, 0.1);
    let [r, p, y] = quaternion_to_euler_zyx(q);
    let gap = mat_gap(rotation_from_euler_zyx(r, p, y), versor::kernels::rotation_unit(q));
    assert!(gap < 1e-9, "{gap}");
}

#[test]
fn f32_kernels_are_accurate_in_f32() {
    let mut rng = Rng::new(0xF32);
    let (mut wq, mut wm) = (0.0f64, 0.0f64);
    for _ in 0..20_000 {
        let a = [rng.range(-PI, PI), rng.range(-FRAC_PI_2, FRAC_PI_2), rng.range(-PI, PI)];
        let (r, p, y) = (a[0] as f32, a[1] as f32, a[2] as f32);
        let q = euler_zyx_to_quaternion(r, p, y).map(f64::from);
        let exact = euler_zyx_to_quaternion(r as f64, p as f64, y as f64);
        wq = wq.max(quat_gap(q, exact));
        let g = Quat::from_euler(EulerRot::ZYX, y, p, r).to_array().map(f64::from);
        assert!(quat_gap(q, [g[3], g[0], g[1], g[2]]) < 1e-6, "{a:?}");
        let m = rotation_from_euler_zyx(r, p, y).map(|row| row.map(f64::from));
        wm = wm.max(mat_gap(m, rotation_from_euler_zyx(r as f64, p as f64, y as f64)));
    }
    // u = 2⁻²⁴ ≈ 6e-8: a few u for sin_cos plus the program's proven bound.
    assert!(wq < 5e-7 && wm < 2e-6, "worst f32 errors: quaternion {wq}, matrix {wm}");
}

#[test]
fn nalgebra_wrappers_are_the_kernels() {
    let (roll, pitch, yaw) = (0.3, -0.4, 2.0);
    let q = versor::quaternion_from_euler_zyx(roll, pitch, yaw);
    assert!(quat_gap(na_wxyz(&q), euler_zyx_to_quaternion(roll, pitch, yaw)) == 0.0);
    let m = versor::rotation_from_euler_zyx(roll, pitch, yaw);
    assert_eq!(na_rows(&m), rotation_from_euler_zyx(roll, pitch, yaw));
    let (r, p, y) = versor::euler_zyx(&q);
    assert!((r - roll).abs() + (p - pitch).abs() + (y - yaw).abs() < 1e-14);
    let axis = Vector3::y_axis();
    let qa = versor::quaternion_from_axis_angle(&axis, 1.2);
    assert!(qa.angle_to(&UnitQuaternion::from_axis_angle(&axis, 1.2)) < 1e-15);
    let ma = versor::rotation_from_axis_angle(&axis, 1.2);
    assert!(mat_gap(na_rows(&ma), na_rows(&Rotation3::from_axis_angle(&axis, 1.2))) < 1e-15);
}

// The macro's rules for angle parameters, through its entry point.

fn generate(args: &str, item: &str) -> Result<versor_engine::kernel::Kernel, String> {
    versor_engine::kernel::generate(args.parse().unwrap(), item.parse().unwrap(), None)
        .map_err(|e| e.error.to_string())
}

fn refused(args: &str, item: &str, want: &str) {
    match generate(args, item) {
        Ok(k) => panic!("{item}: generated {}", k.name),
        Err(e) => assert!(e.contains(want), "{item}: {e}"),
    }
}

const EZ: &str = r#"derivation = "versor:euler-zyx-angles", "#;

#[test]
fn the_emitted_kernel_calls_sin_cos_once_per_angle_of_the_half() {
    let k = generate(
        &format!(r#"{EZ} claim = "(EZ.2)""#),
        "pub fn e(roll: f32, pitch: f32, yaw: f32) -> [f32; 4];",
    )
    .unwrap();
    let code = versor_engine::kernel::pretty(&k.item).unwrap();
    assert_eq!(code.matches("sin_cos(").count(), 3, "{code}");
    let flat: String = code.split_whitespace().collect();
    assert!(flat.contains("<f32as::versor::RealTrig>::sin_cos(roll*0.5f32"), "{code}");
    assert_eq!(k.ops.sin_cos, 3);
    assert!(code.contains("`sin_cos` itself is outside the exact check"), "{code}");
    assert!(k.error_bounds.is_some());
    // A claim that uses only pitch's atoms calls sin_cos for pitch only.
    let k = generate(&format!(r#"{EZ} claim = "(EZ.12)""#), "pub fn t(pitch: f64) -> f64;").unwrap();
    let code = versor_engine::kernel::pretty(&k.item).unwrap();
    assert_eq!(code.matches("sin_cos(").count(), 1, "{code}");
    assert_eq!(k.ops.sin_cos, 1);
}

#[test]
fn angle_kernels_refuse_what_was_not_verified() {
    let e = "pub fn e<T: Real>(roll: T, pitch: T, yaw: T) -> [T; 4];";
    refused(
        &format!(r#"{EZ} claim = "(EZ.2)""#),
        e,
        "generic kernels need the bound `T: ::versor::RealTrig`",
    );
    refused(
        &format!(r#"{EZ} claim = "(EZ.2)""#),
        "pub fn e(roll: [f64; 3], pitch: f64, yaw: f64) -> [f64; 4];",
        "so its type is `T`, in radians",
    );
    refused(
        &format!(r#"{EZ} claim = "(EZ.2)", form = "normalised""#),
        "pub fn e(roll: f64, pitch: f64, yaw: f64) -> [f64; 4];",
        "not available for kernels over angles",
    );
    // (EZ.14) rests on the assumption (EZ.13) cos pitch = 0, which no input can promise.
    refused(&format!(r#"{EZ} claim = "(EZ.14)""#), "pub fn s(pitch: f64) -> f64;", "also needs (EZ.13)");
    // The claim needs every angle it uses.
    refused(
        &format!(r#"{EZ} claim = "(EZ.2)""#),
        "pub fn e(roll: f64, pitch: f64) -> [f64; 4];",
        "which no parameter provides",
    );
    // Rodrigues' formula holds only for a unit axis: the homogeneous form refuses it.
    refused(
        r#"derivation = "versor:axis-angle-angles", claim = "(AX.5)", bind(axis = "𝐧", angle = "θ")"#,
        "pub fn r(axis: [f64; 3], angle: f64) -> [[f64; 3]; 3];",
        "also needs (AX.1)",
    );
    refused(
        r#"derivation = "versor:axis-angle-angles", claim = "(AX.16)", bind(axs = "𝐧", angle = "θ")"#,
        "pub fn r(axis: [f64; 3], angle: f64) -> [f64; 4];",
        "`bind` names `axs`, which is not a parameter",
    );
}

/// A claim that holds only under a hypothesis the kernel cannot rely on must not be emitted
/// through its right side either, even where that side is cheaper.
#[test]
fn a_cheaper_side_equal_only_under_an_assumption_is_not_taken() {
    let dir = std::env::temp_dir().join(format!("versor-angles-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("a.versor"),
        "symbols θ x\n(H.1) assume x = 1\n(T.1) x cos θ = cos θ\n(T.2) cos θ = cos²(θ/2) − sin²(θ/2)\n(T.3) cos²(θ/2) + sin²(θ/2) + x cos θ = 1 + x cos θ\n",
    )
    .unwrap();
    let base = Some(dir.as_path());
    let build = |claim: &str, item: &str| {
        versor_engine::kernel::generate(
            format!(r#"derivation = "a.versor", claim = "{claim}""#).parse().unwrap(),
            item.parse().unwrap(),
            base,
        )
        .map_err(|e| e.error.to_string())
    };
    let e2 = match build("(T.1)", "pub fn k(x: f64, θ: f64) -> f64;") {
        Ok(k) => panic!("generated {}", k.name),
        Err(e) => e,
    };
    assert!(e2.contains("also needs (H.1)"), "{e2}");
    // (T.3) holds under the built-in hypothesis only: its kernel may compute the cheaper right
    // side, and the result must equal 1 + x cos θ at real angles.
    let k = build("(T.3)", "pub fn k(x: f64, θ: f64) -> f64;").unwrap();
    assert!(k.hypotheses.iter().all(|h| h.starts_with("cos²")), "{:?}", k.hypotheses);
    let code = versor_engine::kernel::pretty(&k.item).unwrap();
    let flat: String = code.split_whitespace().collect();
    assert!(flat.contains("sin_cos(θ*0.5f64"), "{code}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn verify_and_pivot_refuse_angle_parameters() {
    let args: proc_macro2::TokenStream =
        r#"derivation = "versor:euler-zyx-angles", claim = "(EZ.9)""#.parse().unwrap();
    let item: syn::ItemFn = syn::parse_str("fn f(roll: f64, pitch: f64) -> f64 { roll * pitch }").unwrap();
    let out = versor_engine::rustcheck::expand(args, quote::quote!(#item)).to_string();
    assert!(out.contains("is an angle of the derivation"), "{out}");
}

/// Every sign flip (`+` ↔ `−`) and angle swap inside the claims the shipped angle kernels are
/// built from makes the claim fail, and then no kernel is generated: the kernel's program
/// (which for (EZ.6) is the right side as written) can only come from a claim that holds.
#[test]
fn mutated_angle_claims_generate_no_kernel() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../engine/derivations/conventions");
    let dir = std::env::temp_dir().join(format!("versor-angle-mutants-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        ("euler-zyx-angles.versor", "(EZ.2)", "pub fn k(roll: f64, pitch: f64, yaw: f64) -> [f64; 4];", ""),
        (
            "euler-zyx-angles.versor",
            "(EZ.6)",
            "pub fn k(roll: f64, pitch: f64, yaw: f64) -> [[f64; 3]; 3];",
            "",
        ),
        (
            "axis-angle-angles.versor",
            "(AX.5)",
            "pub fn k(axis: [f64; 3], angle: f64) -> [[f64; 3]; 3];",
            r#", form = "unit", bind(axis = "𝐧", angle = "θ")"#,
        ),
        (
            "axis-angle-angles.versor",
            "(AX.16)",
            "pub fn k(axis: [f64; 3], angle: f64) -> [f64; 4];",
            r#", bind(axis = "𝐧", angle = "θ")"#,
        ),
    ];
    let mut refused_count = 0;
    for (file, label, item, extra) in cases {
        let text = std::fs::read_to_string(root.join(file)).unwrap();
        let start = text.find(&format!("\n{label} ")).unwrap() + 1;
        // The claim ends at the next statement or blank line (prose follows some claims).
        let rest = &text[start..];
        let end =
            start + [rest.find("\n("), rest.find("\n\n")].into_iter().flatten().min().unwrap_or(rest.len());
        let mut mutants: Vec<String> = Vec::new();
        for (i, c) in text[start..end].char_indices() {
            let at = start + i;
            let swap = match c {
                '+' => Some("−"),
                '−' => Some("+"),
                _ => None,
            };
            if let Some(s) = swap {
                mutants.push(format!("{}{s}{}", &text[..at], &text[at + c.len_utf8()..]));
            }
        }
        for (from, to) in [
            ("roll", "yaw"),
            ("sin(θ/2) n1", "cos(θ/2) n1"),
            ("sin θ K", "sin(θ/2) K"),
            ("cos yaw cos pitch", "cos yaw cos roll"),
        ] {
            if let Some(i) = text[start..end].find(from) {
                let at = start + i;
                mutants.push(format!("{}{to}{}", &text[..at], &text[at + from.len()..]));
            }
        }
        assert!(!mutants.is_empty(), "{label}: no mutant");
        for m in mutants {
            std::fs::write(dir.join("m.versor"), &m).unwrap();
            let args = format!(r#"derivation = "m.versor", claim = "{label}"{extra}"#);
            let got =
                versor_engine::kernel::generate(args.parse().unwrap(), item.parse().unwrap(), Some(&dir));
            match got {
                Ok(k) => panic!("{label}: a mutant generated {}: {}", k.name, &m[start..end.min(m.len())]),
                Err(e) => {
                    let e = e.error.to_string();
                    assert!(e.contains("does not hold") || e.contains("error"), "{label}: {e}");
                    refused_count += 1;
                }
            }
        }
    }
    std::fs::remove_dir_all(&dir).ok();
    assert!(refused_count >= 10, "{refused_count} mutants");
}

/// The angle kernels on glam's types through `versor::convert` (glam stores quaternions scalar
/// last and matrices by columns; the conversions must get both right).
#[test]
fn the_glam_versions_agree_with_glam() {
    use glam::{DMat3, DQuat, DVec3, EulerRot, Mat3, Quat};
    use versor::convert;
    let mut rng = versor_tests::Rng::new(21);
    for _ in 0..200 {
        let (roll, pitch, yaw) = (rng.range(-3.1, 3.1), rng.range(-1.5, 1.5), rng.range(-3.1, 3.1));
        let q: DQuat = convert::quaternion_from_euler_zyx(roll, pitch, yaw);
        let g = DQuat::from_euler(EulerRot::ZYX, yaw, pitch, roll);
        assert!(q.abs_diff_eq(g, 1e-14) || q.abs_diff_eq(-g, 1e-14), "{q:?} vs {g:?}");
        let m: DMat3 = convert::rotation_from_euler_zyx(roll, pitch, yaw);
        assert!(m.abs_diff_eq(DMat3::from_euler(EulerRot::ZYX, yaw, pitch, roll), 1e-14), "{m:?}");
        let [r, p, y] = convert::euler_zyx(q);
        let (gy, gp, gr) = g.to_euler(EulerRot::ZYX);
        assert!((r - gr).abs() < 1e-12 && (p - gp).abs() < 1e-12 && (y - gy).abs() < 1e-12);
        // f32 too.
        let qf: Quat = convert::quaternion_from_euler_zyx(roll as f32, pitch as f32, yaw as f32);
        let gf = Quat::from_euler(EulerRot::ZYX, yaw as f32, pitch as f32, roll as f32);
        assert!(qf.abs_diff_eq(gf, 1e-6) || qf.abs_diff_eq(-gf, 1e-6));

        let axis = DVec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)).normalize();
        let angle = rng.range(-3.1, 3.1);
        let qa: DQuat = convert::quaternion_from_axis_angle(axis, angle);
        assert!(qa.abs_diff_eq(DQuat::from_axis_angle(axis, angle), 1e-14), "{qa:?}");
        let ma: DMat3 = convert::rotation_from_axis_angle(axis, angle);
        assert!(ma.abs_diff_eq(DMat3::from_axis_angle(axis, angle), 1e-14), "{ma:?}");
        let mf: Mat3 = convert::rotation_from_axis_angle(axis.as_vec3(), angle as f32);
        assert!(mf.abs_diff_eq(Mat3::from_axis_angle(axis.as_vec3(), angle as f32), 1e-5));
    }
}
