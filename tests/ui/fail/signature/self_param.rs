struct Frame;

impl Frame {
    #[versor::kernel(claim = "(A.38)")]
    fn rotation(&self, q: [f64; 4]) -> [[f64; 3]; 3];
}

fn main() {
    let _ = Frame.rotation([0.5; 4]);
}
