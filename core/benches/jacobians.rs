//! Values with their Jacobians on one slice of 1024 random unit quaternions and vectors: each
//! `versor::jacobians` kernel beside the value alone (versor's value-only kernel, and nalgebra's
//! `UnitQuaternion * Vector3` / `to_rotation_matrix` / quaternion product), and beside the same
//! Jacobians by forward-mode dual numbers through the value-only kernel (one pass per input
//! component: what a generic autodiff does). The ratio Jacobian kernel / value alone is the price
//! of the derivatives; the ratio dual / Jacobian kernel what sharing one program saves.
//!
//! Group `f64_1024`. Throughput is in elements: ns/element = time / 1024.
//!
//! Run: `cargo bench -p versor-kernels --bench jacobians`; smoke test: `… -- --test`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use versor::jacobians;

/// a + b ε (ε² = 0), for the autodiff baseline.
#[derive(Clone, Copy)]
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

/// R(q) v and both Jacobians by seven dual passes through `rotate_unit`.
fn rotate_by_duals(q: [f64; 4], v: [f64; 3]) -> ([f64; 3], [[f64; 4]; 3], [[f64; 3]; 3]) {
    let (mut r, mut dq, mut dv) = ([0.0; 3], [[0.0; 4]; 3], [[0.0; 3]; 3]);
    for k in 0..7 {
        let qd: [Dual; 4] = std::array::from_fn(|i| Dual(q[i], if i == k { 1.0 } else { 0.0 }));
        let vd: [Dual; 3] = std::array::from_fn(|i| Dual(v[i], if i + 4 == k { 1.0 } else { 0.0 }));
        let o = versor::rotate::rotate_unit(qd, vd);
        for i in 0..3 {
            r[i] = o[i].0;
            if k < 4 {
                dq[i][k] = o[i].1;
            } else {
                dv[i][k - 4] = o[i].1;
            }
        }
    }
    (r, dq, dv)
}

fn bench(c: &mut Criterion) {
    let n = 1usize << 10;
    let mut s = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        (s.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    };
    let quats: Vec<[f64; 4]> = (0..n)
        .map(|_| {
            let q = [next(), next(), next(), next()];
            let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt().max(1e-3);
            q.map(|c| c / norm)
        })
        .collect();
    let vecs: Vec<[f64; 3]> = (0..n).map(|_| [next(), next(), next()]).collect();
    let na_q: Vec<UnitQuaternion<f64>> = quats
        .iter()
        .map(|q| UnitQuaternion::new_unchecked(Quaternion::new(q[0], q[1], q[2], q[3])))
        .collect();
    let na_v: Vec<Vector3<f64>> = vecs.iter().map(|&v| Vector3::from(v)).collect();

    let mut g = c.benchmark_group(format!("f64_{n}"));
    g.throughput(Throughput::Elements(n as u64))
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2));
    // Outputs go to a slice and the inputs are black-boxed as slices (as in the other benches):
    // a black box per element would dominate kernels of a few nanoseconds.
    macro_rules! over {
        ($name:literal, $a:expr, $b:expr, $out:expr, $f:expr) => {{
            let mut out = $out;
            g.bench_function($name, |bench| {
                bench.iter(|| {
                    for ((o, a), b) in black_box(&mut out).iter_mut().zip(black_box(&$a)).zip(black_box(&$b))
                    {
                        *o = $f(*a, *b);
                    }
                })
            });
            black_box(&out);
        }};
    }
    let rev: Vec<[f64; 4]> = quats.iter().rev().copied().collect();
    let na_rev: Vec<UnitQuaternion<f64>> = na_q.iter().rev().copied().collect();
    let jac3 = vec![([0.0; 3], [[0.0; 4]; 3], [[0.0; 3]; 3]); n];
    over!("rotate_unit_with_jacobians", quats, vecs, jac3.clone(), jacobians::rotate_unit_with_jacobians);
    over!("rotate_unit_value_only", quats, vecs, vec![[0.0; 3]; n], versor::rotate::rotate_unit);
    over!(
        "nalgebra_rotate_value_only",
        na_q,
        na_v,
        vec![Vector3::zeros(); n],
        |q: UnitQuaternion<f64>, v| q * v
    );
    over!("rotate_unit_by_dual_numbers", quats, vecs, jac3.clone(), rotate_by_duals);
    over!("rotate_with_jacobians", quats, vecs, jac3, jacobians::rotate_with_jacobians);
    over!(
        "mul_with_jacobians",
        quats,
        rev,
        vec![([0.0; 4], [[0.0; 4]; 4], [[0.0; 4]; 4]); n],
        jacobians::mul_with_jacobians
    );
    over!("nalgebra_mul_value_only", na_q, na_rev, vec![UnitQuaternion::identity(); n], |a, b| a * b);
    over!(
        "rotation_unit_with_jacobian",
        quats,
        quats,
        vec![([[0.0; 3]; 3], [[[0.0; 3]; 3]; 4]); n],
        |q, _| jacobians::rotation_unit_with_jacobian(q)
    );
    over!("rotation_unit_value_only", quats, quats, vec![[[0.0; 3]; 3]; n], |q, _| {
        versor::kernels::rotation_unit(q)
    });
    over!(
        "nalgebra_rotation_value_only",
        na_q,
        na_q,
        vec![nalgebra::Rotation3::identity(); n],
        |q: UnitQuaternion<f64>, _| q.to_rotation_matrix()
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
