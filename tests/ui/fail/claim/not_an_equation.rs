// (A.1) of the annex is a definition, `let q = (q0, ⟨q1 q2 q3⟩)`, not an equation.
#[versor::kernel(claim = "(A.1)")]
fn rotation(q: [f64; 4]) -> [[f64; 3]; 3];

fn main() {
    let _ = rotation([0.5; 4]);
}
