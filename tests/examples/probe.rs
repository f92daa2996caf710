use dasmat_core::control::*;
fn main() {
    let mut ss = StateSpace::new([[-2.0]], [2.0], [1.0], 0.0, 0.01).unwrap();
    println!("{:?}", ss);
    for _ in 0..5 {
        println!("{}", ss.step(1.0));
    }
}
