// A hypothesis stated after the claim, `(L.4) assume q3 = 0`, plays no part in the kernels: at a
// unit q with q3 ≠ 0 they return the first column of R(q), q3 terms included.

#[versor::kernel(derivation = "../../../../tests/ui/pass/later_hypothesis.versor", claim = "(L.2)", form = "unit")]
fn reduced(q: [f64; 4]) -> [f64; 3];

#[versor::kernel(derivation = "../../../../tests/ui/pass/later_hypothesis.versor", claim = "(L.3)", form = "unit")]
fn as_written(q: [f64; 4]) -> [f64; 3];

#[versor::kernel(derivation = "../../../../tests/ui/pass/later_hypothesis.versor", claim = "(L.2)")]
fn homogeneous(q: [f64; 4]) -> [f64; 3];

fn main() {
    // A unit quaternion with q3 = 0.7.
    let q = [0.1f64, 0.5, 0.5, 0.7];
    let [q0, q1, q2, q3] = q;
    let want = [1.0 - 2.0 * (q2 * q2 + q3 * q3), 2.0 * (q1 * q2 + q0 * q3), 2.0 * (q1 * q3 - q0 * q2)];
    for got in [reduced(q), as_written(q), homogeneous(q)] {
        assert!((0..3).all(|i| (got[i] - want[i]).abs() < 1e-12), "{got:?} against {want:?}");
    }
}
