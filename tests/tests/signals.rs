//! Input-signal generators: shapes, timing, sums, tables and rejected parameters.

use dasmat_core::signals::{InputSignal, PiecewiseLinear, Signal, SignalError, Sum, SweepKind, Term};

fn at(s: &Signal<f64>, t: f64) -> f64 {
    s.value(t)
}

#[test]
fn step_block_doublet_3211_ramp() {
    let step = Signal::Step {
        t0: 1.0,
        amplitude: 2.0,
    };
    assert_eq!([at(&step, 0.999), at(&step, 1.0), at(&step, 50.0)], [0.0, 2.0, 2.0]);
    let block = Signal::Block {
        t0: 1.0,
        width: 2.0,
        amplitude: 0.05,
    };
    assert_eq!(
        [at(&block, 0.9), at(&block, 1.0), at(&block, 2.99), at(&block, 3.0)],
        [0.0, 0.05, 0.05, 0.0]
    );
    let d = Signal::Doublet {
        t0: 0.0,
        width: 1.0,
        amplitude: 1.0,
    };
    assert_eq!([at(&d, 0.5), at(&d, 1.5), at(&d, 2.0)], [1.0, -1.0, 0.0]);
    let m = Signal::Multistep3211 {
        t0: 1.0,
        unit: 0.5,
        amplitude: 1.0,
    };
    // +3Δ, −2Δ, +Δ, −Δ, then 0; sampled mid-interval.
    let expect = [1.0, 1.0, 1.0, -1.0, -1.0, 1.0, -1.0, 0.0];
    for (k, e) in expect.iter().enumerate() {
        assert_eq!(at(&m, 1.0 + 0.5 * k as f64 + 0.25), *e, "3211 interval {k}");
    }
    // Zero mean over the 3211: 3 − 2 + 1 − 1 = 1 unit: not zero, as designed.
    let r = Signal::Ramp {
        t0: 2.0,
        t1: 4.0,
        amplitude: -1.0,
    };
    assert_eq!([at(&r, 1.0), at(&r, 3.0), at(&r, 9.0)], [0.0, -0.5, -1.0]);
    assert_eq!(at(&Signal::Constant { value: 3.5 }, -7.0), 3.5);
}

#[test]
fn sine_and_sweeps() {
    let s = Signal::Sine {
        t0: 1.0,
        duration: 10.0,
        amplitude: 2.0,
        frequency: 0.25,
        phase: 0.0,
    };
    assert!((at(&s, 2.0) - 2.0).abs() < 1e-12);
    assert_eq!(at(&s, 11.0), 0.0);
    for kind in [SweepKind::Linear, SweepKind::Logarithmic] {
        let sw: Signal<f64> = Signal::Sweep {
            t0: 0.0,
            duration: 20.0,
            amplitude: 1.0,
            f0: 0.1,
            f1: 2.0,
            kind,
        };
        assert!((sw.frequency(0.0) - 0.1).abs() < 1e-12);
        assert!((sw.frequency(19.999999) - 2.0).abs() < 1e-5);
        // The phase is the integral of 2π f: check dφ/dt = 2π f at a few times via zero
        // crossings spacing ≈ 1/(2 f).
        let mut last = None;
        let mut crossings = vec![];
        let n = 200_000;
        for i in 0..n {
            let t = 20.0 * i as f64 / n as f64;
            let v = at(&sw, t);
            if let Some(p) = last {
                if p < 0.0 && v >= 0.0 || p > 0.0 && v <= 0.0 {
                    crossings.push(t);
                }
            }
            last = Some(v);
        }
        for w in crossings.windows(2).step_by(7) {
            let mid = 0.5 * (w[0] + w[1]);
            let f = 0.5 / (w[1] - w[0]);
            assert!(
                (f / sw.frequency(mid) - 1.0).abs() < 0.02,
                "{kind:?} at {mid}: {f} vs {}",
                sw.frequency(mid)
            );
        }
    }
}

#[test]
fn tables_and_sums() {
    let tab: PiecewiseLinear<f64, 8> = PiecewiseLinear::from_points(&[(0.0, 0.0), (1.0, 2.0), (3.0, -2.0)]).unwrap();
    assert_eq!(
        [tab.value(-1.0), tab.value(0.5), tab.value(2.0), tab.value(10.0)],
        [0.0, 1.0, 0.0, -2.0]
    );
    let mut sum: Sum<f64, 4, 8> = Sum::new();
    sum.push(Signal::Constant { value: -0.05 }).unwrap();
    sum.push(Signal::Block {
        t0: 1.0,
        width: 2.0,
        amplitude: 0.0524,
    })
    .unwrap();
    sum.push_term(Term::Table(tab)).unwrap();
    assert!((sum.value(0.5) - (-0.05 + 1.0)).abs() < 1e-15);
    assert!((sum.value(1.5) - (-0.05 + 0.0524 + 1.0)).abs() < 1e-15);
    sum.push(Signal::Constant { value: 1.0 }).unwrap();
    assert_eq!(sum.push(Signal::Constant { value: 1.0 }), Err(SignalError::Full));
    assert_eq!(sum.len(), 4);
}

#[test]
fn bad_parameters_are_rejected() {
    let mut tab: PiecewiseLinear<f64, 2> = PiecewiseLinear::new();
    tab.push(0.0, 1.0).unwrap();
    assert_eq!(tab.push(0.0, 2.0), Err(SignalError::NotIncreasing(1)));
    assert_eq!(tab.push(f64::NAN, 2.0), Err(SignalError::NotFinite));
    tab.push(1.0, 1.0).unwrap();
    assert_eq!(tab.push(2.0, 1.0), Err(SignalError::Full));
    let bad = [
        (
            Signal::Block {
                t0: 0.0,
                width: 0.0,
                amplitude: 1.0,
            },
            SignalError::NonPositiveDuration,
        ),
        (
            Signal::Ramp {
                t0: 2.0,
                t1: 1.0,
                amplitude: 1.0,
            },
            SignalError::NonPositiveDuration,
        ),
        (
            Signal::Step {
                t0: f64::NAN,
                amplitude: 1.0,
            },
            SignalError::NotFinite,
        ),
        (
            Signal::Sine {
                t0: 0.0,
                duration: 1.0,
                amplitude: 1.0,
                frequency: -1.0,
                phase: 0.0,
            },
            SignalError::BadFrequency,
        ),
        (
            Signal::Sweep {
                t0: 0.0,
                duration: 1.0,
                amplitude: 1.0,
                f0: 0.0,
                f1: 1.0,
                kind: SweepKind::Logarithmic,
            },
            SignalError::BadFrequency,
        ),
    ];
    let mut sum: Sum<f64, 8, 0> = Sum::new();
    for (s, e) in bad {
        assert_eq!(s.validate(), Err(e));
        assert_eq!(sum.push(s), Err(e));
    }
    assert!(sum.is_empty());
    assert!(SignalError::NotIncreasing(3).to_string().contains("point 3"));
}

#[test]
fn f32_signals_work_too() {
    let m = Signal::Multistep3211 {
        t0: 0.0f32,
        unit: 1.0,
        amplitude: 0.1,
    };
    assert_eq!(m.value(3.5), -0.1);
    let sw = Signal::Sweep {
        t0: 0.0f32,
        duration: 10.0,
        amplitude: 1.0,
        f0: 0.5,
        f1: 5.0,
        kind: SweepKind::Logarithmic,
    };
    assert!(sw.value(3.3).abs() <= 1.0);
}
