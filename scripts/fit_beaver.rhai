// System identification of the Beaver (Klein & Morelli's workflow): flight tests simulated
// from the Beaver's definition file with 3211 and doublet inputs on all three axes, in light
// turbulence, measured by instrumentation with noise and biases (vanes on a nose boom, an
// IMU ahead of the c.g.); the aerodynamic model identified by equation error (stepwise
// regression: the structure and start values) and output error (maximum likelihood, with
// output biases); the identified model predicts a manoeuvre it was not fitted on.
//
//   dasmat run scripts/fit_beaver.rhai [-- SECONDS SEED]
//
// Writes fit_beaver_ee.*, fit_beaver.json/.txt (report), fit_beaver_prediction_1*.png and the
// identified aircraft, fitted_beaver.toml (loadable with aircraft("fitted_beaver.toml")).

let seconds = if ARGS.len() > 0 { parse_float(ARGS[0]) } else { 30.0 };
let seed = if ARGS.len() > 1 { parse_int(ARGS[1]) } else { 1 };

// Where the instruments are (datum frame, x aft, m).
let places = #{ alpha_vane: [-2.0, 0.0, 0.3], beta_vane: [-2.0, 0.0, 0.3], accelerometer: [-0.5, 0.0, 0.0] };
let ac = aircraft("beaver-file", #{ sensors: places });
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });

// Flight-test instrumentation: noise (1 sigma) and biases of a typical light-aircraft system.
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
};

fn flight(ac, trim, inputs, seed, seconds, instruments) {
    let sim = simulation(ac, trim);
    for i in inputs { sim.input(i[0], i[1]); }
    sim.integrator("rk4", 0.02);
    sim.turbulence(#{ severity: "light", seed: seed });
    sim.record(["deltae", "deltaa", "deltar", "V", "alpha", "beta", "p", "q", "r", "phi", "theta", "psi", "H", "Ax", "Ay", "Az"]);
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

// Equation error: stepwise regression chooses each coefficient's terms.
let ee = fit_equation_error(data, #{ aircraft: "beaver-file", sensors: places });
ee.write_report("fit_beaver_ee");
for c in ["CX", "CY", "CZ", "Cl", "Cm", "Cn"] { print(`${c}: ${ee.chosen(c)}`); }

// Output error from the equation-error model, its terms free, with output biases.
let oe = fit_output_error(data, #{ aircraft: "beaver-file", sensors: places, start: ee, coefficients: "all", max_iter: 12 });
let theil = oe.validate(flight_data(m3, #{ name: "m3 (held out)" }));
oe.write_report("fit_beaver");
oe.write_model("fitted_beaver.toml");

let worst = 0.0;
for p in oe.params() {
    if !p.name.starts_with("bias") {
        let z = (p.value - p.template) / p.se;
        if z.abs() > worst.abs() { worst = z; }
    }
}
print(`output error: ${oe.params().len()} parameters, the largest error ${worst} bounds`);
for k in theil.keys() { print(`Theil ${k} = ${theil[k]}`); }
// The identified aircraft flies like any other.
let fitted = aircraft("fitted_beaver.toml");
let t2 = fitted.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });
print(`fitted trim: alpha ${to_deg(t2.get("alpha"))} deg (true ${to_deg(trim.get("alpha"))} deg)`);
