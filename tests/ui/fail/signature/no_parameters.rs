#[versor::kernel(claim = "(A.38)")]
fn rotation() -> [[f64; 3]; 3];

fn main() {
    let _ = rotation();
}
