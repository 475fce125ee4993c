//! The verification suite lives in `tests/tests/`; this library holds what its files share: the
//! scalar types they run in and one deterministic random stream.

use std::fmt::Debug;

/// `f32` and `f64`, as the numeric tests need them.
pub trait Float: versor::RealOrd + nalgebra::RealField + Copy + Into<f64> + Debug {
    const NAME: &'static str;
    /// Machine epsilon, as `f64`.
    const EPS: f64;
    /// `v` rounded to this type.
    fn of(v: f64) -> Self;
}

impl Float for f32 {
    const NAME: &'static str = "f32";
    const EPS: f64 = f32::EPSILON as f64;
    fn of(v: f64) -> Self {
        v as f32
    }
}

impl Float for f64 {
    const NAME: &'static str = "f64";
    const EPS: f64 = f64::EPSILON;
    fn of(v: f64) -> Self {
        v
    }
}

/// The xorshift64* generator (Vigna), deterministic and dependency-free: every test that uses
/// it sees the same data on every run, so its measured maxima are reproducible.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed | 1)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    /// A unit quaternion `[w, x, y, z]`, uniform on the sphere: a random 4-vector with squared
    /// norm in [0.01, 1] (rejection keeps the direction uniform), divided by its norm.
    pub fn unit_quat(&mut self) -> [f64; 4] {
        loop {
            let q = [(); 4].map(|_| self.range(-1.0, 1.0));
            let n2: f64 = q.iter().map(|c| c * c).sum();
            if (0.01..=1.0).contains(&n2) {
                let n = n2.sqrt();
                return q.map(|c| c / n);
            }
        }
    }
    /// A non-unit quaternion: a unit quaternion scaled by a random factor in [0.1, 10).
    pub fn scaled_quat(&mut self) -> [f64; 4] {
        let s = self.range(0.1, 10.0);
        self.unit_quat().map(|c| c * s)
    }
}
