use dasmat_core::aircraft::beaver::beaver;
use dasmat_core::trim::*;
fn main() {
    let ac = beaver::<f64>();
    for (v, g, df) in [(35.0, 0.15, 0.0), (35.0, 0.0, 0.0), (35.0, -0.05, 0.0), (35.0, 0.05, 0.0), (36.0, 0.1, 0.0)] {
        let mut req = TrimRequest::level(v, 1828.8, g, [0.0, 0.0, 0.0, df, 1800.0, 20.0]);
        req.max_iterations = 50;
        match ac.trim(&req) { Ok(r) => println!("{v} {g}: alpha {} u {:?}", r.x[1], r.u), Err(e) => println!("{v} {g}: {e}") }
    }
}
