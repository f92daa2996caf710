//! A loop for instruction-count profiles of the Beaver's derivative evaluation:
//! `cargo build --release -p dasmat-core --example profile_beaver`, then
//! `valgrind --tool=callgrind target/release/examples/profile_beaver 20000`
//! (the argument is the number of evaluations; default 20 million for a timed run).

use dasmat_core::aircraft::beaver::{beaver, fdc_cruise_trim};
use dasmat_core::wind::WindInput;

fn main() {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_000_000);
    let (x, u) = fdc_cruise_trim::<f64>();
    let model = beaver::<f64>();
    let mut acc = 0.0;
    let t = std::time::Instant::now();
    for i in 0..n {
        let mut xi = std::hint::black_box(x);
        xi[4] = (i & 7) as f64 * 1e-4;
        if let Ok(d) = model.derivatives(&xi, &u, &WindInput::CALM) {
            acc += d[0];
        }
    }
    let dt = t.elapsed().as_secs_f64();
    println!(
        "{:.1} ns per evaluation, {:.2} M/s ({acc})",
        dt / n as f64 * 1e9,
        n as f64 / dt / 1e6
    );
}
