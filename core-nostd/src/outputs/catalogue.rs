//! The static catalogue of observation outputs: every signal's name, unit, group and
//! description, in one place. Scripts, CSV headers and plots take names and units from here.

/// The groups of observation outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Group {
    /// The 12 rigid-body states.
    States,
    /// Their time derivatives.
    Derivatives,
    /// The air at the aircraft.
    Atmosphere,
    /// Air data.
    AirData,
    /// Body-axis velocities.
    BodyVelocities,
    /// Body-axis velocity rates.
    BodyVelocityRates,
    /// Dimensionless angular rates.
    DimensionlessRates,
    /// Flight-path quantities.
    FlightPath,
    /// Accelerations (specific forces, load factors) at the c.g.
    AccelerationsCg,
    /// Accelerations at the accelerometer location.
    AccelerationsSensor,
    /// α, β and altitude at the vane and static-port locations.
    Vanes,
    /// Aerodynamic coefficients, body axes.
    AeroCoefficients,
    /// Aerodynamic coefficients, stability and air-path axes.
    AeroCoefficientsWind,
    /// Aerodynamic forces and moments.
    AeroForces,
    /// Propulsion coefficients.
    PropulsionCoefficients,
    /// Propulsion forces, moments, power and thrust.
    Propulsion,
    /// Gravity force.
    Gravity,
    /// Wind inputs and the apparent wind force.
    Wind,
    /// Total forces and moments.
    TotalForces,
    /// Radio navigation: ILS, VOR, DME (`crate::nav`).
    Navigation,
    /// Energy.
    Energy,
    /// Attitude quaternion.
    Attitude,
    /// Mass properties.
    Mass,
    /// Validity flags.
    Flags,
    /// The gust terms' part of the aerodynamic coefficients (DASMAT's y14).
    GustCoefficients,
    /// The gust terms' part of the aerodynamic forces and moments (DASMAT's y15).
    GustForces,
    /// Each engine's thrust, power, fuel flow and state, and the total fuel flow.
    Engines,
}

impl Group {
    /// The group's name as scripts write it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::States => "states",
            Self::Derivatives => "derivatives",
            Self::Atmosphere => "atmosphere",
            Self::AirData => "airdata",
            Self::BodyVelocities => "body_velocities",
            Self::BodyVelocityRates => "body_velocity_rates",
            Self::DimensionlessRates => "dimensionless_rates",
            Self::FlightPath => "flight_path",
            Self::AccelerationsCg => "accelerations_cg",
            Self::AccelerationsSensor => "accelerations_sensor",
            Self::Vanes => "vanes",
            Self::AeroCoefficients => "aero_coefficients",
            Self::AeroCoefficientsWind => "aero_coefficients_wind",
            Self::AeroForces => "aero_forces",
            Self::PropulsionCoefficients => "propulsion_coefficients",
            Self::Propulsion => "propulsion",
            Self::Gravity => "gravity",
            Self::Wind => "wind",
            Self::TotalForces => "total_forces",
            Self::Navigation => "navigation",
            Self::Energy => "energy",
            Self::Attitude => "attitude",
            Self::Mass => "mass",
            Self::Flags => "flags",
            Self::GustCoefficients => "gust_coefficients",
            Self::GustForces => "gust_forces",
            Self::Engines => "engines",
        }
    }
}

/// One entry of the catalogue.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SignalInfo {
    /// Its identifier.
    pub id: SignalId,
    /// Name as scripts and CSV headers write it.
    pub name: &'static str,
    /// Unit (SI; `-` for dimensionless).
    pub unit: &'static str,
    /// Group.
    pub group: Group,
    /// What it is.
    pub description: &'static str,
}

macro_rules! catalogue {
    ($( $group:ident { $( $id:ident : $name:literal, $unit:literal, $desc:literal; )* } )*) => {
        /// Identifier of an observation output; its value indexes [`SIGNALS`] and
        /// [`super::Outputs`].
        #[allow(non_camel_case_types)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        #[repr(u16)]
        pub enum SignalId { $($( #[doc = $desc] $id, )*)* }

        /// Every observation output, in [`SignalId`] order.
        pub const SIGNALS: &[SignalInfo] = &[
            $($( SignalInfo { id: SignalId::$id, name: $name, unit: $unit, group: Group::$group, description: $desc }, )*)*
        ];
    };
}

catalogue! {
    States {
        V: "V", "m/s", "true airspeed";
        Alpha: "alpha", "rad", "angle of attack";
        Beta: "beta", "rad", "sideslip angle";
        P: "p", "rad/s", "roll rate, body x";
        Q: "q", "rad/s", "pitch rate, body y";
        R: "r", "rad/s", "yaw rate, body z";
        Psi: "psi", "rad", "yaw (heading) angle";
        Theta: "theta", "rad", "pitch angle";
        Phi: "phi", "rad", "roll angle";
        Xe: "xe", "m", "position north";
        Ye: "ye", "m", "position east";
        H: "H", "m", "altitude above sea level";
    }
    Derivatives {
        VDot: "Vdot", "m/s^2", "rate of change of true airspeed";
        AlphaDot: "alphadot", "rad/s", "rate of change of angle of attack";
        BetaDot: "betadot", "rad/s", "rate of change of sideslip angle";
        PDot: "pdot", "rad/s^2", "roll acceleration";
        QDot: "qdot", "rad/s^2", "pitch acceleration";
        RDot: "rdot", "rad/s^2", "yaw acceleration";
        PsiDot: "psidot", "rad/s", "rate of change of yaw angle";
        ThetaDot: "thetadot", "rad/s", "rate of change of pitch angle";
        PhiDot: "phidot", "rad/s", "rate of change of roll angle";
        XeDot: "xedot", "m/s", "ground speed north";
        YeDot: "yedot", "m/s", "ground speed east";
        HDot: "Hdot", "m/s", "rate of climb";
    }
    Atmosphere {
        Temperature: "T", "K", "static air temperature";
        StaticPressure: "ps", "Pa", "static pressure";
        Density: "rho", "kg/m^3", "air density";
        Viscosity: "mu", "kg/(m s)", "dynamic viscosity (Sutherland)";
        Gravity: "g", "m/s^2", "gravitational acceleration at the aircraft";
        SpeedOfSound: "a", "m/s", "speed of sound";
        DensityRatio: "sigma", "-", "density ratio rho/rho0";
        PressureRatio: "delta", "-", "pressure ratio ps/p0";
        TemperatureRatio: "theta_T", "-", "temperature ratio T/T0";
    }
    AirData {
        Mach: "M", "-", "Mach number";
        Qdyn: "qdyn", "Pa", "dynamic pressure 1/2 rho V^2";
        Qc: "qc", "Pa", "impact pressure";
        Pt: "pt", "Pa", "total (pitot) pressure";
        Tt: "Tt", "K", "total temperature";
        Veas: "Ve", "m/s", "equivalent airspeed";
        Vcas: "Vc", "m/s", "calibrated airspeed";
        Vias: "Vi", "m/s", "indicated airspeed (calibrated airspeed; no position error modelled)";
        ReynoldsPerM: "Re", "1/m", "Reynolds number per metre";
        ReynoldsChord: "Rc", "-", "Reynolds number based on the mean aerodynamic chord";
        PressureAltitude: "Hp", "m", "pressure altitude (ISA troposphere inversion of ps)";
        DensityAltitude: "Hrho", "m", "density altitude (ISA troposphere inversion of rho)";
    }
    BodyVelocities {
        U: "u", "m/s", "air velocity along body x";
        Vb: "v", "m/s", "air velocity along body y";
        W: "w", "m/s", "air velocity along body z";
        Ug: "ug", "m/s", "ground velocity along body x";
        Vg: "vg", "m/s", "ground velocity along body y";
        Wg: "wg", "m/s", "ground velocity along body z";
    }
    BodyVelocityRates {
        UDot: "udot", "m/s^2", "rate of change of u";
        VDotB: "vdot", "m/s^2", "rate of change of v";
        WDot: "wdot", "m/s^2", "rate of change of w";
    }
    DimensionlessRates {
        PHat: "pb2V", "-", "dimensionless roll rate p b/(2V)";
        QHat: "qc_V", "-", "dimensionless pitch rate q cbar/V";
        RHat: "rb2V", "-", "dimensionless yaw rate r b/(2V)";
        PStab: "p_s", "rad/s", "roll rate about the stability x axis";
        RStab: "r_s", "rad/s", "yaw rate about the stability z axis";
        AlphaDotHat: "alphadot_c_V", "-", "dimensionless alphadot cbar/V";
        BetaDotHat: "betadot_b2V", "-", "dimensionless betadot b/(2V)";
    }
    FlightPath {
        GammaA: "gamma_a", "rad", "air-path flight-path angle";
        ChiA: "chi_a", "rad", "air-path azimuth (heading of the air velocity)";
        MuA: "mu_a", "rad", "air-path bank angle";
        GammaG: "gamma", "rad", "flight-path angle over the ground";
        ChiG: "chi", "rad", "track angle over the ground";
        Vground: "Vgs", "m/s", "ground speed (3-D)";
        Vhor: "Vhor", "m/s", "horizontal ground speed";
        FpaAccel: "fpa_accel", "-", "flight-path acceleration Vdot/g";
        Drift: "drift", "rad", "drift angle chi - psi";
        ChiDot: "chidot", "rad/s", "rate of change of the track angle";
        AlphaTotal: "alpha_total", "rad", "total angle of attack acos(u/V)";
        TurnRadius: "turn_radius", "m", "radius of the ground track (Vhor/|chidot|; 0 when straight)";
    }
    AccelerationsCg {
        Fx: "Ax", "m/s^2", "specific force along body x at the c.g.";
        Fy: "Ay", "m/s^2", "specific force along body y at the c.g.";
        Fz: "Az", "m/s^2", "specific force along body z at the c.g.";
        Nx: "nx", "g", "load factor along body x (Ax/g0)";
        Ny: "ny", "g", "load factor along body y (Ay/g0)";
        Nz: "nz", "g", "normal load factor, positive up (-Az/g0)";
        AxK: "ax_k", "m/s^2", "acceleration of the c.g. relative to earth, body x";
        AyK: "ay_k", "m/s^2", "acceleration of the c.g. relative to earth, body y";
        AzK: "az_k", "m/s^2", "acceleration of the c.g. relative to earth, body z";
    }
    AccelerationsSensor {
        FxS: "Ax_s", "m/s^2", "specific force along body x at the accelerometer";
        FyS: "Ay_s", "m/s^2", "specific force along body y at the accelerometer";
        FzS: "Az_s", "m/s^2", "specific force along body z at the accelerometer";
        NxS: "nx_s", "g", "load factor along body x at the accelerometer";
        NyS: "ny_s", "g", "load factor along body y at the accelerometer";
        NzS: "nz_s", "g", "normal load factor at the accelerometer, positive up";
    }
    Vanes {
        AlphaVane: "alpha_vane", "rad", "angle of attack at the alpha vane (includes rotation)";
        BetaVane: "beta_vane", "rad", "sideslip angle at the beta vane (includes rotation)";
        VVane: "V_vane", "m/s", "local airspeed at the alpha vane";
        HSensor: "H_sensor", "m", "altitude of the static port";
    }
    AeroCoefficients {
        CXa: "CXa", "-", "aerodynamic force coefficient, body x";
        CYa: "CYa", "-", "aerodynamic force coefficient, body y";
        CZa: "CZa", "-", "aerodynamic force coefficient, body z";
        Cla: "Cla", "-", "aerodynamic rolling-moment coefficient, body axes, c.g.";
        Cma: "Cma", "-", "aerodynamic pitching-moment coefficient, c.g.";
        Cna: "Cna", "-", "aerodynamic yawing-moment coefficient, body axes, c.g.";
    }
    AeroCoefficientsWind {
        CD: "CD", "-", "drag coefficient (air-path axes)";
        CYw: "CY_w", "-", "side-force coefficient (air-path axes)";
        CL: "CL", "-", "lift coefficient";
        ClS: "Cl_s", "-", "rolling-moment coefficient, stability axes";
        CnS: "Cn_s", "-", "yawing-moment coefficient, stability axes";
        LiftDrag: "L_D", "-", "lift-to-drag ratio";
    }
    AeroForces {
        Xa: "Xa", "N", "aerodynamic force, body x";
        Ya: "Ya", "N", "aerodynamic force, body y";
        Za: "Za", "N", "aerodynamic force, body z";
        La: "La", "N m", "aerodynamic rolling moment about the c.g.";
        Ma: "Ma", "N m", "aerodynamic pitching moment about the c.g.";
        Na: "Na", "N m", "aerodynamic yawing moment about the c.g.";
    }
    PropulsionCoefficients {
        CXp: "CXp", "-", "propulsion force coefficient, body x";
        CYp: "CYp", "-", "propulsion force coefficient, body y";
        CZp: "CZp", "-", "propulsion force coefficient, body z";
        Clp: "Clp", "-", "propulsion rolling-moment coefficient";
        Cmp: "Cmp", "-", "propulsion pitching-moment coefficient";
        Cnp: "Cnp", "-", "propulsion yawing-moment coefficient";
    }
    Propulsion {
        Xp: "Xp", "N", "propulsion force, body x";
        Yp: "Yp", "N", "propulsion force, body y";
        Zp: "Zp", "N", "propulsion force, body z";
        Lp: "Lp", "N m", "propulsion rolling moment about the c.g.";
        Mp: "Mp", "N m", "propulsion pitching moment about the c.g.";
        Np: "Np", "N m", "propulsion yawing moment about the c.g.";
        Power: "P", "W", "engine shaft power";
        Thrust: "thrust", "N", "thrust along the engine axes; for propulsion given as coefficients (the Beaver's dpt polynomials), the equivalent thrust: the propulsive force along body x, Xp = qdyn S CXp";
        ThrustCoef: "dpt", "-", "thrust coefficient (Beaver: propeller pressure jump)";
    }
    Gravity {
        Xgr: "Xgr", "N", "gravity force, body x";
        Ygr: "Ygr", "N", "gravity force, body y";
        Zgr: "Zgr", "N", "gravity force, body z";
        Weight: "W", "N", "weight m g";
    }
    Wind {
        Uw: "uw", "m/s", "wind along body x";
        Vw: "vw", "m/s", "wind along body y";
        Ww: "ww", "m/s", "wind along body z";
        UwDot: "uwdot", "m/s^2", "rate of the body-x wind component";
        VwDot: "vwdot", "m/s^2", "rate of the body-y wind component";
        WwDot: "wwdot", "m/s^2", "rate of the body-z wind component";
        WindN: "Vw_n", "m/s", "wind toward north";
        WindE: "Vw_e", "m/s", "wind toward east";
        WindD: "Vw_d", "m/s", "wind downward";
        WindSpeed: "Vw", "m/s", "horizontal wind speed";
        WindFrom: "Vw_from", "rad", "direction the wind blows from (true)";
        Xw: "Xw", "N", "apparent force of the wind's acceleration, body x";
        Yw: "Yw", "N", "apparent force of the wind's acceleration, body y";
        Zw: "Zw", "N", "apparent force of the wind's acceleration, body z";
        Pg: "pg", "rad/s", "rotary gust, roll";
        Qg: "qg", "rad/s", "rotary gust, pitch";
        Rg: "rg", "rad/s", "rotary gust, yaw";
    }
    TotalForces {
        Xtot: "Xtot", "N", "total force, body x (incl. gravity and wind term)";
        Ytot: "Ytot", "N", "total force, body y";
        Ztot: "Ztot", "N", "total force, body z";
        Ltot: "Ltot", "N m", "total rolling moment about the c.g.";
        Mtot: "Mtot", "N m", "total pitching moment about the c.g.";
        Ntot: "Ntot", "N m", "total yawing moment about the c.g.";
    }
    Navigation {
        DmeRange: "dme_range", "m", "slant range to the tuned DME station (geometric; see dme_valid)";
        LocDeviation: "loc_dev", "rad", "localizer azimuth off the course line, seen from the localizer antenna, positive right of the course";
        GsDeviation: "gs_dev", "rad", "glideslope elevation above the glideslope antenna minus the glide-path angle, positive above (geometric; see gs_valid)";
        LocOffset: "loc_offset", "m", "lateral distance from the runway centre line, positive right";
        GsOffset: "gs_offset", "m", "height above the nominal glide path";
        GsDistance: "gs_distance", "m", "horizontal distance to the glideslope antenna";
        HeightRunway: "H_rw", "m", "height above the glideslope antenna";
        LocDdm: "loc_ddm", "-", "localizer DDM as received, positive right (0.155 full scale; 0 with the flag down)";
        LocUa: "loc_uA", "uA", "localizer deviation current, positive right (150 uA full scale)";
        LocDots: "loc_dev_dots", "dot", "localizer deviation, positive right (2 dots full scale, 1 dot = 75 uA)";
        LocValid: "loc_valid", "-", "localizer flag: 1 inside coverage (+-10 deg to 25 NM, +-35 deg to 17 NM, below 7 deg), 0 outside or not tuned";
        GsDdm: "gs_ddm", "-", "glideslope DDM as received, positive above (0.175 full scale, held at 0.22; 0 with the flag down)";
        GsUa: "gs_uA", "uA", "glideslope deviation current, positive above (150 uA full scale)";
        GsDots: "gs_dev_dots", "dot", "glideslope deviation, positive above (2 dots full scale, 1 dot = 0.12 glide-path angle)";
        GsValid: "gs_valid", "-", "glideslope flag: 1 inside coverage (+-8 deg, 10 NM, 0.45 to 1.75 glide-path angle), 0 outside or not tuned";
        ThresholdDistance: "thr_distance", "m", "distance to the runway threshold along the approach, positive before it";
        ThresholdHeight: "H_thr", "m", "height above the runway threshold";
        DmeValid: "dme_valid", "-", "DME flag: 1 inside the station's range and radio horizon, 0 outside or not tuned";
        VorRadial: "vor_radial", "rad", "VOR radial the aircraft is on (magnetic, 0 to 2 pi; 0 with the flag down)";
        VorBearingTo: "vor_bearing_to", "rad", "magnetic bearing to the VOR station";
        VorToFrom: "vor_to_from", "-", "VOR TO/FROM flag for the selected course: 1 TO, -1 FROM, 0 off (abeam, cone, no signal)";
        VorDeviation: "vor_dev", "rad", "VOR course deviation from the selected course, positive right of the course";
        VorDots: "vor_dev_dots", "dot", "VOR course deviation (5 dots = 10 deg full scale, held there)";
        VorValid: "vor_valid", "-", "VOR flag: 1 inside range and radio horizon and below 40 deg elevation (cone of confusion), 0 else";
        VorDistance: "vor_distance", "m", "horizontal distance to the VOR station";
    }
    Energy {
        EnergyHeight: "He", "m", "energy height H + V^2/(2 g)";
        SpecificExcessPower: "Ps", "m/s", "specific excess power Hdot + V Vdot/g";
        TotalEnergy: "E", "J", "kinetic plus potential energy m (g H + V^2/2)";
    }
    Attitude {
        Q0: "q0", "-", "attitude quaternion, scalar part";
        Q1: "q1", "-", "attitude quaternion, x";
        Q2: "q2", "-", "attitude quaternion, y";
        Q3: "q3", "-", "attitude quaternion, z";
    }
    Mass {
        MassKg: "m", "kg", "mass";
        Ix: "Ix", "kg m^2", "moment of inertia about body x";
        Iy: "Iy", "kg m^2", "moment of inertia about body y";
        Iz: "Iz", "kg m^2", "moment of inertia about body z";
        Jxz: "Jxz", "kg m^2", "product of inertia xz";
    }
    Flags {
        Envelope: "envelope", "-", "envelope flags: 1 V low, 2 V high, 4 alpha, 8 beta, 16 altitude, 32 controls, 64 tables";
    }
    GustCoefficients {
        CXg: "CXg", "-", "gust part of the aerodynamic force coefficient, body x (the terms in ug/V, alpha_g, beta_g and the asymmetric gusts)";
        CYg: "CYg", "-", "gust part of the aerodynamic force coefficient, body y";
        CZg: "CZg", "-", "gust part of the aerodynamic force coefficient, body z";
        Clg: "Clg", "-", "gust part of the rolling-moment coefficient, body axes, c.g.";
        Cmg: "Cmg", "-", "gust part of the pitching-moment coefficient, c.g.";
        Cng: "Cng", "-", "gust part of the yawing-moment coefficient, body axes, c.g.";
    }
    GustForces {
        Xg: "Xg", "N", "gust part of the aerodynamic force, body x";
        Yg: "Yg", "N", "gust part of the aerodynamic force, body y";
        Zg: "Zg", "N", "gust part of the aerodynamic force, body z";
        Lg: "Lg", "N m", "gust part of the aerodynamic rolling moment about the c.g.";
        Mg: "Mg", "N m", "gust part of the aerodynamic pitching moment about the c.g.";
        Ng: "Ng", "N m", "gust part of the aerodynamic yawing moment about the c.g.";
    }
    Engines {
        Thrust1: "thrust_1", "N", "thrust of engine 1 along its axis (engines in the definition's order, the first four; a propulsion without engines, as the Beaver's coefficients or the F-16's body force, is engine 1 with the totals)";
        Thrust2: "thrust_2", "N", "thrust of engine 2 along its axis";
        Thrust3: "thrust_3", "N", "thrust of engine 3 along its axis";
        Thrust4: "thrust_4", "N", "thrust of engine 4 along its axis";
        Power1: "P_1", "W", "shaft power of engine 1";
        Power2: "P_2", "W", "shaft power of engine 2";
        Power3: "P_3", "W", "shaft power of engine 3";
        Power4: "P_4", "W", "shaft power of engine 4";
        FuelFlow1: "fuel_flow_1", "kg/s", "fuel flow of engine 1: zero while it is failed or the tanks are empty";
        FuelFlow2: "fuel_flow_2", "kg/s", "fuel flow of engine 2: zero while it is failed or the tanks are empty";
        FuelFlow3: "fuel_flow_3", "kg/s", "fuel flow of engine 3: zero while it is failed or the tanks are empty";
        FuelFlow4: "fuel_flow_4", "kg/s", "fuel flow of engine 4: zero while it is failed or the tanks are empty";
        Running1: "running_1", "-", "engine 1 state: 1 running, 0 failed (failure input >= 0.5) or out of fuel";
        Running2: "running_2", "-", "engine 2 state: 1 running, 0 failed (failure input >= 0.5) or out of fuel";
        Running3: "running_3", "-", "engine 3 state: 1 running, 0 failed (failure input >= 0.5) or out of fuel";
        Running4: "running_4", "-", "engine 4 state: 1 running, 0 failed (failure input >= 0.5) or out of fuel";
        FuelFlow: "fuel_flow", "kg/s", "total fuel flow of all engines: the rate at which the fuel state falls";
    }
    Mass {
        Xcg: "x_cg", "m", "c.g. position in the datum frame, x (aft); moves with the fuel where the definition says so";
        Ycg: "y_cg", "m", "c.g. position in the datum frame, y (right)";
        Zcg: "z_cg", "m", "c.g. position in the datum frame, z (up)";
    }
}

/// Number of observation outputs.
pub const COUNT: usize = SIGNALS.len();

impl SignalId {
    /// The catalogue entry of this signal.
    pub fn info(self) -> &'static SignalInfo {
        &SIGNALS[self as usize]
    }
}

/// The catalogue entry with this name (exact match), if any.
pub fn find(name: &str) -> Option<&'static SignalInfo> {
    SIGNALS.iter().find(|s| s.name == name)
}
