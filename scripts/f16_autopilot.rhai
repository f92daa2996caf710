// The F-16 flown by NASA's own autopilot and stability augmentation (the NESC check cases'
// F16_control.dml, a DAVE-ML control law run at 100 Hz: altitude, airspeed and course hold): trimmed in level flight at 10,013 ft and
// 335.15 KTAS (check case 11's condition, here on the flat Earth), then an altitude command of
// +100 ft at t = 5 s (check case 13.1's manoeuvre).
//
//   dasmat run scripts/f16_autopilot.rhai
//
// The law's inputs are bound to the model's outputs (in SI: the law converts them to its own
// units, ft, kt and deg) and to references; its outputs `fcs.el`, `fcs.ail`, `fcs.rdr` (deg in
// the file, rad here) and `fcs.PWR` (percent in the file, a fraction here) are the whole
// commands, so the actuators are absolute.

let ft = 0.3048;
let ac = aircraft("f16");
let trim = ac.trim(#{ tas: 335.15 * 1852.0 / 3600.0, altitude: 10013.0 * ft, heading: deg(45.0) });

let ap = controller(0.01);
ap.reference_from_trim("alt_cmd", "H", step(5.0, 100.0 * ft));
ap.reference_from_trim("keas_cmd", "Ve", constant(0.0));
ap.reference("course_cmd", deg(45.0));
ap.law_file("fcs", "f16/F16_control.dml", #{
    bind: #{
        altCmd: "alt_cmd", keasCmd: "keas_cmd", baseChiCmd: "course_cmd",
        altMsl: "H", Vequiv: "Ve", alpha: "alpha", beta: "beta",
        phi: "phi", theta: "theta", psi: "psi", pb: "p", qb: "q", rb: "r",
    },
    set: #{
        apOn: 1.0, sasOn: 1.0, latOffset: 0.0,
        throttle: 0.0, longStk: 0.0, latStk: 0.0, pedal: 0.0,
    },
    // The file's trimmed stick and throttle are those of the participants' own trim: solve
    // them for this model's trim, so the loop starts in equilibrium.
    trim: #{ longStkTrim: "el", throttleTrim: "PWR" },
});
ap.actuator_absolute("elevator", "fcs.el");
ap.actuator_absolute("aileron", "fcs.ail");
ap.actuator_absolute("rudder", "fcs.rdr");
ap.actuator_absolute("throttle", "fcs.PWR");

let sim = simulation(ac, trim);
sim.controller(ap);
sim.integrator("rk4", 0.01);
sim.record(["H", "theta", "alpha", "Ve", "phi", "psi", "elevator", "throttle"], 0.1);
let res = sim.run(20.0);
res.write_csv("f16_autopilot.csv");
plot(res, #{
    file: "f16_autopilot.png",
    title: "F-16 with the NESC autopilot: +100 ft altitude command at t = 5 s",
    panels: [["H"], ["theta", "alpha"], ["elevator"], ["throttle"], ["Ve"]],
    unit: "deg",
    height: 1100,
});
let h0 = trim.get("H");
print(`altitude gained after 20 s: ${(res.last("H") - h0) / ft} ft (commanded 100 ft); largest ${(res.max("H") - h0) / ft} ft`);
print(`pitch at 20 s: ${res.last("theta") * 57.29577951308232} deg (trim ${trim.get("theta") * 57.29577951308232} deg)`);
