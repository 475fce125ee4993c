// The README's macro examples, verbatim (tests/tests/ui.rs checks that each ```rust block of
// the README is in this file), compiled as a user's crate compiles them. `math/rotation.versor`
// is tests/ui/pass/math/rotation.versor, which ui.rs copies beside trybuild's crate manifest.

// Cargo.toml: versor-kernels = "0.1" (its library is `versor`)
use versor::Real;

/// The rotation matrix of a unit quaternion, scalar first.
#[versor::kernel(claim = "(A.38)", form = "unit")]
pub fn rotation<T: Real>(q: [T; 4]) -> [[T; 3]; 3];

/// The same from your own derivation file, column-major for a GPU buffer.
#[versor::kernel(derivation = "math/rotation.versor", claim = "(R.3)", form = "unit", layout = "column-major")]
pub fn rotation_cm(q: [f32; 4]) -> [f32; 9];

use versor::RealOrd; // Real + comparisons + sqrt

/// `m` binds the derivation's matrix `M` (Rust parameters are lower case).
#[versor::kernel(
    derivation = "versor:shepperd",
    branches = ["(S.20)", "(S.21)", "(S.22)", "(S.23)"]
)]
pub fn quaternion_from_rotation<T: RealOrd>(m: [[T; 3]; 3]) -> [T; 4];

#[versor::kernel(
    derivation = "versor:jacobians",
    claim = "(JA.20)",
    form = "unit",
    jacobian = [q = "(JA.21)", v = "(JA.22)"]
)]
pub fn rotate_unit_with_jacobians<T: Real>(q: [T; 4], v: [T; 3]) -> ([T; 3], [[T; 4]; 3], [[T; 3]; 3]);

fn main() {
    // ∂/∂v of the rotated vector is the rotation matrix; at q = 1, ∂/∂q0 is 2 (𝐪 × v) = 0.
    let (r, dq, dv) = rotate_unit_with_jacobians([1.0f64, 0.0, 0.0, 0.0], [1.0, 2.0, 3.0]);
    assert_eq!((r, dv), ([1.0, 2.0, 3.0], [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]));
    assert_eq!([dq[0][0], dq[1][0], dq[2][0]], [0.0; 3]);
    // q = (½, ½, ½, ½): the rotation by 120° about (1, 1, 1), x ↦ y ↦ z ↦ x.
    let r = rotation([0.5f64; 4]);
    assert_eq!(r, [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    let c = rotation_cm([0.5f32; 4]);
    assert_eq!(c, [0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0]);
    assert_eq!(quaternion_from_rotation(r), [0.5; 4]);
}
