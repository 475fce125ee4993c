//! The kernels on the types of nalgebra, glam and mint, both ways: quaternion → matrix, matrix →
//! quaternion, quaternion and vector → vector, angles → quaternion or matrix and back, one at a
//! time or over slices.
//!
//! The kernels take and return plain arrays in one convention (scalar-first `[w, x, y, z]`,
//! matrices as rows). The libraries do not agree with it or with each other: glam and nalgebra
//! store quaternions scalar last, glam's matrices are column-major, mint has both row and column
//! matrices. Each type's layout is written once here, in its implementation of [`QuatLike`],
//! [`Mat3Like`] or [`Vec3Like`], and tested against the library's own conversions
//! (`tests/tests/interop.rs`: glam's `Mat3::from_quat`, nalgebra's
//! `UnitQuaternion::to_rotation_matrix`, the libraries' mint conversions), so feeding the
//! result of one to the other cannot transpose the matrix.
//!
//! | feature | quaternions | matrices | vectors |
//! |---|---|---|---|
//! | (always) | [`Wxyz`], [`Xyzw`] | `[[T; 3]; 3]` (rows), [`Rows`], [`Cols`] | `[T; 3]` |
//! | `nalgebra` | `UnitQuaternion<T>`, `Quaternion<T>` | `Rotation3<T>`, `Matrix3<T>` | `Vector3<T>` |
//! | `glam` | `Quat`, `DQuat` | `Mat3`, `Mat3A`, `DMat3` | `Vec3`, `Vec3A`, `DVec3` |
//! | `mint` | `mint::Quaternion<T>` | `mint::RowMatrix3<T>`, `mint::ColumnMatrix3<T>` | `mint::Vector3<T>` |
//!
//! ```
//! use versor::convert::{self, Cols, Xyzw};
//!
//! // A quaternion stored scalar last (as glam's `Quat::to_array()` gives it): 90° about z.
//! let h = core::f32::consts::FRAC_1_SQRT_2;
//! let q = Xyzw([0.0, 0.0, h, h]);
//! let Cols(c) = convert::rotation(q);
//! assert!((c[0][1] - 1.0).abs() < 1e-6); // column 0 is R·x = y
//! let back: Xyzw<f32> = convert::quaternion_from_rotation(Cols(c));
//! assert!(back.0.iter().zip(&q.0).all(|(a, b)| (a - b).abs() < 1e-6));
//! ```
//!
//! Conversions *into* a unit-quaternion or rotation type (nalgebra's `UnitQuaternion` and
//! `Rotation3`) do not renormalise: they wrap the kernel's result, which for a rotation matrix
//! (or a unit quaternion) is one up to rounding.

use crate::batch::LengthMismatch;
use crate::{Real, RealOrd, RealTrig, angles, kernels, rotate, transpose};

/// A quaternion type: how its components map to the kernels' scalar-first `[w, x, y, z]`.
pub trait QuatLike: Copy {
    /// The scalar type.
    type Scalar: Real;
    /// The components, scalar first.
    fn to_wxyz(self) -> [Self::Scalar; 4];
    /// The quaternion of the components `[w, x, y, z]`, as they are (no normalisation).
    fn from_wxyz(q: [Self::Scalar; 4]) -> Self;
}

/// A 3 × 3 matrix type: how its entries map to the kernels' rows (`m[i][j]` is entry
/// (i+1, j+1)).
pub trait Mat3Like: Copy {
    /// The scalar type.
    type Scalar: Real;
    /// The entries as rows.
    fn to_row_arrays(self) -> [[Self::Scalar; 3]; 3];
    /// The matrix whose rows are `m`.
    fn from_row_arrays(m: [[Self::Scalar; 3]; 3]) -> Self;
}

/// A 3-vector type.
pub trait Vec3Like: Copy {
    /// The scalar type.
    type Scalar: Real;
    /// The components `[x, y, z]`.
    fn to_xyz(self) -> [Self::Scalar; 3];
    /// The vector `[x, y, z]`.
    fn from_xyz(v: [Self::Scalar; 3]) -> Self;
}

/// A quaternion as an array stored scalar first, `[w, x, y, z]` (the kernels' order, Eigen's
/// constructor order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wxyz<T>(pub [T; 4]);

/// A quaternion as an array stored scalar last, `[x, y, z, w]` (the storage order of nalgebra,
/// glam, ROS and scipy).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Xyzw<T>(pub [T; 4]);

/// A matrix as an array of rows: `Rows(m)`, `m[i][j]` is entry (i+1, j+1). The same as a bare
/// `[[T; 3]; 3]`, with the layout in the type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rows<T>(pub [[T; 3]; 3]);

/// A matrix as an array of columns: `Cols(m)`, `m[j][i]` is entry (i+1, j+1) — the layout of
/// glam's `from_cols_array_2d`, OpenGL, Vulkan and WGSL.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cols<T>(pub [[T; 3]; 3]);

impl<T: Real> QuatLike for Wxyz<T> {
    type Scalar = T;
    #[inline(always)]
    fn to_wxyz(self) -> [T; 4] {
        self.0
    }
    #[inline(always)]
    fn from_wxyz(q: [T; 4]) -> Self {
        Wxyz(q)
    }
}

impl<T: Real> QuatLike for Xyzw<T> {
    type Scalar = T;
    #[inline(always)]
    fn to_wxyz(self) -> [T; 4] {
        let [x, y, z, w] = self.0;
        [w, x, y, z]
    }
    #[inline(always)]
    fn from_wxyz([w, x, y, z]: [T; 4]) -> Self {
        Xyzw([x, y, z, w])
    }
}

/// A bare array of arrays is rows, as everywhere in this crate.
impl<T: Real> Mat3Like for [[T; 3]; 3] {
    type Scalar = T;
    #[inline(always)]
    fn to_row_arrays(self) -> [[T; 3]; 3] {
        self
    }
    #[inline(always)]
    fn from_row_arrays(m: [[T; 3]; 3]) -> Self {
        m
    }
}

impl<T: Real> Mat3Like for Rows<T> {
    type Scalar = T;
    #[inline(always)]
    fn to_row_arrays(self) -> [[T; 3]; 3] {
        self.0
    }
    #[inline(always)]
    fn from_row_arrays(m: [[T; 3]; 3]) -> Self {
        Rows(m)
    }
}

impl<T: Real> Mat3Like for Cols<T> {
    type Scalar = T;
    #[inline(always)]
    fn to_row_arrays(self) -> [[T; 3]; 3] {
        transpose(self.0)
    }
    #[inline(always)]
    fn from_row_arrays(m: [[T; 3]; 3]) -> Self {
        Cols(transpose(m))
    }
}

impl<T: Real> Vec3Like for [T; 3] {
    type Scalar = T;
    #[inline(always)]
    fn to_xyz(self) -> [T; 3] {
        self
    }
    #[inline(always)]
    fn from_xyz(v: [T; 3]) -> Self {
        v
    }
}

/// The rotation matrix of a **unit** quaternion ([`kernels::rotation_unit`]); wrong for non-unit
/// input.
#[inline]
pub fn rotation<Q: QuatLike, M: Mat3Like<Scalar = Q::Scalar>>(q: Q) -> M {
    M::from_row_arrays(kernels::rotation_unit(q.to_wxyz()))
}

/// The rotation matrix of any nonzero quaternion, `R(q) / |q|²`
/// ([`kernels::rotation_normalised`]).
#[inline]
pub fn rotation_normalised<Q: QuatLike, M: Mat3Like<Scalar = Q::Scalar>>(q: Q) -> M {
    M::from_row_arrays(kernels::rotation_normalised(q.to_wxyz()))
}

/// `|q|² · R(q)` for any quaternion ([`kernels::rotation_homogeneous`]).
#[inline]
pub fn rotation_homogeneous<Q: QuatLike, M: Mat3Like<Scalar = Q::Scalar>>(q: Q) -> M {
    M::from_row_arrays(kernels::rotation_homogeneous(q.to_wxyz()))
}

/// The unit quaternion of a rotation matrix by Shepperd's method
/// ([`kernels::quaternion_from_rotation`]): of ±q, the one whose largest component is positive.
#[inline]
pub fn quaternion_from_rotation<M: Mat3Like, Q: QuatLike<Scalar = M::Scalar>>(m: M) -> Q
where
    M::Scalar: RealOrd,
{
    Q::from_wxyz(kernels::quaternion_from_rotation(m.to_row_arrays()))
}

/// `v` rotated by the **unit** quaternion `q`, without forming the matrix
/// ([`rotate::rotate_unit`]); wrong for non-unit input.
#[inline]
pub fn rotate_unit<Q: QuatLike, V: Vec3Like<Scalar = Q::Scalar>>(q: Q, v: V) -> V {
    V::from_xyz(rotate::rotate_unit(q.to_wxyz(), v.to_xyz()))
}

/// `vec(q ∘ (0, v) ∘ q̄)` for any quaternion: `|q|²` times `v` rotated by `q / |q|`
/// ([`rotate::rotate`]).
#[inline]
pub fn rotate<Q: QuatLike, V: Vec3Like<Scalar = Q::Scalar>>(q: Q, v: V) -> V {
    V::from_xyz(rotate::rotate(q.to_wxyz(), v.to_xyz()))
}

/// The quaternion of roll-pitch-yaw (ZYX) angles in radians ([`angles::euler_zyx_to_quaternion`]):
/// `let q: glam::Quat = convert::quaternion_from_euler_zyx(roll, pitch, yaw)` is glam's
/// `Quat::from_euler(EulerRot::ZYX, yaw, pitch, roll)` (glam takes yaw first).
#[inline]
pub fn quaternion_from_euler_zyx<Q: QuatLike>(roll: Q::Scalar, pitch: Q::Scalar, yaw: Q::Scalar) -> Q
where
    Q::Scalar: RealTrig,
{
    Q::from_wxyz(angles::euler_zyx_to_quaternion(roll, pitch, yaw))
}

/// The matrix `Rz(yaw) Ry(pitch) Rx(roll)` of roll-pitch-yaw angles in radians
/// ([`angles::rotation_from_euler_zyx`]), in any matrix type.
#[inline]
pub fn rotation_from_euler_zyx<M: Mat3Like>(roll: M::Scalar, pitch: M::Scalar, yaw: M::Scalar) -> M
where
    M::Scalar: RealTrig,
{
    M::from_row_arrays(angles::rotation_from_euler_zyx(roll, pitch, yaw))
}

/// The roll, pitch and yaw (ZYX, radians) of a unit quaternion ([`angles::quaternion_to_euler_zyx`]).
#[inline]
pub fn euler_zyx<Q: QuatLike>(q: Q) -> [Q::Scalar; 3]
where
    Q::Scalar: RealTrig,
{
    angles::quaternion_to_euler_zyx(q.to_wxyz())
}

/// The quaternion of the rotation by `angle` (radians) about `axis` ([`angles::axis_angle_to_quaternion`];
/// a unit quaternion when `axis` is a unit vector, which nothing checks): glam's
/// `Quat::from_axis_angle(axis, angle)`.
#[inline]
pub fn quaternion_from_axis_angle<V: Vec3Like, Q: QuatLike<Scalar = V::Scalar>>(
    axis: V,
    angle: V::Scalar,
) -> Q
where
    V::Scalar: RealTrig,
{
    Q::from_wxyz(angles::axis_angle_to_quaternion(axis.to_xyz(), angle))
}

/// The matrix of the rotation by `angle` (radians) about the **unit** `axis`
/// ([`angles::rotation_from_axis_angle`]; wrong for a non-unit axis): glam's
/// `Mat3::from_axis_angle(axis, angle)`.
#[inline]
pub fn rotation_from_axis_angle<V: Vec3Like, M: Mat3Like<Scalar = V::Scalar>>(axis: V, angle: V::Scalar) -> M
where
    V::Scalar: RealTrig,
{
    M::from_row_arrays(angles::rotation_from_axis_angle(axis.to_xyz(), angle))
}

#[inline(always)]
fn each<A: Copy, B>(input: &[A], out: &mut [B], f: impl Fn(A) -> B) -> Result<(), LengthMismatch> {
    if input.len() != out.len() {
        return Err(LengthMismatch { expected: input.len(), found: out.len() });
    }
    for (o, &i) in out.iter_mut().zip(input) {
        *o = f(i);
    }
    Ok(())
}

/// [`rotation`] over a slice: `out[e]` is the rotation matrix of the unit quaternion `q[e]`,
/// bit for bit what the kernel gives one at a time.
///
/// # Errors
/// [`LengthMismatch`] if `q.len() != out.len()`; nothing is written then.
pub fn rotation_slice<Q: QuatLike, M: Mat3Like<Scalar = Q::Scalar>>(
    q: &[Q],
    out: &mut [M],
) -> Result<(), LengthMismatch> {
    each(q, out, rotation)
}

/// [`rotation_normalised`] over a slice.
///
/// # Errors
/// [`LengthMismatch`] if `q.len() != out.len()`; nothing is written then.
pub fn rotation_normalised_slice<Q: QuatLike, M: Mat3Like<Scalar = Q::Scalar>>(
    q: &[Q],
    out: &mut [M],
) -> Result<(), LengthMismatch> {
    each(q, out, rotation_normalised)
}

/// [`rotation_homogeneous`] over a slice.
///
/// # Errors
/// [`LengthMismatch`] if `q.len() != out.len()`; nothing is written then.
pub fn rotation_homogeneous_slice<Q: QuatLike, M: Mat3Like<Scalar = Q::Scalar>>(
    q: &[Q],
    out: &mut [M],
) -> Result<(), LengthMismatch> {
    each(q, out, rotation_homogeneous)
}

/// [`quaternion_from_rotation`] over a slice.
///
/// # Errors
/// [`LengthMismatch`] if `m.len() != out.len()`; nothing is written then.
pub fn quaternion_from_rotation_slice<M: Mat3Like, Q: QuatLike<Scalar = M::Scalar>>(
    m: &[M],
    out: &mut [Q],
) -> Result<(), LengthMismatch>
where
    M::Scalar: RealOrd,
{
    each(m, out, quaternion_from_rotation)
}

/// [`rotate_unit`] over slices: `out[e]` is `v[e]` rotated by the unit quaternion `q[e]`.
///
/// # Errors
/// [`LengthMismatch`] unless `q`, `v` and `out` have the same length (`expected` is `q.len()`);
/// nothing is written then.
pub fn rotate_unit_slice<Q: QuatLike, V: Vec3Like<Scalar = Q::Scalar>>(
    q: &[Q],
    v: &[V],
    out: &mut [V],
) -> Result<(), LengthMismatch> {
    each2(q, v, out, rotate_unit)
}

/// [`rotate()`] over slices: `out[e]` is `vec(q[e] ∘ (0, v[e]) ∘ q̄[e])`.
///
/// # Errors
/// [`LengthMismatch`] unless `q`, `v` and `out` have the same length (`expected` is `q.len()`);
/// nothing is written then.
pub fn rotate_slice<Q: QuatLike, V: Vec3Like<Scalar = Q::Scalar>>(
    q: &[Q],
    v: &[V],
    out: &mut [V],
) -> Result<(), LengthMismatch> {
    each2(q, v, out, rotate)
}

#[inline(always)]
fn each2<A: Copy, B: Copy, C>(
    a: &[A],
    b: &[B],
    out: &mut [C],
    f: impl Fn(A, B) -> C,
) -> Result<(), LengthMismatch> {
    for n in [b.len(), out.len()] {
        if n != a.len() {
            return Err(LengthMismatch { expected: a.len(), found: n });
        }
    }
    for ((o, &ai), &bi) in out.iter_mut().zip(a).zip(b) {
        *o = f(ai, bi);
    }
    Ok(())
}

#[cfg(feature = "nalgebra")]
#[cfg_attr(docsrs, doc(cfg(feature = "nalgebra")))]
mod with_nalgebra {
    use nalgebra::{Matrix3, Quaternion, RealField, Rotation3, UnitQuaternion, Vector3};

    use super::{Mat3Like, QuatLike, Vec3Like};

    /// nalgebra stores `[i, j, k, w]`; `Quaternion::new` takes `(w, i, j, k)`.
    impl<T: RealField + Copy> QuatLike for Quaternion<T> {
        type Scalar = T;
        #[inline(always)]
        fn to_wxyz(self) -> [T; 4] {
            [self.w, self.i, self.j, self.k]
        }
        #[inline(always)]
        fn from_wxyz([w, x, y, z]: [T; 4]) -> Self {
            Quaternion::new(w, x, y, z)
        }
    }

    /// `from_wxyz` wraps the components without normalising them (`new_unchecked`).
    impl<T: RealField + Copy> QuatLike for UnitQuaternion<T> {
        type Scalar = T;
        #[inline(always)]
        fn to_wxyz(self) -> [T; 4] {
            self.into_inner().to_wxyz()
        }
        #[inline(always)]
        fn from_wxyz(q: [T; 4]) -> Self {
            UnitQuaternion::new_unchecked(Quaternion::from_wxyz(q))
        }
    }

    /// `m[(i, j)]` is entry (i+1, j+1), whatever nalgebra's column-major storage.
    impl<T: RealField + Copy> Mat3Like for Matrix3<T> {
        type Scalar = T;
        #[inline(always)]
        fn to_row_arrays(self) -> [[T; 3]; 3] {
            core::array::from_fn(|i| core::array::from_fn(|j| self[(i, j)]))
        }
        #[inline(always)]
        fn from_row_arrays(m: [[T; 3]; 3]) -> Self {
            Matrix3::new(m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2])
        }
    }

    /// `from_row_arrays` wraps the matrix without checking it (`from_matrix_unchecked`).
    impl<T: RealField + Copy> Mat3Like for Rotation3<T> {
        type Scalar = T;
        #[inline(always)]
        fn to_row_arrays(self) -> [[T; 3]; 3] {
            self.into_inner().to_row_arrays()
        }
        #[inline(always)]
        fn from_row_arrays(m: [[T; 3]; 3]) -> Self {
            Rotation3::from_matrix_unchecked(<Matrix3<T> as Mat3Like>::from_row_arrays(m))
        }
    }

    impl<T: RealField + Copy> Vec3Like for Vector3<T> {
        type Scalar = T;
        #[inline(always)]
        fn to_xyz(self) -> [T; 3] {
            [self.x, self.y, self.z]
        }
        #[inline(always)]
        fn from_xyz([x, y, z]: [T; 3]) -> Self {
            Vector3::new(x, y, z)
        }
    }
}

#[cfg(feature = "glam")]
#[cfg_attr(docsrs, doc(cfg(feature = "glam")))]
mod with_glam {
    use glam::{DMat3, DQuat, DVec3, Mat3, Mat3A, Quat, Vec3, Vec3A};

    use super::{Mat3Like, QuatLike, Vec3Like};

    /// glam's quaternions store `[x, y, z, w]`; its matrices are column-major
    /// (`from_cols_array_2d`), so rows in and out go through the transpose.
    macro_rules! glam_impls {
        ($t:ty, $quat:ty, [$($mat:ty),*], [$($vec:ty),*]) => {
            impl QuatLike for $quat {
                type Scalar = $t;
                #[inline(always)]
                fn to_wxyz(self) -> [$t; 4] {
                    [self.w, self.x, self.y, self.z]
                }
                #[inline(always)]
                fn from_wxyz([w, x, y, z]: [$t; 4]) -> Self {
                    <$quat>::from_xyzw(x, y, z, w)
                }
            }
            $(
                impl Mat3Like for $mat {
                    type Scalar = $t;
                    #[inline(always)]
                    fn to_row_arrays(self) -> [[$t; 3]; 3] {
                        self.transpose().to_cols_array_2d()
                    }
                    #[inline(always)]
                    fn from_row_arrays(m: [[$t; 3]; 3]) -> Self {
                        <$mat>::from_cols_array_2d(&m).transpose()
                    }
                }
            )*
            $(
                impl Vec3Like for $vec {
                    type Scalar = $t;
                    #[inline(always)]
                    fn to_xyz(self) -> [$t; 3] {
                        self.to_array()
                    }
                    #[inline(always)]
                    fn from_xyz(v: [$t; 3]) -> Self {
                        <$vec>::from_array(v)
                    }
                }
            )*
        };
    }

    glam_impls!(f32, Quat, [Mat3, Mat3A], [Vec3, Vec3A]);
    glam_impls!(f64, DQuat, [DMat3], [DVec3]);
}

#[cfg(feature = "mint")]
#[cfg_attr(docsrs, doc(cfg(feature = "mint")))]
mod with_mint {
    use mint::{ColumnMatrix3, Quaternion, RowMatrix3, Vector3};

    use super::{Mat3Like, QuatLike, Vec3Like};
    use crate::{Real, transpose};

    fn arr<T: Copy>(v: Vector3<T>) -> [T; 3] {
        [v.x, v.y, v.z]
    }

    fn vec<T>([x, y, z]: [T; 3]) -> Vector3<T> {
        Vector3 { x, y, z }
    }

    /// `s` is the scalar part, `v` the vector part.
    impl<T: Real> QuatLike for Quaternion<T> {
        type Scalar = T;
        #[inline(always)]
        fn to_wxyz(self) -> [T; 4] {
            [self.s, self.v.x, self.v.y, self.v.z]
        }
        #[inline(always)]
        fn from_wxyz([w, x, y, z]: [T; 4]) -> Self {
            Quaternion { s: w, v: Vector3 { x, y, z } }
        }
    }

    /// Fields `x`, `y`, `z` are the rows.
    impl<T: Real> Mat3Like for RowMatrix3<T> {
        type Scalar = T;
        #[inline(always)]
        fn to_row_arrays(self) -> [[T; 3]; 3] {
            [arr(self.x), arr(self.y), arr(self.z)]
        }
        #[inline(always)]
        fn from_row_arrays([x, y, z]: [[T; 3]; 3]) -> Self {
            RowMatrix3 { x: vec(x), y: vec(y), z: vec(z) }
        }
    }

    /// Fields `x`, `y`, `z` are the columns.
    impl<T: Real> Mat3Like for ColumnMatrix3<T> {
        type Scalar = T;
        #[inline(always)]
        fn to_row_arrays(self) -> [[T; 3]; 3] {
            transpose([arr(self.x), arr(self.y), arr(self.z)])
        }
        #[inline(always)]
        fn from_row_arrays(m: [[T; 3]; 3]) -> Self {
            let [x, y, z] = transpose(m);
            ColumnMatrix3 { x: vec(x), y: vec(y), z: vec(z) }
        }
    }

    impl<T: Real> Vec3Like for Vector3<T> {
        type Scalar = T;
        #[inline(always)]
        fn to_xyz(self) -> [T; 3] {
            arr(self)
        }
        #[inline(always)]
        fn from_xyz(v: [T; 3]) -> Self {
            vec(v)
        }
    }
}
