//! The conventions suite: the derivations under `engine/derivations/conventions/` replayed
//! exactly, every one of their claims cross-checked numerically against nalgebra, the
//! `versor::rotate` kernels against nalgebra, and sign mutations that must be caught.
//!
//! The two checks are independent on purpose. The exact replay proves each claim from the file's
//! own definitions (R is defined as the matrix of `v ↦ vec(q ∘ (0, v) ∘ q̄)`); the numeric check
//! evaluates the same claims (every side of every link, as the engine expanded them) at random
//! points and compares them with what nalgebra computes for the convention the claim names: its
//! matrices, transposes, inverses, products, Euler and axis-angle constructors. A convention
//! transcribed wrongly (a sign, a transpose, a storage order) fails one or the other.
//!
//! Random inputs come from a deterministic xorshift64* stream; each file is checked at
//! `N_RANDOM` points (unit and, for the claims that need no unit norm, non-unit quaternions).

use std::path::{Path, PathBuf};
use std::rc::Rc;

use nalgebra::{Matrix3, Quaternion, Rotation3, Unit, UnitQuaternion, Vector3};
use versor_engine::check::Verdict;
use versor_engine::replay::Replay;
use versor_engine::value::Value;
use versor_engine::{Limits, replay};
use versor_tests::Rng;

/// Random points per derivation file, and random inputs per kernel test.
const N_RANDOM: usize = 1_000;
const N_KERNEL: usize = 10_000;

/// Relative tolerance of the numeric cross-checks in f64 (results are O(1)…O(64)).
const TOL: f64 = 1e-12;

const FILES: [&str; 11] = [
    "axis-angle-angles.versor",
    "axis-angle.versor",
    "euler-zyx-angles.versor",
    "euler-zyx.versor",
    "facts.versor",
    "forms.versor",
    "jacobians.versor",
    "rotate-vector.versor",
    "shepperd.versor",
    "sola.versor",
    "trawny.versor",
];

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../engine/derivations/conventions")
}

fn source(name: &str) -> String {
    let path = dir().join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

fn load(name: &str) -> Replay {
    replay(name, &source(name), &Limits::default())
}

fn render(r: &Replay) -> String {
    versor_engine::report::text::render(r, true)
}

/// The labels of the statements that claim something (have links), in file order.
fn claim_labels(r: &Replay) -> Vec<String> {
    r.items.iter().filter(|i| !i.links.is_empty()).filter_map(|i| i.label.clone()).collect()
}

// ---------------------------------------------------------------------------------------------
// (a) Replay and verdicts

/// Per file, per claim: the hypotheses each link holds under (`&[]` = holds identically).
type Spec = &'static [(&'static str, &'static [&'static [&'static str]])];

/// The built-in hypotheses of the angles (docs/language.md, "Angles").
const ROLL: &str = "cos²(roll/2) + sin²(roll/2) = 1";
const PITCH: &str = "cos²(pitch/2) + sin²(pitch/2) = 1";
const YAW: &str = "cos²(yaw/2) + sin²(yaw/2) = 1";
const THETA: &str = "cos²(θ/2) + sin²(θ/2) = 1";

const VERDICTS: &[(&str, Spec)] = &[
    (
        "forms.versor",
        &[
            ("C.3", &[&[]]),
            ("C.4", &[&[]]),
            // The unit form needs the unit norm; the normalised form does not.
            ("C.6", &[&["C.5"]]),
            ("C.7", &[&[]]),
            // Passive = transpose = R(q̄), for any q.
            ("C.10", &[&[], &[]]),
            ("C.11", &[&[]]),
            // JPL's product is the Hamilton product reversed, identically.
            ("C.14", &[&[], &[]]),
            ("C.15", &[&[]]),
            // JPL's C is Rᵀ once its q4 is read as the Hamilton q0 (C.12).
            ("C.16", &[&["C.12"], &[]]),
            ("C.17", &[&["C.5", "C.12"]]),
            ("C.18", &[&["C.5", "C.12"]]),
            ("C.19", &[&[]]),
            // Scalar-last storage is a relabelling (C.20); glam's form also needs the unit norm.
            ("C.21", &[&["C.20"]]),
            ("C.22", &[&["C.5", "C.20"]]),
        ],
    ),
    (
        "facts.versor",
        &[
            ("F.6", &[&[]]),
            ("F.7", &[&[]]),
            ("F.8", &[&[], &[]]),
            ("F.9", &[&[]]),
            ("F.10", &[&[]]),
            ("F.11", &[&[]]),
            ("F.12", &[&[]]),
            ("F.13", &[&[]]),
            ("F.15", &[&["F.14"]]),
            ("F.16", &[&["F.14"]]),
            ("F.17", &[&["F.14"]]),
            ("F.18", &[&["F.14"]]),
            ("F.19", &[&["F.14"]]),
        ],
    ),
    (
        "trawny.versor",
        &[
            ("TR.0", &[&[]]),
            ("TR.0b", &[&[]]),
            ("TR.1", &[&[], &[], &[]]),
            ("TR.2", &[&[]]),
            ("TR.3", &[&[]]),
            ("TR.4", &[&[]]),
            ("TR.5", &[&[]]),
            ("TR.5b", &[&[], &[]]),
            ("TR.5c", &[&[]]),
            ("TR.6", &[&[]]),
            ("TR.7", &[&[]]),
            ("TR.8", &[&[]]),
            ("TR.10", &[&["TR.9"]]),
            ("TR.11", &[&["TR.9"]]),
            ("TR.12", &[&["TR.9"]]),
            ("TR.13", &[&[]]),
        ],
    ),
    (
        "sola.versor",
        &[
            ("SO.1", &[&[]]),
            ("SO.2", &[&[], &[], &[], &[]]),
            ("SO.3", &[&[]]),
            ("SO.4", &[&[], &[]]),
            ("SO.5", &[&[]]),
            ("SO.6", &[&[]]),
            ("SO.6b", &[&[], &[]]),
            ("SO.7", &[&[], &[]]),
            ("SO.8", &[&[], &[]]),
            ("SO.9", &[&[], &[], &[]]),
            ("SO.10", &[&[]]),
            ("SO.11", &[&[]]),
            ("SO.12", &[&[]]),
            ("SO.13", &[&[]]),
            ("SO.14", &[&[]]),
            // Orthonormality and the sandwich with q⁻¹ = q̄ need the unit norm.
            ("SO.16", &[&["SO.15"]]),
            ("SO.17", &[&["SO.15"]]),
            ("SO.18", &[&[]]),
        ],
    ),
    (
        "rotate-vector.versor",
        &[
            ("RV.2", &[&[], &[]]),
            ("RV.3", &[&[]]),
            ("RV.4", &[&[]]),
            ("RV.5", &[&[]]),
            ("RV.6", &[&[]]),
            // The two-cross-product form is R v only under the unit norm.
            ("RV.8", &[&["RV.7"], &[]]),
            ("RV.9", &[&["RV.7"]]),
        ],
    ),
    (
        "euler-zyx.versor",
        &[
            ("E.5", &[&[]]),
            ("E.6", &[&["E.1", "E.2", "E.3"]]),
            ("E.8", &[&["E.1", "E.2", "E.3"]]),
            ("E.9", &[&["E.1", "E.2", "E.3"]]),
            ("E.10", &[&["E.1", "E.3"]]),
            ("E.11", &[&["E.3"]]),
            ("E.12", &[&["E.3"]]),
            ("E.13", &[&["E.1"]]),
            ("E.14", &[&["E.1"]]),
            ("E.15", &[&["E.2"]]),
            ("E.16", &[&["E.2"]]),
            ("E.18", &[&["E.2", "E.17"]]),
            ("E.19", &[&["E.17"], &["E.17"], &["E.17"], &["E.17"]]),
            ("E.20", &[&["E.2", "E.17"]]),
            ("E.21", &[&["E.2", "E.17"]]),
        ],
    ),
    (
        "euler-zyx-angles.versor",
        &[
            ("EZ.2", &[&[]]),
            ("EZ.3", &[&[ROLL, PITCH, YAW]]),
            ("EZ.5", &[&[ROLL, PITCH, YAW]]),
            ("EZ.6", &[&[ROLL, PITCH, YAW]]),
            ("EZ.7", &[&[ROLL, YAW]]),
            ("EZ.8", &[&[YAW]]),
            ("EZ.9", &[&[YAW]]),
            ("EZ.10", &[&[ROLL]]),
            ("EZ.11", &[&[ROLL]]),
            ("EZ.12", &[&[PITCH]]),
            ("EZ.14", &[&[PITCH, "EZ.13"]]),
            ("EZ.15", &[&["EZ.13"], &["EZ.13"], &["EZ.13"], &["EZ.13"]]),
            ("EZ.16", &[&[PITCH, "EZ.13"]]),
            ("EZ.17", &[&[PITCH, "EZ.13"]]),
        ],
    ),
    (
        "axis-angle-angles.versor",
        &[
            ("AX.4", &[&[THETA, "AX.1"]]),
            ("AX.5", &[&[THETA, "AX.1"]]),
            ("AX.6", &[&[THETA, "AX.1"]]),
            ("AX.7", &[&[THETA]]),
            ("AX.8", &[&[]]),
            ("AX.9", &[&[THETA]]),
            ("AX.10", &[&[THETA, "AX.1"]]),
            ("AX.11", &[&[]]),
            ("AX.12", &[&[THETA, "AX.1"]]),
            ("AX.13", &[&[THETA, "AX.1"]]),
            ("AX.15", &[&[THETA, "AX.1", "AX.14"]]),
            // The kernel's claim, in components: an identity for any axis.
            ("AX.16", &[&[]]),
        ],
    ),
    (
        "axis-angle.versor",
        &[
            ("AA.5", &[&[]]),
            ("AA.6", &[&["AA.2"]]),
            ("AA.7", &[&["AA.1", "AA.2"]]),
            ("AA.8", &[&["AA.1", "AA.2"]]),
            ("AA.9", &[&["AA.1", "AA.2"]]),
            ("AA.10", &[&["AA.1", "AA.2"]]),
            ("AA.11", &[&[]]),
            ("AA.12", &[&["AA.1", "AA.2"]]),
            ("AA.13", &[&["AA.1", "AA.2"]]),
            ("AA.15", &[&["AA.1", "AA.2", "AA.14"]]),
        ],
    ),
    (
        "shepperd.versor",
        &[
            ("S.2", &[&[]]),
            ("S.3", &[&[]]),
            ("S.4", &[&[]]),
            ("S.5", &[&[]]),
            ("S.6", &[&[]]),
            ("S.7", &[&[]]),
            ("S.8", &[&[]]),
            ("S.10", &[&["S.9"], &[]]),
            ("S.11", &[&["S.9"]]),
            ("S.12", &[&["S.9"]]),
            ("S.13", &[&["S.9"]]),
            ("S.14", &[&[]]),
            ("S.15", &[&[]]),
            ("S.16", &[&[]]),
            ("S.17", &[&[]]),
            ("S.18", &[&[]]),
            // The kernel's branches: the unit norm and M = R(q).
            ("S.20", &[&["S.9", "S.19"]]),
            ("S.21", &[&["S.9", "S.19"]]),
            ("S.22", &[&["S.9", "S.19"]]),
            ("S.23", &[&["S.9", "S.19"]]),
            ("S.24", &[&[]]),
        ],
    ),
    (
        "jacobians.versor",
        &[
            ("JA.1", &[&[], &[]]),
            ("JA.2", &[&[]]),
            ("JA.3", &[&[]]),
            ("JA.2a", &[&[]]),
            ("JA.3a", &[&[], &[]]),
            ("JA.4", &[&[], &[]]),
            ("JA.5", &[&[]]),
            ("JA.6", &[&[]]),
            ("JA.7", &[&[]]),
            ("JA.8", &[&[]]),
            ("JA.9", &[&[]]),
            ("JA.10", &[&[]]),
            ("JA.11", &[&[]]),
            ("JA.12", &[&[]]),
            ("JA.13", &[&[]]),
            ("JA.15", &[&["JA.14"]]),
            ("JA.16", &[&[]]),
            ("JA.17", &[&[]]),
            ("JA.18", &[&[], &[]]),
            ("JA.19", &[&[]]),
            ("JA.20", &[&[], &["JA.14"]]),
            ("JA.21", &[&[]]),
            ("JA.22", &[&[]]),
        ],
    ),
];

fn verdict_of(hypotheses: &[&str]) -> Verdict {
    if hypotheses.is_empty() {
        Verdict::Holds
    } else {
        Verdict::HoldsUnder(hypotheses.iter().map(|s| s.to_string()).collect())
    }
}

#[test]
fn every_conventions_file_verifies_with_the_expected_verdicts() {
    let mut found: Vec<String> = std::fs::read_dir(dir())
        .expect("the conventions directory")
        .map(|e| e.expect("a directory entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".versor"))
        .collect();
    found.sort();
    assert_eq!(found, FILES, "the files under engine/derivations/conventions/");
    assert_eq!(VERDICTS.len(), FILES.len());

    for name in FILES {
        let r = load(name);
        let errors: Vec<_> = r.diagnostics.iter().filter(|d| d.is_error()).collect();
        assert!(errors.is_empty(), "{name}:\n{}", render(&r));
        assert!(r.verified(), "{name} does not verify:\n{}", render(&r));
        let s = r.summary();
        assert_eq!((s.fails, s.undecided, s.errata), (0, 0, 0), "{name}");

        let (_, spec) = VERDICTS.iter().find(|(f, _)| *f == name).expect("a verdict table");
        let listed: Vec<&str> = spec.iter().map(|(l, _)| *l).collect();
        assert_eq!(claim_labels(&r), listed, "{name}: every claim has a row in VERDICTS");
        for (label, links) in spec.iter() {
            let item = r.item(label).unwrap_or_else(|| panic!("{name}: no ({label})"));
            let got: Vec<Verdict> = item.links.iter().map(|l| l.verdict.clone()).collect();
            let want: Vec<Verdict> = links.iter().map(|h| verdict_of(h)).collect();
            assert_eq!(got, want, "{name}: ({label})");
        }
    }
}

/// The kernels' claims are the ones generated from, with the verdicts their docs state.
#[test]
fn the_kernel_claims_have_the_verdicts_the_kernels_rely_on() {
    let r = load("rotate-vector.versor");
    let unit = r.item("RV.8").expect("(RV.8)");
    assert_eq!(unit.links[0].verdict, Verdict::HoldsUnder(vec!["RV.7".into()]));
    assert_eq!(r.text(unit.links[0].lhs_span), "v + q0 t + 𝐪 × t");
    let any = r.item("RV.2").expect("(RV.2)");
    assert_eq!(any.links[0].verdict, Verdict::Holds);
    assert_eq!(r.text(any.links[0].lhs_span), "(q0² − 𝐪 • 𝐪) v + 2 q0 (𝐪 × v) + 2 (𝐪 • v) 𝐪");
}

// ---------------------------------------------------------------------------------------------
// Random inputs

/// Draws in nalgebra's types from the test crate's shared xorshift64* stream.
trait Draws {
    /// A unit quaternion, uniform on the sphere.
    fn unit_quaternion(&mut self) -> Quaternion<f64>;
    /// A quaternion of norm in [0.25, 2).
    fn any_quat(&mut self) -> Quaternion<f64>;
    fn vec3(&mut self) -> Vector3<f64>;
    fn axis(&mut self) -> Unit<Vector3<f64>>;
    fn angle(&mut self) -> f64;
}

impl Draws for Rng {
    fn unit_quaternion(&mut self) -> Quaternion<f64> {
        let [w, x, y, z] = self.unit_quat();
        Quaternion::new(w, x, y, z)
    }
    fn any_quat(&mut self) -> Quaternion<f64> {
        self.unit_quaternion() * self.range(0.25, 2.0)
    }
    fn vec3(&mut self) -> Vector3<f64> {
        Vector3::new(self.range(-2.0, 2.0), self.range(-2.0, 2.0), self.range(-2.0, 2.0))
    }
    fn axis(&mut self) -> Unit<Vector3<f64>> {
        let q = self.unit_quaternion();
        Unit::new_normalize(q.imag() + Vector3::new(1e-3, 0.0, 0.0))
    }
    fn angle(&mut self) -> f64 {
        self.range(-std::f64::consts::PI, std::f64::consts::PI)
    }
}

// ---------------------------------------------------------------------------------------------
// Evaluating a replayed file numerically

/// A replayed file whose claims can be evaluated at floating-point points.
struct Numeric {
    name: &'static str,
    r: Replay,
}

impl Numeric {
    fn new(name: &'static str) -> Numeric {
        let r = load(name);
        assert!(r.verified(), "{name}:\n{}", render(&r));
        Numeric { name, r }
    }

    /// The point assigning each symbol of the file (all must be assigned).
    fn point(&self, assign: &[(&str, f64)]) -> Vec<f64> {
        let mut p = vec![f64::NAN; self.r.vars.len()];
        for (name, x) in assign {
            let i = self
                .r
                .vars
                .iter()
                .position(|v| v == name)
                .unwrap_or_else(|| panic!("{}: no symbol {name}", self.name));
            p[i] = *x;
        }
        if let Some(i) = p.iter().position(|x| x.is_nan()) {
            panic!("{}: symbol {} is not assigned", self.name, self.r.vars[i]);
        }
        p
    }

    /// Every side of every link of a claim, as the engine expanded them.
    fn sides(&self, label: &str) -> Vec<Rc<Value>> {
        let item = self.r.item(label).unwrap_or_else(|| panic!("{}: no ({label})", self.name));
        let mut out = Vec::new();
        for l in &item.links {
            let (a, b) = l.values.clone().unwrap_or_else(|| panic!("({label}) has no values"));
            out.push(a);
            out.push(b);
        }
        out
    }

    /// The hypotheses any link of the claim relies on.
    fn hypotheses(&self, label: &str) -> Vec<String> {
        let item = self.r.item(label).expect("a claim");
        let mut h: Vec<String> = item.links.iter().flat_map(|l| l.verdict.hypotheses().to_vec()).collect();
        h.sort();
        h.dedup();
        h
    }

    /// Checks every side of `label` at `point` against `want`; false when a denominator is too
    /// close to zero for the comparison to mean anything (the point is skipped).
    fn check(&self, label: &str, point: &[f64], want: &[f64], context: &dyn std::fmt::Debug) -> bool {
        for (k, side) in self.sides(label).iter().enumerate() {
            let den = side.den.eval_f64(point);
            if den.abs() < 1e-3 {
                return false;
            }
            let got: Vec<f64> = side.num.iter().map(|n| n.eval_f64(point) / den).collect();
            assert_eq!(got.len(), want.len(), "{}: ({label}) side {k}: entry count", self.name);
            for (i, (a, b)) in got.iter().zip(want).enumerate() {
                assert!(
                    (a - b).abs() <= TOL * (1.0 + b.abs()),
                    "{}: ({label}) side {k} entry {i}: versor {a}, nalgebra {b} (difference {:e}) at {context:?}",
                    self.name,
                    a - b
                );
            }
        }
        true
    }
}

/// Row-major entries, as the engine orders a matrix.
fn mat(m: &Matrix3<f64>) -> Vec<f64> {
    (0..3).flat_map(|i| (0..3).map(move |j| m[(i, j)])).collect()
}

/// Scalar first, as the engine orders a quaternion.
fn quat(q: &Quaternion<f64>) -> Vec<f64> {
    vec![q.w, q.i, q.j, q.k]
}

fn vec3(v: &Vector3<f64>) -> Vec<f64> {
    vec![v.x, v.y, v.z]
}

/// nalgebra's rotation matrix of `q / |q|`.
fn rot(q: &Quaternion<f64>) -> Matrix3<f64> {
    UnitQuaternion::new_normalize(*q).to_rotation_matrix().into_inner()
}

/// `|q|²` times nalgebra's rotation matrix of `q / |q|`: the homogeneous matrix.
fn hom(q: &Quaternion<f64>) -> Matrix3<f64> {
    rot(q) * q.norm_squared()
}

/// Runs `expected` for every claim of `file` at every point `inputs` yields, choosing unit or
/// general inputs by the claim's hypotheses. Returns the number of comparisons made.
fn cross_check<X: std::fmt::Debug>(
    file: &Numeric,
    mut inputs: impl FnMut(usize, &[String]) -> X,
    point: impl Fn(&Numeric, &X) -> Vec<f64>,
    expected: impl Fn(&str, &X) -> Vec<f64>,
) -> usize {
    let labels = claim_labels(&file.r);
    assert!(!labels.is_empty());
    let mut checked = 0;
    for n in 0..N_RANDOM {
        for label in &labels {
            let x = inputs(n, &file.hypotheses(label));
            let p = point(file, &x);
            if file.check(label, &p, &expected(label, &x), &x) {
                checked += 1;
            }
        }
    }
    // Every claim was checked at (nearly) every point.
    assert!(checked >= labels.len() * N_RANDOM * 99 / 100, "{}: only {checked} comparisons", file.name);
    checked
}

// ---------------------------------------------------------------------------------------------
// (b) Numeric cross-checks, file by file

#[derive(Debug)]
struct QuatInputs {
    q: Quaternion<f64>,
    p: Quaternion<f64>,
    v: Vector3<f64>,
    v0: f64,
}

/// Unit inputs where a claim relies on the unit-norm hypothesis `unit`, otherwise alternately
/// unit and non-unit ones.
fn quat_inputs(rng: &mut Rng, n: usize, hyps: &[String], unit: &str) -> QuatInputs {
    let general = !hyps.iter().any(|h| h == unit) && n % 2 == 1;
    let (q, p) = if general {
        (rng.any_quat(), rng.any_quat())
    } else {
        (rng.unit_quaternion(), rng.unit_quaternion())
    };
    QuatInputs { q, p, v: rng.vec3(), v0: rng.range(-2.0, 2.0) }
}

#[test]
fn forms_match_nalgebra_conventions() {
    let file = Numeric::new("forms.versor");
    let mut rng = Rng::new(0xC0FFEE);
    let n = cross_check(
        &file,
        |n, h| quat_inputs(&mut rng, n, h, "C.5"),
        |f, x| {
            let (q, p, v) = (&x.q, &x.p, &x.v);
            // JPL's storage [q1 q2 q3 q4] and scalar-last storage [x y z w] are nalgebra's own
            // storage order `coords = [i, j, k, w]`: the relabellings (C.12) and (C.20).
            let (jq, jp) = (&q.coords, &p.coords);
            f.point(&[
                ("q0", q.w),
                ("q1", q.i),
                ("q2", q.j),
                ("q3", q.k),
                ("v1", v.x),
                ("v2", v.y),
                ("v3", v.z),
                ("q4", jq[3]),
                ("p1", jp[0]),
                ("p2", jp[1]),
                ("p3", jp[2]),
                ("p4", jp[3]),
                ("x", jq[0]),
                ("y", jq[1]),
                ("z", jq[2]),
                ("w", jq[3]),
            ])
        },
        |label, x| {
            let (q, p, v) = (&x.q, &x.p, &x.v);
            let n2 = q.norm_squared();
            let uq = UnitQuaternion::new_normalize(*q);
            match label {
                // Active rotation matrix: nalgebra's to_rotation_matrix (times |q|²).
                "C.3" | "C.4" | "C.6" => mat(&hom(q)),
                "C.7" => mat(&rot(q)),
                // Passive: nalgebra's inverse rotation, i.e. the transpose.
                "C.10" | "C.11" | "C.16" | "C.17" | "C.18" => {
                    mat(&(uq.inverse().to_rotation_matrix().into_inner() * n2))
                }
                // JPL's q ⊗ p is nalgebra's (Hamilton) p * q of the same components.
                "C.14" => quat(&(p * q)),
                // C(q ⊗ p) is the passive matrix of the Hamilton product p * q.
                "C.15" => mat(&hom(&(p * q)).transpose()),
                // q ⊗ (0, v) ⊗ q̄ (JPL) is nalgebra's inverse_transform_vector, times |q|².
                "C.19" => vec3(&(uq.inverse_transform_vector(v) * n2)),
                // Scalar-last storage [x y z w] read as nalgebra's coords.
                "C.21" | "C.22" => {
                    let stored = Quaternion::from(q.coords);
                    mat(&hom(&stored))
                }
                _ => panic!("forms.versor: no numeric check for ({label})"),
            }
        },
    );
    eprintln!("forms.versor: {n} comparisons");
}

#[test]
fn facts_match_nalgebra() {
    let file = Numeric::new("facts.versor");
    let mut rng = Rng::new(0xFAC7);
    let n = cross_check(
        &file,
        |n, h| quat_inputs(&mut rng, n, h, "F.14"),
        |f, x| {
            let (q, p, v) = (&x.q, &x.p, &x.v);
            f.point(&[
                ("q0", q.w),
                ("q1", q.i),
                ("q2", q.j),
                ("q3", q.k),
                ("p0", p.w),
                ("p1", p.i),
                ("p2", p.j),
                ("p3", p.k),
                ("v1", v.x),
                ("v2", v.y),
                ("v3", v.z),
            ])
        },
        |label, x| {
            let (q, p) = (&x.q, &x.p);
            let m = hom(q);
            let uq = UnitQuaternion::new_normalize(*q);
            match label {
                "F.6" => mat(&m),
                // Composition: nalgebra's Hamilton product p * q.
                "F.7" => mat(&hom(&(p * q))),
                "F.8" => mat(&(m * m.transpose())),
                "F.9" => vec![m.determinant()],
                "F.10" => mat(&hom(&-q)),
                "F.11" => mat(&hom(&q.conjugate())),
                "F.12" => vec3(&(m * q.imag())),
                "F.13" => vec![m.trace()],
                "F.15" => mat(&(rot(q) * rot(q).transpose())),
                "F.16" => mat(&(rot(q).transpose() * rot(q))),
                "F.17" => vec![rot(q).determinant()],
                "F.18" => mat(&(uq.inverse().to_rotation_matrix() * uq.to_rotation_matrix()).into_inner()),
                "F.19" => vec![rot(q).trace()],
                _ => panic!("facts.versor: no numeric check for ({label})"),
            }
        },
    );
    eprintln!("facts.versor: {n} comparisons");
}

#[test]
fn rotate_vector_forms_match_nalgebra() {
    let file = Numeric::new("rotate-vector.versor");
    let mut rng = Rng::new(0x5EC7);
    let n = cross_check(
        &file,
        |n, h| quat_inputs(&mut rng, n, h, "RV.7"),
        |f, x| {
            let (q, v) = (&x.q, &x.v);
            f.point(&[
                ("q0", q.w),
                ("q1", q.i),
                ("q2", q.j),
                ("q3", q.k),
                ("v0", x.v0),
                ("v1", v.x),
                ("v2", v.y),
                ("v3", v.z),
            ])
        },
        |label, x| {
            let (q, v) = (&x.q, &x.v);
            let n2 = q.norm_squared();
            match label {
                // |q|² times nalgebra's rotation of v by q / |q|.
                "RV.2" | "RV.5" => vec3(&(UnitQuaternion::new_normalize(*q) * v * n2)),
                // nalgebra's own quaternion products.
                "RV.3" => quat(&(q * Quaternion::from_imag(*v) * q.conjugate())),
                "RV.4" => quat(&(q * Quaternion::from_parts(x.v0, *v) * q.conjugate())),
                // nalgebra's `UnitQuaternion * Vector3` is the t-form: on a quaternion that is
                // NOT unit (new_unchecked) it returns exactly what (RV.6) says.
                "RV.6" => vec3(&(UnitQuaternion::new_unchecked(*q) * v)),
                "RV.8" | "RV.9" => vec3(&(UnitQuaternion::new_unchecked(*q) * v)),
                _ => panic!("rotate-vector.versor: no numeric check for ({label})"),
            }
        },
    );
    eprintln!("rotate-vector.versor: {n} comparisons");
}

#[derive(Debug)]
struct Angles {
    roll: f64,
    pitch: f64,
    yaw: f64,
    v: Vector3<f64>,
}

#[test]
fn euler_zyx_matches_nalgebra() {
    use std::f64::consts::FRAC_PI_2;
    let file = Numeric::new("euler-zyx.versor");
    let mut rng = Rng::new(0xE01E);
    let n = cross_check(
        &file,
        |n, h| {
            // Gimbal-lock claims (E.17) at pitch = ±90°, the others anywhere.
            let pitch = if h.iter().any(|h| h == "E.17") {
                if n % 2 == 0 { FRAC_PI_2 } else { -FRAC_PI_2 }
            } else {
                rng.angle()
            };
            Angles { roll: rng.angle(), pitch, yaw: rng.angle(), v: rng.vec3() }
        },
        |f, x| {
            let (s1, c1) = (x.roll / 2.0).sin_cos();
            let (s2, c2) = (x.pitch / 2.0).sin_cos();
            let (s3, c3) = (x.yaw / 2.0).sin_cos();
            f.point(&[
                ("c1", c1),
                ("s1", s1),
                ("c2", c2),
                ("s2", s2),
                ("c3", c3),
                ("s3", s3),
                ("v1", x.v.x),
                ("v2", x.v.y),
                ("v3", x.v.z),
            ])
        },
        |label, x| {
            let uq = UnitQuaternion::from_euler_angles(x.roll, x.pitch, x.yaw);
            let m = Rotation3::from_euler_angles(x.roll, x.pitch, x.yaw).into_inner();
            match label {
                "E.5" => quat(uq.as_ref()),
                "E.6" => vec![uq.as_ref().norm_squared()],
                "E.8" | "E.9" => mat(&m),
                "E.10" => vec![m[(2, 0)]],
                "E.11" => vec![m[(2, 1)]],
                "E.12" => vec![m[(2, 2)]],
                "E.13" => vec![m[(1, 0)]],
                "E.14" => vec![m[(0, 0)]],
                "E.15" => vec![m[(1, 1)]],
                "E.16" => vec![m[(1, 2)]],
                "E.18" => vec![m[(2, 0)] * m[(2, 0)]],
                // R11 = R21 = R32 = R33 = 0 at gimbal lock.
                "E.19" => vec![m[(0, 0)]],
                "E.20" => vec![m[(0, 1)]],
                "E.21" => vec![m[(0, 2)]],
                _ => panic!("euler-zyx.versor: no numeric check for ({label})"),
            }
        },
    );
    eprintln!("euler-zyx.versor: {n} comparisons");
}

/// The same file over angles: the point is the half angles' cos and sin, the expectations
/// nalgebra's from the angles themselves.
#[test]
fn euler_zyx_over_angles_matches_nalgebra() {
    use std::f64::consts::FRAC_PI_2;
    let file = Numeric::new("euler-zyx-angles.versor");
    let mut rng = Rng::new(0xE02E);
    let n = cross_check(
        &file,
        |n, h| {
            let pitch = if h.iter().any(|h| h == "EZ.13") {
                if n % 2 == 0 { FRAC_PI_2 } else { -FRAC_PI_2 }
            } else {
                rng.angle()
            };
            Angles { roll: rng.angle(), pitch, yaw: rng.angle(), v: rng.vec3() }
        },
        |f, x| {
            let (s1, c1) = (x.roll / 2.0).sin_cos();
            let (s2, c2) = (x.pitch / 2.0).sin_cos();
            let (s3, c3) = (x.yaw / 2.0).sin_cos();
            f.point(&[
                ("cos(roll/2)", c1),
                ("sin(roll/2)", s1),
                ("cos(pitch/2)", c2),
                ("sin(pitch/2)", s2),
                ("cos(yaw/2)", c3),
                ("sin(yaw/2)", s3),
                ("v1", x.v.x),
                ("v2", x.v.y),
                ("v3", x.v.z),
            ])
        },
        |label, x| {
            let uq = UnitQuaternion::from_euler_angles(x.roll, x.pitch, x.yaw);
            let m = Rotation3::from_euler_angles(x.roll, x.pitch, x.yaw).into_inner();
            match label {
                "EZ.2" => quat(uq.as_ref()),
                "EZ.3" => vec![uq.as_ref().norm_squared()],
                "EZ.5" | "EZ.6" => mat(&m),
                "EZ.7" => vec![m[(2, 0)]],
                "EZ.8" => vec![m[(2, 1)]],
                "EZ.9" => vec![m[(2, 2)]],
                "EZ.10" => vec![m[(1, 0)]],
                "EZ.11" => vec![m[(0, 0)]],
                "EZ.12" => vec![(x.pitch / 2.0).tan()],
                "EZ.14" => vec![m[(2, 0)] * m[(2, 0)]],
                "EZ.15" => vec![m[(0, 0)]],
                "EZ.16" => vec![m[(0, 1)]],
                "EZ.17" => vec![m[(0, 2)]],
                _ => panic!("euler-zyx-angles.versor: no numeric check for ({label})"),
            }
        },
    );
    eprintln!("euler-zyx-angles.versor: {n} comparisons");
}

#[test]
fn axis_angle_over_angles_matches_nalgebra() {
    use std::f64::consts::PI;
    let file = Numeric::new("axis-angle-angles.versor");
    let mut rng = Rng::new(0xA816);
    let n = cross_check(
        &file,
        |n, h| {
            let theta =
                if h.iter().any(|h| h == "AX.14") { if n % 2 == 0 { PI } else { -PI } } else { rng.angle() };
            AxisAngle { n: rng.axis(), theta, v: rng.vec3() }
        },
        |f, x| {
            let (s, c) = (x.theta / 2.0).sin_cos();
            f.point(&[
                ("cos(θ/2)", c),
                ("sin(θ/2)", s),
                ("n1", x.n.x),
                ("n2", x.n.y),
                ("n3", x.n.z),
                ("v1", x.v.x),
                ("v2", x.v.y),
                ("v3", x.v.z),
            ])
        },
        |label, x| {
            let m = Rotation3::from_axis_angle(&x.n, x.theta).into_inner();
            let uq = UnitQuaternion::from_axis_angle(&x.n, x.theta);
            match label {
                "AX.4" => vec![uq.as_ref().norm_squared()],
                "AX.5" => mat(&m),
                "AX.6" => vec3(&(uq * x.v)),
                "AX.7" => vec![1.0 - x.theta.cos()],
                "AX.8" => vec![x.theta.sin()],
                "AX.9" => vec![(x.theta / 2.0).tan()],
                "AX.10" => vec![m.trace()],
                "AX.11" => mat(&(m - m.transpose())),
                "AX.12" => vec3(&(m * x.n.into_inner())),
                "AX.13" => mat(&((m + m.transpose()) * 0.5 - Matrix3::identity() * x.theta.cos())),
                "AX.15" => mat(&(m + Matrix3::identity())),
                "AX.16" => quat(uq.as_ref()),
                _ => panic!("axis-angle-angles.versor: no numeric check for ({label})"),
            }
        },
    );
    eprintln!("axis-angle-angles.versor: {n} comparisons");
}

#[derive(Debug)]
struct AxisAngle {
    n: Unit<Vector3<f64>>,
    theta: f64,
    v: Vector3<f64>,
}

#[test]
fn axis_angle_matches_nalgebra() {
    use std::f64::consts::PI;
    let file = Numeric::new("axis-angle.versor");
    let mut rng = Rng::new(0xA815);
    let n = cross_check(
        &file,
        |n, h| {
            // (AA.14) is θ = 180°.
            let theta =
                if h.iter().any(|h| h == "AA.14") { if n % 2 == 0 { PI } else { -PI } } else { rng.angle() };
            AxisAngle { n: rng.axis(), theta, v: rng.vec3() }
        },
        |f, x| {
            let (s, c) = (x.theta / 2.0).sin_cos();
            f.point(&[
                ("c", c),
                ("s", s),
                ("n1", x.n.x),
                ("n2", x.n.y),
                ("n3", x.n.z),
                ("v1", x.v.x),
                ("v2", x.v.y),
                ("v3", x.v.z),
            ])
        },
        |label, x| {
            let m = Rotation3::from_axis_angle(&x.n, x.theta).into_inner();
            let uq = UnitQuaternion::from_axis_angle(&x.n, x.theta);
            let k = x.n.cross_matrix();
            match label {
                "AA.5" => vec3(&x.n.cross(&x.v)),
                "AA.6" => mat(&(k * k)),
                "AA.7" => vec![uq.as_ref().norm_squared()],
                "AA.8" => mat(&m),
                "AA.9" => vec3(&(uq * x.v)),
                "AA.10" => vec![m.trace()],
                "AA.11" => mat(&(m - m.transpose())),
                "AA.12" => vec3(&(m * x.n.into_inner())),
                "AA.13" => mat(&((m + m.transpose()) * 0.5 - Matrix3::identity() * x.theta.cos())),
                "AA.15" => mat(&(m + Matrix3::identity())),
                _ => panic!("axis-angle.versor: no numeric check for ({label})"),
            }
        },
    );
    eprintln!("axis-angle.versor: {n} comparisons");
}

#[test]
fn shepperd_identities_match_nalgebra() {
    let file = Numeric::new("shepperd.versor");
    let mut rng = Rng::new(0x5EBB);
    let n = cross_check(
        &file,
        |n, h| quat_inputs(&mut rng, n, h, "S.9"),
        |f, x| {
            let (q, v) = (&x.q, &x.v);
            // M is nalgebra's matrix of q (homogeneous, so (S.19) holds for any q).
            let m = hom(q);
            f.point(&[
                ("q0", q.w),
                ("q1", q.i),
                ("q2", q.j),
                ("q3", q.k),
                ("v1", v.x),
                ("v2", v.y),
                ("v3", v.z),
                ("r11", m[(0, 0)]),
                ("r12", m[(0, 1)]),
                ("r13", m[(0, 2)]),
                ("r21", m[(1, 0)]),
                ("r22", m[(1, 1)]),
                ("r23", m[(1, 2)]),
                ("r31", m[(2, 0)]),
                ("r32", m[(2, 1)]),
                ("r33", m[(2, 2)]),
            ])
        },
        |label, x| {
            let q = &x.q;
            let m = hom(q);
            let e = |i: usize, j: usize| m[(i - 1, j - 1)];
            // nalgebra's own matrix → quaternion (Shepperd's branches), with the sign of q and
            // its norm restored.
            let back = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rot(q)));
            let back = back.as_ref() * (q.norm() * back.as_ref().dot(q).signum());
            match label {
                "S.2" => vec![e(3, 2) - e(2, 3)],
                "S.3" => vec![e(1, 3) - e(3, 1)],
                "S.4" => vec![e(2, 1) - e(1, 2)],
                "S.5" => vec![e(1, 2) + e(2, 1)],
                "S.6" => vec![e(1, 3) + e(3, 1)],
                "S.7" => vec![e(2, 3) + e(3, 2)],
                "S.8" => vec![q.norm_squared() + m.trace()],
                "S.10" => vec![1.0 + m.trace()],
                "S.11" => vec![1.0 + e(1, 1) - e(2, 2) - e(3, 3)],
                "S.12" => vec![1.0 - e(1, 1) + e(2, 2) - e(3, 3)],
                "S.13" => vec![1.0 - e(1, 1) - e(2, 2) + e(3, 3)],
                "S.14" => vec![4.0],
                "S.15" => vec![back.i, back.j, back.k],
                "S.16" => vec![back.w, back.j, back.k],
                "S.17" => vec![back.w, back.i, back.k],
                "S.18" => vec![back.w, back.i, back.j],
                // The branches, from nalgebra's matrix entries (row i, column j).
                "S.20" => vec![1.0 + m.trace(), e(3, 2) - e(2, 3), e(1, 3) - e(3, 1), e(2, 1) - e(1, 2)],
                "S.21" => vec![
                    e(3, 2) - e(2, 3),
                    1.0 + e(1, 1) - e(2, 2) - e(3, 3),
                    e(1, 2) + e(2, 1),
                    e(1, 3) + e(3, 1),
                ],
                "S.22" => vec![
                    e(1, 3) - e(3, 1),
                    e(1, 2) + e(2, 1),
                    1.0 - e(1, 1) + e(2, 2) - e(3, 3),
                    e(2, 3) + e(3, 2),
                ],
                "S.23" => vec![
                    e(2, 1) - e(1, 2),
                    e(1, 3) + e(3, 1),
                    e(2, 3) + e(3, 2),
                    1.0 - e(1, 1) - e(2, 2) + e(3, 3),
                ],
                "S.24" => vec![4.0],
                _ => panic!("shepperd.versor: no numeric check for ({label})"),
            }
        },
    );
    eprintln!("shepperd.versor: {n} comparisons");
}

// ---------------------------------------------------------------------------------------------
// (b, continued) The inverse conversions documented in prose, against nalgebra

/// Roll, pitch, yaw from R = Rz Ry Rx, as euler-zyx.versor documents it (regular case and
/// both gimbal-lock branches).
fn rpy_from_matrix(m: &Matrix3<f64>) -> (f64, f64, f64) {
    use std::f64::consts::FRAC_PI_2;
    let r31 = m[(2, 0)];
    if r31.abs() < 1.0 {
        let pitch = -r31.asin();
        (m[(2, 1)].atan2(m[(2, 2)]), pitch, m[(1, 0)].atan2(m[(0, 0)]))
    } else if r31 <= -1.0 {
        // pitch = +90°: roll − yaw = atan2(R12, R13); yaw = 0.
        (m[(0, 1)].atan2(m[(0, 2)]), FRAC_PI_2, 0.0)
    } else {
        // pitch = −90°: roll + yaw = atan2(−R12, −R13); yaw = 0.
        ((-m[(0, 1)]).atan2(-m[(0, 2)]), -FRAC_PI_2, 0.0)
    }
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

fn max_abs(m: &Matrix3<f64>) -> f64 {
    m.iter().fold(0.0f64, |acc, x| acc.max(x.abs()))
}

#[test]
fn euler_inverse_matches_nalgebra_and_round_trips() {
    use std::f64::consts::FRAC_PI_2;
    let mut rng = Rng::new(0xE11E);
    for _ in 0..N_KERNEL {
        let (roll, pitch, yaw) = (rng.angle(), rng.range(-FRAC_PI_2, FRAC_PI_2), rng.angle());
        let m = Rotation3::from_euler_angles(roll, pitch, yaw);
        let (r, p, y) = rpy_from_matrix(m.matrix());
        for (a, b) in [(r, roll), (p, pitch), (y, yaw)] {
            assert!(angle_diff(a, b) < 1e-6, "({roll}, {pitch}, {yaw}) → ({r}, {p}, {y})");
        }
        // nalgebra's euler_angles, from the matrix and from the quaternion, agree with ours.
        let uq = UnitQuaternion::from_euler_angles(roll, pitch, yaw);
        for (nr, np, ny) in [m.euler_angles(), uq.euler_angles()] {
            for (a, b) in [(nr, r), (np, p), (ny, y)] {
                assert!(angle_diff(a, b) < 1e-6, "nalgebra ({nr}, {np}, {ny}) vs ({r}, {p}, {y})");
            }
        }
        let back = Rotation3::from_euler_angles(r, p, y);
        assert!(max_abs(&(back.matrix() - m.matrix())) < 1e-12);
    }
    // Gimbal lock: our branches round-trip at pitch = ±90°.
    for _ in 0..N_RANDOM {
        for pitch in [FRAC_PI_2, -FRAC_PI_2] {
            let m = Rotation3::from_euler_angles(rng.angle(), pitch, rng.angle());
            let (r, p, y) = rpy_from_matrix(m.matrix());
            assert_eq!((p, y), (pitch, 0.0));
            let back = Rotation3::from_euler_angles(r, p, y);
            assert!(max_abs(&(back.matrix() - m.matrix())) < 1e-12, "pitch {pitch}: {m} vs {back}");
        }
    }
}

/// Matrix → quaternion by the four branches shepperd.versor documents: pivot on the largest of
/// 4 qk² = 1 + tr R, 1 + R11 − R22 − R33, …; d = 2 √(4 qk²) = 4 qk.
fn shepperd(m: &Matrix3<f64>) -> Quaternion<f64> {
    let e = |i: usize, j: usize| m[(i - 1, j - 1)];
    let diag = [
        1.0 + e(1, 1) + e(2, 2) + e(3, 3),
        1.0 + e(1, 1) - e(2, 2) - e(3, 3),
        1.0 - e(1, 1) + e(2, 2) - e(3, 3),
        1.0 - e(1, 1) - e(2, 2) + e(3, 3),
    ];
    let k = (0..4).fold(0, |best, i| if diag[i] > diag[best] { i } else { best });
    let d = 2.0 * diag[k].sqrt();
    let (a, b, c) = (e(3, 2) - e(2, 3), e(1, 3) - e(3, 1), e(2, 1) - e(1, 2));
    let (f, g, h) = (e(1, 2) + e(2, 1), e(1, 3) + e(3, 1), e(2, 3) + e(3, 2));
    let [w, x, y, z] = match k {
        0 => [d / 4.0, a / d, b / d, c / d],
        1 => [a / d, d / 4.0, f / d, g / d],
        2 => [b / d, f / d, d / 4.0, h / d],
        _ => [c / d, g / d, h / d, d / 4.0],
    };
    Quaternion::new(w, x, y, z)
}

/// The same rotation: q and −q are (R(−q) = R(q), facts.versor (F.10)).
fn same_rotation(a: &Quaternion<f64>, b: &Quaternion<f64>) -> f64 {
    (a - b).norm().min((a + b).norm())
}

/// Rotations whose matrix → quaternion conversion is delicate: 180° turns (trace −1, q0 = 0),
/// the identity, and turns close to 180°.
fn hard_rotations() -> Vec<UnitQuaternion<f64>> {
    use std::f64::consts::PI;
    let axes = [
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        Vector3::new(1.0, 1.0, 0.0),
        Vector3::new(0.0, -1.0, 1.0),
        Vector3::new(1.0, 1.0, 1.0),
        Vector3::new(-1.0, 2.0, -3.0),
    ];
    let mut out = vec![UnitQuaternion::identity()];
    for a in axes {
        let a = Unit::new_normalize(a);
        for theta in [PI, -PI, PI - 1e-9, PI - 1e-4, 1e-9, 1e-4, PI / 2.0] {
            out.push(UnitQuaternion::from_axis_angle(&a, theta));
        }
    }
    out
}

#[test]
fn shepperd_branches_match_nalgebra_from_rotation_matrix() {
    let mut rng = Rng::new(0x5E99);
    let mut cases: Vec<UnitQuaternion<f64>> =
        (0..N_KERNEL).map(|_| UnitQuaternion::new_unchecked(rng.unit_quaternion())).collect();
    cases.extend(hard_rotations());
    for uq in cases {
        let rotation = uq.to_rotation_matrix();
        let m = rotation.into_inner();
        let ours = shepperd(&m);
        assert!(same_rotation(&ours, uq.as_ref()) < 1e-14, "{uq:?} → {ours:?}");
        let theirs = UnitQuaternion::from_rotation_matrix(&rotation);
        assert!(same_rotation(&ours, theirs.as_ref()) < 1e-14, "ours {ours:?}, nalgebra {theirs:?}");
        // nalgebra's iterative conversion and its nearest-rotation projection agree.
        let iterative = UnitQuaternion::from_matrix(&m);
        assert!(same_rotation(&ours, iterative.as_ref()) < 1e-9, "ours {ours:?}, from_matrix {iterative:?}");
        let projected = Rotation3::from_matrix(&m);
        let rebuilt = UnitQuaternion::new_normalize(ours).to_rotation_matrix();
        assert!(max_abs(&(projected.matrix() - rebuilt.matrix())) < 1e-9);
    }
}

/// Axis and angle from R, as axis-angle.versor documents it: cos θ = (tr R − 1)/2,
/// R − Rᵀ = 2 sin θ K, and near 180° the symmetric part (AA.13). The angle is in [0, π].
fn axis_angle_from_matrix(m: &Matrix3<f64>) -> Option<(Vector3<f64>, f64)> {
    let cos = (m.trace() - 1.0) / 2.0;
    let vee = Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]);
    let sin = vee.norm() / 2.0;
    let theta = sin.atan2(cos);
    if theta < 1e-12 {
        return None; // the identity: no axis
    }
    if sin > 1e-6 || cos > 0.0 {
        return Some((vee / (2.0 * sin), theta));
    }
    // Near 180°: (R + Rᵀ)/2 − cos θ I = (1 − cos θ) 𝐧 𝐧ᵀ (AA.13); its largest column is a
    // multiple of 𝐧, and the sign comes from R − Rᵀ = 2 sin θ K.
    let s = (m + m.transpose()) * 0.5 - Matrix3::identity() * cos;
    let k = (0..3).fold(0, |best, i| if s[(i, i)] > s[(best, best)] { i } else { best });
    let mut n = s.column(k).into_owned().normalize();
    if n.dot(&vee) < 0.0 {
        n = -n;
    }
    Some((n, theta))
}

#[test]
fn axis_angle_inverse_matches_nalgebra() {
    let mut rng = Rng::new(0xA8A8);
    let mut cases: Vec<UnitQuaternion<f64>> =
        (0..N_KERNEL).map(|_| UnitQuaternion::from_axis_angle(&rng.axis(), rng.angle())).collect();
    cases.extend(hard_rotations());
    for uq in cases {
        let rotation = uq.to_rotation_matrix();
        let m = rotation.into_inner();
        match (axis_angle_from_matrix(&m), rotation.axis_angle()) {
            (None, None) => {}
            (Some((n, theta)), theirs) => {
                let back = Rotation3::from_axis_angle(&Unit::new_normalize(n), theta).into_inner();
                assert!(max_abs(&(back - m)) < 1e-12, "{uq:?}: axis {n}, angle {theta}");
                // nalgebra's axis_angle: the same angle; the same axis away from 180°.
                let (na, nt) = theirs.expect("nalgebra finds an axis");
                assert!((nt - theta).abs() < 1e-7, "{uq:?}: angle {theta} vs nalgebra {nt}");
                if theta < std::f64::consts::PI - 1e-6 {
                    assert!((na.into_inner() - n).norm() < 1e-7, "{uq:?}: axis {n} vs nalgebra {na:?}");
                }
            }
            (None, Some(t)) => assert!(t.1 < 1e-7, "{uq:?}: nalgebra finds angle {}", t.1),
        }
    }
}

/// nalgebra's `euler_angles()` at gimbal lock takes the branches euler-zyx.versor documents:
/// yaw = 0 and roll = roll − yaw at pitch = +90°, roll = roll + yaw at pitch = −90°, and both
/// round-trip through `from_euler_angles`.
#[test]
fn nalgebra_euler_angles_at_gimbal_lock_take_the_documented_branches() {
    use std::f64::consts::FRAC_PI_2;
    let mut rng = Rng::new(0x61B);
    for _ in 0..N_RANDOM {
        let (roll, yaw) = (rng.angle(), rng.angle());
        for (pitch, determined) in [(FRAC_PI_2, roll - yaw), (-FRAC_PI_2, roll + yaw)] {
            let m = Rotation3::from_euler_angles(roll, pitch, yaw);
            let (r, p, y) = m.euler_angles();
            assert_eq!((p, y), (pitch, 0.0));
            assert!(
                angle_diff(r, determined) < 1e-9,
                "pitch {pitch}: nalgebra roll {r}, expected {determined}"
            );
            let (ours, _, _) = rpy_from_matrix(m.matrix());
            assert!(angle_diff(ours, r) < 1e-9);
            let back = Rotation3::from_euler_angles(r, p, y);
            assert!(max_abs(&(back.matrix() - m.matrix())) < 1e-12);
        }
    }
}

/// Layouts the conventions table states: nalgebra stores `[i, j, k, w]` (scalar last, JPL's and
/// ROS's order too) behind a scalar-first constructor, and its matrices column by column; versor's
/// matrix kernels return rows.
#[test]
fn nalgebra_storage_and_layout() {
    let q = Quaternion::new(4.0, 1.0, 2.0, 3.0);
    assert_eq!(q.coords.as_slice(), &[1.0, 2.0, 3.0, 4.0]);
    let m = Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0);
    assert_eq!(m.as_slice(), &[1.0, 4.0, 7.0, 2.0, 5.0, 8.0, 3.0, 6.0, 9.0]);
    let uq = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.4);
    let rows: [[f64; 3]; 3] = versor::matrix_from_xyzw([uq.i, uq.j, uq.k, uq.w]);
    let cols = uq.to_rotation_matrix().into_inner();
    for (i, row) in rows.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            assert!((x - cols.as_slice()[3 * j + i]).abs() < 1e-15);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The generated kernels versor::rotate::{rotate_unit, rotate} against nalgebra

fn wxyz(q: &Quaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

fn close3(a: [f64; 3], b: &Vector3<f64>, scale: f64, tol: f64) -> bool {
    (0..3).all(|i| (a[i] - b[i]).abs() <= tol * scale.max(1e-300))
}

#[test]
fn rotate_unit_matches_nalgebra() {
    let mut rng = Rng::new(0x0417);
    let mut worst = 0.0f64;
    let mut check = |uq: &UnitQuaternion<f64>, v: Vector3<f64>| {
        let got = versor::rotate::rotate_unit(wxyz(uq.as_ref()), [v.x, v.y, v.z]);
        let want = uq * v;
        let err = (0..3).map(|i| (got[i] - want[i]).abs()).fold(0.0, f64::max) / v.amax();
        worst = worst.max(err);
        assert!(err < 1e-14, "{uq:?} * {v}: versor {got:?}, nalgebra {want}");
        // The matrix route (A.38) agrees too.
        let m = versor::rotation(uq);
        assert!(close3(got, &(m * v), v.amax(), 1e-14), "{uq:?} * {v:?}: versor {got:?}, matrix {:?}", m * v);
    };
    for _ in 0..N_KERNEL {
        let uq = UnitQuaternion::new_unchecked(rng.unit_quaternion());
        check(&uq, rng.vec3());
        // −q is the same rotation.
        check(&UnitQuaternion::new_unchecked(-uq.into_inner()), rng.vec3());
    }
    for uq in hard_rotations() {
        for v in [Vector3::x(), Vector3::new(1e10, -3e9, 2.0), Vector3::new(1e-200, 0.0, -1e-200)] {
            check(&uq, v);
        }
    }
    // 180° about z: x ↦ −x exactly; a tiny angle moves v by about θ |v|.
    let half = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI);
    let r = versor::rotate::rotate_unit(wxyz(half.as_ref()), [1.0, 0.0, 0.0]);
    assert!((r[0] + 1.0).abs() < 1e-15 && r[1].abs() < 1e-15 && r[2] == 0.0, "{r:?}");
    let tiny = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1e-12);
    let r = versor::rotate::rotate_unit(wxyz(tiny.as_ref()), [1.0, 0.0, 0.0]);
    assert!((r[1] - 1e-12).abs() < 1e-27 && r[0] == 1.0, "{r:?}");
    // The passive map (JPL's C(q) v, MATLAB's DCM, nalgebra's inverse_transform_vector) is the
    // rotation by the conjugate, (C.10), (C.19).
    for _ in 0..N_RANDOM {
        let uq = UnitQuaternion::new_unchecked(rng.unit_quaternion());
        let v = rng.vec3();
        let c = uq.conjugate();
        let got = versor::rotate::rotate_unit(wxyz(c.as_ref()), [v.x, v.y, v.z]);
        assert!(close3(got, &uq.inverse_transform_vector(&v), v.amax(), 1e-14));
    }
    // f32 too.
    let uq32 = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.7f32);
    let got = versor::rotate::rotate_unit([uq32.w, uq32.i, uq32.j, uq32.k], [1.0f32, 2.0, 3.0]);
    let want = uq32 * Vector3::new(1.0f32, 2.0, 3.0);
    assert!((0..3).all(|i| (got[i] - want[i]).abs() < 1e-5), "{got:?} vs {want}");
    eprintln!("rotate_unit: worst relative error {worst:e}");
}

#[test]
fn rotate_unit_is_not_a_rotation_for_non_unit_input() {
    let mut rng = Rng::new(0x1107);
    for _ in 0..N_RANDOM {
        let q = rng.unit_quaternion() * rng.range(1.1, 2.0);
        let v = rng.vec3();
        let t_form = versor::rotate::rotate_unit(wxyz(&q), [v.x, v.y, v.z]);
        // Exactly what (RV.6) says: R v + (1 − |q|²) v, which is nalgebra's t-form on the
        // unnormalised quaternion...
        let n2 = q.norm_squared();
        let want = UnitQuaternion::new_normalize(q) * v * n2 + v * (1.0 - n2);
        assert!(close3(t_form, &want, 4.0 * v.amax(), 1e-14));
        assert!(close3(t_form, &(UnitQuaternion::new_unchecked(q) * v), 4.0 * v.amax(), 1e-14));
        // ... and neither the rotated vector nor |q|² times it.
        let rotated = UnitQuaternion::new_normalize(q) * v;
        assert!(
            !close3(t_form, &rotated, v.norm(), 1e-3) && !close3(t_form, &(rotated * n2), v.norm(), 1e-3)
        );
    }
}

#[test]
fn rotate_matches_nalgebra_for_any_quaternion() {
    let mut rng = Rng::new(0x4077);
    let check = |q: Quaternion<f64>, v: Vector3<f64>| {
        let got = versor::rotate::rotate(wxyz(&q), [v.x, v.y, v.z]);
        let n2 = q.norm_squared();
        let want = UnitQuaternion::new_normalize(q) * v * n2;
        assert!(close3(got, &want, n2 * v.amax(), 1e-14), "{q:?}, {v}: versor {got:?}, nalgebra {want}");
        // nalgebra's quaternion sandwich q (0, v) q̄, for any q.
        let sandwich = q * Quaternion::from_imag(v) * q.conjugate();
        assert!(close3(got, &sandwich.imag(), n2 * v.amax(), 1e-14));
    };
    for _ in 0..N_KERNEL {
        check(rng.any_quat(), rng.vec3());
        check(rng.unit_quaternion(), rng.vec3());
    }
    for uq in hard_rotations() {
        for scale in [1.0, 1e-5, 3.0, 1e5] {
            check(uq.into_inner() * scale, Vector3::new(0.3, -1.2, 2.5));
        }
    }
    // A unit quaternion: the rotated vector itself, the same as rotate_unit.
    let uq = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 1.0);
    let a = versor::rotate::rotate(wxyz(uq.as_ref()), [0.0, 1.0, 0.0]);
    let b = versor::rotate::rotate_unit(wxyz(uq.as_ref()), [0.0, 1.0, 0.0]);
    assert!((0..3).all(|i| (a[i] - b[i]).abs() < 1e-15));
    // The zero quaternion maps everything to 0.
    assert_eq!(versor::rotate::rotate([0.0; 4], [1.0, 2.0, 3.0]), [0.0; 3]);
    // Dividing by |q|² gives the rotation of a drifted quaternion.
    let q = uq.into_inner() * 1.01;
    let r = versor::rotate::rotate(wxyz(&q), [0.0, 1.0, 0.0]).map(|x| x / q.norm_squared());
    assert!(close3(r, &(uq * Vector3::y()), 1.0, 1e-15));
}

// ---------------------------------------------------------------------------------------------
// (c) Mutations: a wrong sign or order in a convention is caught

/// Every single-sign mutation of `range` in `src`: a binary `+`/`−` (spaces on both sides)
/// flipped, or a unary `−` (a space or bracket before it, none after) dropped. Each is the
/// byte range to replace and its replacement.
fn sign_mutations(src: &str, range: std::ops::Range<usize>) -> Vec<(std::ops::Range<usize>, &'static str)> {
    let text = &src[range.clone()];
    let mut out = Vec::new();
    for (i, _) in text.match_indices(" + ") {
        let at = range.start + i + 1;
        out.push((at..at + '+'.len_utf8(), "−"));
    }
    for (i, _) in text.match_indices('−') {
        let at = range.start + i;
        let before = src[..at].chars().next_back();
        let after = src[at + '−'.len_utf8()..].chars().next();
        let end = at + '−'.len_utf8();
        match (before, after) {
            (Some(' '), Some(' ')) => out.push((at..end, "+")),
            (Some(' ' | '(' | '[' | ';'), Some(c)) if !c.is_whitespace() => out.push((at..end, "")),
            _ => {}
        }
    }
    out.sort_by_key(|(r, _)| r.start);
    out
}

fn fails(r: &Replay, label: &str) -> bool {
    r.item(label).is_some_and(|i| i.links.iter().any(|l| matches!(l.verdict, Verdict::Fails(_))))
}

/// What a mutated claim got: a counterexample, or (where the hypotheses have no rational point
/// for the sampler to find, as cos(pitch) = 0, which needs c2 = ±1/√2) no verdict either way.
fn refuted(r: &Replay, label: &str) -> Option<&'static str> {
    let item = r.item(label)?;
    if item.links.iter().any(|l| matches!(l.verdict, Verdict::Fails(_))) {
        Some("fails")
    } else if item.links.iter().any(|l| matches!(l.verdict, Verdict::Undecided(_))) {
        Some("undecided")
    } else {
        None
    }
}

#[test]
fn a_flipped_sign_in_a_claim_fails_the_replay() {
    let cases: [(&str, &[&str]); 2] = [
        ("rotate-vector.versor", &["RV.2", "RV.5", "RV.6", "RV.8", "RV.9"]),
        ("euler-zyx.versor", &["E.5", "E.9", "E.10", "E.15", "E.16", "E.20", "E.21"]),
    ];
    let (mut mutants, mut undecided) = (0, 0);
    for (file, labels) in cases {
        let src = source(file);
        let r = load(file);
        for label in labels {
            let item = r.item(label).unwrap_or_else(|| panic!("{file}: no ({label})"));
            // After `assume cp = 0` (E.17) no rational counterexample exists: every point the
            // sampler tries must satisfy all hypotheses in force, and cos(pitch) = 0 needs
            // c2 = ±1/√2.
            let gimbal = r.item("E.17").map(|h| h.span.start);
            let irrational = file.starts_with("euler") && gimbal.is_some_and(|g| item.span.start > g);
            let signs = sign_mutations(&src, item.span.range());
            assert!(!signs.is_empty(), "{file}: ({label}) has no sign to flip");
            for (at, flipped) in signs {
                let mutated = format!("{}{flipped}{}", &src[..at.start], &src[at.end..]);
                let m = replay(file, &mutated, &Limits::default());
                let line = mutated[item.span.range().start..].lines().next().unwrap_or("");
                assert!(!m.verified(), "{file}: ({label}) still verifies with a flipped sign: {line}");
                match refuted(&m, label) {
                    Some("fails") => {}
                    Some(_) if irrational => undecided += 1,
                    other => panic!("{file}: ({label}) with a flipped sign is {other:?}: {line}"),
                }
                mutants += 1;
            }
        }
    }
    eprintln!("{mutants} sign mutants caught ({undecided} undecided for want of a rational point)");
    assert!(mutants >= 25, "only {mutants} mutants");
}

#[test]
fn other_convention_mistakes_fail_the_replay() {
    let mutate = |file: &str, from: &str, to: &str| -> Replay {
        let src = source(file);
        assert_eq!(src.matches(from).count(), 1, "{file}: `{from}` must occur once");
        replay(file, &src.replacen(from, to, 1), &Limits::default())
    };
    // The Euler order: Rx Ry Rz is not the quaternion qz ∘ qy ∘ qx.
    let r = mutate("euler-zyx.versor", "(E.8) R = Rz Ry Rx", "(E.8) R = Rx Ry Rz");
    assert!(fails(&r, "E.8"));
    // The quaternion product order: qx ∘ qy ∘ qz is not nalgebra's/tf2's components.
    let r = mutate("euler-zyx.versor", "let q = qz ∘ qy ∘ qx", "let q = qx ∘ qy ∘ qz");
    assert!(fails(&r, "E.5") && fails(&r, "E.8"));
    // Without the unit norm the two-cross-product form is not R v.
    let r = mutate("rotate-vector.versor", "(RV.7) assume q0² + q1² + q2² + q3² = 1", "");
    assert!(fails(&r, "RV.8") && fails(&r, "RV.9"));
    assert!(r.item("RV.2").is_some_and(|i| i.links.iter().all(|l| l.verdict == Verdict::Holds)));
    // t = 2 (v × 𝐪) is the rotation the other way.
    let r = mutate("rotate-vector.versor", "let t = 2 (𝐪 × v)", "let t = 2 (v × 𝐪)");
    assert!(fails(&r, "RV.8") && fails(&r, "RV.5"));
    // JPL's C is not R: it is the transpose.
    let r = mutate("forms.versor", "(C.16) Cq = transpose(R) = D", "(C.16) Cq = R = D");
    assert!(fails(&r, "C.16"));
    // JPL's product is not the Hamilton product in the same order.
    let r = mutate("forms.versor", "= (p4, 𝐩) ∘ (q4, 𝐪)", "= (q4, 𝐪) ∘ (p4, 𝐩)");
    assert!(fails(&r, "C.14"));
    // Passive is not active.
    let r = mutate("forms.versor", "(C.10) D = transpose(R) = Rc", "(C.10) D = R = Rc");
    assert!(fails(&r, "C.10"));
}
