// The derivation file has invalid UTF-8 bytes (0xFF 0xFE) on its fourth line.
#[versor::kernel(claim = "(B.1)", derivation = "../../../../tests/ui/fail/derivation/not_utf8.versor")]
fn rotation(q: [f64; 4]) -> [[f64; 3]; 3];

fn main() {
    let _ = rotation([0.5; 4]);
}
