// A misspelt form gets the closest one suggested, and the list of all of them.
#[versor::kernel(claim = "(A.38)", form = "unti")]
fn rotation(q: [f64; 4]) -> [[f64; 3]; 3];

fn main() {
    let _ = rotation([0.5; 4]);
}
