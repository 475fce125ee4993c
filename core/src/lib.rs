//! # versor
//!
//! Quaternion → rotation-matrix kernels that were **verified while this crate compiled**: the
//! `#[kernel]` macro replays the derivation of Annex A (DRDC-S TR 2005-228), checks that the
//! claim it builds from holds, expands it into exact polynomials, optimises them into
//! straight-line code and only then emits the function. A derivation that does not verify does
//! not build.
//!
//! ## Conventions
//!
//! Every kernel here uses the annex's conventions, and says so in its documentation:
//! - **Hamilton** product (i² = j² = k² = ijk = −1);
//! - **scalar-first** input `[w, x, y, z]` = `[q0, q1, q2, q3]` — nalgebra *stores* `[i, j, k, w]`
//!   although `Quaternion::new(w, i, j, k)` takes the scalar first, so the plain-array functions
//!   name their order: [`matrix_from_wxyz`], [`matrix_from_xyzw`];
//! - **active** rotation: the matrix maps a point to the rotated point, `x = R x′` (A.5), i.e.
//!   `R x′ = vec(q ∘ (0, x′) ∘ q̄)`.
//!
//! ```
//! use nalgebra::{UnitQuaternion, Vector3};
//!
//! // 90° about z, built by nalgebra; nalgebra stores it as [i, j, k, w].
//! let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
//! let c = q.as_ref().coords; // [i, j, k, w]
//!
//! // The same quaternion, scalar first and scalar last: one matrix.
//! let m1 = versor::matrix_from_wxyz([c[3], c[0], c[1], c[2]]);
//! let m2 = versor::matrix_from_xyzw([c[0], c[1], c[2], c[3]]);
//! assert_eq!(m1, m2);
//!
//! // Active rotation: the x axis goes to the y axis.
//! let x = versor::rotation(&q) * Vector3::x();
//! assert!((x - Vector3::y()).norm() < 1e-15);
//! ```
//!
//! The derivation, every verdict and the errata found in the printed annex are in
//! `docs/derivation.md`; the forms are:
//!
//! | kernel | valid for | cost (mul + add/sub) |
//! |---|---|---|
//! | [`kernels::rotation_homogeneous`] | any q: returns \|q\|²·R | 10 + 16 |
//! | [`kernels::rotation_unit`] | unit q (A.4) | 9 + 15 |
//! | [`kernels::rotation_normalised`] | any q ≠ 0: returns R | 16 + 15, 1 div |
//!
//! The kernels are `no_std`; the `std` feature only serves the `versor` command-line tool.

#![no_std]
#![warn(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

// Lets the generated code name `::versor::Real` inside this crate too.
extern crate self as versor;

pub mod batch;
#[cfg(feature = "cli")]
pub mod docgen;
pub mod kernels;

use core::ops::{Add, Div, Mul, Neg, Sub};

use nalgebra::{Matrix3, Quaternion, RealField, Rotation3, UnitQuaternion};

pub use versor_derive::kernel;

/// The scalars the generic kernels run on: `f32`, `f64`, and nalgebra/simba's SIMD lanes — any
/// `Copy` type implementing simba's `SimdRealField`.
pub trait Real:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// The exact constant `num / den`, rounded once (generated kernels only use small integers).
    fn constant(num: i64, den: i64) -> Self;
}

impl<T: simba::simd::SimdRealField + Copy> Real for T {
    #[inline(always)]
    fn constant(num: i64, den: i64) -> Self {
        T::from_subset(&(num as f64 / den as f64))
    }
}

/// The rotation matrix of a unit quaternion (the unit kernel; nalgebra's storage is read as
/// `[i, j, k, w]`).
#[inline]
pub fn rotation<T: RealField + Copy>(q: &UnitQuaternion<T>) -> Rotation3<T> {
    let c = &q.as_ref().coords;
    Rotation3::from_matrix_unchecked(rows_to_matrix(kernels::rotation_unit([c[3], c[0], c[1], c[2]])))
}

/// The rotation matrix of any nonzero quaternion, `R(q) / |q|²` (the normalised kernel): exact
/// for quaternions that drifted from unit norm.
#[inline]
pub fn rotation_of_any<T: RealField + Copy>(q: &Quaternion<T>) -> Matrix3<T> {
    let c = &q.coords;
    rows_to_matrix(kernels::rotation_normalised([c[3], c[0], c[1], c[2]]))
}

/// `|q|² · R(q)`, the homogeneous form (A.38) as printed, for any quaternion.
#[inline]
pub fn rotation_homogeneous<T: RealField + Copy>(q: &Quaternion<T>) -> Matrix3<T> {
    let c = &q.coords;
    rows_to_matrix(kernels::rotation_homogeneous([c[3], c[0], c[1], c[2]]))
}

/// The rotation matrix, as rows, of a unit quaternion given scalar first: `[w, x, y, z]`.
#[inline]
pub fn matrix_from_wxyz<T: Real>(q: [T; 4]) -> [[T; 3]; 3] {
    kernels::rotation_unit(q)
}

/// The rotation matrix, as rows, of a unit quaternion given scalar last: `[x, y, z, w]` (the
/// storage order of nalgebra, glam, ROS and scipy).
#[inline]
pub fn matrix_from_xyzw<T: Real>(q: [T; 4]) -> [[T; 3]; 3] {
    let [x, y, z, w] = q;
    kernels::rotation_unit([w, x, y, z])
}

#[inline]
fn rows_to_matrix<T: RealField + Copy>(m: [[T; 3]; 3]) -> Matrix3<T> {
    Matrix3::new(m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2])
}
