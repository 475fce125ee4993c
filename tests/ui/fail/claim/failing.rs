// A copy of Annex A with one sign flipped in the first row of (A.38): the claim no longer holds,
// so no kernel is generated.
#[versor::kernel(claim = "(A.38)", derivation = "../../../../tests/ui/fail/claim/failing.versor")]
fn rotation(q: [f64; 4]) -> [[f64; 3]; 3];

fn main() {
    let _ = rotation([0.5; 4]);
}
