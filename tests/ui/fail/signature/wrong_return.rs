// (A.38) is a matrix: the result is `[[T; 3]; 3]` or `[T; 9]`, not `[T; 3]`.
#[versor::kernel(claim = "(A.38)")]
fn rotation(q: [f64; 4]) -> [f64; 3];

fn main() {
    let _ = rotation([0.5; 4]);
}
