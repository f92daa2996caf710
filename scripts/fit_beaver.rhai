// System identification of the Beaver (the workflow of Klein & Morelli and NASA's SIDPAC):
// flight tests simulated from the Beaver's definition file with 3211 and doublet inputs on all
// three axes in light turbulence, measured by instrumentation with noise and biases,
// identified by
//   1. equation error — stepwise regression chooses each coefficient's terms among candidates
//      (first-order terms, two squares and a noise-only channel);
//   2. filter error — maximum likelihood with the nonlinear model and a steady-state Kalman
//      filter in the loop (process noise: the turbulence), the main longitudinal and
//      lateral-directional derivatives, the output biases and the noise free, Cramér–Rao bounds
//      corrected for coloured innovations (output error, without process noise, is biased in
//      turbulence: docs/fitting.md);
// then the identified model predicts a manoeuvre it was not fitted on (also in turbulence).
//
//   dasmat run scripts/fit_beaver.rhai [-- SECONDS TURBULENCE_SIGMA_M_S SEED]
//
// Prints every estimate as `param NAME VALUE SE TRUE` and every prediction as `theil OUT VALUE`;
// writes fit_beaver_ee.*, fit_beaver_lon.*, fit_beaver.* (reports: .json, .txt, prediction
// plots), the held-out manoeuvre's measurements fit_beaver_m3.csv, the longitudinal fit's
// model fitted_beaver_lon.toml and the identified aircraft fitted_beaver.toml
// (aircraft("fitted_beaver.toml"), dasmat ... --aircraft fitted_beaver.toml).

let seconds = if ARGS.len() > 0 { parse_float(ARGS[0]) } else { 30.0 };
let sigma = if ARGS.len() > 1 { parse_float(ARGS[1]) } else { 0.3 };
let seed = if ARGS.len() > 2 { parse_int(ARGS[2]) } else { 1 };

// Where the instruments are (datum frame, x aft, m): vanes on a nose boom, the IMU ahead.
let places = #{ alpha_vane: [-2.0, 0.0, 0.3], beta_vane: [-2.0, 0.0, 0.3], accelerometer: [-0.5, 0.0, 0.0] };
let ac = aircraft("beaver-file", #{ sensors: places });
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });

// Flight-test instrumentation: noise (1 sigma) and biases. `g` (constant gravity) measured
// with unit noise is a noise-only channel, offered to stepwise regression as a regressor.
let instruments = #{
    alpha_vane: #{ noise: deg(0.1), bias: deg(0.4) },
    beta_vane:  #{ noise: deg(0.1), bias: deg(-0.3) },
    V_vane:     #{ noise: 0.2, bias: 0.3 },
    p:          #{ noise: deg(0.1), bias: deg(0.2) },
    q:          #{ noise: deg(0.1), bias: deg(-0.15) },
    r:          #{ noise: deg(0.1), bias: deg(0.1) },
    phi:        #{ noise: deg(0.1), bias: deg(0.2) },
    theta:      #{ noise: deg(0.1), bias: deg(-0.2) },
    Ax_s:       #{ noise: 0.02, bias: 0.05 },
    Ay_s:       #{ noise: 0.02, bias: -0.04 },
    Az_s:       #{ noise: 0.05, bias: 0.08 },
    g:          #{ noise: 1.0 },
};

fn flight(ac, trim, inputs, seed, seconds, sigma, instruments) {
    let sim = simulation(ac, trim);
    for i in inputs { sim.input(i[0], i[1]); }
    sim.integrator("rk4", 0.04);
    if sigma > 0.0 {
        sim.turbulence(#{ sigma: [sigma, sigma, sigma], scale: [533.0, 533.0, 533.0], seed: seed });
    }
    sim.record(["deltae", "deltaa", "deltar", "deltaf", "n", "pz", "V", "alpha", "beta", "p", "q", "r", "phi", "theta", "psi", "H", "Ax", "Ay", "Az"]);
    let s = instruments;
    s.seed = seed;
    sim.sensors(s);
    sim.run(seconds)
}

// All three axes in each manoeuvre, one after the other (a third of the record each).
let u = seconds / 3.0;
let inputs1 = [
    ["deltae", s3211(1.0, 0.6, deg(3.0))],
    ["deltaa", s3211(u, 0.6, deg(6.0))],
    ["deltar", doublet(2.0 * u, 1.2, deg(6.0))],
];
let inputs2 = [
    ["deltae", doublet(1.0, 1.0, deg(-3.0))],
    ["deltar", s3211(u, 0.6, deg(5.0))],
    ["deltaa", doublet(2.0 * u, 1.2, deg(-6.0))],
];
let inputs3 = [
    ["deltae", s3211(1.0, 0.8, deg(-2.5))],
    ["deltaa", doublet(u, 1.0, deg(5.0))],
    ["deltar", s3211(2.0 * u, 0.7, deg(-4.0))],
];

// 1. Equation error in light turbulence.
let rough = [flight_data(flight(ac, trim, inputs1, seed, seconds, sigma, instruments), #{ name: "m1 turbulent" }),
             flight_data(flight(ac, trim, inputs2, seed + 1, seconds, sigma, instruments), #{ name: "m2 turbulent" })];
let ee = fit_equation_error(rough, #{
    aircraft: "beaver-file", sensors: places, controls: "hold",
    candidates: ["alpha", "beta", "p_hat", "q_hat", "r_hat", "deltae", "deltaa", "deltar", "alpha^2", "beta^2"],
    extra: ["g"],
});
ee.write_report("fit_beaver_ee");
for c in ["CX", "CY", "CZ", "Cl", "Cm", "Cn"] { print(`chosen ${c} ${ee.chosen(c)}`); }
for p in ee.params() { print(`ee ${p.name} ${p.value} ${p.se} ${p.template}`); }

// 2. Filter error on the same turbulent manoeuvres, from the equation-error estimates; the
// higher-order terms and the unexcited flap terms stay at the file's values, and so do the
// zero-angle terms CX0, CZ0, Cm0, which a constant vane bias cannot be told apart from. The
// airspeed is compared (its bias found): left out, the bias stays in the initial airspeed and
// the dynamic pressure, and the coefficients come out 1–3 % small. Each fit compares the
// other axis's outputs too, so that the filter keeps every state on the turbulent flight:
// the lateral fit V, α, q, θ, and the longitudinal fit β, p, r, φ, Ay (flown open loop
// through the lateral gusts, the lateral states put their drift into the longitudinal
// innovations, and the longitudinal bounds came out 1.3–1.7 × too small; docs/fitting.md has
// the figures). The lateral fit flies the fitted longitudinal model (its template is the
// longitudinal fit's model file: with `free`, the terms not fitted are the template's).
let lon = fit_filter_error(rough, #{
    aircraft: "beaver-file", sensors: places, start: ee, max_iter: 20,
    free: ["CX:alpha^2", "CZ:alpha", "CZ:q_hat", "CZ:deltae", "Cm:alpha", "Cm:q_hat", "Cm:deltae"],
    outputs: ["V", "alpha", "q", "theta", "Ax", "Az", "beta", "p", "r", "phi", "Ay"],
});
lon.write_model("fitted_beaver_lon.toml");
let oe = fit_filter_error(rough, #{
    aircraft: "fitted_beaver_lon.toml", sensors: places, start: lon, max_iter: 20,
    free: ["CY:beta", "CY:r_hat", "CY:deltar", "Cl:beta", "Cl:p_hat", "Cl:r_hat", "Cl:deltaa",
           "Cn:beta", "Cn:p_hat", "Cn:r_hat", "Cn:deltar"],
    outputs: ["V", "alpha", "q", "theta", "beta", "p", "r", "phi", "Ay"],
});
// The fitted lateral model on the fitted longitudinal one: the whole model, written out.
for f in [lon, oe] {
    for p in f.params() { print(`param ${p.name} ${p.value} ${p.se} ${p.template}`); }
}

// 3. Prediction of a manoeuvre not fitted on (other inputs, other turbulence, other noise).
// Its measurements are written as the project's CSV (dasmat fit reads it).
let m3 = flight(ac, trim, inputs3, seed + 12, seconds, sigma, instruments);
m3.write_csv("fit_beaver_m3.csv");
let theil = oe.validate(flight_data(m3, #{ name: "m3 (held out)" }), ["alpha", "q", "beta", "p", "r", "V", "theta", "phi"]);
for k in theil.keys() { print(`theil ${k} ${theil[k]}`); }
lon.write_report("fit_beaver_lon");
oe.write_report("fit_beaver");
oe.write_model("fitted_beaver.toml");

// The identified aircraft flies like any other.
let fitted = aircraft("fitted_beaver.toml");
let t2 = fitted.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });
print(`trim alpha fitted ${to_deg(t2.get("alpha"))} deg, true ${to_deg(trim.get("alpha"))} deg`);

// 4. Data compatibility: an extended Kalman filter and smoother on the kinematic equations
// finds the instruments' biases, the vanes' scale factors and a constant wind (printed as
// `bias NAME VALUE SD TRUE`) from a calm manoeuvre in a 5 m/s wind from 240°, with satellite
// positions (1.5 m noise) and the attitudes of an inertial system (unbiased: the reconstruction
// takes them as its reference; a pitch bias trades with the Ax and vane biases).
let sim = simulation(ac, trim);
for i in inputs1 { sim.input(i[0], i[1]); }
sim.integrator("rk4", 0.04);
sim.wind(5.0, deg(240.0));
sim.record(["deltae", "deltaa", "deltar", "deltaf", "n", "pz", "V", "alpha", "beta", "p", "q", "r", "phi", "theta", "psi", "H", "Ax", "Ay", "Az", "xe", "ye"]);
let s = instruments;
s.seed = seed + 20;
s.theta = #{ noise: deg(0.1) };
s.phi = #{ noise: deg(0.1) };
s.xe = #{ noise: 1.5 };
s.ye = #{ noise: 1.5 };
sim.sensors(s);
let compat = flight_data(sim.run(seconds), #{ name: "compatibility" });
// The sensors from the c.g. (body axes, x forward, z down; the Beaver's c.g. is its datum).
// The accelerometers' noise is the noisiest axis's (Az 0.05 m/s²): one figure for the three.
let rec = reconstruct(compat, #{ sensors: #{ alpha_vane: [2.0, 0.0, -0.3], beta_vane: [2.0, 0.0, -0.3], accelerometer: [0.5, 0.0, 0.0] },
                                noise: #{ accel: 0.05 } });
let truth = #{ Ax: 0.05, Ay: -0.04, Az: 0.08, p: deg(0.2), q: deg(-0.15), r: deg(0.1), alpha: deg(0.4), beta: deg(-0.3),
               V: 0.3, alpha_scale: 0.0, beta_scale: 0.0, wind_north: 5.0 * cos(deg(60.0)), wind_east: 5.0 * sin(deg(60.0)) };
for k in truth.keys() { print(`bias ${k} ${rec.biases[k].value} ${rec.biases[k].sd} ${truth[k]}`); }
