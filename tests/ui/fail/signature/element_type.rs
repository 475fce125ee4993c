// The element type is f32, f64 or a type parameter of the function.
#[versor::kernel(claim = "(A.38)")]
fn rotation(q: [u8; 4]) -> [[u8; 3]; 3];

fn main() {
    let _ = rotation([1; 4]);
}
