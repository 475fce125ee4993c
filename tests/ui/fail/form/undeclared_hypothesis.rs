// `form = "unit"` needs a hypothesis on the inputs, such as the unit norm; this derivation
// declares none.
#[versor::kernel(
    claim = "(B.2)",
    derivation = "../../../../tests/ui/fail/form/undeclared_hypothesis.versor",
    form = "unit"
)]
fn outer(q: [f64; 4]) -> [[f64; 3]; 3];

fn main() {
    let _ = outer([0.5; 4]);
}
