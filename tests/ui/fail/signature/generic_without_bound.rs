#[versor::kernel(claim = "(A.38)", form = "unit")]
fn rotation<T>(q: [T; 4]) -> [[T; 3]; 3];

fn main() {
    let _ = rotation([1.0f64, 0.0, 0.0, 0.0]);
}
