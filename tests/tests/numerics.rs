//! Numerical agreement of the generated kernels with nalgebra, on data: random unit and non-unit
//! quaternions from a deterministic xorshift64* stream, a table of edge cases, the conventions the
//! doctests cannot show, non-finite input, and the batch functions.
//!
//! Errors are measured in ulps relative to the magnitude of the result:
//! `|a − b| / (eps · max(scale, |b|))` per entry, `scale` being 1 for rotations and `|q|²` for
//! the homogeneous form. Every comparison prints its worst case with `eprintln!`
//! (`cargo test -p versor-tests --test numerics -- --nocapture`).

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use versor::batch::{self, MatSoa, QuatSoa};
use versor::kernels;
use versor_tests::{Float, Rng};

// ---------------------------------------------------------------------------------------------
// Tolerances, in ulps of the result's magnitude, chosen from the maxima this suite measures and
// prints (100,000 random quaternions per precision; the data are deterministic).

/// The unit and homogeneous kernels, and versor's nalgebra wrappers of them, against nalgebra.
const K_ROTATION: f64 = 4.0;
/// The normalised kernel against nalgebra: its division and the products by `2 / |q|²` round
/// twice more than the unit form, and nalgebra's own normalisation adds its error (max 4.5).
const K_NORMALISED: f64 = 6.0;
/// Any kernel against the exact value of what it computes (double-double reference).
const K_EXACT: f64 = 4.0;
/// Orthogonality `R Rᵀ = I` and `det R = 1` of the unit kernel's result, evaluated exactly, beyond
/// the part that comes from the input itself (see `unit_is_orthogonal`).
const K_ORTHOGONAL: f64 = 4.0;
/// Quantities derived from a kernel's matrix: `R v` against nalgebra's `q v q̄`, `R(p q)` against
/// `R(p) R(q)` (a matrix-vector or matrix-matrix product rounds on top of the kernel).
const K_DERIVED: f64 = 8.0;

const N_RANDOM: usize = 100_000;
const N_BATCH: usize = 10_000;

// ---------------------------------------------------------------------------------------------
// Data (the scalars and the random stream are `versor_tests::{Float, Rng}`)

fn cast<T: Float>(q: [f64; 4]) -> [T; 4] {
    q.map(T::of)
}

fn na_quat<T: Float>([w, x, y, z]: [T; 4]) -> Quaternion<T> {
    Quaternion::new(w, x, y, z)
}

fn na_unit<T: Float>(q: [T; 4]) -> UnitQuaternion<T> {
    UnitQuaternion::new_unchecked(na_quat(q))
}

fn rows<T: Float>(m: &Matrix3<T>) -> [[T; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

fn to_f64<T: Float>(m: [[T; 3]; 3]) -> [[f64; 3]; 3] {
    m.map(|r| r.map(Into::into))
}

fn norm2<T: Float>(q: [T; 4]) -> f64 {
    q.iter().map(|&c| Into::<f64>::into(c).powi(2)).sum()
}

// ---------------------------------------------------------------------------------------------
// The comparison helpers: each returns or tracks an error in ulps

/// The error of `a` against the reference `b`, in ulps of `eps · max(scale, |b|)`, worst entry.
fn ulps<T: Float>(a: [[T; 3]; 3], b: [[T; 3]; 3], scale: f64) -> f64 {
    let (a, b) = (to_f64(a), to_f64(b));
    let mut worst = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            let err = (a[i][j] - b[i][j]).abs() / (T::EPS * scale.max(b[i][j].abs()));
            worst = worst.max(if err.is_nan() { f64::INFINITY } else { err });
        }
    }
    worst
}

/// The error of the entries of `a` whose reference is small but nonzero (`0 < |b| < 1e-3 · scale`)
/// in ulps of the entry itself: where a tolerance relative to the matrix would not see them.
fn small_entry_ulps<T: Float>(a: [[T; 3]; 3], b: [[T; 3]; 3], scale: f64) -> f64 {
    let (a, b) = (to_f64(a), to_f64(b));
    let mut worst = 0.0f64;
    for (a, b) in a.iter().flatten().zip(b.iter().flatten()) {
        if *b != 0.0 && b.abs() < 1e-3 * scale {
            let err = (a - b).abs() / (T::EPS * b.abs());
            worst = worst.max(if err.is_nan() { f64::INFINITY } else { err });
        }
    }
    worst
}

/// The worst error of a comparison over many quaternions, and the quaternion it occurred at.
struct Worst {
    what: String,
    ulps: f64,
    at: [f64; 4],
}

impl Worst {
    fn new(what: impl Into<String>) -> Self {
        Self { what: what.into(), ulps: 0.0, at: [0.0; 4] }
    }
    fn add<T: Float>(&mut self, ulps: f64, q: [T; 4]) {
        if ulps > self.ulps || ulps.is_nan() {
            self.ulps = ulps;
            self.at = q.map(Into::into);
        }
    }
    /// Prints the worst case (for quantities that are reported, not bounded).
    fn report(&self) {
        eprintln!("{}: max {:.3} ulps at q = {:?}", self.what, self.ulps, self.at);
    }
    /// Prints the worst case and asserts it is within `k` ulps.
    fn check(&self, k: f64) {
        eprintln!("{}: max {:.3} ulps (bound {k}) at q = {:?}", self.what, self.ulps, self.at);
        assert!(self.ulps <= k, "{}: {} ulps > {k} at q = {:?}", self.what, self.ulps, self.at);
    }
}

// ---------------------------------------------------------------------------------------------
// An exact reference: double-double arithmetic (about 106 bits), enough to measure f64 in ulps

/// `hi + lo`, unevaluated, `|lo| <= ulp(hi) / 2`.
#[derive(Clone, Copy, Debug)]
struct Dd {
    hi: f64,
    lo: f64,
}

impl Dd {
    fn of(v: f64) -> Self {
        Dd { hi: v, lo: 0.0 }
    }
    fn renormalise(hi: f64, lo: f64) -> Self {
        let s = hi + lo;
        Dd { hi: s, lo: lo - (s - hi) }
    }
    fn add(self, o: Dd) -> Dd {
        let s = self.hi + o.hi;
        let v = s - self.hi;
        let e = (self.hi - (s - v)) + (o.hi - v);
        Dd::renormalise(s, e + self.lo + o.lo)
    }
    fn neg(self) -> Dd {
        Dd { hi: -self.hi, lo: -self.lo }
    }
    fn sub(self, o: Dd) -> Dd {
        self.add(o.neg())
    }
    fn mul(self, o: Dd) -> Dd {
        let p = self.hi * o.hi;
        let e = self.hi.mul_add(o.hi, -p); // exact: std's `mul_add` is a correctly rounded fma
        Dd::renormalise(p, e + self.hi * o.lo + self.lo * o.hi)
    }
    fn div(self, o: Dd) -> Dd {
        let q1 = self.hi / o.hi;
        let r = self.sub(o.mul(Dd::of(q1)));
        let q2 = r.hi / o.hi;
        let r = r.sub(o.mul(Dd::of(q2)));
        Dd::renormalise(q1, q2).add(Dd::of(r.hi / o.hi))
    }
    fn sqrt(self) -> Dd {
        let s = self.hi.sqrt();
        let r = self.sub(Dd::of(s).mul(Dd::of(s)));
        Dd::renormalise(s, r.hi / (2.0 * s))
    }
    /// The error of `a` against `self`, in f64 (exact for `a` near `self`).
    fn error(self, a: f64) -> f64 {
        (a - self.hi) - self.lo
    }
}

/// Which polynomial a kernel evaluates: what "exact" means for it.
#[derive(Clone, Copy)]
enum Form {
    /// (A.38) reduced by |q|² = 1: `1 − 2(y² + z²)` on the diagonal.
    Unit,
    /// `|q|² R`: `w² + x² − y² − z²` on the diagonal.
    Homogeneous,
    /// `R = |q|² R / |q|²`.
    Normalised,
}

/// The exact result of `form` at `q` (rows).
fn exact(q: [f64; 4], form: Form) -> [[Dd; 3]; 3] {
    let [w, x, y, z] = q.map(Dd::of);
    let two = Dd::of(2.0);
    let sq = |a: Dd| a.mul(a);
    let (ww, xx, yy, zz) = (sq(w), sq(x), sq(y), sq(z));
    let off = |a: Dd, b: Dd, c: Dd, d: Dd, plus: bool| {
        let (ab, cd) = (a.mul(b), c.mul(d));
        two.mul(if plus { ab.add(cd) } else { ab.sub(cd) })
    };
    let offdiag = [
        [None, Some(off(x, y, w, z, false)), Some(off(x, z, w, y, true))],
        [Some(off(x, y, w, z, true)), None, Some(off(y, z, w, x, false))],
        [Some(off(x, z, w, y, false)), Some(off(y, z, w, x, true)), None],
    ];
    let diag = match form {
        Form::Unit => {
            let one = Dd::of(1.0);
            [one.sub(two.mul(yy.add(zz))), one.sub(two.mul(xx.add(zz))), one.sub(two.mul(xx.add(yy)))]
        }
        Form::Homogeneous | Form::Normalised => {
            [ww.add(xx).sub(yy).sub(zz), ww.sub(xx).add(yy).sub(zz), ww.sub(xx).sub(yy).add(zz)]
        }
    };
    let n2 = ww.add(xx).add(yy).add(zz);
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let v = offdiag[i][j].unwrap_or(diag[i]);
            if let Form::Normalised = form { v.div(n2) } else { v }
        })
    })
}

// ---------------------------------------------------------------------------------------------
// The comparisons on random data

/// The error of `a` against the exact `b`, in ulps of `eps · max(scale, |b|)`, worst entry.
fn ulps_exact<T: Float>(a: [[T; 3]; 3], b: [[Dd; 3]; 3], scale: f64) -> f64 {
    let a = to_f64(a);
    let mut worst = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            let err = b[i][j].error(a[i][j]).abs() / (T::EPS * scale.max(b[i][j].hi.abs()));
            worst = worst.max(if err.is_nan() { f64::INFINITY } else { err });
        }
    }
    worst
}

/// Unit quaternions: versor's `rotation`, and the unit and normalised kernels, against nalgebra's
/// `UnitQuaternion::to_rotation_matrix`, and each kernel against the exact value of its form.
fn unit_agrees_with_nalgebra<T: Float>(seed: u64) {
    let mut rng = Rng::new(seed);
    let name = T::NAME;
    let mut w_rotation = Worst::new(format!("{name} versor::rotation vs nalgebra"));
    let mut w_unit = Worst::new(format!("{name} rotation_unit vs nalgebra"));
    let mut w_normalised = Worst::new(format!("{name} rotation_normalised vs nalgebra"));
    let mut x_unit = Worst::new(format!("{name} rotation_unit vs exact"));
    let mut x_normalised = Worst::new(format!("{name} rotation_normalised (unit q) vs exact"));
    for _ in 0..N_RANDOM {
        let q = cast::<T>(rng.unit_quat());
        let uq = na_unit(q);
        let reference = rows(uq.to_rotation_matrix().matrix());
        let (unit, normalised) = (kernels::rotation_unit(q), kernels::rotation_normalised(q));
        w_rotation.add(ulps(rows(versor::rotation(&uq).matrix()), reference, 1.0), q);
        w_unit.add(ulps(unit, reference, 1.0), q);
        w_normalised.add(ulps(normalised, reference, 1.0), q);
        let q64 = q.map(Into::into);
        x_unit.add(ulps_exact(unit, exact(q64, Form::Unit), 1.0), q);
        x_normalised.add(ulps_exact(normalised, exact(q64, Form::Normalised), 1.0), q);
    }
    w_rotation.check(K_ROTATION);
    w_unit.check(K_ROTATION);
    w_normalised.check(K_NORMALISED);
    x_unit.check(K_EXACT);
    x_normalised.check(K_EXACT);
}

/// Non-unit quaternions (|q| in [0.1, 10)): the homogeneous kernel against |q|² times nalgebra's
/// rotation of the normalised q (relative to |q|²), and the normalised kernel against that
/// rotation (relative to 1); versor's `rotation_homogeneous` and `rotation_of_any` wrappers too;
/// and both kernels against the exact value.
fn non_unit_agrees_with_nalgebra<T: Float>(seed: u64) {
    let mut rng = Rng::new(seed);
    let name = T::NAME;
    let mut w_homogeneous = Worst::new(format!("{name} rotation_homogeneous vs |q|² nalgebra"));
    let mut w_homogeneous_na = Worst::new(format!("{name} versor::rotation_homogeneous vs |q|² nalgebra"));
    let mut w_normalised = Worst::new(format!("{name} rotation_normalised (non-unit q) vs nalgebra"));
    let mut w_of_any = Worst::new(format!("{name} versor::rotation_of_any vs nalgebra"));
    let mut x_homogeneous = Worst::new(format!("{name} rotation_homogeneous vs exact"));
    let mut x_normalised = Worst::new(format!("{name} rotation_normalised (non-unit q) vs exact"));
    for _ in 0..N_RANDOM {
        let q = cast::<T>(rng.scaled_quat());
        let nq = na_quat(q);
        let n2 = nq.norm_squared();
        let rotation = UnitQuaternion::new_normalize(nq).to_rotation_matrix().into_inner();
        let (scaled, rotation) = (rows(&(rotation * n2)), rows(&rotation));
        let n2: f64 = n2.into();
        let (homogeneous, normalised) = (kernels::rotation_homogeneous(q), kernels::rotation_normalised(q));
        w_homogeneous.add(ulps(homogeneous, scaled, n2), q);
        w_homogeneous_na.add(ulps(rows(&versor::rotation_homogeneous(&nq)), scaled, n2), q);
        w_normalised.add(ulps(normalised, rotation, 1.0), q);
        w_of_any.add(ulps(rows(&versor::rotation_of_any(&nq)), rotation, 1.0), q);
        let q64 = q.map(Into::into);
        x_homogeneous.add(ulps_exact(homogeneous, exact(q64, Form::Homogeneous), n2), q);
        x_normalised.add(ulps_exact(normalised, exact(q64, Form::Normalised), 1.0), q);
    }
    w_homogeneous.check(K_ROTATION);
    w_homogeneous_na.check(K_ROTATION);
    w_normalised.check(K_NORMALISED);
    w_of_any.check(K_NORMALISED);
    x_homogeneous.check(K_EXACT);
    x_normalised.check(K_EXACT);
}

/// The unit kernel's result is a rotation for unit q: `R Rᵀ = I` and `det R = 1`, both evaluated
/// exactly (double-double) from the kernel's entries, in ulps of `T`.
///
/// A quaternion normalised in floating point has `|q|² = 1 − δ` with `δ` of an ulp or two, and
/// the unit form then returns exactly `(1 − δ) R + δ I` for the true rotation `R` (its diagonal
/// is `1 − 2(y² + z²)`, the homogeneous diagonal plus `δ`). So even exact arithmetic gives
/// `R Rᵀ − I ≈ δ (R + Rᵀ − 2 I)`, up to `4 |δ|` per entry, and `det − 1 ≈ δ (tr R − 3)`, up to
/// `4 |δ|`. The bound is that plus `K_ORTHOGONAL` ulps for the kernel's rounding; both the raw
/// maximum and the rounding part are printed.
fn unit_is_orthogonal<T: Float>(seed: u64) {
    let mut rng = Rng::new(seed);
    let name = T::NAME;
    let mut raw_orth = Worst::new(format!("{name} rotation_unit: |R Rᵀ − I| (raw, includes 4|δ|)"));
    let mut raw_det = Worst::new(format!("{name} rotation_unit: |det R − 1| (raw, includes 4|δ|)"));
    let mut w_orth = Worst::new(format!("{name} rotation_unit: |R Rᵀ − I| − 4|δ|"));
    let mut w_det = Worst::new(format!("{name} rotation_unit: |det R − 1| − 4|δ|"));
    let mut w_delta = Worst::new(format!("{name} |δ| = |1 − |q|²| of the normalised input"));
    for _ in 0..N_RANDOM {
        let q = cast::<T>(rng.unit_quat());
        let delta = q.iter().fold(Dd::of(1.0), |acc, &c| {
            let c = Dd::of(c.into());
            acc.sub(c.mul(c))
        });
        let delta = delta.hi.abs() / T::EPS;
        let r = to_f64(kernels::rotation_unit(q)).map(|row| row.map(Dd::of));
        let mut orth = 0.0f64;
        for i in 0..3 {
            for j in 0..3 {
                let dot = (0..3).fold(Dd::of(0.0), |acc, k| acc.add(r[i][k].mul(r[j][k])));
                orth = orth.max(dot.sub(Dd::of(if i == j { 1.0 } else { 0.0 })).hi.abs());
            }
        }
        let minor = |a: usize, b: usize, c: usize, d: usize| r[1][a].mul(r[2][b]).sub(r[1][c].mul(r[2][d]));
        let det = r[0][0]
            .mul(minor(1, 2, 2, 1))
            .sub(r[0][1].mul(minor(0, 2, 2, 0)))
            .add(r[0][2].mul(minor(0, 1, 1, 0)));
        let (orth, det) = (orth / T::EPS, det.sub(Dd::of(1.0)).hi.abs() / T::EPS);
        raw_orth.add(orth, q);
        raw_det.add(det, q);
        w_orth.add(orth - 4.0 * delta, q);
        w_det.add(det - 4.0 * delta, q);
        w_delta.add(delta, q);
    }
    for w in [raw_orth, raw_det, w_delta] {
        w.report();
    }
    w_orth.check(K_ORTHOGONAL);
    w_det.check(K_ORTHOGONAL);
}

#[test]
fn unit_quaternions_agree_with_nalgebra_f64() {
    unit_agrees_with_nalgebra::<f64>(0x5eed_0001);
}

#[test]
fn unit_quaternions_agree_with_nalgebra_f32() {
    unit_agrees_with_nalgebra::<f32>(0x5eed_0002);
}

#[test]
fn non_unit_quaternions_agree_with_nalgebra_f64() {
    non_unit_agrees_with_nalgebra::<f64>(0x5eed_0003);
}

#[test]
fn non_unit_quaternions_agree_with_nalgebra_f32() {
    non_unit_agrees_with_nalgebra::<f32>(0x5eed_0004);
}

#[test]
fn unit_kernel_is_orthogonal_with_unit_determinant_f64() {
    unit_is_orthogonal::<f64>(0x5eed_0005);
}

#[test]
fn unit_kernel_is_orthogonal_with_unit_determinant_f32() {
    unit_is_orthogonal::<f32>(0x5eed_0006);
}

#[test]
fn double_double_reference_is_exact_enough() {
    // 1/3 to ~106 bits, and (1 + 2⁻⁶⁰)² keeps its 2⁻⁵⁹ term that f64 loses.
    let third = Dd::of(1.0).div(Dd::of(3.0));
    assert!(third.mul(Dd::of(3.0)).sub(Dd::of(1.0)).hi.abs() < 1e-30);
    let a = Dd::of(1.0).add(Dd::of(2f64.powi(-60)));
    assert_eq!(a.mul(a).sub(Dd::of(1.0)).hi, 2f64.powi(-59) + 2f64.powi(-120));
    // The exact forms agree with each other: normalised · |q|² = homogeneous, and for an exactly
    // unit quaternion (½, ½, ½, ½) all three are the same matrix.
    let q = [0.5, 0.5, 0.5, 0.5];
    let (u, h, n) = (exact(q, Form::Unit), exact(q, Form::Homogeneous), exact(q, Form::Normalised));
    for i in 0..3 {
        for j in 0..3 {
            assert_eq!((u[i][j].hi, h[i][j].hi, n[i][j].hi), (u[i][j].hi, u[i][j].hi, u[i][j].hi));
        }
    }
    assert_eq!(u.map(|r| r.map(|v| v.hi)), [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
}

// ---------------------------------------------------------------------------------------------
// Edge cases: one line each

/// An edge case: the unit quaternion `q` scaled by `scale`, and the rotation it must give.
struct Case {
    name: &'static str,
    q: [f64; 4],
    scale: f64,
    expect: [[f64; 3]; 3],
}

const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// The rotation by `angle` about the unit `axis` (Rodrigues), and its quaternion `[w, x, y, z]`.
fn axis_angle(axis: [f64; 3], angle: f64) -> ([f64; 4], [[f64; 3]; 3]) {
    let [a, b, c] = axis;
    let h = angle / 2.0;
    // 1 − cos θ as 2 sin²(θ/2): exact to a few ulps even for tiny angles.
    let (s, one_minus_cos) = (angle.sin(), 2.0 * h.sin().powi(2));
    let k = [[0.0, -c, b], [c, 0.0, -a], [-b, a, 0.0]];
    let m = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let kk: f64 = (0..3).map(|l| k[i][l] * k[l][j]).sum();
            I3[i][j] + s * k[i][j] + one_minus_cos * kk
        })
    });
    ([h.cos(), a * h.sin(), b * h.sin(), c * h.sin()], m)
}

/// The table. `tiny` is a component far below eps but well inside the normal range of the type
/// (1e-300 for f64, 1e-30 for f32): its products underflow, the results must stay exact.
fn edge_cases(tiny: f64) -> Vec<Case> {
    let r = std::f64::consts::FRAC_1_SQRT_2;
    let (tiny_x, tiny_x_m) = axis_angle([1.0, 0.0, 0.0], 1e-8);
    let axis = [0.48, 0.6, 0.64]; // a unit vector: 0.2304 + 0.36 + 0.4096 = 1
    let (tiny_n, tiny_n_m) = axis_angle(axis, 1e-8);
    let (generic, generic_m) = axis_angle(axis, 2.0);
    let near_identity =
        [[1.0, -2.0 * tiny, 2.0 * tiny], [2.0 * tiny, 1.0, -2.0 * tiny], [-2.0 * tiny, 2.0 * tiny, 1.0]];
    #[rustfmt::skip]
    let cases = vec![
        Case { name: "identity", q: [1.0, 0.0, 0.0, 0.0], scale: 1.0, expect: I3 },
        Case { name: "180° about x", q: [0.0, 1.0, 0.0, 0.0], scale: 1.0,
               expect: [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]] },
        Case { name: "180° about y", q: [0.0, 0.0, 1.0, 0.0], scale: 1.0,
               expect: [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]] },
        Case { name: "180° about z", q: [0.0, 0.0, 0.0, 1.0], scale: 1.0,
               expect: [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]] },
        Case { name: "180° about (1,1,0)/√2", q: [0.0, r, r, 0.0], scale: 1.0,
               expect: [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]] },
        Case { name: "90° about x", q: [r, r, 0.0, 0.0], scale: 1.0,
               expect: [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]] },
        Case { name: "1e-8 rad about x", q: tiny_x, scale: 1.0, expect: tiny_x_m },
        Case { name: "1e-8 rad about (0.48,0.6,0.64)", q: tiny_n, scale: 1.0, expect: tiny_n_m },
        Case { name: "tiny x, y, z (w = 1)", q: [1.0, tiny, tiny, tiny], scale: 1.0, expect: near_identity },
        Case { name: "tiny w (180° about x)", q: [tiny, 1.0, 0.0, 0.0], scale: 1.0,
               expect: [[1.0, 0.0, 0.0], [0.0, -1.0, -2.0 * tiny], [0.0, 2.0 * tiny, -1.0]] },
        Case { name: "2 rad about (0.48,0.6,0.64)", q: generic, scale: 1.0, expect: generic_m },
        Case { name: "2 rad, q scaled by 1e-3", q: generic, scale: 1e-3, expect: generic_m },
        Case { name: "2 rad, q scaled by 1e3", q: generic, scale: 1e3, expect: generic_m },
        Case { name: "180° about (1,1,0)/√2, q scaled by 1e-3", q: [0.0, r, r, 0.0], scale: 1e-3,
               expect: [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]] },
        Case { name: "identity, q scaled by 1e3", q: [1.0, 0.0, 0.0, 0.0], scale: 1e3, expect: I3 },
    ];
    cases
}

/// Every row of the table: the three kernels give the expected rotation (the unit kernel only on
/// unscaled rows, the homogeneous one scaled by |q|²), finite entries, and the same matrix for
/// `q` and `−q`.
fn edge_cases_hold<T: Float>(tiny: f64) {
    let (mut worst, mut worst_small) = (0.0f64, 0.0f64);
    for case in edge_cases(tiny) {
        let q = cast::<T>(case.q.map(|c| c * case.scale));
        let n2 = norm2(q);
        let expect = case.expect.map(|r| r.map(T::of));
        let expect_scaled = case.expect.map(|r| r.map(|v| T::of(v * n2)));
        let neg = q.map(|c| -c);
        let mut results = vec![
            ("normalised", kernels::rotation_normalised(q), kernels::rotation_normalised(neg), expect, 1.0),
            (
                "homogeneous",
                kernels::rotation_homogeneous(q),
                kernels::rotation_homogeneous(neg),
                expect_scaled,
                n2,
            ),
        ];
        if case.scale == 1.0 {
            results.push(("unit", kernels::rotation_unit(q), kernels::rotation_unit(neg), expect, 1.0));
        }
        for (kernel, m, m_neg, expect, scale) in results {
            let what = format!("{} {kernel}: {}", T::NAME, case.name);
            assert!(to_f64(m).iter().flatten().all(|v| v.is_finite()), "{what}: {m:?}");
            assert_eq!(m, m_neg, "{what}: q and −q differ");
            let e = ulps(m, expect, scale);
            assert!(e <= K_ROTATION, "{what}: {e} ulps from {expect:?}: {m:?}");
            worst = worst.max(e);
            // Small entries (tiny angles, tiny components) to a few ulps of themselves.
            let small = small_entry_ulps(m, expect, scale);
            assert!(small <= K_ROTATION, "{what}: small entries {small} ulps from {expect:?}: {m:?}");
            worst_small = worst_small.max(small);
        }
    }
    eprintln!(
        "{} edge cases: max {worst:.3} ulps, small entries {worst_small:.3} ulps of themselves (bound {K_ROTATION})",
        T::NAME
    );
}

#[test]
fn edge_cases_f64() {
    edge_cases_hold::<f64>(1e-300);
}

#[test]
fn edge_cases_f32() {
    edge_cases_hold::<f32>(1e-30);
}

#[test]
fn q_and_minus_q_give_the_same_matrix_on_random_data() {
    let mut rng = Rng::new(0x5eed_0007);
    for _ in 0..N_BATCH {
        let q = rng.scaled_quat();
        let neg = q.map(|c| -c);
        assert_eq!(kernels::rotation_unit(q), kernels::rotation_unit(neg), "{q:?}");
        assert_eq!(kernels::rotation_normalised(q), kernels::rotation_normalised(neg), "{q:?}");
        assert_eq!(kernels::rotation_homogeneous(q), kernels::rotation_homogeneous(neg), "{q:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// Conventions

#[test]
fn scalar_last_and_scalar_first_entry_points_agree() {
    let mut rng = Rng::new(0x5eed_0008);
    for _ in 0..N_BATCH {
        let [w, x, y, z] = rng.unit_quat();
        assert_eq!(versor::matrix_from_xyzw([x, y, z, w]), versor::matrix_from_wxyz([w, x, y, z]));
        let [w, x, y, z] = cast::<f32>([w, x, y, z]);
        assert_eq!(versor::matrix_from_xyzw([x, y, z, w]), versor::matrix_from_wxyz([w, x, y, z]));
    }
}

#[test]
fn nalgebra_stores_ijkw() {
    let q = Quaternion::new(1.0, 2.0, 3.0, 4.0); // new(w, i, j, k)
    assert_eq!((q.w, q.i, q.j, q.k), (1.0, 2.0, 3.0, 4.0));
    assert_eq!(q.coords.as_slice(), &[2.0, 3.0, 4.0, 1.0]);
    assert_eq!(q.coords[3], q.w);
    let u = UnitQuaternion::new_normalize(q);
    assert_eq!(u.as_ref().coords[3], u.w);
    assert_eq!(u.as_ref().coords[0], u.i);
}

/// The matrix rotates actively: `rotation(q) * v` is nalgebra's `q * v` (`q v q̄`).
fn active_rotation<T: Float>(seed: u64) {
    let mut rng = Rng::new(seed);
    let mut worst = Worst::new(format!("{} rotation(q) * v vs q * v", T::NAME));
    for _ in 0..N_BATCH {
        let q = cast::<T>(rng.unit_quat());
        let uq = na_unit(q);
        let v = Vector3::new(
            T::of(rng.range(-2.0, 2.0)),
            T::of(rng.range(-2.0, 2.0)),
            T::of(rng.range(-2.0, 2.0)),
        );
        let (a, b) = (versor::rotation(&uq) * v, uq * v);
        let (scale, err): (f64, f64) = (v.norm().into(), (a - b).norm().into());
        worst.add(err / (T::EPS * scale), q);
    }
    worst.check(K_DERIVED);
}

#[test]
fn rotation_is_active_f64() {
    active_rotation::<f64>(0x5eed_0009);
}

#[test]
fn rotation_is_active_f32() {
    active_rotation::<f32>(0x5eed_000a);
}

/// Hamilton's product: `R(p q) = R(p) R(q)` (the matrix of the product composes as maps).
#[test]
fn rotation_composes_with_hamilton_product() {
    let mut rng = Rng::new(0x5eed_000b);
    let mut worst = Worst::new("f64 R(p q) vs R(p) R(q)");
    for _ in 0..N_BATCH {
        let (p, q) = (na_unit(rng.unit_quat()), na_unit(rng.unit_quat()));
        let pq = p * q;
        let c = pq.as_ref().coords;
        let lhs = kernels::rotation_unit([c[3], c[0], c[1], c[2]]);
        let rhs = rows(&(versor::rotation(&p).into_inner() * versor::rotation(&q).into_inner()));
        worst.add(ulps(lhs, rhs, 1.0), [c[3], c[0], c[1], c[2]]);
    }
    worst.check(K_DERIVED);
}

// ---------------------------------------------------------------------------------------------
// Non-finite input: propagates, never panics

type Kernel<T> = fn([T; 4]) -> [[T; 3]; 3];

fn non_finite_propagates<T: Float>() {
    let kernels: [(&str, Kernel<T>); 3] = [
        ("unit", kernels::rotation_unit),
        ("normalised", kernels::rotation_normalised),
        ("homogeneous", kernels::rotation_homogeneous),
    ];
    let base = cast::<T>([0.5, 0.5, 0.5, 0.5]);
    for (name, kernel) in kernels {
        for c in 0..4 {
            let mut q = base;
            q[c] = T::of(f64::NAN);
            let m = to_f64(kernel(q));
            assert!(m.iter().flatten().any(|v| v.is_nan()), "{} {name}, NaN at {c}: {m:?}", T::NAME);
            for inf in [f64::INFINITY, f64::NEG_INFINITY] {
                q[c] = T::of(inf);
                let m = to_f64(kernel(q));
                assert!(
                    m.iter().flatten().any(|v| !v.is_finite()),
                    "{} {name}, {inf} at {c}: {m:?}",
                    T::NAME
                );
            }
        }
    }
    // Through the batch functions too.
    let mut q = vec![base; 8];
    q[3][2] = T::of(f64::NAN);
    let mut out = vec![[[T::of(0.0); 3]; 3]; 8];
    batch::rotation_unit_aos(&q, &mut out).unwrap();
    assert!(to_f64(out[3]).iter().flatten().any(|v| v.is_nan()));
    assert!(
        out.iter().enumerate().all(|(i, m)| i == 3 || to_f64(*m).iter().flatten().all(|v| v.is_finite()))
    );
}

#[test]
fn non_finite_input_propagates_f64() {
    non_finite_propagates::<f64>();
}

#[test]
fn non_finite_input_propagates_f32() {
    non_finite_propagates::<f32>();
}

// ---------------------------------------------------------------------------------------------
// Batches equal the per-element kernels, bit for bit

type AosFn<T> = fn(&[[T; 4]], &mut [[[T; 3]; 3]]) -> Result<(), batch::LengthMismatch>;
type SoaFn<T> = fn(QuatSoa<'_, T>, MatSoa<'_, T>) -> Result<(), batch::LengthMismatch>;

fn same_bits<T: Float>(a: [[T; 3]; 3], b: [[T; 3]; 3]) -> bool {
    to_f64(a).iter().flatten().zip(to_f64(b).iter().flatten()).all(|(x, y)| x.to_bits() == y.to_bits())
}

fn batch_equals_kernel<T: Float>(seed: u64, unit: bool, aos: AosFn<T>, soa: SoaFn<T>, kernel: Kernel<T>) {
    let mut rng = Rng::new(seed);
    let q: Vec<[T; 4]> =
        (0..N_BATCH).map(|_| cast(if unit { rng.unit_quat() } else { rng.scaled_quat() })).collect();
    let expect: Vec<_> = q.iter().map(|&q| kernel(q)).collect();

    let mut out = vec![[[T::of(f64::NAN); 3]; 3]; N_BATCH];
    aos(&q, &mut out).unwrap();
    for (e, (a, b)) in out.iter().zip(&expect).enumerate() {
        assert!(same_bits(*a, *b), "{} AoS element {e}: {a:?} != {b:?}", T::NAME);
    }

    let comp: [Vec<T>; 4] = std::array::from_fn(|c| q.iter().map(|q| q[c]).collect());
    let mut m: [Vec<T>; 9] = std::array::from_fn(|_| vec![T::of(f64::NAN); N_BATCH]);
    let soa_in = QuatSoa { w: &comp[0], x: &comp[1], y: &comp[2], z: &comp[3] };
    soa(soa_in, MatSoa { m: m.each_mut().map(|v| &mut v[..]) }).unwrap();
    for (e, b) in expect.iter().enumerate() {
        let a = std::array::from_fn(|i| std::array::from_fn(|j| m[3 * i + j][e]));
        assert!(same_bits(a, *b), "{} SoA element {e}: {a:?} != {b:?}", T::NAME);
    }
}

fn batches_equal_kernels<T: Float>(seed: u64) {
    batch_equals_kernel::<T>(
        seed,
        true,
        batch::rotation_unit_aos,
        batch::rotation_unit_soa,
        kernels::rotation_unit,
    );
    batch_equals_kernel::<T>(
        seed + 1,
        false,
        batch::rotation_normalised_aos,
        batch::rotation_normalised_soa,
        kernels::rotation_normalised,
    );
    batch_equals_kernel::<T>(
        seed + 2,
        false,
        batch::rotation_homogeneous_aos,
        batch::rotation_homogeneous_soa,
        kernels::rotation_homogeneous,
    );

    // Scalar last.
    let mut rng = Rng::new(seed + 3);
    let q: Vec<[T; 4]> = (0..N_BATCH).map(|_| cast(rng.unit_quat())).collect();
    let xyzw: Vec<[T; 4]> = q.iter().map(|&[w, x, y, z]| [x, y, z, w]).collect();
    let mut out = vec![[[T::of(0.0); 3]; 3]; N_BATCH];
    batch::rotation_unit_aos_xyzw(&xyzw, &mut out).unwrap();
    for (e, (a, q)) in out.iter().zip(&q).enumerate() {
        assert!(same_bits(*a, kernels::rotation_unit(*q)), "{} AoS xyzw element {e}", T::NAME);
    }
}

#[test]
fn batches_equal_per_element_kernels_f64() {
    batches_equal_kernels::<f64>(0x5eed_0010);
}

#[test]
fn batches_equal_per_element_kernels_f32() {
    batches_equal_kernels::<f32>(0x5eed_0020);
}

/// The multi-threaded batches (feature `rayon`) against the single-threaded ones, bit for bit,
/// on a batch that splits into several chunks with a ragged end; and their length check.
fn parallel_batches_equal_single_threaded<T: Float + Send + Sync + batch::Stream>(seed: u64) {
    type SoaFn<T> = for<'a> fn(QuatSoa<'a, T>, MatSoa<'a, T>) -> Result<(), batch::LengthMismatch>;
    let n = 2 * batch::par::CHUNK + 37;
    let mut rng = Rng::new(seed);
    let q: Vec<[T; 4]> =
        (0..n).map(|i| cast(if i % 2 == 0 { rng.unit_quat() } else { rng.scaled_quat() })).collect();
    let comp = |k: usize| q.iter().map(|c| c[k]).collect::<Vec<T>>();
    let (w, x, y, z) = (comp(0), comp(1), comp(2), comp(3));
    let pairs: [(&str, SoaFn<T>, SoaFn<T>); 6] = [
        ("unit", batch::par::rotation_unit_soa, batch::rotation_unit_soa),
        ("normalised", batch::par::rotation_normalised_soa, batch::rotation_normalised_soa),
        ("homogeneous", batch::par::rotation_homogeneous_soa, batch::rotation_homogeneous_soa),
        ("unit stream", batch::par::rotation_unit_soa_stream, batch::rotation_unit_soa_stream),
        (
            "normalised stream",
            batch::par::rotation_normalised_soa_stream,
            batch::rotation_normalised_soa_stream,
        ),
        (
            "homogeneous stream",
            batch::par::rotation_homogeneous_soa_stream,
            batch::rotation_homogeneous_soa_stream,
        ),
    ];
    for (name, par, single) in pairs {
        let mut a = vec![vec![T::of(f64::NAN); n]; 9];
        let mut b = vec![vec![T::of(f64::NAN); n]; 9];
        let run = |f: SoaFn<T>, m: &mut Vec<Vec<T>>| {
            let [m0, m1, m2, m3, m4, m5, m6, m7, m8]: &mut [Vec<T>; 9] = m.as_mut_slice().try_into().unwrap();
            let out = MatSoa { m: [m0, m1, m2, m3, m4, m5, m6, m7, m8].map(|v| v.as_mut_slice()) };
            f(QuatSoa { w: &w, x: &x, y: &y, z: &z }, out).unwrap();
        };
        run(par, &mut a);
        run(single, &mut b);
        for k in 0..9 {
            for e in 0..n {
                assert_eq!(
                    Into::<f64>::into(a[k][e]).to_bits(),
                    Into::<f64>::into(b[k][e]).to_bits(),
                    "{} {name}: entry {k} of element {e}",
                    T::NAME
                );
            }
        }
    }
    // A length mismatch is found before anything is written.
    let mut m = vec![vec![T::of(0.0); n]; 9];
    m[8].pop();
    let [m0, m1, m2, m3, m4, m5, m6, m7, m8]: &mut [Vec<T>; 9] = m.as_mut_slice().try_into().unwrap();
    let out = MatSoa { m: [m0, m1, m2, m3, m4, m5, m6, m7, m8].map(|v| v.as_mut_slice()) };
    let err = batch::par::rotation_unit_soa(QuatSoa { w: &w, x: &x, y: &y, z: &z }, out).unwrap_err();
    assert_eq!(err, batch::LengthMismatch { expected: n, found: n - 1 });
    assert!(m[0].iter().all(|v| Into::<f64>::into(*v) == 0.0));
}

#[test]
fn parallel_batches_equal_single_threaded_f32() {
    parallel_batches_equal_single_threaded::<f32>(0x9a_01);
}

#[test]
fn parallel_batches_equal_single_threaded_f64() {
    parallel_batches_equal_single_threaded::<f64>(0x9a_02);
}

#[test]
fn batch_length_mismatch_is_an_error() {
    let q = [[1.0f64, 0.0, 0.0, 0.0]; 3];
    let mut out = [[[0.0f64; 3]; 3]; 2];
    let err = batch::rotation_unit_aos(&q, &mut out).unwrap_err();
    assert_eq!(err, batch::LengthMismatch { expected: 3, found: 2 });
    assert_eq!(err.to_string(), "batch length mismatch: expected 3 elements, found a slice of 2");
}

// ---------------------------------------------------------------------------------------------
// The nalgebra-typed API, compared in nalgebra's own terms (approx)

/// `versor::rotation`, `rotation_of_any`, `rotation_homogeneous` and `quaternion_from_rotation`
/// against nalgebra, with approx's `relative_eq` on nalgebra types: entries within 4 ε of each
/// other absolutely (they are at most 1 in magnitude, |q|² for the homogeneous form).
#[test]
fn nalgebra_wrappers_are_relative_eq_to_nalgebra() {
    use approx::{assert_relative_eq, relative_eq};
    let eps = 4.0 * f64::EPSILON;
    let mut rng = Rng::new(0xa99);
    for _ in 0..10_000 {
        let [w, x, y, z] = rng.unit_quat();
        let uq = UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z));
        let r = uq.to_rotation_matrix();
        assert_relative_eq!(versor::rotation(&uq), r, epsilon = eps, max_relative = eps);
        // The matrix → quaternion kernel returns q or −q (R(−q) = R(q)).
        let back = versor::quaternion_from_rotation(&r);
        let same = relative_eq!(back, uq, epsilon = eps, max_relative = eps);
        let opposite = relative_eq!(back.into_inner(), -uq.into_inner(), epsilon = eps, max_relative = eps);
        assert!(same || opposite, "{uq:?} → {r} → {back:?}");
        // Non-unit: normalised = nalgebra's rotation of q / |q|, homogeneous = |q|² times it.
        let [w, x, y, z] = rng.scaled_quat();
        let q = Quaternion::new(w, x, y, z);
        let m = UnitQuaternion::new_normalize(q).to_rotation_matrix().into_inner();
        assert_relative_eq!(versor::rotation_of_any(&q), m, epsilon = 2.0 * eps, max_relative = 2.0 * eps);
        let n2 = q.norm_squared();
        assert_relative_eq!(versor::rotation_homogeneous(&q), m * n2, epsilon = eps * n2, max_relative = eps);
    }
}

// ---------------------------------------------------------------------------------------------
// The proven rounding-error bounds of the generated docs, against the measured errors

/// The proven per-entry bounds (in units of u) of kernel `name` declared in `source`, a file of
/// `core/src/`.
fn proven_bounds_in(file: &str, name: &str) -> Vec<f64> {
    // The runtime crate's one list of its kernel sources; their derivations are shipped ones.
    let (_, source) = versor::KERNEL_SOURCES.iter().find(|(f, _)| *f == file).expect("a kernel source");
    versor_engine::kernel::kernels_in(source, None)
        .unwrap()
        .into_iter()
        .map(|k| k.unwrap_or_else(|e| panic!("{}", e.error)))
        .find(|k| k.name == name)
        .and_then(|k| k.error_bounds)
        .unwrap_or_else(|| panic!("{name} states a bound"))
}

/// The proven per-entry bounds (in units of u) of a kernel of `core/src/kernels.rs`.
fn proven_bounds(name: &str) -> Vec<f64> {
    proven_bounds_in("kernels.rs", name)
}

/// Over random inputs in the box [−1, 1]⁴ and on the unit sphere, each entry's absolute error
/// against the exact value of the kernel's polynomial is at most its proven bound times u. The
/// normalised kernel's bound holds for every q ≠ 0, so it also gets quaternions of norm 0.1 to 10
/// and tiny or huge ones (10⁻⁸, 10⁸: still no underflow or overflow).
fn measured_errors_lie_within_the_proven_bounds<T: Float>(seed: u64) {
    let u = T::EPS / 2.0;
    type MatrixKernel<T> = fn([T; 4]) -> [[T; 3]; 3];
    let kernels: [(&str, MatrixKernel<T>, Form); 3] = [
        ("rotation_unit", kernels::rotation_unit, Form::Unit),
        ("rotation_homogeneous", kernels::rotation_homogeneous, Form::Homogeneous),
        ("rotation_normalised", kernels::rotation_normalised, Form::Normalised),
    ];
    for (name, kernel, form) in kernels {
        let bound = proven_bounds(name);
        let mut rng = Rng::new(seed);
        let (mut worst, mut worst_u) = (0.0f64, 0.0f64);
        let any_scale = matches!(form, Form::Normalised);
        for i in 0..N_RANDOM {
            let q = match i % 4 {
                0 => cast::<T>(rng.unit_quat()),
                2 if any_scale => cast::<T>(rng.scaled_quat()),
                3 if any_scale => cast::<T>(rng.unit_quat().map(|c| c * [1e-8, 1e8][i / 4 % 2])),
                _ => cast::<T>([
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                ]),
            };
            let got = to_f64(kernel(q));
            let want = exact(q.map(Into::into), form);
            for r in 0..3 {
                for c in 0..3 {
                    let err = want[r][c].error(got[r][c]).abs() / u;
                    let b = bound[3 * r + c];
                    assert!(
                        err <= b,
                        "{} {name} entry ({}, {}): {err} u > the proven {b} u at {q:?}",
                        T::NAME,
                        r + 1,
                        c + 1
                    );
                    worst = worst.max(err / b);
                    worst_u = worst_u.max(err);
                }
            }
        }
        eprintln!(
            "{} {name}: max {worst_u:.2} u (proven ≤ {:?} u); the measured error reaches {:.0}% of an entry's proven bound",
            T::NAME,
            bound.iter().cloned().fold(0.0, f64::max),
            100.0 * worst
        );
    }
}

#[test]
fn measured_errors_lie_within_the_proven_bounds_f64() {
    measured_errors_lie_within_the_proven_bounds::<f64>(0xb0_0d);
}

#[test]
fn measured_errors_lie_within_the_proven_bounds_f32() {
    measured_errors_lie_within_the_proven_bounds::<f32>(0xb0_0e);
}

/// Branch k of Shepperd's method evaluated exactly (double-double) at the matrix `m` (rows): its
/// right side times 1 / (2 √t_k), entry k as √t_k / 2; `None` when t_k ≤ 0.
fn shepperd_branch(m: [[f64; 3]; 3], k: usize) -> Option<[Dd; 4]> {
    let r = |i: usize, j: usize| Dd::of(m[i - 1][j - 1]);
    let one = Dd::of(1.0);
    let t = [
        one.add(r(1, 1)).add(r(2, 2)).add(r(3, 3)),
        one.add(r(1, 1)).sub(r(2, 2)).sub(r(3, 3)),
        one.sub(r(1, 1)).add(r(2, 2)).sub(r(3, 3)),
        one.sub(r(1, 1)).sub(r(2, 2)).add(r(3, 3)),
    ];
    let (a, b, c) = (r(3, 2).sub(r(2, 3)), r(1, 3).sub(r(3, 1)), r(2, 1).sub(r(1, 2)));
    let (d, e, f) = (r(1, 2).add(r(2, 1)), r(1, 3).add(r(3, 1)), r(2, 3).add(r(3, 2)));
    let rhs = [[t[0], a, b, c], [a, t[1], d, e], [b, d, t[2], f], [c, e, f, t[3]]][k];
    if t[k].hi <= 0.0 {
        return None;
    }
    let root = t[k].sqrt();
    let half = Dd::of(0.5);
    Some(std::array::from_fn(|j| if j == k { root.mul(half) } else { rhs[j].div(root.add(root)) }))
}

/// `quaternion_from_rotation` and `_select` against their proven bounds, on rotation matrices
/// (of random unit quaternions, rounded to `T`) and on arbitrary matrices with entries in
/// [−1, 1], where pivots can be small: the bound holds for the branch taken, against that branch
/// evaluated exactly at the matrix as given. The branch taken is not observable, so the result
/// must lie within the bound of some branch whose exact pivot is at least the proven lower bound
/// (≥ 0.999999); the test fails if it lies within none.
fn pivot_errors_lie_within_the_proven_bounds<T: Float>(seed: u64) {
    let u = T::EPS / 2.0;
    type PivotKernel<T> = fn([[T; 3]; 3]) -> [T; 4];
    let kernels: [(&str, PivotKernel<T>); 2] = [
        ("quaternion_from_rotation", kernels::quaternion_from_rotation),
        ("quaternion_from_rotation_select", kernels::quaternion_from_rotation_select),
    ];
    for (name, kernel) in kernels {
        let bound = proven_bounds(name);
        let mut rng = Rng::new(seed);
        let (mut worst, mut worst_u) = (0.0f64, 0.0f64);
        for i in 0..N_RANDOM {
            let m: [[T; 3]; 3] = if i % 2 == 0 {
                let [w, x, y, z] = rng.unit_quat();
                let r = UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z)).to_rotation_matrix();
                std::array::from_fn(|a| std::array::from_fn(|b| T::of(r[(a, b)])))
            } else {
                std::array::from_fn(|_| std::array::from_fn(|_| T::of(rng.range(-1.0, 1.0))))
            };
            let m64: [[f64; 3]; 3] = m.map(|row| row.map(Into::into));
            let got: [f64; 4] = kernel(m).map(Into::into);
            let (best, best_u) = (0..4)
                .filter_map(|k| shepperd_branch(m64, k).filter(|_| pivot_at_least(m64, k, 0.999_999)))
                .map(|want| {
                    let e: Vec<f64> = (0..4).map(|j| want[j].error(got[j]).abs() / u).collect();
                    ((0..4).map(|j| e[j] / bound[j]).fold(0.0, f64::max), e.into_iter().fold(0.0, f64::max))
                })
                .fold((f64::INFINITY, f64::INFINITY), |a, b| if b.0 < a.0 { b } else { a });
            worst_u = worst_u.max(best_u);
            assert!(
                best <= 1.0,
                "{} {name}: {m64:?} → {got:?} is {best}× the proven bound from every branch",
                T::NAME
            );
            worst = worst.max(best);
        }
        eprintln!(
            "{} {name}: max {worst_u:.2} u (proven ≤ {:?} u); the measured error reaches {:.0}% of a component's proven bound",
            T::NAME,
            bound.iter().cloned().fold(0.0, f64::max),
            100.0 * worst
        );
    }
}

/// Whether branch k's exact pivot t_k is at least `least` (double-double, with a margin far
/// below the gap to the kernel's proven lower bound).
fn pivot_at_least(m: [[f64; 3]; 3], k: usize, least: f64) -> bool {
    let s = [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]][k];
    let t = Dd::of(1.0).add(Dd::of(s[0] * m[0][0])).add(Dd::of(s[1] * m[1][1])).add(Dd::of(s[2] * m[2][2]));
    t.hi >= least - 1e-12
}

#[test]
fn pivot_errors_lie_within_the_proven_bounds_f64() {
    pivot_errors_lie_within_the_proven_bounds::<f64>(0xb0_0f);
}

#[test]
fn pivot_errors_lie_within_the_proven_bounds_f32() {
    pivot_errors_lie_within_the_proven_bounds::<f32>(0xb0_10);
}

/// The proven bounds of the vector-rotation kernels of `core/src/rotate.rs`.
fn proven_rotate_bounds(name: &str) -> Vec<f64> {
    proven_bounds_in("rotate.rs", name)
}

/// `v + q0 t + 𝐪 × t` with `t = 2 (𝐪 × v)` (what `rotate_unit` computes) and
/// `(q0² − 𝐪 • 𝐪) v + 2 q0 (𝐪 × v) + 2 (𝐪 • v) 𝐪` (what `rotate` computes), in double-double.
fn exact_rotations(q: [f64; 4], v: [f64; 3]) -> ([Dd; 3], [Dd; 3]) {
    let [w, x, y, z] = q.map(Dd::of);
    let p = [x, y, z];
    let v = v.map(Dd::of);
    let two = Dd::of(2.0);
    let cross = |a: [Dd; 3], b: [Dd; 3]| {
        [
            a[1].mul(b[2]).sub(a[2].mul(b[1])),
            a[2].mul(b[0]).sub(a[0].mul(b[2])),
            a[0].mul(b[1]).sub(a[1].mul(b[0])),
        ]
    };
    let dot = |a: [Dd; 3], b: [Dd; 3]| a[0].mul(b[0]).add(a[1].mul(b[1])).add(a[2].mul(b[2]));
    let t = cross(p, v).map(|c| two.mul(c));
    let pt = cross(p, t);
    let unit = std::array::from_fn(|i| v[i].add(w.mul(t[i])).add(pt[i]));
    let (s, pv, d) = (w.mul(w).sub(dot(p, p)), cross(p, v), dot(p, v));
    let any = std::array::from_fn(|i| s.mul(v[i]).add(two.mul(w).mul(pv[i])).add(two.mul(d).mul(p[i])));
    (unit, any)
}

fn rotation_errors_lie_within_the_proven_bounds<T: Float>(seed: u64) {
    let u = T::EPS / 2.0;
    let (b_unit, b_any) = (proven_rotate_bounds("rotate_unit"), proven_rotate_bounds("rotate"));
    let mut rng = Rng::new(seed);
    let (mut worst, mut worst_unit, mut worst_any) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..N_RANDOM {
        let mut r = || T::of(rng.range(-1.0, 1.0));
        let q: [T; 4] = [r(), r(), r(), r()];
        let v: [T; 3] = [r(), r(), r()];
        let (unit, any) = exact_rotations(q.map(Into::into), v.map(Into::into));
        let (got_unit, got_any) = (versor::rotate::rotate_unit(q, v), versor::rotate::rotate(q, v));
        for i in 0..3 {
            for (got, want, bound) in [(got_unit[i], unit[i], b_unit[i]), (got_any[i], any[i], b_any[i])] {
                let err = want.error(got.into()).abs() / u;
                assert!(
                    err <= bound,
                    "{}: entry {}: {err} u > the proven {bound} u at {q:?}, {v:?}",
                    T::NAME,
                    i + 1
                );
                worst = worst.max(err / bound);
            }
            worst_unit = worst_unit.max(unit[i].error(got_unit[i].into()).abs() / u);
            worst_any = worst_any.max(any[i].error(got_any[i].into()).abs() / u);
        }
    }
    eprintln!(
        "{} rotate_unit: max {worst_unit:.2} u (proven ≤ {:?} u); rotate: max {worst_any:.2} u (proven ≤ {:?} u); the measured error reaches {:.0}% of an entry's proven bound",
        T::NAME,
        b_unit.iter().cloned().fold(0.0, f64::max),
        b_any.iter().cloned().fold(0.0, f64::max),
        100.0 * worst
    );
}

#[test]
fn rotation_errors_lie_within_the_proven_bounds_f64() {
    rotation_errors_lie_within_the_proven_bounds::<f64>(0xb0_0f);
}

#[test]
fn rotation_errors_lie_within_the_proven_bounds_f32() {
    rotation_errors_lie_within_the_proven_bounds::<f32>(0xb0_10);
}
