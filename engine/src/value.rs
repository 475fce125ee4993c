//! Values of typed expressions: scalars, 3-vectors, row vectors, quaternions and 3×3 matrices
//! whose entries are exact polynomials over one common polynomial denominator.
//!
//! Keeping one denominator per value (usually 1) makes the inverse `q⁻¹ = q̄ / |q|²` and division
//! by scalars exact without rational-function normalisation: a claim `a/d = b/e` is checked as the
//! polynomial identity `a·e − b·d = 0`, valid where `d, e ≠ 0` (reported as side conditions).

use std::fmt;

use crate::algebra::{LimitExceeded, Poly, Rational};

/// The kind of a value, with its size. Vectors are columns; a transposed vector is a
/// [`Shape::Row`]. A matrix has at least two rows and two columns: a product or literal with one
/// row is a row vector, with one column a vector, with one entry a scalar ([`Shape::of_dims`]).
/// A quaternion is never a 4-vector: `col(q)` converts it explicitly.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    Scalar,
    Vector(u32),
    Row(u32),
    Quaternion,
    Matrix(u32, u32),
}

impl Shape {
    /// The 3-vector of the annex.
    pub const VEC3: Shape = Shape::Vector(3);
    /// The row 3-vector.
    pub const ROW3: Shape = Shape::Row(3);
    /// The 3×3 matrix.
    pub const MAT3: Shape = Shape::Matrix(3, 3);

    /// The shape of an `r × c` array: a scalar, a vector, a row vector or a matrix.
    pub fn of_dims(r: usize, c: usize) -> Shape {
        let (r32, c32) = (r as u32, c as u32);
        match (r, c) {
            (1, 1) => Shape::Scalar,
            (_, 1) => Shape::Vector(r32),
            (1, _) => Shape::Row(c32),
            _ => Shape::Matrix(r32, c32),
        }
    }

    /// `(rows, columns)` seen as an array; a quaternion has none (it is not a 4-vector).
    pub fn dims(self) -> Option<(usize, usize)> {
        match self {
            Shape::Scalar => Some((1, 1)),
            Shape::Vector(n) => Some((n as usize, 1)),
            Shape::Row(n) => Some((1, n as usize)),
            Shape::Matrix(r, c) => Some((r as usize, c as usize)),
            Shape::Quaternion => None,
        }
    }

    /// Whether this is a vector, row vector or matrix (of any size).
    pub fn is_array(self) -> bool {
        matches!(self, Shape::Vector(_) | Shape::Row(_) | Shape::Matrix(..))
    }

    /// Number of polynomial entries.
    #[allow(clippy::len_without_is_empty)] // a shape always has entries
    pub fn len(self) -> usize {
        match self {
            Shape::Scalar => 1,
            Shape::Quaternion => 4,
            Shape::Vector(n) | Shape::Row(n) => n as usize,
            Shape::Matrix(r, c) => r as usize * c as usize,
        }
    }

    /// "a scalar", "a vector", "a 4-vector", "a 3×4 matrix", … for messages (the 3-sized kinds of
    /// the annex keep their short names).
    pub fn article(self) -> String {
        match self {
            Shape::Scalar => "a scalar".to_string(),
            Shape::Quaternion => "a quaternion".to_string(),
            Shape::VEC3 => "a vector".to_string(),
            Shape::ROW3 => "a row vector".to_string(),
            Shape::MAT3 => "a matrix".to_string(),
            Shape::Vector(n) => format!("a {n}-vector"),
            Shape::Row(n) => format!("a row {n}-vector"),
            Shape::Matrix(r, c) => format!("a {r}×{c} matrix"),
        }
    }

    /// The name of entry `i` as a reader would say it (1-based, as in the annex).
    pub fn entry_name(self, i: usize) -> String {
        match self {
            Shape::Scalar => "the value".to_string(),
            Shape::Vector(_) | Shape::Row(_) => format!("component {}", i + 1),
            Shape::Quaternion if i == 0 => "the scalar part".to_string(),
            Shape::Quaternion => format!("vector component {}", i),
            Shape::Matrix(_, c) => format!("entry ({},{})", i / c as usize + 1, i % c as usize + 1),
        }
    }
}

impl fmt::Display for Shape {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.article();
        let text = a.strip_prefix("a ").or_else(|| a.strip_prefix("an ")).unwrap_or(&a);
        f.write_str(text)
    }
}

/// Bounds every product is checked against before it is expanded.
#[derive(Clone, Copy, Debug)]
pub struct Bounds {
    pub max_degree: u32,
    pub max_terms: usize,
    /// Bits of any coefficient (numerator plus denominator), checked before a product.
    pub max_bits: u64,
}

/// `num[i] / den` for each entry `i` (row-major for matrices; scalar part first for quaternions).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Value {
    pub shape: Shape,
    pub num: Vec<Poly>,
    pub den: Poly,
}

type R<T> = Result<T, LimitExceeded>;

impl Value {
    pub fn new(shape: Shape, num: Vec<Poly>) -> Value {
        debug_assert_eq!(num.len(), shape.len());
        Value { shape, num, den: Poly::one() }
    }

    pub fn scalar(p: Poly) -> Value {
        Value::new(Shape::Scalar, vec![p])
    }

    pub fn constant(c: Rational) -> Value {
        Value::scalar(Poly::constant(c))
    }

    /// The n×n identity matrix.
    pub fn identity(n: usize) -> Value {
        let num = (0..n * n).map(|i| if i % (n + 1) == 0 { Poly::one() } else { Poly::zero() }).collect();
        Value::new(Shape::of_dims(n, n), num)
    }

    /// The quaternion unit 1, i, j or k (`axis` 0..=3).
    pub fn quaternion_unit(axis: usize) -> Value {
        let num = (0..4).map(|i| if i == axis { Poly::one() } else { Poly::zero() }).collect();
        Value::new(Shape::Quaternion, num)
    }

    pub fn has_unit_den(&self) -> bool {
        self.den.as_constant().is_some_and(|c| c.is_one())
    }

    /// The entry `i` over the common denominator.
    fn with_den(&self, shape: Shape, num: Vec<Poly>) -> Value {
        Value { shape, num, den: self.den.clone() }
    }

    pub fn neg(&self) -> Value {
        self.with_den(self.shape, self.num.iter().map(|p| p.neg()).collect())
    }

    /// Brings two values to one denominator: returns (a', b', den).
    fn common(a: &Value, b: &Value, bd: Bounds) -> R<(Vec<Poly>, Vec<Poly>, Poly)> {
        if a.den == b.den {
            return Ok((a.num.clone(), b.num.clone(), a.den.clone()));
        }
        let an = a.num.iter().map(|p| mul(p, &b.den, bd)).collect::<R<Vec<_>>>()?;
        let bn = b.num.iter().map(|p| mul(p, &a.den, bd)).collect::<R<Vec<_>>>()?;
        Ok((an, bn, mul(&a.den, &b.den, bd)?))
    }

    pub fn add(&self, other: &Value, bd: Bounds) -> R<Value> {
        debug_assert_eq!(self.shape, other.shape);
        let (a, b, den) = Value::common(self, other, bd)?;
        let num = a.iter().zip(&b).map(|(x, y)| x.add(y)).collect();
        Ok(Value { shape: self.shape, num, den })
    }

    pub fn sub(&self, other: &Value, bd: Bounds) -> R<Value> {
        self.add(&other.neg(), bd)
    }

    /// `s · self` for a scalar `s`.
    pub fn scale(&self, s: &Value, bd: Bounds) -> R<Value> {
        debug_assert_eq!(s.shape, Shape::Scalar);
        let num = self.num.iter().map(|p| mul(p, &s.num[0], bd)).collect::<R<Vec<_>>>()?;
        Ok(Value { shape: self.shape, num, den: mul(&self.den, &s.den, bd)? })
    }

    /// `self / s` for a scalar `s` (the caller reports `s ≠ 0` as a side condition).
    pub fn div(&self, s: &Value, bd: Bounds) -> R<Value> {
        debug_assert_eq!(s.shape, Shape::Scalar);
        let num = self.num.iter().map(|p| mul(p, &s.den, bd)).collect::<R<Vec<_>>>()?;
        Ok(Value { shape: self.shape, num, den: mul(&self.den, &s.num[0], bd)? })
    }

    /// `D(self)` for the derivation `D = Σ cₖ ∂/∂vₖ` given as `(vₖ, cₖ)` (a partial derivative
    /// is one pair with c = 1; an angle's, the chain rule through its atoms). The quotient rule:
    /// `D(n/d) = (D(n)·d − n·D(d)) / d²`, so the value is defined exactly where `self` is.
    pub fn derive(&self, d: &[(crate::algebra::Var, Poly)], bd: Bounds) -> R<Value> {
        let apply = |p: &Poly| -> R<Poly> {
            let mut out = Poly::zero();
            for (v, c) in d {
                let dp = p.derivative(*v);
                if !dp.is_zero() {
                    out = out.add(&mul(c, &dp, bd)?);
                    check_terms(&out, bd)?;
                }
            }
            Ok(out)
        };
        let dden = apply(&self.den)?;
        if dden.is_zero() {
            let num = self.num.iter().map(apply).collect::<R<Vec<_>>>()?;
            return Ok(self.with_den(self.shape, num));
        }
        let mut num = Vec::with_capacity(self.num.len());
        for n in &self.num {
            let a = mul(&apply(n)?, &self.den, bd)?;
            let b = mul(n, &dden, bd)?;
            let e = a.sub(&b);
            check_terms(&e, bd)?;
            num.push(e);
        }
        Ok(Value { shape: self.shape, num, den: mul(&self.den, &self.den, bd)? })
    }

    /// Combines two values entry-wise by a bilinear map given as a list of
    /// `(out, a_index, b_index, sign)` products, then divides by both denominators.
    fn bilinear(
        a: &Value,
        b: &Value,
        shape: Shape,
        products: &[(usize, usize, usize, i8)],
        bd: Bounds,
    ) -> R<Value> {
        let mut num = vec![Poly::zero(); shape.len()];
        for &(out, i, j, sign) in products {
            let p = mul(&a.num[i], &b.num[j], bd)?;
            num[out] = if sign > 0 { num[out].add(&p) } else { num[out].sub(&p) };
            check_terms(&num[out], bd)?;
        }
        Ok(Value { shape, num, den: mul(&a.den, &b.den, bd)? })
    }

    /// The Hamilton product `a ∘ b` (i² = j² = k² = ijk = −1).
    pub fn hamilton(a: &Value, b: &Value, bd: Bounds) -> R<Value> {
        const P: &[(usize, usize, usize, i8)] = &[
            (0, 0, 0, 1),
            (0, 1, 1, -1),
            (0, 2, 2, -1),
            (0, 3, 3, -1),
            (1, 0, 1, 1),
            (1, 1, 0, 1),
            (1, 2, 3, 1),
            (1, 3, 2, -1),
            (2, 0, 2, 1),
            (2, 2, 0, 1),
            (2, 3, 1, 1),
            (2, 1, 3, -1),
            (3, 0, 3, 1),
            (3, 3, 0, 1),
            (3, 1, 2, 1),
            (3, 2, 1, -1),
        ];
        Value::bilinear(a, b, Shape::Quaternion, P, bd)
    }

    /// The dot product of two vectors of one length.
    pub fn dot(a: &Value, b: &Value, bd: Bounds) -> R<Value> {
        let products: Vec<_> = (0..a.num.len()).map(|k| (0, k, k, 1)).collect();
        Value::bilinear(a, b, Shape::Scalar, &products, bd)
    }

    pub fn cross(a: &Value, b: &Value, bd: Bounds) -> R<Value> {
        const P: &[(usize, usize, usize, i8)] =
            &[(0, 1, 2, 1), (0, 2, 1, -1), (1, 2, 0, 1), (1, 0, 2, -1), (2, 0, 1, 1), (2, 1, 0, -1)];
        Value::bilinear(a, b, Shape::VEC3, P, bd)
    }

    /// The product of two arrays whose inner sizes agree (the caller checks): matrix times
    /// vector or matrix, row times vector or matrix, vector times row (the outer product) — `R 𝐱'`,
    /// `R S`, `𝐯ᵀ 𝐰`, `𝐪 𝐪ᵀ` — of any sizes.
    pub fn matmul(a: &Value, b: &Value, bd: Bounds) -> R<Value> {
        let (ar, ac) = a.shape.dims().unwrap_or((1, 1));
        let (br, bc) = b.shape.dims().unwrap_or((1, 1));
        debug_assert_eq!(ac, br);
        let shape = Shape::of_dims(ar, bc);
        let mut products = Vec::with_capacity(ar * bc * ac);
        for r in 0..ar {
            for c in 0..bc {
                for k in 0..ac {
                    products.push((r * bc + c, r * ac + k, k * bc + c, 1));
                }
            }
        }
        Value::bilinear(a, b, shape, &products, bd)
    }

    pub fn conj(&self) -> Value {
        let num = self.num.iter().enumerate().map(|(i, p)| if i == 0 { p.clone() } else { p.neg() });
        self.with_den(self.shape, num.collect())
    }

    pub fn vector_part(&self) -> Value {
        self.with_den(Shape::VEC3, self.num[1..].to_vec())
    }

    pub fn scalar_part(&self) -> Value {
        self.with_den(Shape::Scalar, vec![self.num[0].clone()])
    }

    pub fn component(&self, i: usize) -> Value {
        self.with_den(Shape::Scalar, vec![self.num[i].clone()])
    }

    pub fn transpose(&self) -> Value {
        match self.shape {
            Shape::Matrix(r, c) => {
                let (r, c) = (r as usize, c as usize);
                // Entry (i, j) of the transpose, c × r, is entry (j, i) of self.
                let num = (0..r * c).map(|k| self.num[(k % r) * c + k / r].clone()).collect();
                self.with_den(Shape::of_dims(c, r), num)
            }
            Shape::Vector(n) => self.with_den(Shape::Row(n), self.num.clone()),
            Shape::Row(n) => self.with_den(Shape::Vector(n), self.num.clone()),
            _ => self.clone(),
        }
    }

    /// A quaternion as the 4-vector of its components, scalar first (`col(q)`).
    pub fn column(&self) -> Value {
        self.with_den(Shape::Vector(4), self.num.clone())
    }

    /// The cross-product matrix `[𝐯]×`, so that `[𝐯]× 𝐰 = 𝐯 × 𝐰`.
    pub fn skew(&self) -> Value {
        let [x, y, z] = [&self.num[0], &self.num[1], &self.num[2]];
        let o = Poly::zero();
        let num = vec![o.clone(), z.neg(), y.clone(), z.clone(), o.clone(), x.neg(), y.neg(), x.clone(), o];
        self.with_den(Shape::MAT3, num)
    }

    /// `|v|²`: the sum of the squares of the entries (quaternion norm, vector length squared).
    pub fn norm2(&self, bd: Bounds) -> R<Value> {
        let mut sum = Poly::zero();
        for p in &self.num {
            sum = sum.add(&mul(p, p, bd)?);
            check_terms(&sum, bd)?;
        }
        Ok(Value { shape: Shape::Scalar, num: vec![sum], den: mul(&self.den, &self.den, bd)? })
    }

    /// The trace of a square matrix.
    pub fn trace(&self) -> Value {
        let n = self.shape.dims().map_or(1, |d| d.0);
        let t = (0..n).fold(Poly::zero(), |t, i| t.add(&self.num[i * (n + 1)]));
        self.with_den(Shape::Scalar, vec![t])
    }

    pub fn det(&self, bd: Bounds) -> R<Value> {
        let m = |i: usize| &self.num[i];
        let minor = |a: usize, b: usize, c: usize, d: usize| -> R<Poly> {
            Ok(mul(m(a), m(d), bd)?.sub(&mul(m(b), m(c), bd)?))
        };
        let t0 = mul(m(0), &minor(4, 5, 7, 8)?, bd)?;
        let t1 = mul(m(1), &minor(3, 5, 6, 8)?, bd)?;
        let t2 = mul(m(2), &minor(3, 4, 6, 7)?, bd)?;
        let d2 = mul(&self.den, &self.den, bd)?;
        Ok(Value { shape: Shape::Scalar, num: vec![t0.sub(&t1).add(&t2)], den: mul(&d2, &self.den, bd)? })
    }

    /// The inverse of a scalar (`1/s`) or quaternion (`q̄ / |q|²`); the caller reports the
    /// nonvanishing of the new denominator.
    pub fn inverse(&self, bd: Bounds) -> R<Value> {
        match self.shape {
            Shape::Scalar => {
                Ok(Value { shape: Shape::Scalar, num: vec![self.den.clone()], den: self.num[0].clone() })
            }
            _ => {
                // (q/d)⁻¹ = (q̄/d) / (|q|²/d²) = q̄·d / |q|²
                let n2: Poly = {
                    let mut s = Poly::zero();
                    for p in &self.num {
                        s = s.add(&mul(p, p, bd)?);
                    }
                    s
                };
                let conj = self.conj();
                let num = conj.num.iter().map(|p| mul(p, &self.den, bd)).collect::<R<Vec<_>>>()?;
                Ok(Value { shape: self.shape, num, den: n2 })
            }
        }
    }

    /// Integer power ≥ 0 of a scalar, quaternion or matrix (by squaring).
    pub fn pow(&self, e: u32, bd: Bounds) -> R<Value> {
        let one = match self.shape {
            Shape::Scalar => Value::constant(Rational::one()),
            Shape::Quaternion => Value::quaternion_unit(0),
            _ => Value::identity(self.shape.dims().map_or(1, |d| d.0)),
        };
        let mul_v = |a: &Value, b: &Value| -> R<Value> {
            match self.shape {
                Shape::Scalar => a.scale(b, bd),
                Shape::Quaternion => Value::hamilton(a, b, bd),
                _ => Value::matmul(a, b, bd),
            }
        };
        let (mut acc, mut base, mut e) = (one, self.clone(), e);
        while e > 0 {
            if e & 1 == 1 {
                acc = mul_v(&acc, &base)?;
            }
            e >>= 1;
            if e > 0 {
                base = mul_v(&base, &base)?;
            }
        }
        Ok(acc)
    }

    /// Entry-wise residual `self − other` over the common denominator: the polynomials that must
    /// vanish for the two values to be equal (where both denominators are nonzero).
    pub fn residual(&self, other: &Value, bd: Bounds) -> R<Vec<Poly>> {
        if self.den == other.den {
            return Ok(self.num.iter().zip(&other.num).map(|(a, b)| a.sub(b)).collect());
        }
        self.num
            .iter()
            .zip(&other.num)
            .map(|(a, b)| Ok(mul(a, &other.den, bd)?.sub(&mul(b, &self.den, bd)?)))
            .collect()
    }

    /// The exact value of entry `i` at a point, or `None` where the denominator vanishes.
    pub fn eval_entry(&self, i: usize, point: &[Rational]) -> Option<Rational> {
        let d = self.den.eval(point);
        self.num[i].eval(point).checked_div(&d)
    }
}

/// `a·b` within the bounds: degree, terms and coefficient bits, each checked before expanding.
pub fn mul(a: &Poly, b: &Poly, bd: Bounds) -> R<Poly> {
    // A product's coefficient needs at most the two factors' bits and a carry per term summed:
    // refuse before multiplying numbers that input can make arbitrarily large.
    let needed = a.max_coefficient_bits() + b.max_coefficient_bits();
    if needed > bd.max_bits {
        let carry = (usize::BITS - a.len().min(b.len()).leading_zeros()) as u64;
        return Err(LimitExceeded::Bits { limit: bd.max_bits, needed: needed + carry });
    }
    a.checked_mul(b, bd.max_degree, bd.max_terms)
}

fn check_terms(p: &Poly, bd: Bounds) -> R<()> {
    let needed = p.len().saturating_mul(p.term_weight());
    if needed > bd.max_terms {
        return Err(LimitExceeded::Terms { limit: bd.max_terms, needed });
    }
    Ok(())
}
