//! The breakpoint location of the core's tables (`calc::table::BreakpointSet::locate`): its
//! first guess from evenly spaced breakpoints must find the interval a plain search finds, on
//! any breakpoint set, at and between the breakpoints, in f32 and f64.

use dasmat_core::calc::{BreakpointSet, Extrapolate};
use dasmat_core::Scalar;

/// The interval by a linear scan: the largest i ≤ n − 2 with bp[i] ≤ x (0 below and for NaN).
fn scanned<S: Scalar>(bp: &[S], x: S) -> usize {
    (0..bp.len() - 1).rev().find(|&i| bp[i] <= x).unwrap_or(0)
}

fn next_up<S: Scalar>(x: S, k: i32) -> S {
    // A few ulps either side: x ± k · ε · max(|x|, 1) · 0.6 lands one or two ulps away.
    x + S::c(k as f64) * S::EPSILON * x.abs().max(S::ONE) * S::c(0.6)
}

fn check_sets<S: Scalar>() {
    let sets: Vec<Vec<f64>> = vec![
        (0..12).map(|i| -10.0 + 5.0 * i as f64).collect(), // the F-16's α
        vec![-24.0, -12.0, 0.0, 12.0, 24.0],               // its elevator
        (0..7).map(|i| 0.1 * i as f64).collect(),          // 0.1 steps: not exact in binary
        vec![0.0, 1e-3, 0.5, 0.51, 7.0, 100.0, 1e4],       // far from even
        vec![-1.0, 1.0],
        (0..200).map(|i| (i as f64).powi(2)).collect(),
    ];
    let mut checked = 0;
    for set in &sets {
        let numbers: Vec<S> = set.iter().map(|&v| S::c(v)).collect();
        let bp = BreakpointSet {
            offset: 0,
            len: numbers.len() as u16,
            extrapolate: Extrapolate::Both,
        };
        let (lo, hi) = (numbers[0], numbers[numbers.len() - 1]);
        let mut xs: Vec<S> = Vec::new();
        for &b in &numbers {
            for k in -3..=3 {
                xs.push(next_up(b, k));
            }
        }
        for j in 0..=1000 {
            xs.push(lo + (hi - lo) * S::c(j as f64 / 1000.0));
        }
        for x in xs {
            let (i, t, outside) = bp.locate(&numbers, x);
            let want = scanned(&numbers, x);
            assert_eq!(i, want, "x {} in {set:?}", x.to_f64());
            let (x0, x1) = (numbers[i], numbers[i + 1]);
            assert_eq!(t.to_f64(), ((x - x0) / (x1 - x0)).to_f64(), "t at {}", x.to_f64());
            assert_eq!(outside, x < lo || x > hi);
            checked += 1;
        }
        // NaN and the infinities keep their old answers: interval 0 / last, t NaN / ±∞.
        let (i, t, outside) = bp.locate(&numbers, S::c(f64::NAN));
        assert!(i == 0 && t.to_f64().is_nan() && !outside);
        let (i, _, outside) = bp.locate(&numbers, S::c(f64::INFINITY));
        assert!(i == numbers.len() - 2 && outside);
        let (i, _, outside) = bp.locate(&numbers, S::c(f64::NEG_INFINITY));
        assert!(i == 0 && outside);
    }
    println!("{checked} locations checked");
}

#[test]
fn the_first_guess_finds_the_interval_a_search_finds_in_f64() {
    check_sets::<f64>();
}

#[test]
fn the_first_guess_finds_the_interval_a_search_finds_in_f32() {
    check_sets::<f32>();
}
