// (C.3) holds only under the unit norm (C.1): its left side is not the first column of |q|² R
// for other q, so the homogeneous form, which promises any input, is refused.
#[versor::kernel(
    derivation = "../../../../tests/ui/fail/form/contract.versor",
    claim = "(C.3)",
    form = "homogeneous"
)]
fn column(q: [f64; 4]) -> [f64; 3];

fn main() {
    let _ = column([0.5; 4]);
}
