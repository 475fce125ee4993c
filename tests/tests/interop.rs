//! `versor::convert` on the types of glam, nalgebra and mint, checked against each library's own
//! conversions: glam's `Mat3::from_quat` and `Quat::from_mat3`, nalgebra's
//! `UnitQuaternion::to_rotation_matrix` and `from_rotation_matrix`, and glam's and nalgebra's mint
//! conversions. The point is the layout: glam's matrices are column-major and glam and nalgebra
//! store quaternions scalar last, so a conversion that read rows as columns would give Rᵀ — the
//! first test shows that such a mistake is caught.

use glam::{DMat3, DQuat, DVec3, Mat3, Mat3A, Quat, Vec3, Vec3A};
use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};
use versor::convert::{self, Cols, Mat3Like, QuatLike, Rows, Vec3Like, Wxyz, Xyzw};
use versor::kernels;
use versor_tests::Rng;

const N: usize = 2_000;

/// The worst entry difference of two row arrays.
fn diff(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> f64 {
    (0..9).map(|k| (a[k / 3][k % 3] - b[k / 3][k % 3]).abs()).fold(0.0, f64::max)
}

/// `|a − (±b)|`, the worst component, for the better sign.
fn up_to_sign(a: [f64; 4], b: [f64; 4]) -> f64 {
    let d = |s: f64| (0..4).map(|i| (a[i] - s * b[i]).abs()).fold(0.0, f64::max);
    d(1.0).min(d(-1.0))
}

fn rows_f32(m: [[f32; 3]; 3]) -> [[f64; 3]; 3] {
    m.map(|r| r.map(f64::from))
}

/// glam's `DQuat` of versor's scalar-first `[w, x, y, z]`.
fn dquat([w, x, y, z]: [f64; 4]) -> DQuat {
    DQuat::from_xyzw(x, y, z, w)
}

fn quat([w, x, y, z]: [f64; 4]) -> Quat {
    Quat::from_xyzw(x as f32, y as f32, z as f32, w as f32)
}

fn vec3(rng: &mut Rng) -> [f64; 3] {
    [(); 3].map(|_| rng.range(-3.0, 3.0))
}

#[test]
fn a_transposed_reading_would_be_caught() {
    // 90° about z: R·x = y. Reading versor's rows as glam columns gives Rᵀ, which sends x to −y.
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let rows = kernels::rotation_unit([h, 0.0, 0.0, h]);
    let wrong = DMat3::from_cols_array_2d(&rows);
    let right: DMat3 = convert::rotation(dquat([h, 0.0, 0.0, h]));
    assert!(right.abs_diff_eq(DMat3::from_quat(dquat([h, 0.0, 0.0, h])), 1e-15));
    assert!((right * DVec3::X).abs_diff_eq(DVec3::Y, 1e-15));
    assert!((wrong * DVec3::X).abs_diff_eq(-DVec3::Y, 1e-15), "rows as columns is Rᵀ");
    // And the comparison below would see it: random rotations are not symmetric.
    let mut rng = Rng::new(0x7A);
    let q = rng.unit_quat();
    let m = DMat3::from_quat(dquat(q));
    assert!(!DMat3::from_cols_array_2d(&kernels::rotation_unit(q)).abs_diff_eq(m, 1e-3));
}

// ---------------------------------------------------------------------------------------------
// glam

#[test]
fn glam_matrices_are_glams_from_quat_in_f32_and_f64() {
    let mut rng = Rng::new(0x61A3);
    for _ in 0..N {
        let q = rng.unit_quat();
        let (dq, fq) = (dquat(q), quat(q));
        let m: DMat3 = convert::rotation(dq);
        assert!(m.abs_diff_eq(DMat3::from_quat(dq), 1e-15), "{dq:?}: {m} vs {}", DMat3::from_quat(dq));
        let m: Mat3 = convert::rotation(fq);
        assert!(m.abs_diff_eq(Mat3::from_quat(fq), 1e-6), "{fq:?}");
        let m: Mat3A = convert::rotation(fq);
        assert!(m.abs_diff_eq(Mat3A::from_quat(fq), 1e-6), "{fq:?}");
        // The column-major arrays are glam's own column arrays.
        let cols = versor::matrix_from_xyzw_cols(dq.to_array());
        assert!(diff(cols, DMat3::from_quat(dq).to_cols_array_2d()) < 1e-15);
        let Cols(c) = convert::rotation(Xyzw(dq.to_array()));
        assert_eq!(c, cols);
        let c = versor::matrix_from_wxyz_cols(q);
        assert!(diff(c, DMat3::from_quat(dq).to_cols_array_2d()) < 1e-15);
    }
}

#[test]
fn glam_rows_are_glams_rows() {
    let mut rng = Rng::new(0x9E);
    for _ in 0..100 {
        let m = DMat3::from_cols_array(&[(); 9].map(|_| rng.range(-1.0, 1.0)));
        let rows = m.to_row_arrays();
        for (i, row) in rows.iter().enumerate() {
            assert_eq!(*row, m.row(i).to_array(), "row {i}");
        }
        assert_eq!(DMat3::from_row_arrays(rows), m);
        let f = m.as_mat3();
        assert_eq!(Mat3::from_row_arrays(f.to_row_arrays()), f);
        assert_eq!(Mat3A::from_row_arrays(f.to_row_arrays()), Mat3A::from(f));
    }
}

#[test]
fn glam_normalised_and_homogeneous_forms_for_non_unit_quaternions() {
    let mut rng = Rng::new(0x4E);
    for _ in 0..N {
        let dq = dquat(rng.scaled_quat());
        let n2 = dq.length_squared();
        let want = DMat3::from_quat(dq.normalize());
        let m: DMat3 = convert::rotation_normalised(dq);
        assert!(m.abs_diff_eq(want, 1e-14), "{dq:?}");
        let m: DMat3 = convert::rotation_homogeneous(dq);
        assert!(m.abs_diff_eq(want * n2, 1e-13 * n2), "{dq:?}");
    }
}

#[test]
fn glam_quaternions_from_matrices_agree_with_glams_from_mat3() {
    let mut rng = Rng::new(0x51);
    for _ in 0..N {
        let q = rng.unit_quat();
        let m = DMat3::from_quat(dquat(q));
        let got: DQuat = convert::quaternion_from_rotation(m);
        let want = DQuat::from_mat3(&m);
        assert!(up_to_sign(got.to_array(), want.to_array()) < 1e-14, "{m}: {got:?} vs {want:?}");
        assert!(up_to_sign(got.to_array(), dquat(q).to_array()) < 1e-14);
        let f = m.as_mat3();
        let got: Quat = convert::quaternion_from_rotation(f);
        let want = Quat::from_mat3(&f);
        assert!(up_to_sign(got.to_array().map(f64::from), want.to_array().map(f64::from)) < 1e-6);
        let got: Quat = convert::quaternion_from_rotation(Mat3A::from(f));
        assert!(up_to_sign(got.to_array().map(f64::from), want.to_array().map(f64::from)) < 1e-6);
    }
}

#[test]
fn glam_vectors_rotate_as_glam_rotates_them() {
    let mut rng = Rng::new(0x3C);
    for _ in 0..N {
        let (dq, v) = (dquat(rng.unit_quat()), DVec3::from_array(vec3(&mut rng)));
        let got: DVec3 = convert::rotate_unit(dq, v);
        assert!(got.abs_diff_eq(dq * v, 1e-14), "{dq:?} {v:?}");
        let s = dquat(rng.scaled_quat());
        let got: DVec3 = convert::rotate(s, v);
        let want = s.mul_vec3(v);
        assert!(got.abs_diff_eq(want, 1e-13 * (1.0 + want.length())), "{s:?} {v:?}");
        let (fq, fv) = (dq.as_quat(), v.as_vec3());
        let got: Vec3 = convert::rotate_unit(fq, fv);
        assert!(got.abs_diff_eq(fq * fv, 1e-5), "{fq:?} {fv:?}");
        let got: Vec3A = convert::rotate_unit(fq, Vec3A::from(fv));
        assert!(got.abs_diff_eq(fq * Vec3A::from(fv), 1e-5));
    }
}

#[test]
fn glam_slices_equal_one_at_a_time_and_check_lengths() {
    let mut rng = Rng::new(0x5B);
    let q: Vec<Quat> = (0..37).map(|_| quat(rng.unit_quat())).collect();
    let v: Vec<Vec3> = (0..37).map(|_| Vec3::from_array(vec3(&mut rng).map(|c| c as f32))).collect();
    let mut m = vec![Mat3::ZERO; 37];
    convert::rotation_slice(&q, &mut m).unwrap();
    let mut back = vec![Quat::IDENTITY; 37];
    convert::quaternion_from_rotation_slice(&m, &mut back).unwrap();
    let mut r = vec![Vec3::ZERO; 37];
    convert::rotate_unit_slice(&q, &v, &mut r).unwrap();
    for e in 0..37 {
        assert_eq!(m[e], convert::rotation::<_, Mat3>(q[e]), "element {e}");
        assert!(m[e].abs_diff_eq(Mat3::from_quat(q[e]), 1e-6));
        assert_eq!(back[e], convert::quaternion_from_rotation::<_, Quat>(m[e]));
        assert_eq!(r[e], convert::rotate_unit(q[e], v[e]));
    }
    let mut short = vec![Mat3::ZERO; 36];
    let err = convert::rotation_slice(&q, &mut short).unwrap_err();
    assert_eq!((err.expected, err.found), (37, 36));
    assert!(short.iter().all(|m| *m == Mat3::ZERO), "nothing written");
    let err = convert::rotate_unit_slice(&q, &v[..3], &mut r).unwrap_err();
    assert_eq!((err.expected, err.found), (37, 3));
    let mut d = vec![DMat3::ZERO; 37];
    let dq: Vec<DQuat> = q.iter().map(|q| q.as_dquat()).collect();
    convert::rotation_normalised_slice(&dq, &mut d).unwrap();
    assert!(d.iter().zip(&dq).all(|(m, q)| *m == convert::rotation_normalised::<_, DMat3>(*q)));
    convert::rotation_homogeneous_slice(&dq, &mut d).unwrap();
    assert!(d.iter().zip(&dq).all(|(m, q)| *m == convert::rotation_homogeneous::<_, DMat3>(*q)));
    let dv: Vec<DVec3> = v.iter().map(|v| v.as_dvec3()).collect();
    let mut dr = vec![DVec3::ZERO; 37];
    convert::rotate_slice(&dq, &dv, &mut dr).unwrap();
    assert!((0..37).all(|e| dr[e] == convert::rotate(dq[e], dv[e])));
}

// ---------------------------------------------------------------------------------------------
// nalgebra

fn unit(q: [f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(Quaternion::new(q[0], q[1], q[2], q[3]))
}

#[test]
fn nalgebra_matrices_are_nalgebras_to_rotation_matrix() {
    let mut rng = Rng::new(0x4A);
    for _ in 0..N {
        let uq = unit(rng.unit_quat());
        let want = uq.to_rotation_matrix();
        let m: Rotation3<f64> = convert::rotation(uq);
        assert!((m.matrix() - want.matrix()).abs().max() < 1e-15, "{uq:?}");
        assert_eq!(m, versor::rotation(&uq), "the same as the nalgebra wrapper");
        let m: Matrix3<f64> = convert::rotation(uq);
        assert!((m - want.matrix()).abs().max() < 1e-15);
        // Non-unit: nalgebra's rotation of the normalised quaternion.
        let q = Quaternion::from(nalgebra::Vector4::from(dquat(rng.scaled_quat()).to_array()));
        let want = UnitQuaternion::from_quaternion(q).to_rotation_matrix();
        let m: Matrix3<f64> = convert::rotation_normalised(q);
        assert!((m - want.matrix()).abs().max() < 1e-14, "{q:?}");
        assert_eq!(m, versor::rotation_of_any(&q));
        let m: Matrix3<f64> = convert::rotation_homogeneous(q);
        assert_eq!(m, versor::rotation_homogeneous(&q));
        // A matrix's rows are nalgebra's rows.
        let rows = m.to_row_arrays();
        for (i, row) in rows.iter().enumerate() {
            assert_eq!(*row, [m[(i, 0)], m[(i, 1)], m[(i, 2)]]);
            assert_eq!(Vector3::from(*row).transpose(), m.row(i));
        }
    }
}

#[test]
fn nalgebra_quaternions_from_matrices_and_rotated_vectors() {
    let mut rng = Rng::new(0x4B);
    for _ in 0..N {
        let uq = unit(rng.unit_quat());
        let r = uq.to_rotation_matrix();
        let got: UnitQuaternion<f64> = convert::quaternion_from_rotation(r);
        let want = UnitQuaternion::from_rotation_matrix(&r);
        assert!(got.angle_to(&want) < 1e-7, "{r}: {got:?} vs {want:?}");
        assert_eq!(got, versor::quaternion_from_rotation(&r), "the same as the nalgebra wrapper");
        let as_q: Quaternion<f64> = convert::quaternion_from_rotation(*r.matrix());
        assert!(up_to_sign(Wxyz::from_wxyz(as_q.to_wxyz()).0, uq.to_wxyz()) < 1e-14);
        let v = Vector3::from(vec3(&mut rng));
        let got: Vector3<f64> = convert::rotate_unit(uq, v);
        assert!((got - uq * v).abs().max() < 1e-14);
        assert!((got - r * v).abs().max() < 1e-14);
    }
}

// ---------------------------------------------------------------------------------------------
// mint, against glam's and nalgebra's mint conversions

#[test]
fn mint_matrices_are_what_glam_and_nalgebra_convert_to_mint() {
    let mut rng = Rng::new(0x3D);
    for _ in 0..N {
        let q = rng.unit_quat();
        let dq = dquat(q);
        let mq: mint::Quaternion<f64> = dq.into();
        assert_eq!(mq.to_wxyz(), q, "mint's s is the scalar part");
        assert_eq!(DQuat::from(mint::Quaternion::from_wxyz(q)), dq);
        let rows: mint::RowMatrix3<f64> = convert::rotation(mq);
        let cols: mint::ColumnMatrix3<f64> = convert::rotation(mq);
        let glam_m = DMat3::from_quat(dq);
        assert!(DMat3::from(rows).abs_diff_eq(glam_m, 1e-15), "glam's RowMatrix3 → DMat3");
        assert!(DMat3::from(cols).abs_diff_eq(glam_m, 1e-15), "glam's ColumnMatrix3 → DMat3");
        let glam_rows: mint::RowMatrix3<f64> = glam_m.into();
        assert!(diff(glam_rows.to_row_arrays(), rows.to_row_arrays()) < 1e-15);
        // nalgebra converts only column matrices: its Matrix3 of our ColumnMatrix3.
        let na = Matrix3::from(cols);
        let nq = nalgebra::Quaternion::from(mq);
        let want = UnitQuaternion::new_unchecked(nq).to_rotation_matrix();
        assert!((na - want.matrix()).abs().max() < 1e-15);
        let na_cols: mint::ColumnMatrix3<f64> = (*want.matrix()).into();
        assert!(diff(na_cols.to_row_arrays(), rows.to_row_arrays()) < 1e-15);
        // Back: the quaternion of either mint matrix.
        let back: mint::Quaternion<f64> = convert::quaternion_from_rotation(rows);
        assert!(up_to_sign(back.to_wxyz(), q) < 1e-14);
        let back: mint::Quaternion<f64> = convert::quaternion_from_rotation(cols);
        assert!(up_to_sign(back.to_wxyz(), q) < 1e-14);
        // Vectors.
        let v = vec3(&mut rng);
        let mv = mint::Vector3::from_xyz(v);
        let got: mint::Vector3<f64> = convert::rotate_unit(mq, mv);
        assert!(DVec3::from(got).abs_diff_eq(dq * DVec3::from(mv), 1e-14));
        // f32 the same way.
        let fq: mint::Quaternion<f32> = quat(q).into();
        let m: mint::ColumnMatrix3<f32> = convert::rotation(fq);
        assert!(Mat3::from(m).abs_diff_eq(Mat3::from_quat(quat(q)), 1e-6));
        assert!(diff(rows_f32(Rows::from_row_arrays(m.to_row_arrays()).0), glam_m.to_row_arrays()) < 1e-6);
    }
}

#[test]
fn mint_slices() {
    let mut rng = Rng::new(0x3E);
    let q: Vec<mint::Quaternion<f64>> =
        (0..20).map(|_| mint::Quaternion::from_wxyz(rng.unit_quat())).collect();
    let mut m = vec![mint::RowMatrix3::from_row_arrays([[0.0; 3]; 3]); 20];
    convert::rotation_slice(&q, &mut m).unwrap();
    let mut back = vec![mint::Quaternion::from_wxyz([0.0; 4]); 20];
    convert::quaternion_from_rotation_slice(&m, &mut back).unwrap();
    for e in 0..20 {
        assert_eq!(m[e].to_row_arrays(), kernels::rotation_unit(q[e].to_wxyz()));
        assert!(up_to_sign(back[e].to_wxyz(), q[e].to_wxyz()) < 1e-14);
    }
}
