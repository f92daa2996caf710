//! A check case's set-up file (`scripts/nesc/caseNN.toml`): vehicle, Earth model, initial
//! conditions (in the cases' units: feet, degrees), wind, duration, integration step, and the
//! folder of the participants' trajectories.

use dasmat_core::earth::eom::{rates_wrt_inertial, InertialState, WindProfile};
use dasmat_core::earth::{dcm_ecef_to_ned, EarthModel, Geodetic, Gravitation};
use dasmat_core::frames::EulerAngles;
use dasmat_core::math::Vec3;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

const FT: f64 = 0.3048;

/// The initial conditions.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// Geodetic latitude (deg).
    pub latitude_deg: f64,
    /// Longitude (deg).
    pub longitude_deg: f64,
    /// Height above the ellipsoid (sphere) (ft).
    pub altitude_ft: f64,
    /// Velocity relative to the Earth, north-east-down (ft/s) (not with `[trim]`).
    #[serde(default)]
    pub velocity_ned_ft_s: [f64; 3],
    /// Yaw, pitch, roll relative to north-east-down (deg) (not with `[trim]`).
    #[serde(default)]
    pub euler_deg: [f64; 3],
    /// Body rates relative to the inertial frame (deg/s): roll, pitch, yaw.
    pub rates_wrt_inertial_deg_s: Option<[f64; 3]>,
    /// Or body rates relative to the Earth (deg/s).
    pub rates_wrt_earth_deg_s: Option<[f64; 3]>,
}

/// A wind linear in altitude between two levels (constant beyond them).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wind {
    /// Lower level (ft).
    pub low_ft: f64,
    /// Wind at the lower level, north-east-down, the way it blows (ft/s).
    pub low_ned_ft_s: [f64; 3],
    /// Upper level (ft).
    pub high_ft: f64,
    /// Wind at the upper level (ft/s).
    pub high_ned_ft_s: [f64; 3],
}

/// Straight and level flight, trimmed on the rotating Earth.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Trim {
    /// True airspeed (kt), or
    pub true_airspeed_kt: Option<f64>,
    /// true airspeed (ft/s): exactly one of the two.
    pub true_airspeed_ft_s: Option<f64>,
    /// True course (deg).
    pub course_deg: f64,
}

impl Trim {
    /// The true airspeed (m/s); `None` unless exactly one of the two is given.
    pub fn true_airspeed(&self) -> Option<f64> {
        match (self.true_airspeed_kt, self.true_airspeed_ft_s) {
            (Some(kt), None) => Some(kt * 1852.0 / 3600.0),
            (None, Some(fps)) => Some(fps * FT),
            _ => None,
        }
    }
}

/// A case file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// The folder of the participants' trajectories (`Atmos_NN_Name`).
    pub reference: String,
    /// What the case verifies.
    pub title: String,
    /// `sphere` or `brick`.
    pub vehicle: String,
    /// Earth model name ([`EarthModel::from_name`]).
    pub earth: String,
    /// Gravitation name ([`Gravitation::from_name`]).
    pub gravitation: String,
    /// Length of the run (s).
    pub duration_s: f64,
    /// Integration step (s), RK4.
    pub step_s: f64,
    /// Output interval (s), a multiple of the step.
    pub output_every_s: f64,
    /// Constants of the vehicle's model overridden.
    #[serde(default)]
    pub set: BTreeMap<String, f64>,
    /// Initial conditions.
    pub initial: Initial,
    /// Wind (none: still air).
    pub wind: Option<Wind>,
    /// Trim straight and level (instead of the initial velocity, attitude and rates).
    pub trim: Option<Trim>,
    /// Apply the model file's lower limit (`minValue`) of the airspeed input (default true).
    #[serde(default = "yes")]
    pub airspeed_floor: bool,
    /// A control law flying the F-16 (cases 13.x, 15, 16; with `[trim]`).
    pub autopilot: Option<super::autopilot_file::AutopilotFile>,
}

fn yes() -> bool {
    true
}

/// A case ready to fly.
#[derive(Clone, Debug)]
pub struct Case {
    /// Its number as written in the file name (`01`, `10`, `13p1`).
    pub number: String,
    /// The file.
    pub file: CaseFile,
    /// The Earth model.
    pub earth: EarthModel,
    /// The initial state (`None`: trimmed, see [`CaseFile::trim`]).
    pub state: Option<InertialState<f64>>,
    /// The initial position.
    pub position: Geodetic<f64>,
    /// The wind profile (SI).
    pub wind: WindProfile<f64>,
    /// Steps per output.
    pub steps_per_output: usize,
    /// Outputs (after the initial one).
    pub outputs: usize,
}

fn vec_ft(v: [f64; 3]) -> Vec3<f64> {
    Vec3::new(v[0] * FT, v[1] * FT, v[2] * FT)
}

impl Case {
    /// Reads and checks the case file at `path`; `number` names it.
    pub fn load(path: &Path, number: &str) -> Result<Self, String> {
        let label = path.display();
        let text = std::fs::read_to_string(path).map_err(|e| format!("{label}: cannot read: {e}"))?;
        let file: CaseFile = toml::from_str(&text).map_err(|e| format!("{label}: {e}"))?;
        let err = |what: String| format!("{label}: {what}");
        let gravitation = Gravitation::from_name(&file.gravitation)
            .map_err(|e| err(format!("gravitation `{}`: {e}", file.gravitation)))?;
        let earth =
            EarthModel::from_name(&file.earth, gravitation).map_err(|e| err(format!("earth `{}`: {e}", file.earth)))?;
        if earth.is_flat() {
            return Err(err(
                "earth `flat`: the check cases fly over a round Earth; use sphere, sphere-rotating or wgs84".into(),
            ));
        }
        for (name, v) in [
            ("duration_s", file.duration_s),
            ("step_s", file.step_s),
            ("output_every_s", file.output_every_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(err(format!("{name} = {v}: give a positive number of seconds")));
            }
        }
        let ratio = file.output_every_s / file.step_s;
        if (ratio - ratio.round()).abs() > 1e-9 || ratio.round() < 1.0 {
            return Err(err(format!(
                "output_every_s = {} is not a whole number of steps of {} s",
                file.output_every_s, file.step_s
            )));
        }
        let steps_per_output = ratio.round() as usize;
        let outputs = (file.duration_s / file.output_every_s).round() as usize;
        if outputs > 10_000_000 {
            return Err(err(
                "too many outputs; shorten duration_s or lengthen output_every_s".into()
            ));
        }
        // The scripts' bound on one run (a quarter of an hour or more of computing).
        let steps = (file.duration_s / file.step_s).round();
        if steps > crate::sim::record::MAX_STEPS as f64 {
            return Err(err(format!(
                "duration_s = {} at step_s = {} is {steps:.3e} integration steps, more than the {:.0e} a run may take: lengthen step_s or shorten duration_s",
                file.duration_s,
                file.step_s,
                crate::sim::record::MAX_STEPS as f64
            )));
        }
        let i = &file.initial;
        let named = [
            ("latitude_deg", i.latitude_deg),
            ("longitude_deg", i.longitude_deg),
            ("altitude_ft", i.altitude_ft),
        ]
        .into_iter()
        .chain(i.velocity_ned_ft_s.map(|v| ("velocity_ned_ft_s", v)))
        .chain(i.euler_deg.map(|v| ("euler_deg", v)))
        .chain(
            i.rates_wrt_inertial_deg_s
                .into_iter()
                .flatten()
                .map(|v| ("rates_wrt_inertial_deg_s", v)),
        )
        .chain(
            i.rates_wrt_earth_deg_s
                .into_iter()
                .flatten()
                .map(|v| ("rates_wrt_earth_deg_s", v)),
        );
        for (name, v) in named {
            if !v.is_finite() {
                return Err(err(format!(
                    "[initial] {name}: {v} is not a number; give finite initial conditions"
                )));
            }
        }
        if i.latitude_deg.abs() > 90.0 {
            return Err(err(format!("latitude_deg = {}: beyond ±90°", i.latitude_deg)));
        }
        let geo = Geodetic {
            latitude: i.latitude_deg.to_radians(),
            longitude: i.longitude_deg.to_radians(),
            height: i.altitude_ft * FT,
        };
        let euler = EulerAngles::new(
            i.euler_deg[0].to_radians(),
            i.euler_deg[1].to_radians(),
            i.euler_deg[2].to_radians(),
        );
        let deg = |v: [f64; 3]| Vec3::new(v[0].to_radians(), v[1].to_radians(), v[2].to_radians());
        let explain = |e: dasmat_core::earth::EarthError| err(format!("[initial]: {e}"));
        let state = if let Some(t) = &file.trim {
            let v = t
                .true_airspeed()
                .ok_or_else(|| err("[trim]: give one of true_airspeed_kt and true_airspeed_ft_s".into()))?;
            if !(v.is_finite() && v > 0.0 && t.course_deg.is_finite()) {
                return Err(err(
                    "[trim]: give a positive true airspeed and a finite course_deg".into()
                ));
            }
            earth.to_ecef(&geo).map_err(explain)?;
            None
        } else {
            let (rates, wrt_earth) = match (i.rates_wrt_inertial_deg_s, i.rates_wrt_earth_deg_s) {
                (Some(w), None) => (deg(w), false),
                (None, Some(w)) => (deg(w), true),
                _ => {
                    return Err(err(
                        "[initial]: give exactly one of rates_wrt_inertial_deg_s and rates_wrt_earth_deg_s".into(),
                    ))
                }
            };
            let mut state = InertialState::from_geodetic(&earth, &geo, vec_ft(i.velocity_ned_ft_s), &euler, rates)
                .map_err(explain)?;
            if wrt_earth {
                let g = earth.to_geodetic(&state.position).map_err(explain)?;
                let c_be = euler
                    .dcm_earth_to_body()
                    .mul_mat(&dcm_ecef_to_ned(g.latitude, g.longitude));
                state.rates = rates_wrt_inertial(&earth, &c_be, rates);
            }
            Some(state)
        };
        if let Some(a) = &file.autopilot {
            if file.trim.is_none() {
                return Err(err("[autopilot] flies from a trim: give [trim] too".into()));
            }
            a.check(file.step_s, file.output_every_s).map_err(err)?;
        }
        let wind = match &file.wind {
            None => WindProfile::steady(Vec3::ZERO),
            Some(w) => {
                let all = w
                    .low_ned_ft_s
                    .iter()
                    .chain(&w.high_ned_ft_s)
                    .chain([&w.low_ft, &w.high_ft]);
                if all.clone().any(|v| !v.is_finite()) {
                    return Err(err("[wind]: a value is NaN or infinite".into()));
                }
                if w.high_ft <= w.low_ft {
                    return Err(err(format!(
                        "[wind]: high_ft = {} must lie above low_ft = {}",
                        w.high_ft, w.low_ft
                    )));
                }
                WindProfile {
                    low_height: w.low_ft * FT,
                    low: vec_ft(w.low_ned_ft_s),
                    high_height: w.high_ft * FT,
                    high: vec_ft(w.high_ned_ft_s),
                }
            }
        };
        Ok(Self {
            number: number.to_string(),
            file,
            earth,
            state,
            position: geo,
            wind,
            steps_per_output,
            outputs,
        })
    }
}
