//! Values of the re-checker: the five kinds (scalar, vector, row, quaternion scalar first, 3×3
//! matrix row-major), each entry `num[i] / den` over one common denominator of name-keyed
//! polynomials, and their arithmetic — written from the definitions (Hamilton's i² = j² = k² =
//! ijk = −1, the cross product, row-by-column products), sharing nothing with the engine's
//! `value` module. Symbols are real; a value is meant where its denominator is nonzero.

use super::npoly::NPoly;

/// The kind of a value. Vectors are columns; a transposed vector is a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    Scalar,
    Vector,
    Row,
    Quaternion,
    Matrix,
}

impl Kind {
    pub fn len(self) -> usize {
        match self {
            Kind::Scalar => 1,
            Kind::Vector | Kind::Row => 3,
            Kind::Quaternion => 4,
            Kind::Matrix => 9,
        }
    }

    pub fn is_empty(self) -> bool {
        false
    }

    /// `(rows, columns)` of the kind seen as a matrix, for the products of linear algebra.
    pub(crate) fn dims(self) -> Option<(usize, usize)> {
        match self {
            Kind::Matrix => Some((3, 3)),
            Kind::Vector => Some((3, 1)),
            Kind::Row => Some((1, 3)),
            _ => None,
        }
    }
}

/// `num[i] / den` for each entry `i`.
#[derive(Clone, Debug, PartialEq)]
pub struct Val {
    pub kind: Kind,
    pub num: Vec<NPoly>,
    pub den: NPoly,
}

impl Val {
    pub fn new(kind: Kind, num: Vec<NPoly>) -> Val {
        Val { kind, num, den: NPoly::one() }
    }

    pub fn zero(kind: Kind) -> Val {
        Val::new(kind, vec![NPoly::zero(); kind.len()])
    }

    pub(crate) fn scalar(p: NPoly) -> Val {
        Val::new(Kind::Scalar, vec![p])
    }

    pub(crate) fn identity() -> Val {
        Val::new(
            Kind::Matrix,
            (0..9).map(|i| if i % 4 == 0 { NPoly::one() } else { NPoly::zero() }).collect(),
        )
    }

    /// The quaternion 1, i, j or k.
    pub(crate) fn unit(axis: usize) -> Val {
        Val::new(
            Kind::Quaternion,
            (0..4).map(|i| if i == axis { NPoly::one() } else { NPoly::zero() }).collect(),
        )
    }

    pub(crate) fn with(&self, kind: Kind, num: Vec<NPoly>) -> Val {
        Val { kind, num, den: self.den.clone() }
    }

    pub(crate) fn neg(&self) -> Val {
        self.with(self.kind, self.num.iter().map(NPoly::neg).collect())
    }

    /// `a ± b` of one kind, over the product of the denominators (or the shared one).
    pub(crate) fn add(&self, b: &Val, sign: i64) -> Val {
        let pm = |x: &NPoly, y: &NPoly| if sign < 0 { x.sub(y) } else { x.add(y) };
        if self.den == b.den {
            let num = self.num.iter().zip(&b.num).map(|(x, y)| pm(x, y)).collect();
            return self.with(self.kind, num);
        }
        let num = self.num.iter().zip(&b.num).map(|(x, y)| pm(&x.mul(&b.den), &y.mul(&self.den))).collect();
        Val { kind: self.kind, num, den: self.den.mul(&b.den) }
    }

    /// `s · self` for a scalar `s`.
    pub(crate) fn scale(&self, s: &Val) -> Val {
        Val {
            kind: self.kind,
            num: self.num.iter().map(|p| p.mul(&s.num[0])).collect(),
            den: self.den.mul(&s.den),
        }
    }

    pub(crate) fn conj(&self) -> Val {
        let num =
            self.num.iter().enumerate().map(|(i, p)| if i == 0 { p.clone() } else { p.neg() }).collect();
        self.with(self.kind, num)
    }

    pub(crate) fn transpose(&self) -> Val {
        match self.kind {
            Kind::Matrix => {
                self.with(Kind::Matrix, (0..9).map(|i| self.num[3 * (i % 3) + i / 3].clone()).collect())
            }
            Kind::Vector => self.with(Kind::Row, self.num.clone()),
            _ => self.with(Kind::Vector, self.num.clone()),
        }
    }

    /// Σ numᵢ² over den²: the squared norm of any kind but a matrix.
    pub(crate) fn norm2(&self) -> Val {
        let pairs: Vec<_> = self.num.iter().map(|p| (p, p, false)).collect();
        let s = NPoly::sum_of_products(&pairs);
        Val { kind: Kind::Scalar, num: vec![s], den: self.den.mul(&self.den) }
    }
}

/// `(a0, 𝐚)(b0, 𝐛) = (a0 b0 − 𝐚•𝐛, a0 𝐛 + b0 𝐚 + 𝐚 × 𝐛)`.
pub(crate) fn hamilton(a: &Val, b: &Val) -> Val {
    let (x, y) = (&a.num, &b.num);
    // (i, j, minus): the four products of each component.
    let entry =
        |t: [(usize, usize, bool); 4]| NPoly::sum_of_products(&t.map(|(i, j, minus)| (&x[i], &y[j], minus)));
    let num = vec![
        entry([(0, 0, false), (1, 1, true), (2, 2, true), (3, 3, true)]),
        entry([(0, 1, false), (1, 0, false), (2, 3, false), (3, 2, true)]),
        entry([(0, 2, false), (2, 0, false), (3, 1, false), (1, 3, true)]),
        entry([(0, 3, false), (3, 0, false), (1, 2, false), (2, 1, true)]),
    ];
    Val { kind: Kind::Quaternion, num, den: a.den.mul(&b.den) }
}

pub(crate) fn dot(a: &Val, b: &Val) -> Val {
    let s = NPoly::sum_of_products(&[
        (&a.num[0], &b.num[0], false),
        (&a.num[1], &b.num[1], false),
        (&a.num[2], &b.num[2], false),
    ]);
    Val { kind: Kind::Scalar, num: vec![s], den: a.den.mul(&b.den) }
}

pub(crate) fn cross(a: &Val, b: &Val) -> Val {
    let (x, y) = (&a.num, &b.num);
    let c = |i: usize, j: usize| NPoly::sum_of_products(&[(&x[i], &y[j], false), (&x[j], &y[i], true)]);
    Val { kind: Kind::Vector, num: vec![c(1, 2), c(2, 0), c(0, 1)], den: a.den.mul(&b.den) }
}

/// The matrix product of two kinds seen as matrices (3×3, 3×1, 1×3), when the sizes fit.
pub(crate) fn matmul(a: &Val, b: &Val) -> Option<Val> {
    let ((ar, ac), (br, bc)) = (a.kind.dims()?, b.kind.dims()?);
    if ac != br {
        return None;
    }
    let kind = match (ar, bc) {
        (3, 3) => Kind::Matrix,
        (3, 1) => Kind::Vector,
        (1, 3) => Kind::Row,
        _ => Kind::Scalar,
    };
    let mut num = Vec::with_capacity(ar * bc);
    for r in 0..ar {
        for c in 0..bc {
            let pairs: Vec<_> = (0..ac).map(|k| (&a.num[r * ac + k], &b.num[k * bc + c], false)).collect();
            num.push(NPoly::sum_of_products(&pairs));
        }
    }
    Some(Val { kind, num, den: a.den.mul(&b.den) })
}

pub(crate) fn det(m: &Val) -> Val {
    let e = |r: usize, c: usize| &m.num[3 * r + c];
    let minor =
        |r0: usize, r1: usize, c0: usize, c1: usize| e(r0, c0).mul(e(r1, c1)).sub(&e(r0, c1).mul(e(r1, c0)));
    let d = e(0, 0)
        .mul(&minor(1, 2, 1, 2))
        .sub(&e(0, 1).mul(&minor(1, 2, 0, 2)))
        .add(&e(0, 2).mul(&minor(1, 2, 0, 1)));
    Val { kind: Kind::Scalar, num: vec![d], den: m.den.pow(3) }
}

/// Concatenates the entries of scalar and vector parts over one common denominator: the product
/// of their distinct denominators, each part multiplied by the others'.
pub(crate) fn assemble(kind: Kind, parts: &[Val]) -> Val {
    let mut distinct: Vec<&NPoly> = Vec::new();
    for p in parts {
        if !distinct.contains(&&p.den) {
            distinct.push(&p.den);
        }
    }
    let product = |skip: Option<&NPoly>| {
        distinct.iter().filter(|d| Some(**d) != skip).fold(NPoly::one(), |acc, d| acc.mul(d))
    };
    let mut num = Vec::with_capacity(kind.len());
    for p in parts {
        let cof = product(Some(&p.den));
        num.extend(p.num.iter().map(|n| n.mul(&cof)));
    }
    Val { kind, num, den: product(None) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vec3(a: i64, b: i64, c: i64) -> Val {
        Val::new(Kind::Vector, vec![NPoly::integer(a), NPoly::integer(b), NPoly::integer(c)])
    }

    #[test]
    fn hamilton_units_multiply_as_i_j_k() {
        let (one, i, j, k) = (Val::unit(0), Val::unit(1), Val::unit(2), Val::unit(3));
        assert_eq!(hamilton(&i, &j), k);
        assert_eq!(hamilton(&j, &k), i);
        assert_eq!(hamilton(&k, &i), j);
        assert_eq!(hamilton(&j, &i), k.neg());
        for u in [&i, &j, &k] {
            assert_eq!(hamilton(u, u), one.neg());
            assert_eq!(hamilton(&one, u), *u);
        }
        assert_eq!(hamilton(&hamilton(&i, &j), &k), one.neg(), "ijk = −1");
    }

    #[test]
    fn cross_dot_and_products_of_basis_vectors() {
        let (e1, e2, e3) = (vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1));
        assert_eq!(cross(&e1, &e2), e3);
        assert_eq!(cross(&e2, &e3), e1);
        assert_eq!(cross(&e2, &e1), e3.neg());
        assert_eq!(dot(&e1, &e2).num[0], NPoly::zero());
        // e1 e2ᵀ has a single 1 at (1, 2); e1ᵀ e1 = 1; I e3 = e3.
        let outer = matmul(&e1, &e2.transpose()).unwrap();
        assert_eq!(outer.kind, Kind::Matrix);
        assert!(outer.num.iter().enumerate().all(|(n, p)| *p == NPoly::integer(i64::from(n == 1))));
        assert_eq!(matmul(&e1.transpose(), &e1).unwrap().num, vec![NPoly::one()]);
        assert_eq!(matmul(&Val::identity(), &e3).unwrap(), e3);
        assert!(matmul(&e1, &e1).is_none(), "a column times a column");
        assert_eq!(det(&Val::identity()).num[0], NPoly::one());
        let swap =
            Val::new(Kind::Matrix, [0, 1, 0, 1, 0, 0, 0, 0, 1].iter().map(|&x| NPoly::integer(x)).collect());
        assert_eq!(det(&swap).num[0], NPoly::integer(-1));
    }

    #[test]
    fn sums_and_parts_keep_one_denominator() {
        let x = NPoly::var("x");
        let half = Val { kind: Kind::Scalar, num: vec![NPoly::one()], den: x.clone() };
        let third = Val { kind: Kind::Scalar, num: vec![NPoly::one()], den: NPoly::integer(3) };
        // 1/x + 1/3 = (3 + x) / 3x
        let s = half.add(&third, 1);
        assert_eq!(s.num[0], NPoly::integer(3).add(&x));
        assert_eq!(s.den, x.scale(&num_rational::BigRational::from_integer(3.into())));
        let q = assemble(Kind::Quaternion, &[half.clone(), vec3(1, 2, 3)]);
        assert_eq!(q.den, x);
        assert_eq!(q.num[0], NPoly::one());
        assert_eq!(q.num[3], x.scale(&num_rational::BigRational::from_integer(3.into())));
    }
}
