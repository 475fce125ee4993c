#[versor::kernel(claim = "(A.38)", layout = "diagonal")]
fn rotation(q: [f64; 4]) -> [f64; 9];

fn main() {
    let _ = rotation([0.5; 4]);
}
