// (C.5) needs q3 = 0 (C.4) besides the unit norm: the unit form assumes only the unit norm.
#[versor::kernel(
    derivation = "../../../../tests/ui/fail/form/contract.versor",
    claim = "(C.5)",
    form = "unit"
)]
fn column(q: [f64; 4]) -> [f64; 3];

fn main() {
    let _ = column([0.5; 4]);
}
