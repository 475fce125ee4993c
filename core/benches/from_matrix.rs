//! Matrix → quaternion, side by side on one slice of rotation matrices: versor's pivoting kernel
//! `kernels::quaternion_from_rotation` (Shepperd's method, generated from shepperd.versor),
//! nalgebra's `UnitQuaternion::from_rotation_matrix` and glam's `Quat::from_mat3` (both also
//! Shepperd-style four-branch conversions), each in an AoS loop over the same rotations, and
//! versor's batch functions `batch::quaternion_from_rotation_aos` and `_soa` (the same kernel;
//! the SoA input is the same matrices, one array per entry).
//!
//! The rotations are random, so each of the four branches is taken about a quarter of the time
//! and the branch predictor cannot learn the choice (as for any of the three).
//!
//! Groups `f32_1024`, `f64_1024` (in L1/L2). Throughput is in elements: ns/element = time / 1024.
//!
//! Run: `cargo bench -p versor-kernels --bench from_matrix`; smoke test: `… -- --test`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Matrix3, Quaternion, RealField, Rotation3, UnitQuaternion};

/// What the benchmark needs of `f32` and `f64`: versor, nalgebra and glam types.
trait Scalar: versor::RealOrd + RealField + Copy + Default {
    type GlamMat: Copy;
    type GlamQuat: Copy + Default;
    const NAME: &'static str;
    fn of_f64(v: f64) -> Self;
    /// glam's matrix of the rows (glam is column-major).
    fn glam_mat(rows: [[Self; 3]; 3]) -> Self::GlamMat;
    fn glam_quat(m: &Self::GlamMat) -> Self::GlamQuat;
}

impl Scalar for f32 {
    type GlamMat = glam::Mat3;
    type GlamQuat = glam::Quat;
    const NAME: &'static str = "f32";
    fn of_f64(v: f64) -> Self {
        v as f32
    }
    fn glam_mat(r: [[f32; 3]; 3]) -> glam::Mat3 {
        glam::Mat3::from_cols_array_2d(&[
            [r[0][0], r[1][0], r[2][0]],
            [r[0][1], r[1][1], r[2][1]],
            [r[0][2], r[1][2], r[2][2]],
        ])
    }
    #[inline]
    fn glam_quat(m: &glam::Mat3) -> glam::Quat {
        glam::Quat::from_mat3(m)
    }
}

impl Scalar for f64 {
    type GlamMat = glam::DMat3;
    type GlamQuat = glam::DQuat;
    const NAME: &'static str = "f64";
    fn of_f64(v: f64) -> Self {
        v
    }
    fn glam_mat(r: [[f64; 3]; 3]) -> glam::DMat3 {
        glam::DMat3::from_cols_array_2d(&[
            [r[0][0], r[1][0], r[2][0]],
            [r[0][1], r[1][1], r[2][1]],
            [r[0][2], r[1][2], r[2][2]],
        ])
    }
    #[inline]
    fn glam_quat(m: &glam::DMat3) -> glam::DQuat {
        glam::DQuat::from_mat3(m)
    }
}

/// `n` rotation matrices (rows) of random unit quaternions, computed in f64 and rounded once.
fn rotations<T: Scalar>(n: usize) -> Vec<[[T; 3]; 3]> {
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        (s.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    };
    (0..n)
        .map(|_| {
            loop {
                let q = Quaternion::new(next(), next(), next(), next());
                if q.norm() > 1e-3 {
                    let m = UnitQuaternion::new_normalize(q).to_rotation_matrix();
                    break std::array::from_fn(|i| std::array::from_fn(|j| T::of_f64(m[(i, j)])));
                }
            }
        })
        .collect()
}

fn group<T: Scalar>(c: &mut Criterion, n: usize) {
    let rows = rotations::<T>(n);
    let na: Vec<Rotation3<T>> =
        rows.iter().map(|r| Rotation3::from_matrix_unchecked(Matrix3::from_fn(|i, j| r[i][j]))).collect();
    let gl: Vec<T::GlamMat> = rows.iter().map(|&r| T::glam_mat(r)).collect();
    let mut out = vec![[T::default(); 4]; n];
    let mut na_out = vec![UnitQuaternion::<T>::identity(); n];
    let mut gl_out = vec![T::GlamQuat::default(); n];

    let mut g = c.benchmark_group(format!("{}_{n}", T::NAME));
    g.throughput(Throughput::Elements(n as u64))
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2));
    g.bench_function("versor_from_rotation", |b| {
        b.iter(|| {
            for (q, m) in black_box(&mut out).iter_mut().zip(black_box(&rows)) {
                *q = versor::kernels::quaternion_from_rotation(*m);
            }
        })
    });
    g.bench_function("versor_select_kernel_loop", |b| {
        b.iter(|| {
            for (q, m) in black_box(&mut out).iter_mut().zip(black_box(&rows)) {
                *q = versor::kernels::quaternion_from_rotation_select(*m);
            }
        })
    });
    g.bench_function("versor_batch_aos", |b| {
        b.iter(|| versor::batch::quaternion_from_rotation_aos(black_box(&rows), black_box(&mut out)).unwrap())
    });
    // The thirteen SoA arrays in one buffer, array k skewed by 48·k elements: arrays of 1,024
    // elements would otherwise all start at one offset modulo 4 KiB and alias in L1 (see the
    // performance notes of `versor::batch`).
    let mut soa = vec![T::default(); 13 * (n + 48 * 13)];
    let mut arrays: Vec<&mut [T]> = Vec::new();
    let mut rest = &mut soa[..];
    for k in 0..13 {
        let (skewed, tail) = rest.split_at_mut(n + 48 * k);
        arrays.push(&mut skewed[48 * k..]);
        rest = tail;
    }
    let mut outs = arrays.split_off(9);
    for (k, a) in arrays.iter_mut().enumerate() {
        for (v, r) in a.iter_mut().zip(&rows) {
            *v = r[k / 3][k % 3];
        }
    }
    g.bench_function("versor_batch_soa", |b| {
        b.iter(|| {
            let m = versor::batch::MatSoaRef { m: std::array::from_fn(|k| &*arrays[k]) };
            let [w, x, y, z] = &mut outs[..] else { unreachable!("four output arrays") };
            let out = versor::batch::QuatSoaMut { w, x, y, z };
            versor::batch::quaternion_from_rotation_soa(black_box(m), out).unwrap()
        })
    });
    g.bench_function("nalgebra_from_rotation_matrix", |b| {
        b.iter(|| {
            for (q, m) in black_box(&mut na_out).iter_mut().zip(black_box(&na)) {
                *q = UnitQuaternion::from_rotation_matrix(m);
            }
        })
    });
    g.bench_function("glam_from_mat3", |b| {
        b.iter(|| {
            for (q, m) in black_box(&mut gl_out).iter_mut().zip(black_box(&gl)) {
                *q = T::glam_quat(m);
            }
        })
    });
    g.finish();
}

fn benches(c: &mut Criterion) {
    group::<f32>(c, 1 << 10);
    group::<f64>(c, 1 << 10);
}

criterion_group!(from_matrix_benches, benches);
criterion_main!(from_matrix_benches);
