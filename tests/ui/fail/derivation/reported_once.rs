// The file's errors are reported once, on the first kernel built from it; the others point there.
#[versor::kernel(derivation = "../../../../tests/ui/fail/derivation/reported_once.versor", claim = "(T.3)")]
fn first(q: [f64; 4]) -> [f64; 4];

#[versor::kernel(derivation = "../../../../tests/ui/fail/derivation/reported_once.versor", claim = "(T.3)")]
fn second(q: [f64; 4]) -> [f64; 4];

#[versor::kernel(derivation = "../../../../tests/ui/fail/derivation/reported_once.versor", claim = "(T.3)")]
fn third(q: [f64; 4]) -> [f64; 4];

fn main() {
    let _ = (first([0.5; 4]), second([0.5; 4]), third([0.5; 4]));
}
