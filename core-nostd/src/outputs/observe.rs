use super::{Outputs, SignalId as Id, COUNT};
use crate::aero::Aerodynamics;
use crate::airdata::AirData;
use crate::atmosphere::{Atmosphere, G0, ISA_R, P0, RHO0, T0};
use crate::frames::{datum_to_body_offset, dcm_body_to_airpath, dcm_body_to_stability, EulerAngles, Quaternion};
use crate::mass::MassModel;
use crate::math::Vec3;
use crate::model::state::{ALPHA, BETA, H, P, PHI, PSI, Q, R, THETA, V, XE, YE};
use crate::model::{Aircraft, Evaluation};
use crate::propulsion::{Propulsion, REPORTED_ENGINES};
use crate::Scalar;

impl<S, Atm, Aero, Prop, Mass, const N: usize, const M: usize> Aircraft<S, Atm, Aero, Prop, Mass, N, M>
where
    S: Scalar,
    Atm: Atmosphere<S>,
    Aero: Aerodynamics<S, M>,
    Prop: Propulsion<S, M>,
    Mass: MassModel<S>,
{
    /// All observation outputs at state `x`, from the evaluation `e` of that state.
    pub fn observe(&self, x: &[S; N], e: &Evaluation<S, N>) -> Outputs<S> {
        let mut o = Outputs {
            values: [S::ZERO; COUNT],
        };
        let d = &e.xdot;
        let two = S::c(2.0);
        let g0 = S::c(G0);
        let geo = &self.geometry;
        let v = x[V];
        let omega = Vec3::new(x[P], x[Q], x[R]);

        // States and derivatives.
        let states = [
            Id::V,
            Id::Alpha,
            Id::Beta,
            Id::P,
            Id::Q,
            Id::R,
            Id::Psi,
            Id::Theta,
            Id::Phi,
            Id::Xe,
            Id::Ye,
            Id::H,
        ];
        let derivs = [
            Id::VDot,
            Id::AlphaDot,
            Id::BetaDot,
            Id::PDot,
            Id::QDot,
            Id::RDot,
            Id::PsiDot,
            Id::ThetaDot,
            Id::PhiDot,
            Id::XeDot,
            Id::YeDot,
            Id::HDot,
        ];
        for i in 0..12 {
            o.set(states[i], x[i]);
            o.set(derivs[i], d[i]);
        }

        // Atmosphere and air data.
        let atm = &e.atmosphere;
        o.set(Id::Temperature, atm.temperature);
        o.set(Id::StaticPressure, atm.pressure);
        o.set(Id::Density, atm.density);
        o.set(Id::Viscosity, atm.viscosity);
        o.set(Id::Gravity, atm.gravity);
        o.set(Id::SpeedOfSound, atm.speed_of_sound);
        o.set(Id::DensityRatio, atm.density / S::c(RHO0));
        o.set(Id::PressureRatio, atm.pressure / S::c(P0));
        o.set(Id::TemperatureRatio, atm.temperature / S::c(T0));
        let ad = AirData::new(v, atm);
        o.set(Id::Mach, ad.mach);
        o.set(Id::Qdyn, e.qdyn);
        o.set(Id::Qc, ad.qc);
        o.set(Id::Pt, ad.pt);
        o.set(Id::Tt, ad.tt);
        o.set(Id::Veas, ad.v_eas);
        o.set(Id::Vcas, ad.v_cas);
        o.set(Id::Vias, ad.v_cas);
        o.set(Id::ReynoldsPerM, ad.reynolds_per_m);
        o.set(Id::ReynoldsChord, ad.reynolds_per_m * geo.chord);
        // ISA troposphere: p/p0 = (1 − λH/T0)^(g0/(Rλ)), ρ/ρ0 = (1 − λH/T0)^(g0/(Rλ) − 1).
        let lapse = S::c(0.0065);
        let n = S::c(G0 / (ISA_R * 0.0065));
        let t0 = S::c(T0);
        o.set(
            Id::PressureAltitude,
            t0 / lapse * (S::ONE - (atm.pressure / S::c(P0)).powf(S::ONE / n)),
        );
        o.set(
            Id::DensityAltitude,
            t0 / lapse * (S::ONE - (atm.density / S::c(RHO0)).powf(S::ONE / (n - S::ONE))),
        );

        // Body velocities and their rates.
        let va = e.v_air;
        let vg = va + e.wind.velocity;
        o.set(Id::U, va.x);
        o.set(Id::Vb, va.y);
        o.set(Id::W, va.z);
        o.set(Id::Ug, vg.x);
        o.set(Id::Vg, vg.y);
        o.set(Id::Wg, vg.z);
        let (sa, ca) = x[ALPHA].sin_cos();
        let (sb, cb) = x[BETA].sin_cos();
        let (vd, ad_, bd) = (d[V], d[ALPHA], d[BETA]);
        let vdot_body = Vec3::new(
            vd * ca * cb - v * ad_ * sa * cb - v * bd * ca * sb,
            vd * sb + v * bd * cb,
            vd * sa * cb + v * ad_ * ca * cb - v * bd * sa * sb,
        );
        o.set(Id::UDot, vdot_body.x);
        o.set(Id::VDotB, vdot_body.y);
        o.set(Id::WDot, vdot_body.z);

        // Dimensionless rates.
        let hb = geo.span / (two * v);
        let cv = geo.chord / v;
        o.set(Id::PHat, x[P] * hb);
        o.set(Id::QHat, x[Q] * cv);
        o.set(Id::RHat, x[R] * hb);
        o.set(Id::PStab, x[P] * ca + x[R] * sa);
        o.set(Id::RStab, -x[P] * sa + x[R] * ca);
        o.set(Id::AlphaDotHat, d[ALPHA] * cv);
        o.set(Id::BetaDotHat, d[BETA] * hb);

        // Flight path.
        let c_be = e.euler.dcm_earth_to_body();
        let path = EulerAngles::from_dcm(&dcm_body_to_airpath(x[ALPHA], x[BETA]).mul_mat(&c_be));
        o.set(Id::GammaA, path.theta);
        o.set(Id::ChiA, path.psi);
        o.set(Id::MuA, path.phi);
        let vge = c_be.tmul_vec(vg);
        let vhor = (vge.x.sq() + vge.y.sq()).sqrt();
        let chi = vge.y.atan2(vge.x);
        o.set(Id::GammaG, (-vge.z).atan2(vhor));
        o.set(Id::ChiG, chi);
        o.set(Id::Vground, vge.norm());
        o.set(Id::Vhor, vhor);
        o.set(Id::FpaAccel, d[V] / atm.gravity);
        let mut drift = chi - x[PSI];
        let tau = two * S::PI;
        drift -= tau * ((drift + S::PI) / tau).floor();
        o.set(Id::Drift, drift);
        // χ̇ from the horizontal ground acceleration: χ̇ = (vN aE − vE aN)/Vhor², with the earth
        // acceleration of the c.g. (kinematic acceleration rotated to earth axes).
        let f_ng = e.aero_force + e.propulsion.force;
        let m = e.mass.mass;
        let spec = f_ng.scale(S::ONE / m);
        let acc_b = spec + e.gravity_force.scale(S::ONE / m);
        let acc_e = c_be.tmul_vec(acc_b);
        let chi_dot = if vhor > S::ZERO {
            (vge.x * acc_e.y - vge.y * acc_e.x) / vhor.sq()
        } else {
            S::ZERO
        };
        o.set(Id::ChiDot, chi_dot);
        o.set(Id::AlphaTotal, (va.x / v).clamp_to(-S::ONE, S::ONE).acos());
        o.set(
            Id::TurnRadius,
            if chi_dot.abs() > S::c(1e-9) {
                vhor / chi_dot.abs()
            } else {
                S::ZERO
            },
        );

        // Accelerations at the c.g. and at the accelerometer.
        o.set(Id::Fx, spec.x);
        o.set(Id::Fy, spec.y);
        o.set(Id::Fz, spec.z);
        o.set(Id::Nx, spec.x / g0);
        o.set(Id::Ny, spec.y / g0);
        o.set(Id::Nz, -spec.z / g0);
        o.set(Id::AxK, acc_b.x);
        o.set(Id::AyK, acc_b.y);
        o.set(Id::AzK, acc_b.z);
        let r_acc = datum_to_body_offset(self.sensors.accelerometer, e.mass.cg);
        let f_s = spec + e.omega_dot.cross(r_acc) + omega.cross(omega.cross(r_acc));
        o.set(Id::FxS, f_s.x);
        o.set(Id::FyS, f_s.y);
        o.set(Id::FzS, f_s.z);
        o.set(Id::NxS, f_s.x / g0);
        o.set(Id::NyS, f_s.y / g0);
        o.set(Id::NzS, -f_s.z / g0);

        // Vanes and static port.
        let local = |p: Vec3<S>| va + omega.cross(datum_to_body_offset(p, e.mass.cg));
        let la = local(self.sensors.alpha_vane);
        let lb = local(self.sensors.beta_vane);
        o.set(Id::AlphaVane, la.z.atan2(la.x));
        let lbn = lb.norm();
        o.set(
            Id::BetaVane,
            if lbn > S::ZERO {
                (lb.y / lbn).clamp_to(-S::ONE, S::ONE).asin()
            } else {
                S::ZERO
            },
        );
        o.set(Id::VVane, la.norm());
        let r_sp = c_be.tmul_vec(datum_to_body_offset(self.sensors.static_port, e.mass.cg));
        o.set(Id::HSensor, x[H] - r_sp.z);

        // Aerodynamic coefficients and forces.
        let qs = e.qdyn * geo.area;
        let ac = &e.aero_coefficients;
        o.set(Id::CXa, ac.cx);
        o.set(Id::CYa, ac.cy);
        o.set(Id::CZa, ac.cz);
        o.set(Id::Cla, ac.cl);
        o.set(Id::Cma, ac.cm);
        o.set(Id::Cna, ac.cn);
        let fw = dcm_body_to_airpath(x[ALPHA], x[BETA]).mul_vec(ac.force());
        let (cd, cl) = (-fw.x, -fw.z);
        o.set(Id::CD, cd);
        o.set(Id::CYw, fw.y);
        o.set(Id::CL, cl);
        // Stability-axis moments: rotate the dimensional moment, normalise by b.
        let ms = dcm_body_to_stability(x[ALPHA]).mul_vec(e.aero_moment);
        o.set(Id::ClS, ms.x / (qs * geo.span));
        o.set(Id::CnS, ms.z / (qs * geo.span));
        o.set(Id::LiftDrag, if cd != S::ZERO { cl / cd } else { S::ZERO });
        for (id, v) in [
            (Id::Xg, e.gust_force.x),
            (Id::Yg, e.gust_force.y),
            (Id::Zg, e.gust_force.z),
            (Id::Lg, e.gust_moment.x),
            (Id::Mg, e.gust_moment.y),
            (Id::Ng, e.gust_moment.z),
            (Id::CXg, e.gust_force.x / qs),
            (Id::CYg, e.gust_force.y / qs),
            (Id::CZg, e.gust_force.z / qs),
            (Id::Clg, e.gust_moment.x / (qs * geo.span)),
            (Id::Cmg, e.gust_moment.y / (qs * geo.chord)),
            (Id::Cng, e.gust_moment.z / (qs * geo.span)),
        ] {
            o.set(id, v);
        }
        o.set(Id::Xa, e.aero_force.x);
        o.set(Id::Ya, e.aero_force.y);
        o.set(Id::Za, e.aero_force.z);
        o.set(Id::La, e.aero_moment.x);
        o.set(Id::Ma, e.aero_moment.y);
        o.set(Id::Na, e.aero_moment.z);

        // Propulsion.
        let pr = &e.propulsion;
        o.set(Id::CXp, pr.force.x / qs);
        o.set(Id::CYp, pr.force.y / qs);
        o.set(Id::CZp, pr.force.z / qs);
        o.set(Id::Clp, pr.moment.x / (qs * geo.span));
        o.set(Id::Cmp, pr.moment.y / (qs * geo.chord));
        o.set(Id::Cnp, pr.moment.z / (qs * geo.span));
        o.set(Id::Xp, pr.force.x);
        o.set(Id::Yp, pr.force.y);
        o.set(Id::Zp, pr.force.z);
        o.set(Id::Lp, pr.moment.x);
        o.set(Id::Mp, pr.moment.y);
        o.set(Id::Np, pr.moment.z);
        o.set(Id::Power, pr.power);
        // Propulsion given as coefficients (the Beaver) has no thrust of its own: its
        // equivalent thrust is the propulsive force along body x.
        let coefficient_form = pr.coefficients.cx != S::ZERO || pr.coefficients.cz != S::ZERO;
        o.set(
            Id::Thrust,
            if pr.thrust == S::ZERO && coefficient_form {
                pr.force.x
            } else {
                pr.thrust
            },
        );
        o.set(Id::ThrustCoef, pr.thrust_coefficient);
        // Engine by engine; a propulsion without engines is one engine with the totals.
        const PER_ENGINE: [[Id; 4]; REPORTED_ENGINES] = [
            [Id::Thrust1, Id::Power1, Id::FuelFlow1, Id::Running1],
            [Id::Thrust2, Id::Power2, Id::FuelFlow2, Id::Running2],
            [Id::Thrust3, Id::Power3, Id::FuelFlow3, Id::Running3],
            [Id::Thrust4, Id::Power4, Id::FuelFlow4, Id::Running4],
        ];
        let flag = |b: bool| if b { S::ONE } else { S::ZERO };
        if pr.engine_count == 0 {
            let thrust = o.get(Id::Thrust);
            o.set(Id::Thrust1, thrust);
            o.set(Id::Power1, pr.power);
            o.set(Id::FuelFlow1, pr.fuel_flow);
            o.set(Id::Running1, flag(thrust != S::ZERO || pr.power != S::ZERO));
        } else {
            for (ids, en) in PER_ENGINE.iter().zip(&pr.engines).take(pr.engine_count) {
                o.set(ids[0], en.thrust);
                o.set(ids[1], en.power);
                o.set(ids[2], en.fuel_flow);
                o.set(ids[3], flag(en.running));
            }
        }
        o.set(Id::FuelFlow, pr.fuel_flow);
        o.set(Id::Xcg, e.mass.cg.x);
        o.set(Id::Ycg, e.mass.cg.y);
        o.set(Id::Zcg, e.mass.cg.z);

        // Gravity, wind, totals.
        o.set(Id::Xgr, e.gravity_force.x);
        o.set(Id::Ygr, e.gravity_force.y);
        o.set(Id::Zgr, e.gravity_force.z);
        o.set(Id::Weight, m * atm.gravity);
        let w = &e.wind;
        o.set(Id::Uw, w.velocity.x);
        o.set(Id::Vw, w.velocity.y);
        o.set(Id::Ww, w.velocity.z);
        o.set(Id::UwDot, w.rate.x);
        o.set(Id::VwDot, w.rate.y);
        o.set(Id::WwDot, w.rate.z);
        let we = c_be.tmul_vec(w.velocity);
        o.set(Id::WindN, we.x);
        o.set(Id::WindE, we.y);
        o.set(Id::WindD, we.z);
        let wspeed = (we.x.sq() + we.y.sq()).sqrt();
        o.set(Id::WindSpeed, wspeed);
        let mut from = (-we.y).atan2(-we.x);
        if from < S::ZERO {
            from += tau;
        }
        o.set(Id::WindFrom, if wspeed > S::ZERO { from } else { S::ZERO });
        o.set(Id::Xw, e.wind_force.x);
        o.set(Id::Yw, e.wind_force.y);
        o.set(Id::Zw, e.wind_force.z);
        o.set(Id::Pg, w.rotary.x);
        o.set(Id::Qg, w.rotary.y);
        o.set(Id::Rg, w.rotary.z);
        let ft = f_ng + e.gravity_force + e.wind_force;
        let mt = e.aero_moment + pr.moment;
        o.set(Id::Xtot, ft.x);
        o.set(Id::Ytot, ft.y);
        o.set(Id::Ztot, ft.z);
        o.set(Id::Ltot, mt.x);
        o.set(Id::Mtot, mt.y);
        o.set(Id::Ntot, mt.z);

        // Navigation: the tuned receivers (crate::nav).
        let rd = self.nav.receive(Vec3::new(x[XE], x[YE], x[H]));
        let flag = |b: bool| if b { S::ONE } else { S::ZERO };
        let il = &rd.ils;
        o.set(Id::DmeRange, rd.dme.range);
        o.set(Id::DmeValid, flag(rd.dme.valid));
        o.set(Id::LocDeviation, il.loc_angle);
        o.set(Id::LocOffset, il.loc_offset);
        o.set(Id::GsDeviation, il.gs_angle);
        o.set(Id::GsOffset, il.gs_offset);
        o.set(Id::GsDistance, il.gs_distance);
        o.set(Id::HeightRunway, il.gs_height);
        o.set(Id::LocDdm, il.loc_ddm);
        o.set(Id::LocUa, il.loc_ua);
        o.set(Id::LocDots, il.loc_dots);
        o.set(Id::LocValid, flag(il.loc_valid));
        o.set(Id::GsDdm, il.gs_ddm);
        o.set(Id::GsUa, il.gs_ua);
        o.set(Id::GsDots, il.gs_dots);
        o.set(Id::GsValid, flag(il.gs_valid));
        o.set(Id::ThresholdDistance, il.threshold_distance);
        o.set(Id::ThresholdHeight, il.threshold_height);
        let vr = &rd.vor;
        o.set(Id::VorRadial, vr.radial);
        o.set(Id::VorBearingTo, vr.bearing_to);
        o.set(Id::VorToFrom, vr.to_from.value());
        o.set(Id::VorDeviation, vr.deviation);
        o.set(Id::VorDots, vr.dots);
        o.set(Id::VorValid, flag(vr.valid));
        o.set(Id::VorDistance, vr.distance);

        // Energy.
        let g = atm.gravity;
        o.set(Id::EnergyHeight, x[H] + v * v / (two * g));
        o.set(Id::SpecificExcessPower, d[H] + v * d[V] / g);
        o.set(Id::TotalEnergy, m * (g * x[H] + S::c(0.5) * v * v));

        // Attitude quaternion.
        let qa = Quaternion::from_euler(&EulerAngles::new(x[PSI], x[THETA], x[PHI]));
        o.set(Id::Q0, qa.w);
        o.set(Id::Q1, qa.x);
        o.set(Id::Q2, qa.y);
        o.set(Id::Q3, qa.z);

        // Mass and flags.
        let i = &e.mass.inertia.m;
        o.set(Id::MassKg, m);
        o.set(Id::Ix, i[0][0]);
        o.set(Id::Iy, i[1][1]);
        o.set(Id::Iz, i[2][2]);
        o.set(Id::Jxz, -i[0][2]);
        o.set(Id::Envelope, S::c(e.envelope as f64));
        o
    }
}
