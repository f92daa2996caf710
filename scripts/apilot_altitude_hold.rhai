// A closed-loop autopilot in the style of FDC's APILOT1: pitch-attitude hold with pitch-rate
// damping as the inner loop, altitude hold around it, and an altitude-select step of +20 m at
// t = 10 s; a roll-attitude hold keeps the wings level. Elevator and aileron actuators are
// first-order servos with position and rate limits.
//
//   dasmat run scripts/apilot_altitude_hold.rhai

let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });
let h0 = trim.get("H");
let theta0 = trim.get("theta");

let ap = controller(0.02);                       // 50 Hz
ap.reference("H_ref", constant(h0) + step(10.0, 20.0));
ap.reference("theta_trim", theta0);
ap.reference("phi_ref", 0.0);
// Outer loop: altitude error → pitch-attitude command (rad), limited to ±10°.
ap.law("theta_cmd", pid(0.008, 0.0008, 0.004).limits(deg(-10.0), deg(10.0)), #{ H_ref: 1.0, H: -1.0 });
// Inner loop: pitch-attitude error and pitch rate → elevator (positive δe pitches down).
ap.law("de_cmd", pid(-1.6, -0.25, 0.0), #{ theta_cmd: 1.0, theta_trim: 1.0, theta: -1.0, q: -0.3 });
// Roll-attitude hold (positive δa rolls left).
ap.law("da_cmd", pid(0.6, 0.05, 0.0), #{ phi: 1.0, phi_ref: -1.0, p: 0.1 });
ap.actuator("deltae", "de_cmd", first_order(0.1).limits(deg(-30.0), deg(20.0)).rate_limit(deg(40.0)));
ap.actuator("deltaa", "da_cmd", first_order(0.1).limits(deg(-20.0), deg(20.0)).rate_limit(deg(40.0)));

let sim = simulation(ac, trim);
sim.controller(ap);
sim.integrator("rk4", 0.01);
sim.record(["H", "theta", "q", "V", "phi", "deltae", "deltaa", "alpha"], 0.1);
let res = sim.run(90.0);

res.write_csv("apilot_altitude_hold.csv");
plot(res, #{
    file: "apilot_altitude_hold.png",
    title: "Beaver altitude hold: +20 m altitude select at t = 10 s",
    panels: [["H"], ["theta"], ["deltae"], ["V"], ["phi", "deltaa"]],
    height: 1200,
});
let h_end = res.last("H");
print(`altitude after 90 s: ${h_end} m (commanded ${h0 + 20.0} m), overshoot ${res.max("H") - (h0 + 20.0)} m`);
