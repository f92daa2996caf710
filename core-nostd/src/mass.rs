//! Mass models: mass, c.g. and inertia tensor, constant over an integration step.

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

/// A mass model: the mass properties for the current step.
pub trait MassModel<S: Scalar> {
    /// Mass, c.g. and inertia now.
    fn properties(&self) -> &MassProperties<S>;
}

/// Constant mass properties.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ConstantMass<S>(pub MassProperties<S>);

impl<S: Scalar> MassModel<S> for ConstantMass<S> {
    #[inline(always)]
    fn properties(&self) -> &MassProperties<S> {
        &self.0
    }
}
