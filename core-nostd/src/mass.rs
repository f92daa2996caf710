//! Mass models: mass, c.g. and inertia tensor, evaluated with the rest of the model at every
//! evaluation (of the controls and, for an aircraft with a fuel state, of that state).
//!
//! The equations of motion take the mass as quasi-steady: a mass that changes as fuel burns
//! enters through m, the c.g. and I at each evaluation, without the ṁV and İω terms (the burnt
//! fuel leaves with the aircraft's own velocity; the change of the inertia over a step is
//! negligible against the aerodynamic moments).

use crate::math::{Mat3, Vec3};
use crate::Scalar;

/// Mass properties about the c.g., body axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MassProperties<S> {
    /// Mass m (kg).
    pub mass: S,
    /// Position of the c.g. in the datum frame (m).
    pub cg: Vec3<S>,
    /// Inertia tensor I (kg m²), body axes about the c.g.:
    /// [[Ix, −Jxy, −Jxz], [−Jxy, Iy, −Jyz], [−Jxz, −Jyz, Iz]].
    pub inertia: Mat3<S>,
    /// I⁻¹ (1/(kg m²)), kept with I so the moment equations need no inversion per step.
    pub inertia_inv: Mat3<S>,
}

/// Why mass properties were rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MassError {
    /// Mass not positive and finite.
    BadMass,
    /// Inertia tensor singular or not finite.
    SingularInertia,
    /// Moments of inertia violate the triangle inequality (Ix + Iy ≥ Iz and so on): no rigid
    /// body has them.
    NotPhysical,
}

impl<S: Scalar> MassProperties<S> {
    /// Mass properties from mass (kg), c.g. (datum frame, m), moments of inertia Ix, Iy, Iz and
    /// products of inertia Jxy, Jxz, Jyz (kg m², body axes, J = ∫ xz dm and so on).
    #[allow(clippy::too_many_arguments)]
    pub fn new(mass: S, cg: Vec3<S>, ix: S, iy: S, iz: S, jxy: S, jxz: S, jyz: S) -> Result<Self, MassError> {
        if !(mass.is_finite() && mass > S::ZERO) {
            return Err(MassError::BadMass);
        }
        if !(ix > S::ZERO && iy > S::ZERO && iz > S::ZERO) || ix + iy < iz || iy + iz < ix || ix + iz < iy {
            return Err(MassError::NotPhysical);
        }
        let inertia = Mat3::from_rows([[ix, -jxy, -jxz], [-jxy, iy, -jyz], [-jxz, -jyz, iz]]);
        let inertia_inv = inertia.inverse().ok_or(MassError::SingularInertia)?;
        Ok(Self {
            mass,
            cg,
            inertia,
            inertia_inv,
        })
    }
}

/// A mass model: the mass properties for the current evaluation.
pub trait MassModel<S: Scalar> {
    /// Mass, c.g. and inertia now, for the control inputs `u` (a payload may be one) and the
    /// states after the 12 rigid-body ones `x` (engine states, then the fuel state of an
    /// aircraft that has one, kg); an error when they describe no rigid body.
    fn properties(&self, u: &[S], x: &[S]) -> Result<MassProperties<S>, MassError>;
}

/// Constant mass properties.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ConstantMass<S>(pub MassProperties<S>);

impl<S: Scalar> MassModel<S> for ConstantMass<S> {
    #[inline(always)]
    fn properties(&self, _: &[S], _: &[S]) -> Result<MassProperties<S>, MassError> {
        Ok(self.0)
    }
}

/// Mass properties computed by a program ([`crate::calc::Program`], at most `R` registers) of
/// the control inputs (loaded at register [`crate::calc::CONDITION_INPUTS`] on) and the states
/// after the 12 rigid-body ones (loaded at register `first_state` on): the mass of an aircraft
/// whose fuel is a state (m = m_empty + m_fuel, its c.g. and inertia tables of the fuel) or
/// whose payload is an input. `outputs` names the registers of m (kg), the c.g. x, y, z (datum
/// frame, m) and Ix, Iy, Iz, Jxy, Jxz, Jyz (kg m²). When the program reads neither, `constant`
/// holds its result and nothing is computed per step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProgramMass<'a, S, const R: usize> {
    /// The calculation.
    pub program: crate::calc::Program<'a, S>,
    /// Registers of m, c.g. (3), Ix, Iy, Iz, Jxy, Jxz, Jyz.
    pub outputs: [u16; 10],
    /// The properties when they depend on neither the controls nor the states.
    pub constant: Option<MassProperties<S>>,
    /// Register of the first state after the 12 rigid-body ones (the others follow it).
    pub first_state: u16,
}

impl<S, const R: usize> ProgramMass<'_, S, R> {
    /// Calls `f` with each register [`MassModel::properties`] reads after a run: every
    /// one, as the machine code made for these registers ([`crate::calc::Native::for_outputs`])
    /// leaves no other. Its output fields are read as they were when that code was made.
    pub fn registers_read(&self, mut f: impl FnMut(u16)) {
        self.outputs.iter().for_each(|&r| f(r));
    }
}

impl<S: Scalar, const R: usize> MassModel<S> for ProgramMass<'_, S, R> {
    #[inline]
    fn properties(&self, u: &[S], x: &[S]) -> Result<MassProperties<S>, MassError> {
        if let Some(c) = self.constant {
            return Ok(c);
        }
        let v = self.program.with_registers::<R, _>(
            |r| {
                for (dst, &x) in r.iter_mut().skip(crate::calc::CONDITION_INPUTS).zip(u) {
                    *dst = x;
                }
                for (dst, &x) in r.iter_mut().skip(self.first_state as usize).zip(x) {
                    *dst = x;
                }
            },
            |r, _| self.outputs.map(|o| crate::calc::Program::read(r, o)),
        );
        MassProperties::new(v[0], Vec3::new(v[1], v[2], v[3]), v[4], v[5], v[6], v[7], v[8], v[9])
    }
}
