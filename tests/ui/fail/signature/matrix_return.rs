// A kernel returns plain arrays: another matrix type is an unsupported return shape, not an
// element-type mismatch.
#[versor::kernel(claim = "(A.38)")]
fn rotation(q: [f64; 4]) -> nalgebra::Matrix3<f64>;

fn main() {
    let _ = rotation([0.5; 4]);
}
