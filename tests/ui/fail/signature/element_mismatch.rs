#[versor::kernel(claim = "(A.38)")]
fn rotation(q: [f32; 4]) -> [[f64; 3]; 3];

fn main() {
    let _ = rotation([1.0, 0.0, 0.0, 0.0]);
}
