//! The generated kernels: each is a signature under `#[kernel(…)]`, its body written by the macro
//! from verified claims: the three matrix forms from (A.38) of the embedded Annex A, the
//! matrix → quaternion conversion from the branch claims (S.20)–(S.23) of
//! `versor:shepperd` (`engine/derivations/conventions/shepperd.versor`, embedded in the engine),
//! with branches and without. `versor emit` prints these bodies.
//!
//! Convention of all five: Hamilton product, scalar-first quaternions `q = [q0, q1, q2, q3]`
//! (`[w, x, y, z]`), active rotation `x = R x′`, matrices as rows (`m[i][j]` is entry
//! (i+1, j+1)).

use crate::{Real, RealOrd};

/// The rotation matrix (A.38) in its homogeneous form: for any quaternion it returns
/// `|q|² · R`, a rotation scaled by the squared norm.
#[crate::kernel(claim = "(A.38)", form = "homogeneous")]
pub fn rotation_homogeneous<T: Real>(q: [T; 4]) -> [[T; 3]; 3];

/// The rotation matrix of a unit quaternion: (A.38) reduced under the unit norm (A.4), the form
/// Eigen's `toRotationMatrix` and glam's `from_quat` compute. Wrong for non-unit input.
#[crate::kernel(claim = "(A.38)", form = "unit")]
pub fn rotation_unit<T: Real>(q: [T; 4]) -> [[T; 3]; 3];

/// The rotation matrix of any nonzero quaternion: (A.38) divided by `|q|²`, exactly a rotation
/// even when `q` has drifted from unit norm.
#[crate::kernel(claim = "(A.38)", form = "normalised")]
pub fn rotation_normalised<T: Real>(q: [T; 4]) -> [[T; 3]; 3];

/// The unit quaternion `[w, x, y, z]` of a rotation matrix given as rows, by Shepperd's method:
/// the inverse of [`rotation_unit`] up to the sign of `q` (both `q` and `−q` have the matrix).
///
/// Each branch is a claim of `shepperd.versor` proved exactly under its hypotheses — the unit
/// norm (S.9) and that `m` is the rotation matrix of `q` (S.19) — and the kernel evaluates the
/// branch with the largest pivot, which is at least 1 for *every* input matrix (S.24), so it
/// stays accurate at 180° turns and on diagonal matrices, where the trace-only formula fails.
/// The returned quaternion has its pivot (a component of largest magnitude, up to rounding)
/// positive. For a matrix that is a rotation only up to rounding the result is close to its
/// quaternion, with norm close to 1.
#[crate::kernel(
    derivation = "versor:shepperd",
    branches = ["(S.20)", "(S.21)", "(S.22)", "(S.23)"]
)]
pub fn quaternion_from_rotation<T: RealOrd>(m: [[T; 3]; 3]) -> [T; 4];

/// [`quaternion_from_rotation`] without branches: from the same verified claims it computes all
/// four branches and picks each component with selects, by the same comparisons, so the result
/// is the same bit for bit (NaN and ties included). It runs 33 operations on every input where
/// the branching kernel runs at most 21, but a loop over it has no data-dependent branch and
/// vectorises: the SoA batch [`crate::batch::quaternion_from_rotation_soa`] uses it for `f32`.
#[crate::kernel(
    derivation = "versor:shepperd",
    branches = ["(S.20)", "(S.21)", "(S.22)", "(S.23)"],
    form = "select"
)]
pub fn quaternion_from_rotation_select<T: RealOrd>(m: [[T; 3]; 3]) -> [T; 4];
