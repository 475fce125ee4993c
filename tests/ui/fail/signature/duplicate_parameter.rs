#[versor::kernel(claim = "(A.38)")]
fn rotation(q: [f64; 4], q: [f64; 4]) -> [[f64; 3]; 3];

fn main() {}
