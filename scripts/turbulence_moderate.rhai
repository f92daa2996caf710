// The Beaver in moderate Dryden turbulence (MIL-F-8785C) at its 45 m/s, 6000 ft cruise point,
// flown by a pitch-attitude and roll-attitude hold (the inner loops of
// apilot_altitude_hold.rhai): the attitude stays put while the air mass moves the aircraft.
//
//   dasmat run scripts/turbulence_moderate.rhai [-- SEED]

let seed = if ARGS.len() > 0 { parse_int(ARGS[0]) } else { 1 };
let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });

let ap = controller(0.02);
ap.reference("theta_ref", trim.get("theta"));
ap.law("de_cmd", pid(-1.6, -0.25, 0.0), #{ theta_ref: 1.0, theta: -1.0, q: -0.3 });
ap.law("da_cmd", pid(0.6, 0.05, 0.0), #{ phi: 1.0, p: 0.1 });
ap.actuator("deltae", "de_cmd", first_order(0.1).limits(deg(-30.0), deg(20.0)).rate_limit(deg(40.0)));
ap.actuator("deltaa", "da_cmd", first_order(0.1).limits(deg(-20.0), deg(20.0)).rate_limit(deg(40.0)));

let sim = simulation(ac, trim);
sim.controller(ap);
sim.turbulence(#{ severity: "moderate", seed: seed });      // coefficients follow the airspeed
sim.record(["uw", "vw", "ww", "pg", "V", "alpha", "beta", "nz", "H", "phi", "deltae", "deltaa"], 0.05);
let res = sim.run(120.0);

res.write_csv("turbulence_moderate.csv");
plot(res, #{
    file: "turbulence_moderate.png",
    title: "Beaver in moderate turbulence, attitude hold",
    panels: [["uw", "vw", "ww"], ["alpha", "beta"], ["nz"], ["H"], ["phi"], ["deltae", "deltaa"]],
    height: 1400,
});
print(`rms ww = ${res.rms("ww")} m/s, alpha ${to_deg(res.min("alpha"))} .. ${to_deg(res.max("alpha"))} deg, nz ${res.min("nz")} .. ${res.max("nz")}`);
