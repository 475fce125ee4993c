// The example of docs/verifying-code.md, verbatim (tests/tests/ui.rs checks that it is).
use versor::verify;

/// The rotation matrix of a unit quaternion `q = [w, x, y, z]`, written by hand.
#[verify(claim = "(A.38)", form = "unit")]
pub fn rotation(q: [f64; 4]) -> [[f64; 3]; 3] {
    let [w, x, y, z] = q;
    let (x2, y2, z2) = (x + x, y + y, z + z);
    let (xx, yy, zz) = (x * x2, y * y2, z * z2);
    let (xy, xz, yz) = (x * y2, x * z2, y * z2);
    let (wx, wy, wz) = (w * x2, w * y2, w * z2);
    [
        [1.0 - (yy + zz), xy - wz, xz + wy],
        [xy + wz, 1.0 - (xx + zz), yz - wx],
        [xz - wy, yz + wx, 1.0 - (xx + yy)],
    ]
}

/// glam's form of the rotated vector, for any quaternion: |q|² times the rotation of `v`.
#[verify(derivation = "versor:rotate-vector", claim = "(RV.2)", form = "homogeneous")]
pub fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let [w, x, y, z] = q;
    let d = x * v[0] + y * v[1] + z * v[2];
    let s = w * w - (x * x + y * y + z * z);
    let c = [y * v[2] - z * v[1], z * v[0] - x * v[2], x * v[1] - y * v[0]];
    [
        s * v[0] + 2.0 * d * x + 2.0 * w * c[0],
        s * v[1] + 2.0 * d * y + 2.0 * w * c[1],
        s * v[2] + 2.0 * d * z + 2.0 * w * c[2],
    ]
}

fn main() {
    let r = rotation([1.0, 0.0, 0.0, 0.0]);
    assert_eq!(r, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    // A quarter turn about z takes x to y.
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let v = rotate([h, 0.0, 0.0, h], [1.0, 0.0, 0.0]);
    assert!((v[0]).abs() < 1e-15 && (v[1] - 1.0).abs() < 1e-15);
}
