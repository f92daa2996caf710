//! Data compatibility (flight-path reconstruction): the kinematic equations driven by the
//! accelerometers and rate gyros, checked against the air data, attitudes, altitude and (where
//! the data have them) positions by an extended Kalman filter and a Rauch–Tung–Striebel
//! smoother (Klein & Morelli, ch. 10).
//!
//! State x = [u, v, w (m/s, body, relative to the earth), φ, θ, ψ (rad), h (m), bₐₓ, bₐᵧ, bₐ𝓏
//! (m/s²), b_p, b_q, b_r (rad/s), b_α, b_β (rad), b_V (m/s), k_α, k_β (scale factors), w_N,
//! w_E (m/s, a constant horizontal wind, the air's velocity north and east), x_N, y_E (m)],
//! inputs the measured specific force a and rates ω (corrected a − bₐ, ω − b_ω), flat earth:
//!
//! u̇ = r v − q w − g sin θ + aₓ,  v̇ = p w − r u + g cos θ sin φ + aᵧ,
//! ẇ = q u − p v + g cos θ cos φ + a𝓏,  Euler-angle rates from p, q, r,
//! with gravity of the altitude g = g₀ (R / (R + h))² (g₀ = 9.80665 m/s², R = 6,371,020 m: at
//! 1,829 m it is 0.0056 m/s² below g₀, which a constant g₀ would put into the Az bias),
//! ḣ = u sin θ − v sin φ cos θ − w cos φ cos θ,  (ẋ_N, ẏ_E) = the first two rows of C_eb (u, v, w),
//! biases, scale factors and wind constant;
//!
//! measurements, with the air's velocity (u, v, w)ₐ = (u, v, w) − C_be (w_N, w_E, 0) and
//! Vₐ = |(u, v, w)ₐ|: V = Vₐ + b_V, α = (1 + k_α) atan(wₐ/uₐ) + b_α,
//! β = (1 + k_β) asin(vₐ/Vₐ) + b_β, φ, θ, h, and ψ, x_N, y_E where the data have `psi`, `xe`
//! and `ye`. The wind and the airspeed bias are told apart only by positions (or heading
//! changes); the attitudes are taken as unbiased (an attitude bias trades with the
//! accelerometer and vane biases). The filter's process noise comes from the accelerometer
//! and gyro noise through the input Jacobian; the transition and measurement Jacobians are
//! central differences. The smoother gives the reconstructed states and the biases with their
//! standard deviations.

use super::data::FlightData;
use dasmat_core::atmosphere::fdc_gravity;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

const NX: usize = 22;

/// Noise standard deviations of the instruments (SI, rad).
#[derive(Clone, Copy, Debug)]
pub struct Noise {
    /// Accelerometers (m/s²).
    pub accel: f64,
    /// Rate gyros (rad/s).
    pub gyro: f64,
    /// Airspeed (m/s).
    pub airspeed: f64,
    /// Vanes (rad).
    pub vane: f64,
    /// Attitudes (rad).
    pub attitude: f64,
    /// Altitude (m).
    pub altitude: f64,
    /// Positions `xe`, `ye` (m).
    pub position: f64,
}

impl Default for Noise {
    fn default() -> Self {
        Self {
            accel: 0.02,
            gyro: 0.1f64.to_radians(),
            airspeed: 0.2,
            vane: 0.1f64.to_radians(),
            attitude: 0.1f64.to_radians(),
            altitude: 1.0,
            position: 1.5,
        }
    }
}

/// An estimated instrument bias, scale factor (`alpha_scale`, `beta_scale`) or wind component
/// (`wind_north`, `wind_east`, m/s).
#[derive(Clone, Debug, Serialize)]
pub struct Bias {
    /// The channel.
    pub channel: &'static str,
    /// Estimate (the channel's unit).
    pub value: f64,
    /// Standard deviation.
    pub sd: f64,
}

/// The reconstruction.
#[derive(Clone, Debug)]
pub struct Reconstruction {
    /// The data with the reconstructed V, α, β, φ, θ, ψ, H and the bias-corrected rates and
    /// accelerations (at the c.g.).
    pub data: FlightData,
    /// The biases.
    pub biases: Vec<Bias>,
}

fn f(x: &[f64], a: [f64; 3], w: [f64; 3]) -> [f64; NX] {
    let (u, v, ww, phi, th) = (x[0], x[1], x[2], x[3], x[4]);
    let (ax, ay, az) = (a[0] - x[7], a[1] - x[8], a[2] - x[9]);
    let (p, q, r) = (w[0] - x[10], w[1] - x[11], w[2] - x[12]);
    let (sp, cp, st, ct) = (phi.sin(), phi.cos(), th.sin(), th.cos());
    let g = fdc_gravity(x[6]);
    let mut d = [0.0; NX];
    d[0] = r * v - q * ww - g * st + ax;
    d[1] = p * ww - r * u + g * ct * sp + ay;
    d[2] = q * u - p * v + g * ct * cp + az;
    d[3] = p + st / ct * (q * sp + r * cp);
    d[4] = q * cp - r * sp;
    d[5] = (q * sp + r * cp) / ct;
    d[6] = u * st - v * sp * ct - ww * cp * ct;
    let c = dcm_earth_from_body(phi, th, x[5]);
    d[20] = c[0][0] * u + c[0][1] * v + c[0][2] * ww;
    d[21] = c[1][0] * u + c[1][1] * v + c[1][2] * ww;
    d
}

/// C_eb: body to earth (north, east, down) for the Euler angles φ, θ, ψ.
fn dcm_earth_from_body(phi: f64, th: f64, psi: f64) -> [[f64; 3]; 3] {
    let (sp, cp, st, ct, ss, cs) = (phi.sin(), phi.cos(), th.sin(), th.cos(), psi.sin(), psi.cos());
    [
        [ct * cs, sp * st * cs - cp * ss, cp * st * cs + sp * ss],
        [ct * ss, sp * st * ss + cp * cs, cp * st * ss - sp * cs],
        [-st, sp * ct, cp * ct],
    ]
}

/// Which measurements the data have besides V, α, β, φ, θ, h.
#[derive(Clone, Copy)]
struct Measured {
    psi: bool,
    position: bool,
}

fn h(x: &[f64], m: Measured) -> Vec<f64> {
    let c = dcm_earth_from_body(x[3], x[4], x[5]);
    // The wind along body axes: C_be (w_N, w_E, 0), C_be = C_ebᵀ.
    let wb: [f64; 3] = core::array::from_fn(|i| c[0][i] * x[18] + c[1][i] * x[19]);
    let (ua, va, wa) = (x[0] - wb[0], x[1] - wb[1], x[2] - wb[2]);
    let vt = (ua * ua + va * va + wa * wa).sqrt();
    let mut y = vec![
        vt + x[15],
        (1.0 + x[16]) * wa.atan2(ua) + x[13],
        (1.0 + x[17]) * (va / vt).asin() + x[14],
        x[3],
        x[4],
        x[6],
    ];
    if m.psi {
        y.push(x[5]);
    }
    if m.position {
        y.extend([x[20], x[21]]);
    }
    y
}

/// The measured specific force and rates at the two ends of a step.
#[derive(Clone, Copy)]
struct Inputs {
    a: [[f64; 3]; 2],
    w: [[f64; 3]; 2],
}

/// One step of the state over `dt`: the midpoint rule (RK2) with the inputs interpolated
/// linearly between the samples. (Inputs held over the step lag the integrated velocities and
/// attitudes by half a sample, Δt/2 · a — at 25 Hz and 3 m/s² of manoeuvre 0.06 m/s, 0.08° of
/// α —, which the biases then absorb.)
fn step(x: &[f64], u: &Inputs, dt: f64) -> Vec<f64> {
    let k1 = f(x, u.a[0], u.w[0]);
    let mid: Vec<f64> = (0..NX).map(|i| x[i] + 0.5 * dt * k1[i]).collect();
    let half = |v: &[[f64; 3]; 2]| core::array::from_fn(|i| 0.5 * (v[0][i] + v[1][i]));
    let k2 = f(&mid, half(&u.a), half(&u.w));
    (0..NX).map(|i| x[i] + dt * k2[i]).collect()
}

/// Reconstructs the flight path of `d`, its vanes and accelerometer at `alpha_vane`,
/// `beta_vane`, `accelerometer` from the c.g. (body axes, m) where the data's channels come
/// from those sensors (their readings are first brought to the c.g.).
pub fn reconstruct(
    d: &FlightData,
    noise: &Noise,
    alpha_vane: [f64; 3],
    beta_vane: [f64; 3],
    accelerometer: [f64; 3],
) -> Result<Reconstruction, String> {
    let need = [
        "V", "alpha", "beta", "p", "q", "r", "phi", "theta", "H", "Ax", "Ay", "Az",
    ];
    d.check(&need, NX)?;
    let n = d.len();
    let c = |s: &str| d.get(s).map(|v| v.to_vec());
    let (vm, am, bm) = (c("V")?, c("alpha")?, c("beta")?);
    let (pm, qm, rm) = (c("p")?, c("q")?, c("r")?);
    let (phim, thm, hm) = (c("phi")?, c("theta")?, c("H")?);
    let psim = d.channels.get("psi").cloned().unwrap_or_else(|| vec![0.0; n]);
    let (mut axm, mut aym, mut azm) = (c("Ax")?, c("Ay")?, c("Az")?);
    let dt = d.dt();
    let from = |ch: &str, s: &str| d.sources.get(ch).is_some_and(|c| c == s);
    let (mut am, mut bm) = (am, bm);
    if from("alpha", "alpha_vane") {
        (0..n).for_each(|k| am[k] += qm[k] * alpha_vane[0] / vm[k]);
    }
    if from("beta", "beta_vane") {
        (0..n).for_each(|k| bm[k] -= (rm[k] * beta_vane[0] - pm[k] * beta_vane[2]) / vm[k]);
    }
    if from("Ax", "Ax_s") {
        let dv = |x: &[f64]| -> Vec<f64> {
            (0..n)
                .map(|k| {
                    (x[(k + 1).min(n - 1)] - x[k.saturating_sub(1)])
                        / (dt * ((k + 1).min(n - 1) - k.saturating_sub(1)) as f64)
                })
                .collect()
        };
        let (pd, qd, rd) = (dv(&pm), dv(&qm), dv(&rm));
        let r = nalgebra::Vector3::from(accelerometer);
        for k in 0..n {
            let w = nalgebra::Vector3::new(pm[k], qm[k], rm[k]);
            let wd = nalgebra::Vector3::new(pd[k], qd[k], rd[k]);
            let e = wd.cross(&r) + w.cross(&w.cross(&r));
            axm[k] -= e.x;
            aym[k] -= e.y;
            azm[k] -= e.z;
        }
    }
    let meas = Measured {
        psi: d.channels.contains_key("psi"),
        position: d.channels.contains_key("xe") && d.channels.contains_key("ye"),
    };
    let mut need_more = vec![];
    if meas.psi {
        need_more.push("psi");
    }
    if meas.position {
        need_more.extend(["xe", "ye"]);
    }
    d.check(&need_more, NX)?;
    let (xem, yem) = if meas.position {
        (c("xe")?, c("ye")?)
    } else {
        (vec![0.0; n], vec![0.0; n])
    };
    let y = |k: usize| {
        let mut v = vec![vm[k], am[k], bm[k], phim[k], thm[k], hm[k]];
        if meas.psi {
            v.push(psim[k]);
        }
        if meas.position {
            v.extend([xem[k], yem[k]]);
        }
        DVector::from_vec(v)
    };
    let ny = y(0).len();
    // Start: the first sample, biases, scale factors and wind zero with a broad prior.
    let (ca, sa, cb, sb) = (am[0].cos(), am[0].sin(), bm[0].cos(), bm[0].sin());
    let mut x = DVector::from_column_slice(&[
        vm[0] * ca * cb,
        vm[0] * sb,
        vm[0] * sa * cb,
        phim[0],
        thm[0],
        psim[0],
        hm[0],
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        xem[0],
        yem[0],
    ]);
    let prior = [
        1.0, 1.0, 1.0, 0.01, 0.01, 0.01, 5.0, 0.3, 0.3, 0.3, 0.02, 0.02, 0.02, 0.02, 0.02, 1.0, 0.05, 0.05, 10.0, 10.0,
        5.0, 5.0,
    ];
    let mut pm_ = DMatrix::from_diagonal(&DVector::from_iterator(NX, prior.iter().map(|s| s * s)));
    let mut rdiag = vec![
        noise.airspeed.powi(2),
        noise.vane.powi(2),
        noise.vane.powi(2),
        noise.attitude.powi(2),
        noise.attitude.powi(2),
        noise.altitude.powi(2),
    ];
    if meas.psi {
        rdiag.push(noise.attitude.powi(2));
    }
    if meas.position {
        rdiag.extend([noise.position.powi(2), noise.position.powi(2)]);
    }
    let rmat = DMatrix::from_diagonal(&DVector::from_vec(rdiag));
    let mut xf = Vec::with_capacity(n);
    let mut pf = Vec::with_capacity(n);
    let mut xp = Vec::with_capacity(n);
    let mut pp = Vec::with_capacity(n);
    let mut fk = Vec::with_capacity(n);
    for k in 0..n {
        if k > 0 {
            let inputs = Inputs {
                a: [[axm[k - 1], aym[k - 1], azm[k - 1]], [axm[k], aym[k], azm[k]]],
                w: [[pm[k - 1], qm[k - 1], rm[k - 1]], [pm[k], qm[k], rm[k]]],
            };
            let xs: Vec<f64> = x.iter().copied().collect();
            let xn = step(&xs, &inputs, dt);
            // Jacobians by central differences: of the state and of the inputs.
            let mut fm = DMatrix::<f64>::zeros(NX, NX);
            for j in 0..NX {
                let e = 1e-6 * xs[j].abs().max(1e-3);
                let (mut a1, mut a2) = (xs.clone(), xs.clone());
                a1[j] += e;
                a2[j] -= e;
                let (s1, s2) = (step(&a1, &inputs, dt), step(&a2, &inputs, dt));
                for i in 0..NX {
                    fm[(i, j)] = (s1[i] - s2[i]) / (2.0 * e);
                }
            }
            let mut gm = DMatrix::<f64>::zeros(NX, 6);
            for j in 0..6 {
                // An input error over the whole step (both ends).
                let e = 1e-6;
                let (mut u1, mut u2) = (inputs, inputs);
                for end in 0..2 {
                    if j < 3 {
                        u1.a[end][j] += e;
                        u2.a[end][j] -= e;
                    } else {
                        u1.w[end][j - 3] += e;
                        u2.w[end][j - 3] -= e;
                    }
                }
                let (s1, s2) = (step(&xs, &u1, dt), step(&xs, &u2, dt));
                for i in 0..NX {
                    gm[(i, j)] = (s1[i] - s2[i]) / (2.0 * e);
                }
            }
            let sig = DMatrix::from_diagonal(&DVector::from_column_slice(&[
                noise.accel.powi(2),
                noise.accel.powi(2),
                noise.accel.powi(2),
                noise.gyro.powi(2),
                noise.gyro.powi(2),
                noise.gyro.powi(2),
            ]));
            let mut q = &gm * sig * gm.transpose();
            for i in 7..NX {
                q[(i, i)] += 1e-14;
            }
            pm_ = &fm * &pm_ * fm.transpose() + q;
            x = DVector::from_vec(xn);
            fk.push(fm);
        }
        xp.push(x.clone());
        pp.push(pm_.clone());
        // Measurement update.
        let xs: Vec<f64> = x.iter().copied().collect();
        let y0 = h(&xs, meas);
        let mut hm_ = DMatrix::<f64>::zeros(ny, NX);
        for j in 0..NX {
            let e = 1e-6 * xs[j].abs().max(1e-3);
            let (mut a1, mut a2) = (xs.clone(), xs.clone());
            a1[j] += e;
            a2[j] -= e;
            let (h1, h2) = (h(&a1, meas), h(&a2, meas));
            for i in 0..ny {
                hm_[(i, j)] = (h1[i] - h2[i]) / (2.0 * e);
            }
        }
        let mut innov = y(k) - DVector::from_column_slice(&y0);
        if meas.psi {
            // Headings wrap: the difference on (−π, π].
            let i = 6;
            innov[i] = (innov[i] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
        }
        let s = &hm_ * &pm_ * hm_.transpose() + &rmat;
        let sinv = s
            .try_inverse()
            .ok_or("reconstruction: singular innovation covariance")?;
        let gain = &pm_ * hm_.transpose() * sinv;
        x += &gain * innov;
        let ikh = DMatrix::<f64>::identity(NX, NX) - &gain * &hm_;
        // Joseph form: stays symmetric and positive.
        pm_ = &ikh * &pm_ * ikh.transpose() + &gain * &rmat * gain.transpose();
        if x.iter().any(|v| !v.is_finite()) {
            return Err(format!(
                "{}: the reconstruction diverged at t = {} s: the data are not compatible with the kinematics (check units and signs of the channels)",
                d.name, d.time[k]
            ));
        }
        xf.push(x.clone());
        pf.push(pm_.clone());
    }
    // Rauch–Tung–Striebel smoother.
    let mut xs = xf.clone();
    let mut ps = pf.clone();
    for k in (0..n - 1).rev() {
        let ppinv = pp[k + 1]
            .clone()
            .try_inverse()
            .ok_or("reconstruction: singular predicted covariance")?;
        let ck = &pf[k] * fk[k].transpose() * ppinv;
        xs[k] = &xf[k] + &ck * (&xs[k + 1] - &xp[k + 1]);
        ps[k] = &pf[k] + &ck * (&ps[k + 1] - &pp[k + 1]) * ck.transpose();
    }
    let mut out = d.clone();
    for (ch, v) in [("Ax", &axm), ("Ay", &aym), ("Az", &azm)] {
        out.channels.insert(ch.to_string(), v.clone());
    }
    out.name = format!("{} (reconstructed)", d.name);
    let col = |i: usize| -> Vec<f64> { xs.iter().map(|x| x[i]).collect() };
    // The air-relative velocity with the estimated wind.
    let air: Vec<[f64; 3]> = xs
        .iter()
        .map(|x| {
            let c = dcm_earth_from_body(x[3], x[4], x[5]);
            core::array::from_fn(|i| x[i] - c[0][i] * x[18] - c[1][i] * x[19])
        })
        .collect();
    let vt: Vec<f64> = air
        .iter()
        .map(|a| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt())
        .collect();
    let set = |o: &mut FlightData, ch: &str, vals: Vec<f64>| {
        o.channels.insert(ch.to_string(), vals);
        o.sources.insert(ch.to_string(), ch.to_string());
    };
    set(&mut out, "alpha", air.iter().map(|a| a[2].atan2(a[0])).collect());
    set(&mut out, "beta", (0..n).map(|k| (air[k][1] / vt[k]).asin()).collect());
    set(&mut out, "V", vt);
    set(&mut out, "phi", col(3));
    set(&mut out, "theta", col(4));
    set(&mut out, "psi", col(5));
    set(&mut out, "H", col(6));
    let last = &xs[0];
    let sd = |i: usize| ps[0][(i, i)].max(0.0).sqrt();
    let names = [
        "Ax",
        "Ay",
        "Az",
        "p",
        "q",
        "r",
        "alpha",
        "beta",
        "V",
        "alpha_scale",
        "beta_scale",
        "wind_north",
        "wind_east",
    ];
    let mut biases = Vec::new();
    for (j, ch) in names.iter().enumerate() {
        let i = 7 + j;
        biases.push(Bias {
            channel: ch,
            value: last[i],
            sd: sd(i),
        });
        if j < 6 {
            let b = last[i];
            let src = out.channels.get(*ch).cloned().unwrap_or_default();
            set(&mut out, ch, src.iter().map(|x| x - b).collect());
        }
    }
    Ok(Reconstruction { data: out, biases })
}
