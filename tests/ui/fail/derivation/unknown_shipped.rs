// A shipped derivation is named `versor:NAME`: a misspelt name gets the closest and the list.
#[versor::kernel(derivation = "versor:shepherd", branches = ["(S.20)", "(S.21)", "(S.22)", "(S.23)"])]
fn from_rotation(m: [[f64; 3]; 3]) -> [f64; 4];

fn main() {
    let _ = from_rotation([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
}
