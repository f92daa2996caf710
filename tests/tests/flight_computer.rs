//! The flight computer's portable logic (f32, as on the Cortex-M4F) flying the simulated Beaver
//! in process: altitude hold, then altitude and heading select, in calm air and in wind.

use dasmat_core::aircraft::beaver::{beaver, cruise_request, NU, NX};
use dasmat_core::fc::{sensor_frame, Autopilot, Gains, PitchMode, RollMode};
use dasmat_core::frames::{body_velocity, EulerAngles};
use dasmat_core::integrators::rk4_step;
use dasmat_core::math::Vec3;
use dasmat_core::wind::{body_wind, ConstantWind, WindField, WindInput};

struct Run {
    t: Vec<f64>,
    h: Vec<f64>,
    psi: Vec<f64>,
    /// Final position (north, east).
    end: (f64, f64),
}

fn fly(wind: Option<ConstantWind<f64>>, seconds: f64) -> Run {
    let ac = beaver::<f64>();
    let trim = ac.trim(&cruise_request()).unwrap();
    let trim_u: Vec<f32> = trim.u.iter().map(|v| *v as f32).collect();
    let mut ap = Autopilot::new(0.02, &trim_u, trim.x[7] as f32, Gains::default()).unwrap();
    let wind_at = |x: &[f64; NX]| match &wind {
        None => WindInput::CALM,
        Some(w) => body_wind(
            &w.sample(Vec3::new(x[9], x[10], -x[11]), 0.0),
            &EulerAngles::new(x[6], x[7], x[8]).dcm_earth_to_body(),
            Vec3::new(x[3], x[4], x[5]),
            body_velocity(x[0], x[1], x[2]),
        ),
    };
    let (mut x, mut u) = (trim.x, trim.u);
    let mut run = Run {
        t: vec![],
        h: vec![],
        psi: vec![],
        end: (0.0, 0.0),
    };
    let steps = (seconds / 0.01) as usize;
    for k in 0..steps {
        let t = k as f64 * 0.01;
        if k % 2 == 0 {
            if k == 4000 {
                ap.set_pitch_mode(PitchMode::AltitudeSelect(1828.8 + 50.0));
                ap.set_roll_mode(RollMode::HeadingSelect(30f32.to_radians()));
            }
            let e = ac.evaluate(&x, &u, &wind_at(&x)).unwrap();
            let frame = sensor_frame(&ac.observe(&x, &e));
            let cmd = ap.step(&frame, k as u64);
            for (ui, c) in u.iter_mut().zip(cmd.commands.iter()).take(NU) {
                *ui = *c as f64;
            }
            run.t.push(t);
            run.h.push(x[11]);
            run.psi.push(x[6]);
        }
        let uu = u;
        let mut f = |_t: f64, xs: &[f64; NX]| ac.derivatives(xs, &uu, &wind_at(xs));
        x = rk4_step(&mut f, t, &x, 0.01).unwrap();
    }
    run.end = (x[9], x[10]);
    run
}

fn check(run: &Run, what: &str) {
    if std::env::var("DASMAT_TRACE").is_ok() {
        for (k, t) in run.t.iter().enumerate().step_by(250) {
            println!("t {t:6.1} H {:9.3} psi {:7.3}", run.h[k], run.psi[k].to_degrees());
        }
    }
    let band = |from: f64, to: f64, v: &[f64]| -> (f64, f64) {
        run.t
            .iter()
            .zip(v)
            .filter(|(t, _)| **t >= from && **t < to)
            .fold((f64::MAX, f64::MIN), |(lo, hi), (_, x)| (lo.min(*x), hi.max(*x)))
    };
    let (lo, hi) = band(0.0, 40.0, &run.h);
    assert!(
        lo > 1828.8 - 1.0 && hi < 1828.8 + 1.0,
        "{what}: altitude hold band {lo}..{hi}"
    );
    let (lo, hi) = band(110.0, 140.0, &run.h);
    assert!(
        lo > 1878.8 - 2.0 && hi < 1878.8 + 2.0,
        "{what}: altitude select captured: {lo}..{hi}"
    );
    let (lo, hi) = band(110.0, 140.0, &run.psi);
    assert!(
        (lo.to_degrees() - 30.0).abs() < 2.0 && (hi.to_degrees() - 30.0).abs() < 2.0,
        "{what}: heading captured {}..{}",
        lo.to_degrees(),
        hi.to_degrees()
    );
    println!(
        "{what}: altitude {:.2}..{:.2} m after capture, heading {:.2}..{:.2} deg",
        band(110.0, 140.0, &run.h).0,
        band(110.0, 140.0, &run.h).1,
        lo.to_degrees(),
        hi.to_degrees()
    );
}

#[test]
fn autopilot_holds_and_captures_in_calm_air() {
    check(&fly(None, 140.0), "calm");
}

#[test]
fn autopilot_holds_and_captures_in_wind() {
    let windy = fly(Some(ConstantWind::from_direction(8.0, 270f64.to_radians())), 140.0);
    check(&windy, "wind 8 m/s from 270°");
    // The wind carried the aircraft 8 m/s × 140 s east; a uniform wind leaves the air-relative
    // motion, and so the autopilot's work, unchanged.
    let calm = fly(None, 140.0);
    assert!(
        (windy.end.1 - calm.end.1 - 8.0 * 140.0).abs() < 1.0,
        "drift {}",
        windy.end.1 - calm.end.1
    );
}
