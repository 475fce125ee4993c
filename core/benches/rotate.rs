//! Rotating vectors, side by side on one slice of (quaternion, vector) pairs: versor's
//! `rotate_unit` (generated from rotate-vector.versor (RV.8), unit q) and `rotate` ((RV.2), any
//! q), nalgebra's `UnitQuaternion * Vector3` and glam's `Quat * Vec3`, each in an AoS loop, and
//! versor's unit matrix kernel followed by a matrix-vector product (building R first).
//!
//! Groups `f32_1024`, `f64_1024` (in L1/L2). Throughput is in elements: ns/element = time / 1024.
//!
//! Run: `cargo bench -p versor-kernels --bench rotate`; smoke test: `… -- --test`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Quaternion, RealField, UnitQuaternion, Vector3};

/// What the benchmark needs of `f32` and `f64`: versor, nalgebra and glam types.
trait Scalar: versor::Real + RealField + Copy + Default {
    type GlamQuat: Copy;
    type GlamVec: Copy + Default;
    const NAME: &'static str;
    fn of_f64(v: f64) -> Self;
    fn glam_quat(wxyz: [Self; 4]) -> Self::GlamQuat;
    fn glam_vec(v: [Self; 3]) -> Self::GlamVec;
    fn glam_rotate(q: Self::GlamQuat, v: Self::GlamVec) -> Self::GlamVec;
}

impl Scalar for f32 {
    type GlamQuat = glam::Quat;
    type GlamVec = glam::Vec3;
    const NAME: &'static str = "f32";
    fn of_f64(v: f64) -> Self {
        v as f32
    }
    fn glam_quat([w, x, y, z]: [f32; 4]) -> glam::Quat {
        glam::Quat::from_xyzw(x, y, z, w)
    }
    fn glam_vec(v: [f32; 3]) -> glam::Vec3 {
        glam::Vec3::from_array(v)
    }
    #[inline]
    fn glam_rotate(q: glam::Quat, v: glam::Vec3) -> glam::Vec3 {
        q * v
    }
}

impl Scalar for f64 {
    type GlamQuat = glam::DQuat;
    type GlamVec = glam::DVec3;
    const NAME: &'static str = "f64";
    fn of_f64(v: f64) -> Self {
        v
    }
    fn glam_quat([w, x, y, z]: [f64; 4]) -> glam::DQuat {
        glam::DQuat::from_xyzw(x, y, z, w)
    }
    fn glam_vec(v: [f64; 3]) -> glam::DVec3 {
        glam::DVec3::from_array(v)
    }
    #[inline]
    fn glam_rotate(q: glam::DQuat, v: glam::DVec3) -> glam::DVec3 {
        q * v
    }
}

/// `n` random unit quaternions (scalar first) and vectors, computed in f64 and rounded once.
fn data<T: Scalar>(n: usize) -> (Vec<[T; 4]>, Vec<[T; 3]>) {
    let mut s = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        (s.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    };
    let mut qs = Vec::with_capacity(n);
    let mut vs = Vec::with_capacity(n);
    while qs.len() < n {
        let q = [next(), next(), next(), next()];
        let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
        if norm > 1e-3 {
            qs.push(q.map(|c| T::of_f64(c / norm)));
            vs.push([next(), next(), next()].map(T::of_f64));
        }
    }
    (qs, vs)
}

fn group<T: Scalar>(c: &mut Criterion, n: usize) {
    let (qs, vs) = data::<T>(n);
    let na_q: Vec<UnitQuaternion<T>> =
        qs.iter().map(|&[w, x, y, z]| UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z))).collect();
    let na_v: Vec<Vector3<T>> = vs.iter().map(|&v| Vector3::from(v)).collect();
    let gl_q: Vec<T::GlamQuat> = qs.iter().map(|&q| T::glam_quat(q)).collect();
    let gl_v: Vec<T::GlamVec> = vs.iter().map(|&v| T::glam_vec(v)).collect();
    let mut out = vec![[T::default(); 3]; n];
    let mut na_out = vec![Vector3::<T>::zeros(); n];
    let mut gl_out = vec![T::GlamVec::default(); n];

    let mut g = c.benchmark_group(format!("{}_{n}", T::NAME));
    g.throughput(Throughput::Elements(n as u64))
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2));
    // Each kernel through a generic function, not a `fn` pointer: an indirect call would not
    // inline, and the library loops it is compared with do.
    type Data<'a, T> = (&'a [[T; 4]], &'a [[T; 3]], &'a mut [[T; 3]]);
    fn each<T: Scalar>(
        g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
        name: &str,
        (qs, vs, out): Data<'_, T>,
        f: impl Fn([T; 4], [T; 3]) -> [T; 3],
    ) {
        g.bench_function(name, |b| {
            b.iter(|| {
                for ((o, q), v) in black_box(&mut *out).iter_mut().zip(black_box(qs)).zip(black_box(vs)) {
                    *o = f(*q, *v);
                }
            })
        });
    }
    each(&mut g, "versor_rotate_unit", (&qs, &vs, &mut out), versor::rotate::rotate_unit);
    each(&mut g, "versor_rotate", (&qs, &vs, &mut out), versor::rotate::rotate);
    each(&mut g, "versor_matrix_then_product", (&qs, &vs, &mut out), |q, v| {
        let m = versor::kernels::rotation_unit(q);
        std::array::from_fn(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
    });
    g.bench_function("nalgebra_unit_quaternion_mul_vector", |b| {
        b.iter(|| {
            for ((o, q), v) in black_box(&mut na_out).iter_mut().zip(black_box(&na_q)).zip(black_box(&na_v)) {
                *o = q * v;
            }
        })
    });
    g.bench_function("glam_quat_mul_vec3", |b| {
        b.iter(|| {
            for ((o, q), v) in black_box(&mut gl_out).iter_mut().zip(black_box(&gl_q)).zip(black_box(&gl_v)) {
                *o = T::glam_rotate(*q, *v);
            }
        })
    });
    g.finish();
}

fn benches(c: &mut Criterion) {
    group::<f32>(c, 1 << 10);
    group::<f64>(c, 1 << 10);
}

criterion_group!(rotate_benches, benches);
criterion_main!(rotate_benches);
