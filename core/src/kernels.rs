//! The generated kernels: each is a signature under `#[kernel(…)]`, its body written by the macro
//! from the verified claim (A.38) of the embedded Annex A. `versor emit` prints these bodies.
//!
//! Convention of all three: Hamilton product, scalar-first input `q = [q0, q1, q2, q3]`
//! (`[w, x, y, z]`), active rotation `x = R x′`, output as rows (`m[i][j]` is entry (i+1, j+1)).

use crate::Real;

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
