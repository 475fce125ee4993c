// A loop is not read: the error is on the loop, never a silent pass.
#[versor::verify(claim = "(A.38)", form = "unit")]
fn rotation(q: [f64; 4]) -> [[f64; 3]; 3] {
    let s = q[0];
    for _ in 0..2 {}
    [[s, s, s], [s, s, s], [s, s, s]]
}

fn main() {
    let _ = rotation([1.0, 0.0, 0.0, 0.0]);
}
