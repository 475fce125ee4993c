// q is a quaternion of the annex: four components, not three.
#[versor::kernel(claim = "(A.38)")]
fn rotation(q: [f64; 3]) -> [[f64; 3]; 3];

fn main() {
    let _ = rotation([0.5; 3]);
}
