// A 3211 elevator input from the cruise trim, recorded for parameter identification: the input,
// the states, the accelerations at the c.g. and at an accelerometer, and the alpha vane.
//
//   dasmat run scripts/elevator_3211.rhai

let ac = aircraft("beaver", #{
    // A boom-mounted alpha vane 2 m ahead of the c.g. and an IMU 0.5 m ahead (datum frame: x aft).
    sensors: #{ alpha_vane: [-2.0, 0.0, 0.3], accelerometer: [-0.5, 0.0, 0.0] },
});
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });

let sim = simulation(ac, trim);
sim.input("deltae", s3211(1.0, 0.7, deg(2.0)));
sim.integrator("rk4", 0.01);
sim.record(["deltae", "V", "alpha", "q", "theta", "H", "Ax", "Az", "Az_s", "nz", "alpha_vane", "qdyn"], 0.02);
let res = sim.run(20.0);

res.write_csv("elevator_3211.csv");
plot(res, #{
    file: "elevator_3211.png",
    title: "Beaver 3211 elevator input for identification",
    panels: [["deltae"], ["alpha", "alpha_vane"], ["q"], ["nz"], ["V"]],
    height: 1200,
});
print(`peak q = ${to_deg(res.max("q"))} deg/s, peak nz = ${res.max("nz")}`);
