//! The aerodynamic coefficients flight data measure, for equation error: from the specific
//! forces A (accelerometer, body axes, m/s²) and the angular accelerations ω̇ (smoothed
//! derivatives of the rate gyros),
//!
//! [CX CY CZ] = (m A − F_p)/(q̄ S) − C_p,F,
//! [Cl Cm Cn] = (I ω̇ + ω × I ω − M_p) ⊘ (q̄ S [b c̄ b]) − C_p,M,
//!
//! less the template's α̇ and β̇ terms, every term averaged over a window of ±0.1 s — the angular
//! accelerations as exact window means of the rates' derivatives ((ωₖ₊ₕ − ωₖ₋ₕ)/(2hΔt)), all
//! else (and the regressors) by the trapezoidal rule over the same window, so that the
//! equations hold between the averages and no differentiation noise or lag enters — where q̄ = ½ ρ(H) V², F_p, M_p and C_p are what the
//! template's propulsion model gives at the measured condition (the engine model is known;
//! the airframe is identified). A vane's α, β are brought to the c.g. (α = α_v + q x_v/V,
//! β = β_v − (r x_v − p z_v)/V) and the accelerometer's A to the c.g.
//! (A = A_s − ω̇ × r − ω × (ω × r)) with the template's sensor positions.

use super::data::FlightData;
use super::model::{Monomial, Point, Template};
use crate::definition::data_aircraft::MAX_CONTROLS;
use crate::model::Model;
use dasmat_core::atmosphere::Atmosphere;
use dasmat_core::mass::MassModel;
use dasmat_core::math::Vec3;

/// One manoeuvre's measured coefficients (window means) and the per-sample variables the
/// regressors are formed from.
#[derive(Clone, Debug, Default)]
pub struct Measured {
    /// α, β, p̂, q̂, r̂ per sample.
    pub states: Vec<[f64; 5]>,
    /// Controls per sample.
    pub controls: Vec<[f64; MAX_CONTROLS]>,
    /// CX … Cn, the window means centred on samples h … n − h − 1.
    pub z: [Vec<f64>; 6],
    /// The window's half-width (samples).
    pub h: usize,
    /// The controls are held between samples (a simulation's zero-order hold) rather than
    /// sampled continuous signals.
    pub hold: bool,
}

impl Measured {
    /// The window means of the regressor `m`, aligned with `z`: with held controls, each
    /// sample interval's integral is the trapezoid of m over the states with the interval's
    /// control value; otherwise the trapezoid of m over the samples.
    pub fn column(&self, m: &Monomial) -> Vec<f64> {
        let n = self.states.len();
        if self.hold {
            let iv: Vec<f64> = (0..n.saturating_sub(1))
                .map(|j| {
                    let u = &self.controls[j];
                    let a = m.value(&Point {
                        states: self.states[j],
                        controls: u,
                    });
                    let b = m.value(&Point {
                        states: self.states[j + 1],
                        controls: u,
                    });
                    0.5 * (a + b)
                })
                .collect();
            let h = self.h;
            let mut s: f64 = iv[..2 * h].iter().sum();
            let mut out = Vec::with_capacity(n - 2 * h);
            for k in h..n - h {
                if k > h {
                    s += iv[k + h - 1] - iv[k - h - 1];
                }
                out.push(s / (2 * h) as f64);
            }
            out
        } else {
            let v: Vec<f64> = (0..n)
                .map(|k| {
                    m.value(&Point {
                        states: self.states[k],
                        controls: &self.controls[k],
                    })
                })
                .collect();
            box_mean(&v, self.h)
        }
    }
}

/// The mean of dx/dt over [tₖ₋ₕ, tₖ₊ₕ], exactly: (xₖ₊ₕ − xₖ₋ₕ)/(2h Δt), for k in h..n−h.
pub fn box_derivative(x: &[f64], dt: f64, h: usize) -> Vec<f64> {
    (h..x.len().saturating_sub(h))
        .map(|k| (x[k + h] - x[k - h]) / (2.0 * h as f64 * dt))
        .collect()
}

/// The mean of x over [tₖ₋ₕ, tₖ₊ₕ] by the trapezoidal rule, for k in h..n−h: the same window
/// as [`box_derivative`], so that an equation that holds at every instant holds between the
/// two (the regressors are filtered exactly as the derivatives are).
pub fn box_mean(x: &[f64], h: usize) -> Vec<f64> {
    let n = x.len();
    if n <= 2 * h {
        return vec![];
    }
    let w = 1.0 / (2 * h) as f64;
    let mut s: f64 = 0.5 * (x[0] + x[2 * h]) + x[1..2 * h].iter().sum::<f64>();
    let mut out = Vec::with_capacity(n - 2 * h);
    for k in h..n - h {
        if k > h {
            // Slide the window one sample: drop x[k−h−1] (weight ½ → 0) and x[k−h] (1 → ½),
            // add x[k+h−1] (½ → 1) and x[k+h] (0 → ½).
            s += 0.5 * (x[k + h - 1] + x[k + h]) - 0.5 * (x[k - h - 1] + x[k - h]);
        }
        out.push(s * w);
    }
    out
}

/// dx/dt by central differences (one-sided at the ends).
fn central_derivative(x: &[f64], dt: f64) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|k| match (k, n) {
            (_, 0 | 1) => 0.0,
            (0, _) => (x[1] - x[0]) / dt,
            (k, n) if k == n - 1 => (x[k] - x[k - 1]) / dt,
            (k, _) => (x[k + 1] - x[k - 1]) / (2.0 * dt),
        })
        .collect()
}

/// The channels equation error needs.
pub const NEEDED: [&str; 10] = ["V", "alpha", "beta", "p", "q", "r", "H", "Ax", "Ay", "Az"];

/// The measured coefficients of `d` with the template `t` (its propulsion, mass, geometry).
/// Controls absent from the data are held at the template's defaults, said in `warnings`.
pub fn measure(d: &FlightData, t: &Template, hold: bool, warnings: &mut Vec<String>) -> Result<Measured, String> {
    let ac = &t.aircraft;
    let n = d.len();
    let dt = d.dt();
    let ch = |c: &str| d.get(c);
    let (v, mut al, mut be) = (ch("V")?, ch("alpha")?.to_vec(), ch("beta")?.to_vec());
    let (p, q, r, h_alt) = (ch("p")?, ch("q")?, ch("r")?, ch("H")?);
    let (ax, ay, az) = (ch("Ax")?, ch("Ay")?, ch("Az")?);
    let mut u = vec![[0.0; MAX_CONTROLS]; n];
    for (i, name) in t.controls.iter().enumerate() {
        match d.channels.get(name) {
            Some(x) => u.iter_mut().zip(x).for_each(|(uk, &x)| uk[i] = x),
            None => {
                warnings.push(format!(
                    "{}: no `{name}` channel: held at the template's {} for the fit",
                    d.name, t.defaults[i]
                ));
                u.iter_mut().for_each(|uk| uk[i] = t.defaults[i]);
            }
        }
    }
    // Half-width of the window over which the equations are averaged (0.1 s).
    let h = ((0.1 / dt).round() as usize).max(1);
    if n <= 2 * h + 2 {
        return Err(format!(
            "{}: too short a record ({n} samples) for equation error",
            d.name
        ));
    }
    // Angular accelerations: exact window means of the gyro rates' derivatives; the instants'
    // values (for the axis corrections) by central differences.
    let (pd, qd, rd) = (
        central_derivative(p, dt),
        central_derivative(q, dt),
        central_derivative(r, dt),
    );
    let (pdb, qdb, rdb) = (
        box_derivative(p, dt, h),
        box_derivative(q, dt, h),
        box_derivative(r, dt, h),
    );
    let mp = ac
        .mass
        .properties(&u[0], &[])
        .map_err(|e| format!("{}: mass: {e:?}", t.path.display()))?;
    let s = &ac.sensors;
    let vane_a = s.alpha_vane - mp.cg;
    let vane_b = s.beta_vane - mp.cg;
    let acc = s.accelerometer - mp.cg;
    if d.sources.get("alpha").is_some_and(|c| c == "alpha_vane") {
        for k in 0..n {
            al[k] += q[k] * vane_a.x / v[k];
        }
    }
    if d.sources.get("beta").is_some_and(|c| c == "beta_vane") {
        for k in 0..n {
            be[k] -= (r[k] * vane_b.x - p[k] * vane_b.z) / v[k];
        }
    }
    let ad = box_derivative(&al, dt, h);
    let bd = box_derivative(&be, dt, h);
    let g = &ac.geometry;
    let (b, c, area) = (g.span, g.chord, g.area);
    // Per instant: the coefficient without the I ω̇ term (filtered below), the I ω̇ term's
    // divisor, the regressor variables.
    let mut rest: [Vec<f64>; 6] = Default::default();
    let mut div: [Vec<f64>; 3] = Default::default();
    let mut states: Vec<[f64; 5]> = Vec::with_capacity(n);
    for k in 0..n {
        let air = ac
            .atmosphere
            .at(h_alt[k])
            .map_err(|e| format!("{}: altitude {} m at t = {} s: {e:?}", d.name, h_alt[k], d.time[k]))?;
        let qbar = 0.5 * air.density * v[k] * v[k];
        if qbar.is_nan() || qbar <= 1.0 {
            return Err(format!(
                "{}: dynamic pressure {qbar:.3} Pa at t = {} s (V = {} m/s): the data are not of flight",
                d.name, d.time[k], v[k]
            ));
        }
        let w = Vec3::new(p[k], q[k], r[k]);
        let wd = Vec3::new(pd[k], qd[k], rd[k]);
        let mut a = Vec3::new(ax[k], ay[k], az[k]);
        if d.sources.get("Ax").is_some_and(|c| c == "Ax_s") {
            a = a - wd.cross(acc) - w.cross(w.cross(acc));
        }
        let prop = Model::<12, MAX_CONTROLS>::engine(ac, v[k], al[k], h_alt[k], &u[k], &[], &mut [])
            .map_err(|e| format!("{}: the propulsion model at t = {} s: {e:?}", d.name, d.time[k]))?;
        let f = a * mp.mass - prop.force;
        let m = w.cross(mp.inertia.mul_vec(w)) - prop.moment;
        let pc = prop.coefficients.to_array();
        let qs = qbar * area;
        let meas = [
            f.x / qs,
            f.y / qs,
            f.z / qs,
            m.x / (qs * b),
            m.y / (qs * c),
            m.z / (qs * b),
        ];
        for i in 0..6 {
            rest[i].push(meas[i] - pc[i]);
        }
        div[0].push(qs * b);
        div[1].push(qs * c);
        div[2].push(qs * b);
        states.push([
            al[k],
            be[k],
            p[k] * b / (2.0 * v[k]),
            q[k] * c / v[k],
            r[k] * b / (2.0 * v[k]),
        ]);
    }
    let m_len = n - 2 * h;
    let rest: Vec<Vec<f64>> = rest.iter().map(|x| box_mean(x, h)).collect();
    let vb = box_mean(v, h);
    let iw: Vec<Vec3<f64>> = (0..m_len)
        .map(|k| mp.inertia.mul_vec(Vec3::new(pdb[k], qdb[k], rdb[k])))
        .collect();
    let mut out = Measured {
        states,
        controls: u,
        z: Default::default(),
        h,
        hold,
    };
    for k in 0..m_len {
        let (ah, bh) = (ad[k] * c / vb[k], bd[k] * b / (2.0 * vb[k]));
        let inertial = [
            0.0,
            0.0,
            0.0,
            iw[k].x / div[0][k + h],
            iw[k].y / div[1][k + h],
            iw[k].z / div[2][k + h],
        ];
        for i in 0..6 {
            out.z[i].push(rest[i][k] + inertial[i] - t.poly.alpha_dot[i] * ah - t.poly.beta_dot[i] * bh);
        }
    }
    Ok(out)
}
