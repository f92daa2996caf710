// System identification of the Beaver (Klein & Morelli's workflow): flight tests simulated
// from the Beaver's definition file with 3211 and doublet inputs on all three axes, in light
// turbulence, measured by instrumentation with noise and biases (vanes on a nose boom, an IMU
// ahead of the c.g.); the aerodynamic model identified by equation error (stepwise regression:
// structure and start values) and output error (maximum likelihood with the nonlinear model,
// output biases, Cramér–Rao bounds); the identified model predicts a manoeuvre it was not
// fitted on.
//
//   dasmat run scripts/fit_beaver.rhai [-- SECONDS SEED]
//
// Writes fit_beaver_ee.json/.txt (stepwise regression), fit_beaver.json/.txt (output error and
// the prediction), fit_beaver_prediction_1.png (+ _residuals) and the identified aircraft,
// fitted_beaver.toml (loadable with aircraft("fitted_beaver.toml") or --aircraft).

let seconds = if ARGS.len() > 0 { parse_float(ARGS[0]) } else { 30.0 };
let seed = if ARGS.len() > 1 { parse_int(ARGS[1]) } else { 1 };

// Where the instruments are (datum frame, x aft, m).
let places = #{ alpha_vane: [-2.0, 0.0, 0.3], beta_vane: [-2.0, 0.0, 0.3], accelerometer: [-0.5, 0.0, 0.0] };
let ac = aircraft("beaver-file", #{ sensors: places });
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });

// Flight-test instrumentation: noise (1 sigma) and biases of a typical light-aircraft system.
// `g` (constant gravity) measured with unit noise is a noise-only channel: stepwise regression
// must not choose it.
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

fn flight(ac, trim, inputs, seed, seconds, instruments) {
    let sim = simulation(ac, trim);
    for i in inputs { sim.input(i[0], i[1]); }
    sim.integrator("rk4", 0.02);
    sim.turbulence(#{ severity: "light", seed: seed });
    sim.record(["deltae", "deltaa", "deltar", "deltaf", "n", "pz", "V", "alpha", "beta", "p", "q", "r", "phi", "theta", "psi", "H", "Ax", "Ay", "Az"]);
    let s = instruments;
    s.seed = seed;
    sim.sensors(s);
    sim.run(seconds)
}

let u = seconds / 30.0;
// Fitted: all three axes in each manoeuvre, one after the other.
let m1 = flight(ac, trim, [
    ["deltae", s3211(1.0, 0.6, deg(3.0))],
    ["deltaa", s3211(10.0 * u, 0.8, deg(6.0))],
    ["deltar", doublet(20.0 * u, 1.5, deg(6.0))],
], seed, seconds, instruments);
let m2 = flight(ac, trim, [
    ["deltae", doublet(1.0, 1.0, deg(-3.0))],
    ["deltar", s3211(10.0 * u, 0.8, deg(5.0))],
    ["deltaa", doublet(20.0 * u, 1.5, deg(-6.0))],
], seed + 1, seconds, instruments);
// Held out: other inputs, another turbulence and noise.
let m3 = flight(ac, trim, [
    ["deltae", s3211(1.0, 0.8, deg(-2.5))],
    ["deltaa", doublet(8.0 * u, 1.0, deg(5.0))],
    ["deltar", s3211(14.0 * u, 0.7, deg(-4.0))],
], seed + 2, seconds, instruments);

let data = [flight_data(m1, #{ name: "m1" }), flight_data(m2, #{ name: "m2" })];

// Equation error: stepwise regression chooses each coefficient's terms among first-order
// terms, two squares and the noise-only channel.
let ee = fit_equation_error(data, #{
    aircraft: "beaver-file", sensors: places, controls: "hold",
    candidates: ["alpha", "beta", "p_hat", "q_hat", "r_hat", "deltae", "deltaa", "deltar", "alpha^2", "beta^2"],
    extra: ["g"],
});
ee.write_report("fit_beaver_ee");
for c in ["CX", "CY", "CZ", "Cl", "Cm", "Cn"] { print(`stepwise ${c}: ${ee.chosen(c)}`); }

// Output error: the nonlinear model in the loop, the main terms free (the higher-order ones
// and the unexcited flap terms kept at the file's values), start from equation error,
// longitudinal then lateral, each with its output biases.
let lon = fit_output_error(data, #{
    aircraft: "beaver-file", sensors: places, start: ee, max_iter: 10,
    free: ["CX:1", "CX:alpha", "CX:alpha^2", "CX:q_hat", "CZ:1", "CZ:alpha", "CZ:q_hat", "CZ:deltae",
           "Cm:1", "Cm:alpha", "Cm:q_hat", "Cm:deltae"],
    outputs: ["V", "alpha", "q", "theta", "Ax", "Az"],
});
let oe = fit_output_error(data, #{
    aircraft: "beaver-file", sensors: places, start: lon, max_iter: 10,
    free: ["CY:beta", "CY:p_hat", "CY:r_hat", "CY:deltar", "Cl:beta", "Cl:p_hat", "Cl:r_hat", "Cl:deltaa",
           "Cl:deltar", "Cn:beta", "Cn:p_hat", "Cn:r_hat", "Cn:deltaa", "Cn:deltar"],
    outputs: ["beta", "p", "r", "phi", "Ay"],
});
let theil = oe.validate(flight_data(m3, #{ name: "m3 (held out)" }), ["alpha", "q", "beta", "p", "r", "V", "theta", "phi"]);
lon.write_report("fit_beaver_lon");
oe.write_report("fit_beaver");
oe.write_model("fitted_beaver.toml");

for f in [lon, oe] {
    for p in f.params() {
        if !p.name.starts_with("bias") {
            print(`${p.name} = ${p.value} +- ${p.se} (true ${p.template}): ${(p.value - p.template) / p.se} bounds`);
        }
    }
}
for k in theil.keys() { print(`Theil ${k} = ${theil[k]}`); }
// The identified aircraft flies like any other.
let fitted = aircraft("fitted_beaver.toml");
let t2 = fitted.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });
print(`fitted trim: alpha ${to_deg(t2.get("alpha"))} deg (true ${to_deg(trim.get("alpha"))} deg)`);
