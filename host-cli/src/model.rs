//! The aircraft models the host runs, behind one interface.
//!
//! [`Model`] is implemented for every `dasmat-core` aircraft in f64; host code that runs a model
//! (simulations, batches, files) is generic over it, so each aircraft type gets its own
//! compiled loop with static dispatch. [`AnyAircraft`] holds one of the known aircraft; its
//! [`crate::dispatch!`] macro picks the type once per run, never per step.

use crate::definition::build::build_f64;
use crate::definition::data_aircraft::DataAircraft;
use crate::definition::native::Definition;
use dasmat_core::aero::Aerodynamics;
use dasmat_core::atmosphere::{Atmosphere, SelectableAtmosphere};
use dasmat_core::linearize::{LinearModel, WIND_INPUTS};
use dasmat_core::mass::MassModel;
use dasmat_core::model::{Aircraft, ControlSpec, Evaluation, ModelError, SensorLocations, TrimControls};
use dasmat_core::outputs::{Outputs, SignalId};
use dasmat_core::propulsion::{Propulsion, PropulsionInput, PropulsionOutput};
use dasmat_core::trim::{TrimError, TrimRequest, TrimResult};
use dasmat_core::wind::WindInput;

/// What the host needs of an aircraft with `N` states and `M` controls.
pub trait Model<const N: usize, const M: usize>: Send + Sync {
    /// Aircraft name.
    fn name(&self) -> &'static str;
    /// The used controls: names, units, limits (indices into the `[f64; M]` control vectors;
    /// slots past them are unused and stay 0).
    fn controls(&self) -> &[ControlSpec<f64>];
    /// Name of state `i`.
    fn state_name(&self, i: usize) -> &'static str;
    /// Unit of state `i`.
    fn state_unit(&self, i: usize) -> &'static str;
    /// The trim controls.
    fn trim_controls(&self) -> Option<TrimControls>;
    /// Wing span b (m).
    fn span(&self) -> f64;
    /// The data envelope.
    fn envelope(&self) -> dasmat_core::model::Envelope<f64>;
    /// The radio-navigation stations and what the receivers are tuned to.
    fn nav(&self) -> &dasmat_core::nav::NavAids<f64>;
    /// One evaluation.
    fn evaluate(&self, x: &[f64; N], u: &[f64; M], w: &WindInput<f64>) -> Result<Evaluation<f64, N>, ModelError>;
    /// The state derivatives alone (what an integrator needs: no output-only terms).
    fn derivatives(&self, x: &[f64; N], u: &[f64; M], w: &WindInput<f64>) -> Result<[f64; N], ModelError>;
    /// All observation outputs.
    fn observe(&self, x: &[f64; N], e: &Evaluation<f64, N>) -> Outputs<f64>;
    /// A trim.
    fn trim(&self, req: &TrimRequest<f64, M>) -> Result<TrimResult<f64, N, M>, TrimError>;
    /// A linearization for the outputs `outputs` (any number, as a slice).
    fn linearize_outputs(
        &self,
        x: &[f64; N],
        u: &[f64; M],
        outputs: &[SignalId],
    ) -> Result<HostLinear<N, M>, ModelError>;
    /// The propulsion system alone at a flight condition: output and engine-state derivatives.
    fn engine(
        &self,
        v: f64,
        alpha: f64,
        h: f64,
        u: &[f64; M],
        x_engine: &[f64],
        dx: &mut [f64],
    ) -> Result<PropulsionOutput<f64>, ModelError>;
}

/// A linear model with a run-time number of outputs.
pub struct HostLinear<const N: usize, const M: usize> {
    /// State, control and wind-input part (no outputs).
    pub base: LinearModel<f64, N, M, 0>,
    /// Output names' ids.
    pub outputs: Vec<SignalId>,
    /// Output values at the point.
    pub y0: Vec<f64>,
    /// C rows.
    pub c: Vec<[f64; N]>,
    /// D rows (controls).
    pub d: Vec<[f64; M]>,
    /// D rows (wind inputs).
    pub f: Vec<[f64; WIND_INPUTS]>,
}

impl<Atm, Aero, Prop, Mass, const N: usize, const M: usize> Model<N, M> for Aircraft<f64, Atm, Aero, Prop, Mass, N, M>
where
    Atm: Atmosphere<f64> + Send + Sync,
    Aero: Aerodynamics<f64, M> + Send + Sync,
    Prop: Propulsion<f64, M> + Send + Sync,
    Mass: MassModel<f64> + Send + Sync,
{
    fn name(&self) -> &'static str {
        self.name
    }
    fn controls(&self) -> &[ControlSpec<f64>] {
        self.used_controls()
    }
    fn state_name(&self, i: usize) -> &'static str {
        Aircraft::state_name(self, i)
    }
    fn state_unit(&self, i: usize) -> &'static str {
        dasmat_core::model::state::STATE_UNITS
            .get(i)
            .copied()
            .or_else(|| i.checked_sub(12).and_then(|k| self.engine_states.get(k)).map(|s| s.1))
            .unwrap_or("-")
    }
    fn trim_controls(&self) -> Option<TrimControls> {
        self.trim_controls
    }
    fn span(&self) -> f64 {
        self.geometry.span
    }
    fn envelope(&self) -> dasmat_core::model::Envelope<f64> {
        self.envelope
    }
    fn nav(&self) -> &dasmat_core::nav::NavAids<f64> {
        &self.nav
    }
    fn evaluate(&self, x: &[f64; N], u: &[f64; M], w: &WindInput<f64>) -> Result<Evaluation<f64, N>, ModelError> {
        Aircraft::evaluate(self, x, u, w)
    }
    fn derivatives(&self, x: &[f64; N], u: &[f64; M], w: &WindInput<f64>) -> Result<[f64; N], ModelError> {
        Aircraft::derivatives(self, x, u, w)
    }
    fn observe(&self, x: &[f64; N], e: &Evaluation<f64, N>) -> Outputs<f64> {
        Aircraft::observe(self, x, e)
    }
    fn trim(&self, req: &TrimRequest<f64, M>) -> Result<TrimResult<f64, N, M>, TrimError> {
        Aircraft::trim(self, req)
    }
    fn linearize_outputs(
        &self,
        x: &[f64; N],
        u: &[f64; M],
        outputs: &[SignalId],
    ) -> Result<HostLinear<N, M>, ModelError> {
        use dasmat_core::outputs::{COUNT, SIGNALS};
        let base = self.linearize(x, u, [])?;
        let mut lin = HostLinear {
            base,
            outputs: outputs.to_vec(),
            y0: vec![],
            c: vec![],
            d: vec![],
            f: vec![],
        };
        if !outputs.is_empty() {
            let all: [SignalId; COUNT] = core::array::from_fn(|i| SIGNALS[i].id);
            let full = Box::new(self.linearize(x, u, all)?);
            for id in outputs {
                let k = *id as usize;
                lin.y0.push(full.y0[k]);
                lin.c.push(full.c[k]);
                lin.d.push(full.d[k]);
                lin.f.push(full.f[k]);
            }
        }
        Ok(lin)
    }
    fn engine(
        &self,
        v: f64,
        alpha: f64,
        h: f64,
        u: &[f64; M],
        x_engine: &[f64],
        dx: &mut [f64],
    ) -> Result<PropulsionOutput<f64>, ModelError> {
        let atmosphere = self.atmosphere.at(h)?;
        let qdyn = 0.5 * atmosphere.density * v * v;
        let input = PropulsionInput {
            atmosphere,
            v,
            alpha,
            beta: 0.0,
            qdyn,
            cg: self.mass.properties(u, x_engine).map(|m| m.cg).unwrap_or_default(),
            altitude: h,
        };
        Ok(self.propulsion.evaluate(&input, u, x_engine, dx))
    }
}

/// One of the aircraft the host knows.
#[derive(Clone, Debug)]
pub enum AnyAircraft {
    /// The FDC Beaver (static engine, 12 states).
    Beaver(Box<dasmat_core::aircraft::beaver::Beaver<f64>>),
    /// The Beaver with a manifold-pressure lag (13 states).
    BeaverLagged(Box<dasmat_core::aircraft::beaver::BeaverLagged<f64>>),
    /// An aircraft from a definition file, no engine states.
    Data0(Box<DataAircraft<0, 12>>),
    /// An aircraft from a definition file, one engine state.
    Data1(Box<DataAircraft<1, 13>>),
    /// An aircraft from a definition file, two engine states.
    Data2(Box<DataAircraft<2, 14>>),
    /// An aircraft from a definition file, three engine states (or two and the fuel).
    Data3(Box<DataAircraft<3, 15>>),
}

/// Runs `$body` with `$ac` bound to the concrete aircraft inside an [`AnyAircraft`].
#[macro_export]
macro_rules! dispatch {
    ($any:expr, $ac:ident => $body:expr) => {
        match $any {
            $crate::model::AnyAircraft::Beaver($ac) => $body,
            $crate::model::AnyAircraft::BeaverLagged($ac) => $body,
            $crate::model::AnyAircraft::Data0($ac) => $body,
            $crate::model::AnyAircraft::Data1($ac) => $body,
            $crate::model::AnyAircraft::Data2($ac) => $body,
            $crate::model::AnyAircraft::Data3($ac) => $body,
        }
    };
}

impl AnyAircraft {
    /// Name of the aircraft definition.
    pub fn name(&self) -> &'static str {
        dispatch!(self, ac => ac.name)
    }
    /// The controls.
    pub fn controls(&self) -> Vec<ControlSpec<f64>> {
        dispatch!(self, ac => ac.used_controls().to_vec())
    }
    /// Number of states.
    pub fn nx(&self) -> usize {
        dispatch!(self, ac => ac.engine_states.len() + 12)
    }
    /// State names.
    pub fn state_names(&self) -> Vec<&'static str> {
        dispatch!(self, ac => (0..self.nx()).map(|i| ac.state_name(i)).collect())
    }
    /// Selects the atmosphere model.
    pub fn set_atmosphere(&mut self, a: SelectableAtmosphere) {
        dispatch!(self, ac => ac.atmosphere = a)
    }
    /// The atmosphere model's name.
    pub fn atmosphere_name(&self) -> &'static str {
        dispatch!(self, ac => ac.atmosphere.name())
    }
    /// Radio-navigation stations and tuning, to change.
    pub fn nav_mut(&mut self) -> &mut dasmat_core::nav::NavAids<f64> {
        dispatch!(self, ac => &mut ac.nav)
    }
    /// Sensor locations, to change.
    pub fn sensors_mut(&mut self) -> &mut SensorLocations<f64> {
        dispatch!(self, ac => &mut ac.sensors)
    }
    /// Sets a control's limits.
    pub fn set_limits(&mut self, index: usize, lo: f64, hi: f64) {
        dispatch!(self, ac => if let Some(c) = ac.controls.get_mut(index) {
            c.min = lo;
            c.max = hi;
        })
    }
}

/// Default controls of an aircraft: the fixed settings and trim guesses its definition gives
/// (`ControlSpec::default`: for the Beaver flaps 0, 1800 RPM, 20 inHg). Unused slots are 0.
pub fn default_controls<const M: usize>(controls: &[ControlSpec<f64>]) -> [f64; M] {
    core::array::from_fn(|i| match controls.get(i) {
        Some(c) => c.default,
        None => 0.0,
    })
}

/// Index of a control by name, or an error listing the controls and the nearest.
pub fn control_index(controls: &[ControlSpec<f64>], name: &str) -> Result<usize, String> {
    let names: Vec<&str> = controls.iter().map(|c| c.name).collect();
    names.iter().position(|n| *n == name).ok_or_else(|| {
        format!(
            "unknown control `{name}`{}; the controls are: {}",
            crate::names::suggest(name, &names),
            names.join(", ")
        )
    })
}

impl AnyAircraft {
    /// The aircraft a definition describes, sized by its number of engine and fuel states.
    pub fn from_definition(d: &Definition) -> Result<Self, String> {
        Ok(match d.states.len() {
            0 => Self::Data0(Box::new(build_f64::<0, 12>(d)?)),
            1 => Self::Data1(Box::new(build_f64::<1, 13>(d)?)),
            2 => Self::Data2(Box::new(build_f64::<2, 14>(d)?)),
            3 => Self::Data3(Box::new(build_f64::<3, 15>(d)?)),
            n => {
                return Err(format!(
                    "{}: {n} engine and fuel states; 0 to 3 are supported",
                    d.path.display()
                ))
            }
        })
    }
}
