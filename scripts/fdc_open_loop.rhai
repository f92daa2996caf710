// FDC's open-loop example: from the 45 m/s, 6000 ft cruise trim of the Beaver, 3° block inputs
// of 2 s on the elevator, the ailerons and the rudder, and 120 s of free response.
//
//   dasmat run scripts/fdc_open_loop.rhai

let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, gamma: 0.0, controls: #{ n: 1800.0, deltaf: 0.0 } });
print(`trim: alpha = ${to_deg(trim.get("alpha"))} deg, deltae = ${to_deg(trim.get("deltae"))} deg, pz = ${trim.get("pz")} inHg`);

let sim = simulation(ac, trim);
// The blocks add to the trim settings: on for 2 s from t = 1 s.
sim.input("deltae", block(1.0, 2.0, deg(3.0)));
sim.input("deltaa", block(1.0, 2.0, deg(3.0)));
sim.input("deltar", block(1.0, 2.0, deg(3.0)));
sim.integrator("rk4", 0.01);
sim.record(["V", "alpha", "beta", "p", "q", "r", "psi", "theta", "phi", "xe", "ye", "H", "deltae", "deltaa", "deltar", "nz"], 0.1);
let res = sim.run(120.0);

res.write_csv("fdc_open_loop.csv");
for file in ["fdc_open_loop.png", "fdc_open_loop.svg"] {
    plot(res, #{
        file: file,
        title: "Beaver, 3 deg block inputs on elevator, ailerons, rudder (FDC open-loop example)",
        panels: [["deltae", "deltaa", "deltar"], ["alpha", "beta", "theta"], ["p", "q", "r"], ["phi", "psi"], ["V"], ["H"]],
        height: 1400,
    });
}
print(`after 120 s: V = ${res.last("V")} m/s, H = ${res.last("H")} m, psi = ${to_deg(res.last("psi"))} deg`);
