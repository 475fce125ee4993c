#[versor::kernel(claim = "(A.99)")]
fn rotation(q: [f64; 4]) -> [[f64; 3]; 3];

fn main() {
    let _ = rotation([0.5; 4]);
}
