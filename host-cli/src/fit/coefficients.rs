//! The aerodynamic coefficients flight data measure, for equation error: from the specific
//! forces A (accelerometer, body axes, m/s²) and the angular accelerations ω̇ (smoothed
//! derivatives of the rate gyros),
//!
//! [CX CY CZ] = (m A − F_p)/(q̄ S) − C_p,F,
//! [Cl Cm Cn] = (I ω̇ + ω × I ω − M_p) ⊘ (q̄ S [b c̄ b]) − C_p,M,
//!
//! less the template's α̇ and β̇ terms, where q̄ = ½ ρ(H) V², F_p, M_p and C_p are what the
//! template's propulsion model gives at the measured condition (the engine model is known;
//! the airframe is identified). A vane's α, β are brought to the c.g. (α = α_v + q x_v/V,
//! β = β_v − (r x_v − p z_v)/V) and the accelerometer's A to the c.g.
//! (A = A_s − ω̇ × r − ω × (ω × r)) with the template's sensor positions.

use super::data::FlightData;
use super::model::Template;
use crate::model::{Model, MAX_CONTROLS};
use dasmat_core::atmosphere::Atmosphere;
use dasmat_core::mass::MassModel;
use dasmat_core::math::Vec3;

/// Per-sample regressor variables and the measured coefficients of one manoeuvre.
#[derive(Clone, Debug, Default)]
pub struct Measured {
    /// α, β, p̂, q̂, r̂ per sample.
    pub states: Vec<[f64; 5]>,
    /// Controls per sample.
    pub controls: Vec<[f64; MAX_CONTROLS]>,
    /// CX … Cn per sample.
    pub z: [Vec<f64>; 6],
}

impl Measured {
    /// Appends another manoeuvre.
    pub fn extend(&mut self, o: Measured) {
        self.states.extend(o.states);
        self.controls.extend(o.controls);
        for (a, b) in self.z.iter_mut().zip(o.z) {
            a.extend(b);
        }
    }
}

/// dx/dt by a local least-squares line over ±`half` samples (a Savitzky–Golay first
/// derivative; the window shrinks at the ends): ẋₖ = Σⱼ j (xₖ₊ⱼ − xₖ₋ⱼ) / (2 Δt Σⱼ j²).
pub fn smooth_derivative(x: &[f64], dt: f64, half: usize) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|k| {
            let h = half.min(k).min(n - 1 - k);
            if h == 0 {
                return if n < 2 {
                    0.0
                } else if k == 0 {
                    (x[1] - x[0]) / dt
                } else {
                    (x[k] - x[k - 1]) / dt
                };
            }
            let (mut num, mut den) = (0.0, 0.0);
            for j in 1..=h {
                num += j as f64 * (x[k + j] - x[k - j]);
                den += (j * j) as f64;
            }
            num / (2.0 * dt * den)
        })
        .collect()
}

/// The channels equation error needs.
pub const NEEDED: [&str; 10] = ["V", "alpha", "beta", "p", "q", "r", "H", "Ax", "Ay", "Az"];

/// The measured coefficients of `d` with the template `t` (its propulsion, mass, geometry).
/// Controls absent from the data are held at the template's defaults, said in `warnings`.
pub fn measure(d: &FlightData, t: &Template, warnings: &mut Vec<String>) -> Result<Measured, String> {
    let ac = &t.aircraft;
    let n = d.len();
    let dt = d.dt();
    let ch = |c: &str| d.get(c);
    let (v, mut al, mut be) = (ch("V")?, ch("alpha")?.to_vec(), ch("beta")?.to_vec());
    let (p, q, r, h) = (ch("p")?, ch("q")?, ch("r")?, ch("H")?);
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
    let half = ((0.1 / dt).round() as usize).max(2);
    let (pd, qd, rd) = (
        smooth_derivative(p, dt, half),
        smooth_derivative(q, dt, half),
        smooth_derivative(r, dt, half),
    );
    let mp = ac
        .mass
        .properties(&u[0])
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
    let ad = smooth_derivative(&al, dt, half);
    let bd = smooth_derivative(&be, dt, half);
    let g = &ac.geometry;
    let (b, c, area) = (g.span, g.chord, g.area);
    let mut out = Measured {
        states: Vec::with_capacity(n),
        controls: u.clone(),
        z: Default::default(),
    };
    for k in 0..n {
        let air = ac
            .atmosphere
            .at(h[k])
            .map_err(|e| format!("{}: altitude {} m at t = {} s: {e:?}", d.name, h[k], d.time[k]))?;
        let qbar = 0.5 * air.density * v[k] * v[k];
        if !(qbar > 1.0) {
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
        let prop = Model::<12, MAX_CONTROLS>::engine(ac, v[k], al[k], h[k], &u[k], &[], &mut [])
            .map_err(|e| format!("{}: the propulsion model at t = {} s: {e:?}", d.name, d.time[k]))?;
        let f = a * mp.mass - prop.force;
        let m = mp.inertia.mul_vec(wd) + w.cross(mp.inertia.mul_vec(w)) - prop.moment;
        let pc = prop.coefficients.to_array();
        let (ah, bh) = (ad[k] * c / v[k], bd[k] * b / (2.0 * v[k]));
        let meas = [
            f.x / (qbar * area),
            f.y / (qbar * area),
            f.z / (qbar * area),
            m.x / (qbar * area * b),
            m.y / (qbar * area * c),
            m.z / (qbar * area * b),
        ];
        for i in 0..6 {
            out.z[i].push(meas[i] - pc[i] - t.poly.alpha_dot[i] * ah - t.poly.beta_dot[i] * bh);
        }
        out.states.push([
            al[k],
            be[k],
            p[k] * b / (2.0 * v[k]),
            q[k] * c / v[k],
            r[k] * b / (2.0 * v[k]),
        ]);
    }
    Ok(out)
}
