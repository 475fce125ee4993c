#[versor::kernel(claim = "(A.38)", limits(colour = 3))]
fn rotation(q: [f64; 4]) -> [[f64; 3]; 3];

fn main() {
    let _ = rotation([0.5; 4]);
}
