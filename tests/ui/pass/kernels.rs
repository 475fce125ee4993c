// Every form of (A.38) from the embedded annex, for f32 and for a generic `T: versor::Real`, and
// a column-major `[f64; 9]`; checked at q = (½, ½, ½, ½), the rotation by 120° about (1, 1, 1),
// and at 2q, where the three forms differ; and the pivoting matrix → quaternion kernel back.

#[versor::kernel(claim = "(A.38)", form = "homogeneous")]
fn homogeneous_f32(q: [f32; 4]) -> [[f32; 3]; 3];

#[versor::kernel(claim = "(A.38)", form = "unit")]
fn unit_f32(q: [f32; 4]) -> [[f32; 3]; 3];

#[versor::kernel(claim = "(A.38)", form = "normalised")]
fn normalised_f32(q: [f32; 4]) -> [[f32; 3]; 3];

#[versor::kernel(claim = "(A.38)", form = "homogeneous")]
fn homogeneous<T: versor::Real>(q: [T; 4]) -> [[T; 3]; 3];

#[versor::kernel(claim = "(A.38)", form = "unit")]
fn unit<T: versor::Real>(q: [T; 4]) -> [[T; 3]; 3];

#[versor::kernel(claim = "(A.38)", form = "normalised")]
fn normalised<T: versor::Real>(q: [T; 4]) -> [[T; 3]; 3];

#[versor::kernel(claim = "(A.38)", form = "unit", layout = "column-major")]
fn unit_columns(q: [f64; 4]) -> [f64; 9];

// The pivoting matrix → quaternion kernel, for f32 (the trait for √ is named by path).
#[versor::kernel(
    derivation = "../../../../engine/derivations/conventions/shepperd.versor",
    branches = ["(S.20)", "(S.21)", "(S.22)", "(S.23)"]
)]
fn from_rotation_f32(m: [[f32; 3]; 3]) -> [f32; 4];

/// `m` equals `k · want`, entry by entry.
fn rows_are(m: [[f64; 3]; 3], k: f64, want: [[f64; 3]; 3]) -> bool {
    (0..3).all(|i| (0..3).all(|j| (m[i][j] - k * want[i][j]).abs() < 1e-6))
}

fn widen(m: [[f32; 3]; 3]) -> [[f64; 3]; 3] {
    m.map(|r| r.map(f64::from))
}

fn main() {
    // x ↦ y ↦ z ↦ x.
    let r = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let q = [0.5, 0.5, 0.5, 0.5];
    let q32 = [0.5f32; 4];

    // A unit quaternion: all three forms are R.
    assert!(rows_are(homogeneous(q), 1.0, r));
    assert!(rows_are(unit(q), 1.0, r));
    assert!(rows_are(normalised(q), 1.0, r));
    assert!(rows_are(widen(homogeneous_f32(q32)), 1.0, r));
    assert!(rows_are(widen(unit_f32(q32)), 1.0, r));
    assert!(rows_are(widen(normalised_f32(q32)), 1.0, r));
    assert!(rows_are(widen(homogeneous::<f32>(q32)), 1.0, r));
    assert!(rows_are(widen(unit::<f32>(q32)), 1.0, r));
    assert!(rows_are(widen(normalised::<f32>(q32)), 1.0, r));

    // Column-major: m[3*j + i] is entry (i+1, j+1).
    let c = unit_columns(q);
    assert!((0..3).all(|i| (0..3).all(|j| (c[3 * j + i] - r[i][j]).abs() < 1e-12)));

    // |2q|² = 4: the homogeneous form is 4R, the normalised one R, and the unit form, reduced
    // under q0² + q1² + q2² + q3² = 1, has the diagonal 1 − 2(q2² + q3²) = −3 of Eigen and glam.
    let q2 = [1.0, 1.0, 1.0, 1.0];
    let unit_at_2q = [[-3.0, 0.0, 4.0], [4.0, -3.0, 0.0], [0.0, 4.0, -3.0]];
    assert!(rows_are(homogeneous(q2), 4.0, r));
    assert!(rows_are(normalised(q2), 1.0, r));
    assert!(rows_are(unit(q2), 1.0, unit_at_2q));
    assert!(rows_are(widen(homogeneous_f32([1.0; 4])), 4.0, r));
    assert!(rows_are(widen(normalised_f32([1.0; 4])), 1.0, r));
    assert!(rows_are(widen(unit_f32([1.0; 4])), 1.0, unit_at_2q));

    // Back from the matrix: q, with its pivot (all four are ½ here) positive.
    let r32 = r.map(|row| row.map(|x| x as f32));
    assert_eq!(from_rotation_f32(r32), q32);
}
