// A pitch-attitude hold written as a script closure, evaluated at 50 Hz: the closure gets the
// time and the outputs and returns control deviations from trim.
//
//   dasmat run scripts/closure_pitch_hold.rhai

let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });
let theta_ref = trim.get("theta") + deg(3.0);

let sim = simulation(ac, trim);
let integral = 0.0;                              // captured by the closure: its state
sim.controller(0.02, |t, y| {
    // PI law on the pitch attitude with pitch-rate damping; positive elevator pitches down.
    let e = theta_ref - y.theta;
    integral += e * 0.02;
    #{ deltae: -1.5 * e - 0.6 * integral + 0.4 * y.q }
});
sim.record(["theta", "q", "deltae", "V", "H"], 0.1);
let res = sim.run(30.0);
res.write_csv("closure_pitch_hold.csv");
plot(res, #{ file: "closure_pitch_hold.png", title: "Pitch-attitude hold from a script closure", panels: [["theta"], ["deltae"], ["V"]] });
print(`theta after 30 s: ${to_deg(res.last("theta"))} deg (commanded ${to_deg(theta_ref)} deg)`);
