//! Control blocks: responses against their continuous-time definitions.

use dasmat_core::control::{
    Block, BlockError, Delay, FirstOrder, Gain, GainSchedule, LeadLag, Pid, RateLimit, Saturation, SecondOrder,
    StateSpace, TransferFunction,
};

fn run<B: Block<f64>>(b: &mut B, u: f64, n: usize) -> Vec<f64> {
    (0..n).map(|_| b.step(u)).collect()
}

#[test]
fn first_order_is_exact_for_held_inputs() {
    let (tau, dt) = (0.5, 0.01);
    let mut f = FirstOrder::new(tau, dt).unwrap();
    let y = run(&mut f, 1.0, 300);
    for (k, v) in y.iter().enumerate() {
        let exact = 1.0 - (-((k + 1) as f64) * dt / tau).exp();
        assert!((v - exact).abs() < 1e-14, "sample {k}");
    }
    let mut lim = FirstOrder::new(0.1, dt)
        .unwrap()
        .with_limits(-0.2, 0.3)
        .unwrap()
        .with_rate_limit(1.0)
        .unwrap();
    let y = run(&mut lim, 1.0, 100);
    assert!(y.windows(2).all(|w| w[1] - w[0] <= 1.0 * dt + 1e-15), "rate limited");
    assert!((y.last().unwrap() - 0.3).abs() < 1e-15, "position limited");
}

#[test]
fn tustin_transfer_functions() {
    let dt = 0.02;
    // 1/(τ s + 1) by Tustin: DC gain 1, and close to the exact lag.
    let mut tf: TransferFunction<f64, 4> = TransferFunction::new(&[1.0], &[0.5, 1.0], dt).unwrap();
    assert!((tf.dc_gain() - 1.0).abs() < 1e-14);
    let y = run(&mut tf, 1.0, 100);
    let exact = 1.0 - (-2.0f64 / 0.5).exp();
    assert!((y[99] - exact).abs() < 1e-3, "{} vs {exact}", y[99]);
    // Second-order ωn²/(s² + 2ζωn s + ωn²): settles at 1 with the textbook overshoot.
    let (wn, z) = (4.0, 0.3);
    let mut tf2: TransferFunction<f64, 4> =
        TransferFunction::new(&[wn * wn], &[1.0, 2.0 * z * wn, wn * wn], 0.001).unwrap();
    let y = run(&mut tf2, 1.0, 10_000);
    let peak = y.iter().cloned().fold(f64::MIN, f64::max);
    let os = (-std::f64::consts::PI * z / (1.0f64 - z * z).sqrt()).exp();
    assert!((peak - 1.0 - os).abs() < 2e-3, "overshoot {} vs {os}", peak - 1.0);
    assert!((y[9999] - 1.0).abs() < 2e-5, "settled: e^(−ζωn·10 s) = 6e-6");
    // Reset to steady state: no transient.
    tf2.reset(2.0);
    assert!((tf2.step(2.0) - 2.0).abs() < 1e-9);
    let mut ll = LeadLag::new(2.0, 1.0, 0.1, dt).unwrap();
    let y = run(&mut ll, 1.0, 500);
    assert!(
        (y[499] - 2.0).abs() < 1e-9 && y[0] > 2.0,
        "lead: overshoots its DC gain first"
    );
    assert_eq!(
        TransferFunction::<f64, 2>::new(&[1.0], &[0.0, 1.0], dt).unwrap_err(),
        BlockError::BadSystem
    );
    assert_eq!(
        TransferFunction::<f64, 1>::new(&[1.0], &[1.0, 2.0, 1.0], dt).unwrap_err(),
        BlockError::BadSystem
    );
}

#[test]
fn pid_with_anti_windup() {
    let dt = 0.01;
    let mut p = Pid::new(2.0, 0.0, 0.0, 0.01, dt).unwrap();
    assert_eq!(p.step(0.5), 1.0);
    let mut pi = Pid::new(0.0, 1.0, 0.0, 0.01, dt).unwrap();
    let y = run(&mut pi, 1.0, 100);
    assert!((y[99] - 1.0).abs() < 1e-12, "∫1 dt over 1 s");
    // Saturated: the integrator stops winding up, so the output leaves the limit as soon as the
    // error reverses.
    let mut sat = Pid::new(1.0, 5.0, 0.0, 0.01, dt)
        .unwrap()
        .with_limits(-1.0, 1.0)
        .unwrap();
    run(&mut sat, 10.0, 500);
    assert!(sat.integral() < 0.2, "integral wound up to {}", sat.integral());
    assert!(sat.step(-0.5) < 1.0);
    // Derivative of a ramp: kd · slope after the filter settles.
    let mut d = Pid::new(0.0, 0.0, 1.0, 0.02, dt).unwrap();
    let mut last = 0.0;
    for k in 0..200 {
        last = d.step(0.3 * k as f64 * dt);
    }
    assert!((last - 0.3).abs() < 1e-6);
    assert!(Pid::new(1.0, 0.0, 0.0, 0.0, dt).is_err());
    assert!(Pid::new(1.0, f64::NAN, 0.0, 0.1, dt).is_err());
}

#[test]
fn second_order_actuator_state_space_and_static_blocks() {
    let mut a = SecondOrder::new(30.0, 0.7, 0.01)
        .unwrap()
        .with_limits(-0.3, 0.3)
        .unwrap()
        .with_rate_limit(1.0)
        .unwrap();
    let y = run(&mut a, 0.2, 100);
    assert!((y[99] - 0.2).abs() < 1e-6);
    // Rate limit 1/s: 0.2 takes at least 0.2 s.
    assert!(y[18] < 0.2);
    let mut ss = StateSpace::new([[-2.0]], [2.0], [1.0], 0.0, 0.01).unwrap();
    let y = run(&mut ss, 1.0, 1000);
    assert!(
        (y[999] - 1.0).abs() < 1e-8,
        "DC gain −C A⁻¹ B = 1 (after 10 s: e^(−20) left)"
    );
    let mut g = Gain { k: -3.0 };
    assert_eq!(g.step(2.0), -6.0);
    let mut s = Saturation::new(-1.0, 2.0).unwrap();
    assert_eq!((s.step(-5.0), s.step(5.0), s.step(0.5)), (-1.0, 2.0, 0.5));
    assert_eq!(Saturation::new(1.0, 0.0).unwrap_err(), BlockError::BadLimits);
    let mut r = RateLimit::new(2.0, 0.1).unwrap();
    assert_eq!(run(&mut r, 1.0, 6), vec![0.2, 0.4, 0.6000000000000001, 0.8, 1.0, 1.0]);
    let mut d: Delay<f64, 8> = Delay::new(3).unwrap();
    assert_eq!(
        (1..=6).map(|k| d.step(k as f64)).collect::<Vec<_>>(),
        vec![0.0, 0.0, 0.0, 1.0, 2.0, 3.0]
    );
    assert_eq!(Delay::<f64, 4>::new(4).unwrap_err(), BlockError::TooLong);
    let mut gs = GainSchedule::new([30.0, 50.0], [2.0, 1.0]).unwrap();
    gs.schedule(40.0);
    assert_eq!(gs.step(1.0), 1.5);
}
