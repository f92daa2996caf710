//! The equations of motion of the generic aircraft.

use super::state::{ALPHA, BETA, H, P, PHI, PSI, Q, R, RIGID_BODY_STATES, THETA, V, XE, YE};
use super::{envelope_flags as ef, Aircraft, ModelError, RateTermCoupling};
use crate::aero::{AeroCoefficients, AeroInput, Aerodynamics, CoefficientAxes, Coeffs6};
use crate::atmosphere::{Atmosphere, AtmosphereState};
use crate::frames::{datum_to_body_offset, dcm_body_to_airpath_of, dcm_body_to_stability_of, EulerAngles, EulerTrig};
use crate::mass::{MassModel, MassProperties};
use crate::math::{Mat3, Vec3};
use crate::propulsion::{Propulsion, PropulsionInput, PropulsionOutput};
use crate::scalar::all_finite;
use crate::wind::WindInput;
use crate::Scalar;

/// Everything one evaluation of the model computed: the state derivatives and the intermediate
/// quantities the observation outputs are built from.
#[derive(Clone, Copy, Debug)]
pub struct Evaluation<S, const N: usize> {
    /// State derivatives ẋ.
    pub xdot: [S; N],
    /// The air at the aircraft.
    pub atmosphere: AtmosphereState<S>,
    /// Dynamic pressure q̄ = ½ ρ V² (Pa).
    pub qdyn: S,
    /// Sines and cosines of ψ, θ, φ.
    pub euler: EulerTrig<S>,
    /// Air velocity along body axes (u, v, w) (m/s).
    pub v_air: Vec3<S>,
    /// The wind inputs used.
    pub wind: WindInput<S>,
    /// Aerodynamic force coefficients and moment coefficients, body axes about the c.g.,
    /// including the α̇ and β̇ contributions.
    pub aero_coefficients: Coeffs6<S>,
    /// Aerodynamic force (N), body axes.
    pub aero_force: Vec3<S>,
    /// Aerodynamic moment about the c.g. (N m), body axes.
    pub aero_moment: Vec3<S>,
    /// The gust terms' part of the aerodynamic force (N, body axes): zero in calm air.
    pub gust_force: Vec3<S>,
    /// The gust terms' part of the aerodynamic moment about the c.g. (N m, body axes).
    pub gust_moment: Vec3<S>,
    /// Propulsion output; its force and moment include its coefficient increments.
    pub propulsion: PropulsionOutput<S>,
    /// Gravity force (N), body axes.
    pub gravity_force: Vec3<S>,
    /// Apparent force from the wind's acceleration, −m(V̇w + ω × Vw) (N), body axes.
    pub wind_force: Vec3<S>,
    /// Mass properties used.
    pub mass: MassProperties<S>,
    /// Body angular accelerations (ṗ, q̇, ṙ) (rad/s²).
    pub omega_dot: Vec3<S>,
    /// Envelope flags ([`super::envelope_flags`]); 0 inside the envelope.
    pub envelope: u8,
}

impl<S: Scalar, const N: usize> Evaluation<S, N> {
    /// Body angular rates (p, q, r) (rad/s) from the state.
    pub fn omega(x: &[S; N]) -> Vec3<S> {
        Vec3::new(x[P], x[Q], x[R])
    }
}

/// Dimensional body-axis force and moment of a coefficient set in `axes` about a reference point
/// at `arm` from the c.g. (body axes): F = q̄S C_F, M = q̄S (b Cl, c̄ Cm, b Cn) + arm × F,
/// both rotated to body axes first.
#[inline(always)]
fn dimensional<S: Scalar>(
    c: &Coeffs6<S>,
    qs: S,
    b: S,
    cbar: S,
    to_body: &Option<Mat3<S>>,
    arm: Vec3<S>,
) -> (Vec3<S>, Vec3<S>) {
    let f = c.force().scale(qs);
    let m = Vec3::new(c.cl * qs * b, c.cm * qs * cbar, c.cn * qs * b);
    let (f, m) = match to_body {
        Some(t) => (t.mul_vec(f), t.mul_vec(m)),
        None => (f, m),
    };
    (f, m + arm.cross(f))
}

/// The aerodynamic and propulsive loads of [`Aircraft::loads_in_air`]: body axes, about the
/// centre of gravity, N and N·m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AirLoads<S> {
    /// Aerodynamic force.
    pub aero_force: Vec3<S>,
    /// Aerodynamic moment.
    pub aero_moment: Vec3<S>,
    /// Propulsive force (thrust and the propulsion's own coefficients).
    pub propulsion_force: Vec3<S>,
    /// Propulsive moment.
    pub propulsion_moment: Vec3<S>,
}

/// The loads of [`Aircraft::evaluate`] before its force equations: body axes, N and N·m.
struct LoadParts<S> {
    propulsion: PropulsionOutput<S>,
    /// The aerodynamic force and moment of the base coefficients.
    fa0: Vec3<S>,
    ma0: Vec3<S>,
    /// Per unit α̇ (rad/s).
    fad: Vec3<S>,
    mad: Vec3<S>,
    /// Per unit β̇ (rad/s).
    fbd: Vec3<S>,
    mbd: Vec3<S>,
    /// The gust terms' share of the base force and moment (zero when no gust acts).
    gust_force: Vec3<S>,
    gust_moment: Vec3<S>,
    /// A table was looked up outside its breakpoints.
    aero_outside: bool,
    /// Whether the model has α̇ and β̇ terms ([`Aerodynamics::rate_terms`]); without them the
    /// per-unit loads above are zero and not computed.
    rate_terms: (bool, bool),
}

impl<S, Atm, Aero, Prop, Mass, const N: usize, const M: usize> Aircraft<S, Atm, Aero, Prop, Mass, N, M>
where
    S: Scalar,
    Atm: Atmosphere<S>,
    Aero: Aerodynamics<S, M>,
    Prop: Propulsion<S, M>,
    Mass: MassModel<S>,
{
    /// The state derivatives ẋ = f(x, u, wind).
    #[inline]
    pub fn derivatives(&self, x: &[S; N], u: &[S; M], wind: &WindInput<S>) -> Result<[S; N], ModelError> {
        // The gust terms' share is an output only: not computed here (it would evaluate the
        // aerodynamics a second time in every step through turbulence).
        self.evaluate_with(x, u, wind, None, false).map(|e| e.xdot)
    }

    /// Evaluates the model at state `x`, controls `u` and wind `wind`.
    ///
    /// With X, Y, Z the total body-axis force (aerodynamic + propulsion + gravity + wind
    /// term) and L, M, N the moment about the c.g.:
    ///
    /// - V̇ = (X cα cβ + Y sβ + Z sα cβ)/m
    /// - α̇ = (−X sα + Z cα)/(m V cβ) + q − tan β (p cα + r sα)
    /// - β̇ = (−X cα sβ + Y cβ − Z sα sβ)/(m V) + p sα − r cα
    /// - ω̇ = I⁻¹ (M − ω × I ω), ω = (p, q, r)
    /// - ψ̇ = (q sφ + r cφ)/cθ, θ̇ = q cφ − r sφ, φ̇ = p + ψ̇ sθ
    /// - (ẋe, ẏe, −Ḣ) = C_eb (u + uw, v + vw, w + ww)
    ///
    /// Gravity is m g (−sθ, cθ sφ, cθ cφ); the wind term is −m (V̇w + ω × Vw) with V̇w the
    /// body-axis rate of the wind components. The aerodynamic forces depend linearly on α̇ and β̇
    /// (see [`crate::aero`]), so the α̇ and β̇ equations form a 2×2 linear system, solved exactly:
    /// \[1 − eα·Fα̇, −eα·Fβ̇; −eβ·Fα̇, 1 − eβ·Fβ̇\] (α̇, β̇) = (α̇₀, β̇₀), with eα, eβ the rows
    /// of the α̇ and β̇ equations and Fα̇, Fβ̇ the force per unit α̇, β̇.
    ///
    /// The evaluation includes the gust terms' share of the aerodynamics (an output:
    /// [`Evaluation::gust_force`]), which costs a second evaluation of the aerodynamics while a
    /// gust acts; [`Aircraft::derivatives`] leaves it out.
    #[inline]
    pub fn evaluate(&self, x: &[S; N], u: &[S; M], wind: &WindInput<S>) -> Result<Evaluation<S, N>, ModelError> {
        self.evaluate_with(x, u, wind, None, true)
    }

    /// [`Aircraft::evaluate`] in the air `air` at the aircraft, in place of its atmosphere
    /// model's at x\[H\]: for equations of motion that have found the air themselves (the
    /// rotating-Earth equations of [`crate::earth::eom`], whose loads use this model's
    /// aerodynamics and propulsion).
    #[inline]
    pub fn evaluate_in_air(
        &self,
        x: &[S; N],
        u: &[S; M],
        wind: &WindInput<S>,
        air: &AtmosphereState<S>,
    ) -> Result<Evaluation<S, N>, ModelError> {
        self.evaluate_with(x, u, wind, Some(air), true)
    }

    /// The aerodynamic and propulsive loads alone (body axes, about the centre of gravity; N and
    /// N·m) at the air-relative state `x` (V, α, β, the body rates relative to the air, the
    /// height; the attitude and position are not read) in still air `air`: what equations of
    /// motion of their own need from the aircraft (the rotating-Earth equations of
    /// [`crate::earth::eom`]). The same numbers as [`Aircraft::evaluate_in_air`]'s
    /// `aero_force`, `aero_moment` and `propulsion`, without the flat-Earth equations of motion;
    /// aerodynamics with α̇ or β̇ terms take that full evaluation (level attitude), since their
    /// loads depend on the flat equations' α̇ and β̇.
    pub fn loads_in_air(&self, x: &[S; N], u: &[S; M], air: &AtmosphereState<S>) -> Result<AirLoads<S>, ModelError> {
        self.check_inputs(x, u, &WindInput::CALM)?;
        // No sideslip check: β = ±90° is a singularity of the flat force equations (α̇ has
        // 1/cos β), not of the loads.
        let x_eng = x.get(RIGID_BODY_STATES..).unwrap_or(&[]);
        let mass = self.mass.properties(u, x_eng).map_err(ModelError::Mass)?;
        let mut engine_rates = [S::ZERO; N];
        let (sa, ca) = x[ALPHA].sin_cos();
        let (sb, cb) = x[BETA].sin_cos();
        let p = self.load_parts(
            x,
            u,
            &WindInput::CALM,
            air,
            &mass,
            [sa, ca, sb, cb],
            engine_rates.get_mut(RIGID_BODY_STATES..).unwrap_or(&mut []),
            false,
        );
        if [p.fad, p.mad, p.fbd, p.mbd].iter().any(|a| *a != Vec3::ZERO) {
            let mut level = *x;
            level[PSI] = S::ZERO;
            level[THETA] = S::ZERO;
            level[PHI] = S::ZERO;
            let e = self.evaluate_with(&level, u, &WindInput::CALM, Some(air), false)?;
            return Ok(AirLoads {
                aero_force: e.aero_force,
                aero_moment: e.aero_moment,
                propulsion_force: e.propulsion.force,
                propulsion_moment: e.propulsion.moment,
            });
        }
        let loads = AirLoads {
            aero_force: p.fa0,
            aero_moment: p.ma0,
            propulsion_force: p.propulsion.force,
            propulsion_moment: p.propulsion.moment,
        };
        let finite = [
            loads.aero_force,
            loads.aero_moment,
            loads.propulsion_force,
            loads.propulsion_moment,
        ]
        .iter()
        .all(|a| a.is_finite());
        if finite {
            Ok(loads)
        } else {
            Err(ModelError::NonFiniteResult)
        }
    }

    /// The checks every evaluation starts with: finite state, inputs and wind, an airspeed
    /// at or above the model's least (and positive).
    #[inline(always)]
    fn check_inputs(&self, x: &[S; N], u: &[S; M], wind: &WindInput<S>) -> Result<(), ModelError> {
        #[allow(clippy::let_unit_value)]
        let () = Self::STATE_SIZE_OK;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(ModelError::NonFiniteState(i));
        }
        if let Some(i) = u.iter().position(|v| !v.is_finite()) {
            return Err(ModelError::NonFiniteInput(i));
        }
        if !wind.is_finite() {
            return Err(ModelError::NonFiniteDisturbance);
        }
        let v = x[V];
        if !(v >= self.min_airspeed && v > S::ZERO) {
            return Err(ModelError::AirspeedTooLow);
        }
        Ok(())
    }

    /// [`Aircraft::evaluate`] in the air given (or the atmosphere model's), with the gust
    /// terms' share computed or (`gust_share` false) left zero.
    #[inline(always)]
    fn evaluate_with(
        &self,
        x: &[S; N],
        u: &[S; M],
        wind: &WindInput<S>,
        air: Option<&AtmosphereState<S>>,
        gust_share: bool,
    ) -> Result<Evaluation<S, N>, ModelError> {
        self.check_inputs(x, u, wind)?;
        // The air first: its chain (height → temperature → pressure through a logarithm and an
        // exponential → density → dynamic pressure) is the longest of the evaluation, and the
        // processor can run it while the sines and cosines below are computed. Its error is
        // reported after theirs, as before.
        let air = match air {
            Some(air) => Ok(*air),
            None => self.atmosphere.at(x[H]),
        };
        let v = x[V];
        let (sa, ca) = x[ALPHA].sin_cos();
        let (sb, cb) = x[BETA].sin_cos();
        if cb < S::c(1e-6) {
            return Err(ModelError::SideslipSingular);
        }
        let euler = EulerAngles::new(x[PSI], x[THETA], x[PHI]).trig();
        if euler.cth.abs() < S::c(1e-6) {
            return Err(ModelError::PitchSingular);
        }
        let atmosphere = air?;
        let x_eng = x.get(RIGID_BODY_STATES..).unwrap_or(&[]);
        let mass = self.mass.properties(u, x_eng).map_err(ModelError::Mass)?;
        let m = mass.mass;
        let geo = &self.geometry;
        let omega = Vec3::new(x[P], x[Q], x[R]);
        let v_air = Vec3::new(v * ca * cb, v * sb, v * sa * cb);
        let qdyn = S::c(0.5) * atmosphere.density * v * v;
        let qs = qdyn * geo.area;

        let mut xdot = [S::ZERO; N];
        let LoadParts {
            propulsion,
            fa0,
            ma0,
            fad,
            mad,
            fbd,
            mbd,
            gust_force,
            gust_moment,
            aero_outside,
            rate_terms: (alpha_dot_terms, beta_dot_terms),
        } = self.load_parts(
            x,
            u,
            wind,
            &atmosphere,
            &mass,
            [sa, ca, sb, cb],
            xdot.get_mut(RIGID_BODY_STATES..).unwrap_or(&mut []),
            gust_share,
        );

        let g = atmosphere.gravity;
        let gravity_force = Vec3::new(-euler.sth, euler.cth * euler.sphi, euler.cth * euler.cphi).scale(m * g);
        let wind_force = -(wind.rate + omega.cross(wind.velocity)).scale(m);

        // Force equations in air-path form; α̇ and β̇ solved exactly.
        let f0 = fa0 + propulsion.force + gravity_force + wind_force;
        let mv = m * v;
        let e_alpha = Vec3::new(-sa, S::ZERO, ca).scale(S::ONE / (mv * cb));
        let e_beta = Vec3::new(-ca * sb, cb, -sa * sb).scale(S::ONE / mv);
        let tb = sb / cb;
        let alpha_dot0 = e_alpha.dot(f0) + x[Q] - tb * (x[P] * ca + x[R] * sa);
        let beta_dot0 = e_beta.dot(f0) + x[P] * sa - x[R] * ca;
        // A model without α̇ (β̇) terms has Fα̇ = 0 (Fβ̇ = 0): its column is the identity's.
        // (Leaving the zero products out can turn a −0 of a load or of α̇, β̇ into +0; nothing
        // else changes.)
        let (a11, a21) = if alpha_dot_terms {
            (S::ONE - e_alpha.dot(fad), -e_beta.dot(fad))
        } else {
            (S::ONE, S::ZERO)
        };
        let (a12, a22) = if beta_dot_terms {
            (-e_alpha.dot(fbd), S::ONE - e_beta.dot(fbd))
        } else {
            (S::ZERO, S::ONE)
        };
        let det = a11 * a22 - a12 * a21;
        if !(det.abs() > S::c(1e-6)) {
            return Err(ModelError::ImplicitAeroSingular);
        }
        let (alpha_dot, beta_dot) = if a12 == S::ZERO && a21 == S::ZERO {
            (alpha_dot0 * (S::ONE / a11), beta_dot0 * (S::ONE / a22))
        } else {
            (
                (a22 * alpha_dot0 - a12 * beta_dot0) / det,
                (a11 * beta_dot0 - a21 * alpha_dot0) / det,
            )
        };
        let (mut aero_force, mut aero_moment) = (fa0, ma0);
        if alpha_dot_terms {
            aero_force += fad.scale(alpha_dot);
            aero_moment += mad.scale(alpha_dot);
        }
        if beta_dot_terms {
            aero_force += fbd.scale(beta_dot);
            aero_moment += mbd.scale(beta_dot);
        }
        let f = match self.rate_term_coupling {
            RateTermCoupling::Exact => aero_force + propulsion.force + gravity_force + wind_force,
            RateTermCoupling::FdcVdot => f0,
        };
        let v_dot = (f.x * ca * cb + f.y * sb + f.z * sa * cb) * (S::ONE / m);

        // Moment equations in body axes.
        let moment = aero_moment + propulsion.moment;
        let h_ang = mass.inertia.mul_vec(omega);
        let omega_dot = mass.inertia_inv.mul_vec(moment - omega.cross(h_ang));

        // Kinematics and navigation.
        let psi_dot = (x[Q] * euler.sphi + x[R] * euler.cphi) / euler.cth;
        let c_be = euler.dcm_earth_to_body();
        let v_e = c_be.tmul_vec(v_air + wind.velocity);

        xdot[V] = v_dot;
        xdot[ALPHA] = alpha_dot;
        xdot[BETA] = beta_dot;
        xdot[P] = omega_dot.x;
        xdot[Q] = omega_dot.y;
        xdot[R] = omega_dot.z;
        xdot[PSI] = psi_dot;
        xdot[THETA] = x[Q] * euler.cphi - x[R] * euler.sphi;
        xdot[PHI] = x[P] + psi_dot * euler.sth;
        xdot[XE] = v_e.x;
        xdot[YE] = v_e.y;
        xdot[H] = -v_e.z;
        if !all_finite(&xdot) {
            return Err(ModelError::NonFiniteResult);
        }

        let inv_qs = S::ONE / qs;
        let aero_coefficients = Coeffs6 {
            cx: aero_force.x * inv_qs,
            cy: aero_force.y * inv_qs,
            cz: aero_force.z * inv_qs,
            cl: aero_moment.x * inv_qs / geo.span,
            cm: aero_moment.y * inv_qs / geo.chord,
            cn: aero_moment.z * inv_qs / geo.span,
        };
        let env = &self.envelope;
        let mut envelope = 0;
        if v < env.airspeed.0 {
            envelope |= ef::AIRSPEED_LOW;
        }
        if v > env.airspeed.1 {
            envelope |= ef::AIRSPEED_HIGH;
        }
        if x[ALPHA] < env.alpha.0 || x[ALPHA] > env.alpha.1 {
            envelope |= ef::ALPHA;
        }
        if x[BETA].abs() > env.beta_max {
            envelope |= ef::BETA;
        }
        if x[H] < env.altitude.0 || x[H] > env.altitude.1 {
            envelope |= ef::ALTITUDE;
        }
        if self.controls.iter().zip(u).any(|(c, &ui)| ui < c.min || ui > c.max) {
            envelope |= ef::CONTROL;
        }
        if aero_outside || propulsion.outside_data {
            envelope |= ef::TABLE;
        }
        Ok(Evaluation {
            xdot,
            atmosphere,
            qdyn,
            euler,
            v_air,
            wind: *wind,
            aero_coefficients,
            aero_force,
            aero_moment,
            gust_force,
            gust_moment,
            propulsion,
            gravity_force,
            wind_force,
            mass,
            omega_dot,
            envelope,
        })
    }

    /// The aerodynamic and propulsive loads at the state `x` in the air `atmosphere`, before the
    /// α̇ and β̇ terms are resolved: propulsion first (its thrust coefficient can drive
    /// slipstream aerodynamics; the engines' state derivatives go to `engine_rates`), then the
    /// aerodynamic coefficients made dimensional about the centre of gravity,
    /// F = q̄ S C_F, M = q̄ S (b C_l, c̄ C_m, b C_n), with the rates made non-dimensional by the
    /// air-relative rates p̂ = (p − p_w) b/(2V), q̂ = (q − q_w) c̄/V, r̂ = (r − r_w) b/(2V), and
    /// per unit α̇ and β̇ (rad/s) the force and moment of the α̇ c̄/V and β̇ b/(2V) terms.
    /// `trig` is (sin α, cos α, sin β, cos β) of the state.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn load_parts(
        &self,
        x: &[S; N],
        u: &[S; M],
        wind: &WindInput<S>,
        atmosphere: &AtmosphereState<S>,
        mass: &MassProperties<S>,
        trig: [S; 4],
        engine_rates: &mut [S],
        gust_share: bool,
    ) -> LoadParts<S> {
        let atmosphere = *atmosphere;
        let [sa, ca, sb, cb] = trig;
        let v = x[V];
        let geo = &self.geometry;
        let omega = Vec3::new(x[P], x[Q], x[R]);
        let qdyn = S::c(0.5) * atmosphere.density * v * v;
        let qs = qdyn * geo.area;
        let x_eng = x.get(RIGID_BODY_STATES..).unwrap_or(&[]);

        // Propulsion first: its thrust coefficient can drive slipstream aerodynamics.
        let prop_in = PropulsionInput {
            atmosphere,
            v,
            alpha: x[ALPHA],
            beta: x[BETA],
            qdyn,
            cg: mass.cg,
            altitude: x[H],
        };
        let mut propulsion = self.propulsion.evaluate(&prop_in, u, x_eng, engine_rates);
        let (fp_c, mp_c) = dimensional(&propulsion.coefficients, qs, geo.span, geo.chord, &None, Vec3::ZERO);
        propulsion.force += fp_c;
        propulsion.moment += mp_c;

        // Aerodynamics, with air-relative rates.
        let w_air = omega - wind.rotary;
        let half_b_v = geo.span / (S::c(2.0) * v);
        let c_v = geo.chord / v;
        let aero_in = AeroInput {
            v,
            alpha: x[ALPHA],
            beta: x[BETA],
            p_hat: w_air.x * half_b_v,
            q_hat: w_air.y * c_v,
            r_hat: w_air.z * half_b_v,
            qdyn,
            density: atmosphere.density,
            mach: v / atmosphere.speed_of_sound,
            altitude: x[H],
            pressure: atmosphere.pressure,
            temperature: atmosphere.temperature,
            speed_of_sound: atmosphere.speed_of_sound,
            thrust_coefficient: propulsion.thrust_coefficient,
            u_gust: wind.gust.x / v,
            alpha_gust: wind.gust.z / v,
            beta_gust: wind.gust.y / v,
            u_gust_asym: wind.rotary.z * half_b_v,
            alpha_gust_asym: wind.rotary.x * half_b_v,
        };
        let AeroCoefficients {
            base,
            alpha_dot,
            beta_dot,
            outside_data: aero_outside,
        } = self.aerodynamics.coefficients(&aero_in, u);
        let to_body = match self.aerodynamics.axes() {
            CoefficientAxes::Body => None,
            CoefficientAxes::Stability => Some(dcm_body_to_stability_of(sa, ca).transpose()),
            CoefficientAxes::AirPath => Some(dcm_body_to_airpath_of(sa, ca, sb, cb).transpose()),
        };
        let arm = datum_to_body_offset(self.aerodynamics.reference_point(), mass.cg);
        let (fa0, ma0) = dimensional(&base, qs, geo.span, geo.chord, &to_body, arm);
        // The gust terms' part (DASMAT's gust coefficients and forces): the base coefficients
        // less those without the gust inputs, evaluated only while a gust acts.
        let gusty = gust_share
            && [
                aero_in.u_gust,
                aero_in.alpha_gust,
                aero_in.beta_gust,
                aero_in.u_gust_asym,
                aero_in.alpha_gust_asym,
            ]
            .iter()
            .any(|g| *g != S::ZERO);
        let (gust_force, gust_moment) = if gusty {
            let calm = AeroInput {
                u_gust: S::ZERO,
                alpha_gust: S::ZERO,
                beta_gust: S::ZERO,
                u_gust_asym: S::ZERO,
                alpha_gust_asym: S::ZERO,
                ..aero_in
            };
            let (f, m) = dimensional(
                &self.aerodynamics.coefficients(&calm, u).base,
                qs,
                geo.span,
                geo.chord,
                &to_body,
                arm,
            );
            (fa0 - f, ma0 - m)
        } else {
            (Vec3::ZERO, Vec3::ZERO)
        };
        // Per unit α̇ and β̇ (rad/s): the coefficients multiply α̇ c̄/V and β̇ b/(2V).
        let (alpha_dot_terms, beta_dot_terms) = self.aerodynamics.rate_terms();
        let (fad, mad) = if alpha_dot_terms {
            dimensional(&alpha_dot, qs * c_v, geo.span, geo.chord, &to_body, arm)
        } else {
            (Vec3::ZERO, Vec3::ZERO)
        };
        let (fbd, mbd) = if beta_dot_terms {
            dimensional(&beta_dot, qs * half_b_v, geo.span, geo.chord, &to_body, arm)
        } else {
            (Vec3::ZERO, Vec3::ZERO)
        };

        LoadParts {
            propulsion,
            fa0,
            ma0,
            fad,
            mad,
            fbd,
            mbd,
            gust_force,
            gust_moment,
            aero_outside,
            rate_terms: (alpha_dot_terms, beta_dot_terms),
        }
    }
}
