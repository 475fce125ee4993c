// 0.1 is not a binary fraction: the error names the literal.
#[versor::verify(derivation = "versor:rotate-vector", claim = "(RV.8)", form = "unit")]
fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let t = 0.1 * v[0] * q[0];
    [t, t, t]
}

fn main() {
    let _ = rotate([1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
}
