// The macro writes the body; a function with one of its own is refused.
#[versor::kernel(claim = "(A.38)")]
fn rotation(q: [f64; 4]) -> [[f64; 3]; 3] {
    let _ = q;
    [[0.0; 3]; 3]
}

fn main() {}
