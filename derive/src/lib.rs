//! The proc-macro of versor. It is a thin shell: all the work — replaying the derivation,
//! checking the claim, choosing the form, optimising and emitting — is
//! [`versor_engine::kernel::expand`], a plain function the engine's tests call directly.
//!
//! Use it through the runtime crate, `versor::kernel` (and `versor::verify`, which proves a
//! hand-written function against a claim: [`versor_engine::rustcheck::expand`]); see their
//! documentation for the arguments.

use proc_macro::TokenStream;

/// Generates a kernel function from a verified claim of a derivation.
///
/// ```text
/// #[versor::kernel(claim = "(A.38)", form = "unit")]
/// pub fn rotation_unit<T: versor::Real>(q: [T; 4]) -> [[T; 3]; 3];
/// ```
///
/// Arguments: `claim` (required), `derivation = "path"` (relative to the crate's Cargo.toml) or
/// `derivation = "versor:NAME"` for a shipped one (`annex-a`, the default, `shepperd`,
/// `rotate-vector`, `axis-angle`, `euler-zyx`, `forms`, `facts`),
/// `form = "homogeneous" | "unit" | "normalised"` (or `"normalized"`),
/// `layout = "row-major" | "column-major"` for `[T; 9]` results, `real = path::Trait` for the
/// constant-conversion trait of generic kernels, `limits(name = N, …)`.
///
/// A pivoting kernel (form `"pivot"`) takes `branches = ["(S.20)", "(S.21)", "(S.22)", "(S.23)"]`
/// instead of `claim`: one verified claim `4 qk q = …` per component of a quaternion, evaluated
/// on the largest pivot; a generic `T` is then bound by `versor::RealOrd` (or
/// `real_ord = path::Trait`), which adds comparisons and `sqrt`. With `form = "select"` the same
/// kernel is emitted without branches: every branch is computed and the components are chosen by
/// selects, with the same result bit for bit, for loops that should vectorise.
///
/// ```text
/// #[versor::kernel(derivation = "…/shepperd.versor", branches = ["(S.20)", "(S.21)", "(S.22)", "(S.23)"])]
/// pub fn quaternion_from_rotation<T: versor::RealOrd>(m: [[T; 3]; 3]) -> [T; 4];
/// ```
///
/// The kernel promises only what was verified: `homogeneous` and `normalised` need a claim that
/// holds with no hypothesis, `unit` one whose only hypothesis is the unit norm of the quaternion
/// parameter; the generated documentation names the expression computed, the claim, the
/// hypotheses, the divisors that must not vanish, the cost and, for programs without division,
/// a proven rounding-error bound per entry.
///
/// Parameters are scalars `T`, vectors `[T; 3]`, quaternions `[T; 4]` and matrices `[[T; 3]; 3]`
/// (rows), each named as the derivation names the object; a lower-case name binds an upper-case
/// one (`m` binds `M`) when that is the only match.
#[proc_macro_attribute]
pub fn kernel(args: TokenStream, item: TokenStream) -> TokenStream {
    versor_engine::kernel::expand(args.into(), item.into()).into()
}

/// Proves that a hand-written function computes a verified claim, in exact real arithmetic,
/// and emits it unchanged; otherwise the build fails with the entry that differs, the
/// difference and a counterexample input, or with an error on the construct the checker cannot
/// read.
///
/// ```text
/// #[versor::verify(claim = "(A.38)", form = "unit")]
/// pub fn rot(q: [f64; 4]) -> [[f64; 3]; 3] { … }
/// ```
///
/// Arguments: `claim` (required), `derivation`, `form = "homogeneous" | "unit" | "normalised"`
/// and `limits(…)`, with the meanings and the contract of `#[kernel]`. The checker is
/// `versor_engine::rustcheck`; what it reads is in `docs/verifying-code.md`.
#[proc_macro_attribute]
pub fn verify(args: TokenStream, item: TokenStream) -> TokenStream {
    versor_engine::rustcheck::expand(args.into(), item.into()).into()
}
