// A pivoting kernel compares and takes square roots: `versor::Real` is not enough.
#[versor::kernel(
    derivation = "../../../../engine/derivations/conventions/shepperd.versor",
    branches = ["(S.20)", "(S.21)", "(S.22)", "(S.23)"]
)]
fn from_rotation<T: versor::Real>(m: [[T; 3]; 3]) -> [T; 4];

fn main() {
    let _ = from_rotation([[1.0f64, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
}
