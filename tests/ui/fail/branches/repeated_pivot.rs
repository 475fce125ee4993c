// Two branches that divide by the same component: (S.21) is given twice, so no branch pivots on
// q2. The error goes on the second literal.
#[versor::kernel(
    derivation = "../../../../engine/derivations/conventions/shepperd.versor",
    branches = ["(S.20)", "(S.21)", "(S.21)", "(S.23)"]
)]
fn from_rotation<T: versor::RealOrd>(m: [[T; 3]; 3]) -> [T; 4];

fn main() {
    let _ = from_rotation([[1.0f64, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
}
