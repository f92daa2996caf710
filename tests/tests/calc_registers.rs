//! The register classes of the core's programs (`calc::Program::with_registers`): a program runs
//! in the smallest class that holds it, whether that class is run in the caller's frame (64 and
//! 128 registers) or out of line (256 … 4096), and a program larger than the caller's limit
//! computes nothing and says so.

use dasmat_core::calc::{Op, Program};
use dasmat_core::Scalar;

/// A chain over `n` registers: r₀ is the input, rₖ = rₖ₋₁ + r₀, so r_{n−1} = n r₀.
fn chain<S: Scalar>(n: u16) -> Program<'static, S> {
    let ops: Vec<Op> = (1..n).map(|k| Op::Add(k, k - 1, 0)).collect();
    let mut p = Program::<S>::empty(1);
    p.ops = Box::leak(ops.into_boxed_slice());
    p.registers = n;
    p
}

fn last<S: Scalar, const R: usize>(p: &Program<'_, S>, x: S) -> (S, bool) {
    let n = p.registers as usize;
    // A program beyond the limit reads an empty file of 64 registers.
    p.with_registers::<R, _>(
        |r| r[0] = x,
        |r, outside| (r.get(n - 1).copied().unwrap_or(S::ZERO), outside),
    )
}

fn check<S: Scalar>() {
    // Either side of each class border, the in-frame classes and the out-of-line ones.
    for n in [2u16, 64, 65, 128, 129, 256, 257, 1000, 2048, 4096] {
        let p = chain::<S>(n);
        assert_eq!(p.validate::<4096>(), Ok(()), "{n} registers");
        let (v, outside) = last::<S, 4096>(&p, S::c(1.5));
        assert_eq!(v, S::c(1.5 * n as f64), "{n} registers");
        assert!(!outside, "{n} registers");
        assert!(!p.run(&mut vec![S::c(1.5); n as usize]), "{n} registers: run");
        // With a limit below the program's class: nothing computed, and flagged.
        let (v, outside) = last::<S, 128>(&p, S::c(1.5));
        if n <= 128 {
            assert_eq!((v, outside), (S::c(1.5 * n as f64), false), "{n} registers, limit 128");
        } else {
            assert!(outside, "{n} registers, limit 128: not flagged");
            assert_eq!(v, S::ZERO, "{n} registers, limit 128: computed");
        }
    }
}

#[test]
fn programs_run_in_every_register_class_in_line_or_out_of_line_and_refuse_beyond_the_limit() {
    check::<f64>();
    check::<f32>();
}
