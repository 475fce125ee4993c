// The annex's `p` is q ∘ x′, a product, not an object made of distinct symbols.
#[versor::kernel(claim = "(A.38)")]
fn rotation(p: [f64; 4]) -> [[f64; 3]; 3];

fn main() {
    let _ = rotation([0.5; 4]);
}
