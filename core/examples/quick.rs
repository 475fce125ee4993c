fn main() {
    let q = [0.5f64, 0.5, 0.5, 0.5];
    println!("{:?}", versor::kernels::rotation_unit(q));
    println!("{:?}", versor::kernels::rotation_homogeneous([1.0f64, 2.0, 3.0, 4.0]));
    println!("{:?}", versor::kernels::rotation_normalised([1.0f64, 2.0, 3.0, 4.0]));
}
