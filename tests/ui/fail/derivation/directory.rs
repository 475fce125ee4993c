// `.` is the crate's own directory, not a derivation file.
#[versor::kernel(claim = "(A.38)", derivation = ".")]
fn rotation(q: [f64; 4]) -> [[f64; 3]; 3];

fn main() {
    let _ = rotation([0.5; 4]);
}
