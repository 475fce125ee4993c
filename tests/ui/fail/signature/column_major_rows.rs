// `[[T; 3]; 3]` is rows by construction: a column-major layout needs `[T; 9]`.
#[versor::kernel(claim = "(A.38)", layout = "column-major")]
fn rotation(q: [f64; 4]) -> [[f64; 3]; 3];

fn main() {
    let _ = rotation([0.5; 4]);
}
