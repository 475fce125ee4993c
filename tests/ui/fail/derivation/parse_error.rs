// The derivation has an unbalanced bracket: the error is on the derivation literal and quotes
// the derivation's own file:line:col.
#[versor::kernel(claim = "(B.2)", derivation = "../../../../tests/ui/fail/derivation/parse_error.versor")]
fn rotation(q: [f64; 4]) -> [[f64; 3]; 3];

fn main() {
    let _ = rotation([0.5; 4]);
}
