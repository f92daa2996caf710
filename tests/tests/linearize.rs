//! Linearization of the Beaver about its cruise trim and the modes of the result.

use dasmat_core::aircraft::beaver::{beaver, cruise_request, NU, NX};
use dasmat_core::integrators::rk4_step;
use dasmat_core::linearize::{LinearModel, LATERAL_STATES, LONGITUDINAL_STATES};
use dasmat_core::math::Complex;
use dasmat_core::modes::{analyse, ModeKind};
use dasmat_core::outputs::SignalId;
use dasmat_core::trim::TrimResult;
use dasmat_core::wind::WindInput;

fn cruise() -> TrimResult<f64, NX, NU> {
    beaver::<f64>().trim(&cruise_request()).unwrap()
}

fn lin<const P: usize>(outputs: [SignalId; P], step: f64) -> LinearModel<f64, NX, NU, P> {
    let t = cruise();
    beaver::<f64>()
        .linearize_with_step(&t.x, &t.u, &[0.0; 6], outputs, step)
        .unwrap()
}

#[test]
fn jacobians_agree_with_smaller_steps() {
    let a = lin([SignalId::Nz], 6e-6);
    let b = lin([SignalId::Nz], 6e-7);
    let scale = |m: &[[f64; NX]; NX], i: usize| m[i].iter().fold(1e-3f64, |s, v| s.max(v.abs()));
    for i in 0..NX {
        for j in 0..NX {
            let d = (a.a[i][j] - b.a[i][j]).abs() / scale(&a.a, i);
            assert!(d < 1e-6, "A[{i}][{j}]: {} vs {} ({d:e})", a.a[i][j], b.a[i][j]);
        }
        for j in 0..NU {
            let s = a.b[i].iter().fold(1e-6f64, |s, v| s.max(v.abs()));
            assert!((a.b[i][j] - b.b[i][j]).abs() / s < 1e-6, "B[{i}][{j}]");
        }
        for j in 0..6 {
            let s = a.e[i].iter().fold(1e-6f64, |s, v| s.max(v.abs()));
            assert!((a.e[i][j] - b.e[i][j]).abs() / s < 1e-6, "E[{i}][{j}]");
        }
    }
    assert!((a.c[0][1] - b.c[0][1]).abs() < 1e-6 * a.c[0][1].abs());
}

#[test]
fn known_entries() {
    let l = lin([SignalId::Alpha, SignalId::Nz], 6e-6);
    let x = l.x0;
    // θ̇ = q cos φ − r sin φ: ∂θ̇/∂q = cos φ = 1; ψ̇: ∂ψ̇/∂r = cos φ / cos θ.
    assert!((l.a[7][4] - 1.0).abs() < 1e-9);
    assert!((l.a[6][5] - 1.0 / x[7].cos()).abs() < 1e-9);
    // Positions are linear in V: ∂ẋe/∂V = ẋe/V; wind adds directly: ∂ẋe/∂uw = cos θ cos ψ.
    assert!((l.a[9][0] - l.xdot0[9] / x[0]).abs() < 1e-9);
    assert!((l.e[9][0] - x[7].cos()).abs() < 1e-9);
    // Nothing depends on xe, ye.
    assert!((0..NX).all(|i| l.a[i][9] == 0.0 && l.a[i][10] == 0.0));
    // The output α is the state α.
    assert!((l.c[0][1] - 1.0).abs() < 1e-10 && l.c[0].iter().enumerate().all(|(j, v)| j == 1 || v.abs() < 1e-10));
    assert!(l.d[0].iter().all(|v| v.abs() < 1e-10));
    // The elevator pitches the nose down (Cmδe < 0): ∂q̇/∂δe < 0.
    assert!(l.b[4][0] < 0.0);
    let (along, blong) = l.longitudinal(&beaver::<f64>().trim_controls.unwrap());
    assert_eq!(along[0][1], l.a[0][1]);
    assert_eq!(blong[3][0], l.b[4][0]);
    let (alat, _) = l.lateral(&beaver::<f64>().trim_controls.unwrap());
    assert_eq!(alat[2][0], l.a[LATERAL_STATES[2]][LATERAL_STATES[0]]);
    assert_eq!(LONGITUDINAL_STATES[2], 7);
}

#[test]
fn linear_model_predicts_a_small_elevator_step() {
    let ac = beaver::<f64>();
    let t = cruise();
    let l = lin::<0>([], 6e-6);
    let de = 1e-3;
    let mut u = t.u;
    u[0] += de;
    let (h, n) = (0.01, 500);
    let mut f = |_t: f64, x: &[f64; NX]| ac.derivatives(x, &u, &WindInput::CALM);
    let mut lin_f = |_t: f64, dx: &[f64; NX]| -> Result<[f64; NX], ()> {
        Ok(core::array::from_fn(|i| {
            (0..NX).map(|j| l.a[i][j] * dx[j]).sum::<f64>() + l.b[i][0] * de
        }))
    };
    let (mut x, mut dx) = (t.x, [0.0; NX]);
    for _ in 0..n {
        x = rk4_step(&mut f, 0.0, &x, h).unwrap();
        dx = rk4_step(&mut lin_f, 0.0, &dx, h).unwrap();
    }
    for (i, name) in [(0, "V"), (1, "alpha"), (4, "q"), (7, "theta"), (11, "H")] {
        let nl = x[i] - t.x[i];
        assert!(
            (nl - dx[i]).abs() < 0.01 * nl.abs().max(1e-6),
            "{name}: nonlinear {nl:e} linear {:e}",
            dx[i]
        );
    }
}

#[test]
fn cruise_modes_are_the_classic_five_and_plausible() {
    let l = lin::<0>([], 6e-6);
    let modes = analyse(&l.a).unwrap();
    for m in modes.iter() {
        println!(
            "{:<28} λ = {:>9.5} {:+.5}i  ωn {:.4} rad/s  ζ {:.4}  period {:?}  τ {:?}",
            m.kind.name(),
            m.eigenvalue.re,
            m.eigenvalue.im,
            m.natural_frequency,
            m.damping,
            m.period,
            m.time_constant
        );
    }
    let get = |k| *modes.find(k).unwrap_or_else(|| panic!("no {k:?} mode"));
    let sp = get(ModeKind::ShortPeriod);
    assert!((1.0..10.0).contains(&sp.natural_frequency) && (0.3..1.0).contains(&sp.damping));
    let ph = get(ModeKind::Phugoid);
    assert!((10.0..60.0).contains(&ph.period.unwrap()) && (0.0..0.3).contains(&ph.damping));
    let dr = get(ModeKind::DutchRoll);
    assert!((0.5..3.0).contains(&dr.natural_frequency) && (0.05..0.8).contains(&dr.damping));
    let roll = get(ModeKind::RollSubsidence);
    assert!((0.05..1.0).contains(&roll.time_constant.unwrap()));
    let spiral = get(ModeKind::Spiral);
    assert!(spiral.time_constant.unwrap().abs() > 5.0);
    assert!(sp.natural_frequency > 5.0 * ph.natural_frequency);
    // 12 states: 2 + 2 + 2 pairs, roll, spiral, height, and 3 neutral (ψ, xe, ye).
    assert_eq!(
        modes.iter().map(|m| if m.oscillatory { 2 } else { 1 }).sum::<usize>(),
        12
    );
    assert_eq!(modes.iter().filter(|m| m.kind == ModeKind::Neutral).count(), 3);
    assert!(modes.find(ModeKind::Height).is_some());
    // Each eigenpair satisfies A v = λ v over the states that feed back (positions and heading
    // are pure integrators and left out).
    for m in modes.iter().filter(|m| m.kind != ModeKind::Neutral) {
        for i in [0, 1, 2, 3, 4, 5, 7, 8, 11] {
            let mut s = Complex::ZERO;
            for j in [0, 1, 2, 3, 4, 5, 7, 8, 11] {
                s = s + m.eigenvector[j].scale(l.a[i][j]);
            }
            let r = (s - m.eigenvalue * m.eigenvector[i]).abs();
            assert!(r < 1e-8, "{:?}: residual {r:e} in row {i}", m.kind);
        }
    }
    // Time to half amplitude of the short period: ln 2 / (ζ ωn).
    assert!((sp.time_to_half.unwrap() - core::f64::consts::LN_2 / (sp.damping * sp.natural_frequency)).abs() < 1e-12);
}
