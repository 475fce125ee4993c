//! Batch quaternion → rotation-matrix conversion, side by side: versor's AoS and SoA loops,
//! versor's SoA loop with streaming stores, nalgebra's and glam's conversions in an AoS loop, and
//! three memory baselines that read and write the same bytes with trivial work (AoS plain stores,
//! SoA plain stores, SoA streaming stores).
//!
//! Groups `f32_1024`, `f32_4M`, `f64_1024`, `f64_4M`: 1,024 elements stay in L1/L2, 4,194,304
//! elements (208 MiB in f32, 416 MiB in f64 per layout) are far out of the 32 MiB L3. The
//! throughput is in elements, so criterion prints elements/s; ns/element = time / N.
//!
//! Run: `cargo bench -p versor-kernels --bench batch`; smoke test: `cargo bench -p versor-kernels --bench batch -- --test`.

use std::hint::black_box;
use std::marker::PhantomData;
use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, SamplingMode, Throughput, criterion_group, criterion_main};
use nalgebra::{Matrix3, Quaternion, RealField, UnitQuaternion};
use versor::batch::{self, MatSoa, QuatSoa};

// ---------------------------------------------------------------------------------------------
// Scalars

/// What the benchmark needs of `f32` and `f64`: versor, nalgebra and glam types, and the
/// streaming-store baseline (which is written with intrinsics per type).
trait Scalar: versor::batch::Stream + RealField + Copy + Default {
    type GlamQuat: Copy;
    type GlamMat: Copy + Default;
    const NAME: &'static str;
    fn of_f64(v: f64) -> Self;
    fn glam_quat(xyzw: [Self; 4]) -> Self::GlamQuat;
    fn glam_mat(q: Self::GlamQuat) -> Self::GlamMat;
    /// The SoA baseline with non-temporal stores; falls back to plain stores off x86_64.
    fn stream_soa(q: [&[Self]; 4], out: [&mut [Self]; 9]);
}

impl Scalar for f32 {
    type GlamQuat = glam::Quat;
    type GlamMat = glam::Mat3;
    const NAME: &'static str = "f32";
    fn of_f64(v: f64) -> Self {
        v as f32
    }
    fn glam_quat([x, y, z, w]: [f32; 4]) -> glam::Quat {
        glam::Quat::from_xyzw(x, y, z, w)
    }
    #[inline]
    fn glam_mat(q: glam::Quat) -> glam::Mat3 {
        glam::Mat3::from_quat(q)
    }
    fn stream_soa(q: [&[f32]; 4], out: [&mut [f32]; 9]) {
        #[cfg(target_arch = "x86_64")]
        stream_soa_f32(q, out);
        #[cfg(not(target_arch = "x86_64"))]
        plain_soa(q, out);
    }
}

impl Scalar for f64 {
    type GlamQuat = glam::DQuat;
    type GlamMat = glam::DMat3;
    const NAME: &'static str = "f64";
    fn of_f64(v: f64) -> Self {
        v
    }
    fn glam_quat([x, y, z, w]: [f64; 4]) -> glam::DQuat {
        glam::DQuat::from_xyzw(x, y, z, w)
    }
    #[inline]
    fn glam_mat(q: glam::DQuat) -> glam::DMat3 {
        glam::DMat3::from_quat(q)
    }
    fn stream_soa(q: [&[f64]; 4], out: [&mut [f64]; 9]) {
        #[cfg(target_arch = "x86_64")]
        stream_soa_f64(q, out);
        #[cfg(not(target_arch = "x86_64"))]
        plain_soa(q, out);
    }
}

// ---------------------------------------------------------------------------------------------
// 64-byte aligned SoA buffers

/// One cache line.
#[repr(C, align(64))]
#[derive(Clone, Copy)]
struct Aligned([f64; 8]);

/// A zeroed buffer of `len` scalars (`f32` or `f64` only: see `Scalar`) starting `skew` cache
/// lines past a 64-byte boundary.
///
/// The skew matters for SoA: large allocations come from `mmap`, so every one of the thirteen
/// arrays would start at the same offset modulo 4 KiB. Their `i`-th elements then share an L1 set
/// (13 lines for 8 ways) and every store 4K-aliases the next loads; giving array `k` a skew of
/// `3 k` lines spreads them over distinct sets (see `SKEW`).
struct AlignedBuf<T> {
    lines: Vec<Aligned>,
    skew: usize,
    len: usize,
    _t: PhantomData<T>,
}

impl<T: Scalar> AlignedBuf<T> {
    fn new(len: usize, skew: usize) -> Self {
        let per_line = 64 / size_of::<T>();
        let lines = vec![Aligned([0.0; 8]); len.div_ceil(per_line) + skew];
        Self { lines, skew, len, _t: PhantomData }
    }
    fn from_fn(len: usize, skew: usize, mut f: impl FnMut(usize) -> T) -> Self {
        let mut b = Self::new(len, skew);
        for (i, v) in b.as_mut_slice().iter_mut().enumerate() {
            *v = f(i);
        }
        b
    }
    fn as_slice(&self) -> &[T] {
        let lines = &self.lines[self.skew..];
        // SAFETY: `T` is `f32` or `f64` (the only `Scalar`s): every bit pattern is valid, its
        // alignment divides 64, and `lines` holds at least `len * size_of::<T>()` bytes.
        unsafe { std::slice::from_raw_parts(lines.as_ptr().cast::<T>(), self.len) }
    }
    fn as_mut_slice(&mut self) -> &mut [T] {
        let lines = &mut self.lines[self.skew..];
        // SAFETY: as in `as_slice`, and `&mut self` makes the borrow unique.
        unsafe { std::slice::from_raw_parts_mut(lines.as_mut_ptr().cast::<T>(), self.len) }
    }
}

/// The skew, in cache lines, of SoA array `k` (0..13): `SKEW * k`.
const SKEW: usize = 3;

// ---------------------------------------------------------------------------------------------
// Data, allocated once per group

/// A deterministic xorshift64* generator.
struct XorShift(u64);

impl XorShift {
    /// Uniform in [-1, 1).
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// `n` random unit quaternions, scalar first, normalised in f64.
fn unit_quats<T: Scalar>(n: usize, seed: u64) -> Vec<[T; 4]> {
    let mut r = XorShift(seed);
    (0..n)
        .map(|_| {
            loop {
                let q = [r.next(), r.next(), r.next(), r.next()];
                let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
                if norm > 1e-3 {
                    break q.map(|c| T::of_f64(c / norm));
                }
            }
        })
        .collect()
}

struct Data<T: Scalar> {
    aos_in: Vec<[T; 4]>,
    aos_out: Vec<[[T; 3]; 3]>,
    soa_in: [AlignedBuf<T>; 4],
    soa_out: [AlignedBuf<T>; 9],
    na_in: Vec<UnitQuaternion<T>>,
    na_out: Vec<Matrix3<T>>,
    glam_in: Vec<T::GlamQuat>,
    glam_out: Vec<T::GlamMat>,
}

impl<T: Scalar> Data<T> {
    fn new(n: usize) -> Self {
        let q = unit_quats::<T>(n, 0x9e37_79b9_7f4a_7c15);
        Data {
            soa_in: std::array::from_fn(|c| AlignedBuf::from_fn(n, SKEW * c, |i| q[i][c])),
            soa_out: std::array::from_fn(|k| AlignedBuf::new(n, SKEW * (4 + k))),
            na_in: q
                .iter()
                .map(|&[w, x, y, z]| UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z)))
                .collect(),
            na_out: vec![Matrix3::zeros(); n],
            glam_in: q.iter().map(|&[w, x, y, z]| T::glam_quat([x, y, z, w])).collect(),
            glam_out: vec![T::GlamMat::default(); n],
            aos_out: vec![[[T::default(); 3]; 3]; n],
            aos_in: q,
        }
    }
    fn soa(&mut self) -> (QuatSoa<'_, T>, MatSoa<'_, T>) {
        let [w, x, y, z] = self.soa_in.each_ref().map(AlignedBuf::as_slice);
        (QuatSoa { w, x, y, z }, MatSoa { m: self.soa_out.each_mut().map(AlignedBuf::as_mut_slice) })
    }
}

// ---------------------------------------------------------------------------------------------
// Baselines: the same bytes read and written, trivial work (a few adds)

fn plain_aos<T: Scalar>(q: &[[T; 4]], out: &mut [[[T; 3]; 3]]) {
    for (m, &[w, x, y, z]) in out.iter_mut().zip(q) {
        *m = [[w, x, y], [z, w + x, x + y], [y + z, z + w, w + y]];
    }
}

fn plain_soa<T: Scalar>(q: [&[T]; 4], out: [&mut [T]; 9]) {
    let n = q[0].len();
    let (w, x, y, z) = (&q[0][..n], &q[1][..n], &q[2][..n], &q[3][..n]);
    let [m0, m1, m2, m3, m4, m5, m6, m7, m8] = out;
    let (m0, m1, m2) = (&mut m0[..n], &mut m1[..n], &mut m2[..n]);
    let (m3, m4, m5) = (&mut m3[..n], &mut m4[..n], &mut m5[..n]);
    let (m6, m7, m8) = (&mut m6[..n], &mut m7[..n], &mut m8[..n]);
    for i in 0..n {
        let (w, x, y, z) = (w[i], x[i], y[i], z[i]);
        m0[i] = w;
        m1[i] = x;
        m2[i] = y;
        m3[i] = z;
        m4[i] = w + x;
        m5[i] = x + y;
        m6[i] = y + z;
        m7[i] = z + w;
        m8[i] = w + y;
    }
}

/// Asserts what the streaming loops rely on: equal lengths, whole cache lines, and 64-byte
/// aligned starts (the `AlignedBuf`s are skewed by whole lines).
#[cfg(target_arch = "x86_64")]
fn check_stream<T>(q: &[&[T]; 4], out: &[&mut [T]; 9]) -> usize {
    let n = q[0].len();
    assert!(n % (64 / size_of::<T>()) == 0);
    assert!(q.iter().all(|s| s.len() == n && s.as_ptr().addr() % 64 == 0));
    assert!(out.iter().all(|s| s.len() == n && s.as_ptr().addr() % 64 == 0));
    n
}

// The streaming loops write whole cache lines: each iteration covers one line of every array
// and issues the four 16-byte non-temporal stores of a line back to back, so each write-combining
// buffer fills and leaves at once. Interleaving the nine arrays store by store (16 bytes to each
// in turn) measured 20–25× slower on this machine, in and out of cache: the partial lines are
// flushed early.

#[cfg(target_arch = "x86_64")]
fn stream_soa_f32(q: [&[f32]; 4], out: [&mut [f32]; 9]) {
    use std::arch::x86_64::{__m128, _mm_add_ps, _mm_load_ps, _mm_sfence, _mm_stream_ps};
    let n = check_stream(&q, &out);
    let [w, x, y, z] = q.map(<[f32]>::as_ptr);
    let m = out.map(<[f32]>::as_mut_ptr);
    for i in (0..n).step_by(16) {
        // SAFETY: `i + 16 <= n`, every slice has length `n` and a 64-byte aligned start.
        unsafe {
            let add =
                |a: [__m128; 4], b: [__m128; 4]| std::array::from_fn::<_, 4, _>(|l| _mm_add_ps(a[l], b[l]));
            let line = |p: *const f32| [0, 4, 8, 12].map(|o| _mm_load_ps(p.add(i + o)));
            let store = |p: *mut f32, v: [__m128; 4]| {
                for (o, v) in v.into_iter().enumerate() {
                    _mm_stream_ps(p.add(i + 4 * o), v);
                }
            };
            let (w, x, y, z) = (line(w), line(x), line(y), line(z));
            store(m[0], w);
            store(m[1], x);
            store(m[2], y);
            store(m[3], z);
            store(m[4], add(w, x));
            store(m[5], add(x, y));
            store(m[6], add(y, z));
            store(m[7], add(z, w));
            store(m[8], add(w, y));
        }
    }
    // SAFETY: `sse` is part of the x86_64 baseline.
    unsafe { _mm_sfence() };
}

#[cfg(target_arch = "x86_64")]
fn stream_soa_f64(q: [&[f64]; 4], out: [&mut [f64]; 9]) {
    use std::arch::x86_64::{__m128d, _mm_add_pd, _mm_load_pd, _mm_sfence, _mm_stream_pd};
    let n = check_stream(&q, &out);
    let [w, x, y, z] = q.map(<[f64]>::as_ptr);
    let m = out.map(<[f64]>::as_mut_ptr);
    for i in (0..n).step_by(8) {
        // SAFETY: `i + 8 <= n`, every slice has length `n` and a 64-byte aligned start.
        unsafe {
            let add =
                |a: [__m128d; 4], b: [__m128d; 4]| std::array::from_fn::<_, 4, _>(|l| _mm_add_pd(a[l], b[l]));
            let line = |p: *const f64| [0, 2, 4, 6].map(|o| _mm_load_pd(p.add(i + o)));
            let store = |p: *mut f64, v: [__m128d; 4]| {
                for (o, v) in v.into_iter().enumerate() {
                    _mm_stream_pd(p.add(i + 2 * o), v);
                }
            };
            let (w, x, y, z) = (line(w), line(x), line(y), line(z));
            store(m[0], w);
            store(m[1], x);
            store(m[2], y);
            store(m[3], z);
            store(m[4], add(w, x));
            store(m[5], add(x, y));
            store(m[6], add(y, z));
            store(m[7], add(z, w));
            store(m[8], add(w, y));
        }
    }
    // SAFETY: `sse2` is part of the x86_64 baseline.
    unsafe { _mm_sfence() };
}

#[cfg(feature = "rayon")]
fn arr<S, const N: usize>(v: Vec<S>) -> [S; N] {
    v.try_into().unwrap_or_else(|_| unreachable!())
}

/// The streaming floor on rayon's threads: the arrays split like the parallel batches split
/// them (halves at multiples of 16 elements, down to `batch::par::CHUNK`).
#[cfg(feature = "rayon")]
fn stream_soa_par<T: Scalar + Send + Sync>(q: [&[T]; 4], out: [&mut [T]; 9]) {
    let n = q[0].len();
    if n <= batch::par::CHUNK {
        T::stream_soa(q, out);
        return;
    }
    let mid = (n / 2) / 16 * 16;
    let (q0, q1): (Vec<&[T]>, Vec<&[T]>) = q.iter().map(|s| s.split_at(mid)).unzip();
    let (m0, m1): (Vec<&mut [T]>, Vec<&mut [T]>) = out.into_iter().map(|s| s.split_at_mut(mid)).unzip();
    let (a, b) = ((arr(q0), arr(m0)), (arr(q1), arr(m1)));
    rayon::join(|| stream_soa_par(a.0, a.1), || stream_soa_par(b.0, b.1));
}

// ---------------------------------------------------------------------------------------------
// Groups

type SoaFn<T> = fn(QuatSoa<'_, T>, MatSoa<'_, T>) -> Result<(), batch::LengthMismatch>;

fn group<T: Scalar>(c: &mut Criterion, n: usize, label: &str) {
    let mut d = Data::<T>::new(n);
    let mut g: BenchmarkGroup<'_, WallTime> = c.benchmark_group(format!("{}_{label}", T::NAME));
    g.throughput(Throughput::Elements(n as u64))
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2));
    if n > 1 << 20 {
        // Tens of milliseconds per iteration: the same number of iterations in every sample.
        g.sampling_mode(SamplingMode::Flat);
    }

    g.bench_function("versor_unit_aos", |b| {
        b.iter(|| batch::rotation_unit_aos(black_box(&d.aos_in), black_box(&mut d.aos_out)).unwrap())
    });
    let soa: [(&str, SoaFn<T>); 4] = [
        ("versor_unit_soa", batch::rotation_unit_soa),
        ("versor_unit_soa_stream", batch::rotation_unit_soa_stream),
        ("versor_normalised_soa", batch::rotation_normalised_soa),
        ("versor_homogeneous_soa", batch::rotation_homogeneous_soa),
    ];
    for (name, f) in soa {
        g.bench_function(name, |b| {
            b.iter(|| {
                let (q, out) = d.soa();
                f(black_box(q), black_box(out)).unwrap()
            })
        });
    }
    g.bench_function("nalgebra_aos", |b| {
        b.iter(|| {
            for (m, q) in black_box(&mut d.na_out).iter_mut().zip(black_box(&d.na_in)) {
                *m = q.to_rotation_matrix().into_inner();
            }
        })
    });
    g.bench_function("glam_aos", |b| {
        b.iter(|| {
            for (m, &q) in black_box(&mut d.glam_out).iter_mut().zip(black_box(&d.glam_in)) {
                *m = T::glam_mat(q);
            }
        })
    });
    g.bench_function("floor_aos_plain", |b| {
        b.iter(|| plain_aos(black_box(&d.aos_in), black_box(&mut d.aos_out)))
    });
    g.bench_function("floor_soa_plain", |b| {
        b.iter(|| {
            let (q, out) = d.soa();
            plain_soa(black_box([q.w, q.x, q.y, q.z]), black_box(out.m))
        })
    });
    g.bench_function("floor_soa_stream", |b| {
        b.iter(|| {
            let (q, out) = d.soa();
            T::stream_soa(black_box([q.w, q.x, q.y, q.z]), black_box(out.m))
        })
    });
    #[cfg(feature = "rayon")]
    if n > 1 << 20 {
        // The multi-threaded batches (chunks of `batch::par::CHUNK` on rayon's threads), and the
        // streaming floor split the same way over the same threads: what the memory takes.
        let par: [(&str, SoaFn<T>); 2] = [
            ("versor_unit_soa_par", batch::par::rotation_unit_soa),
            ("versor_unit_soa_stream_par", batch::par::rotation_unit_soa_stream),
        ];
        for (name, f) in par {
            g.bench_function(name, |b| {
                b.iter(|| {
                    let (q, out) = d.soa();
                    f(black_box(q), black_box(out)).unwrap()
                })
            });
        }
        g.bench_function("floor_soa_stream_par", |b| {
            b.iter(|| {
                let (q, out) = d.soa();
                stream_soa_par::<T>(black_box([q.w, q.x, q.y, q.z]), black_box(out.m))
            })
        });
    }
    g.finish();
}

const IN_CACHE: usize = 1 << 10;
const OUT_OF_CACHE: usize = 1 << 22;

fn benches(c: &mut Criterion) {
    group::<f32>(c, IN_CACHE, "1024");
    group::<f32>(c, OUT_OF_CACHE, "4M");
    group::<f64>(c, IN_CACHE, "1024");
    group::<f64>(c, OUT_OF_CACHE, "4M");
}

criterion_group!(batch_benches, benches);
criterion_main!(batch_benches);
