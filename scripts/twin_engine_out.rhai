// A user-written aircraft (aircraft/twin.toml: a light piston twin with a lift table, two
// lagged engines with a failure input and a fuel flow each, and its fuel on board as a state),
// trimmed and flown: trim in level flight at 60 m/s with 200 kg of fuel, then the left engine
// fails at t = 3 s with the controls held. The right engine's thrust yaws the aircraft left
// (ψ falls), the sideslip rolls it; the engine-out trim shows the rudder and the sideslip that
// hold it straight. The per-engine outputs show each engine's thrust and fuel flow: the failed
// engine's fall to zero at once, the fuel goes on burning in the right one. Last, a tank run
// dry: both engines stop when the fuel state reaches zero.
//
//   dasmat run scripts/twin_engine_out.rhai

let ac = aircraft("twin");
print(`${ac.name}: controls ${ac.controls}, states ${ac.states}`);
let trim = ac.trim(#{ tas: 60.0, altitude: 1000.0, gamma: 0.0, fuel: 200.0 });
print(`trim: alpha = ${to_deg(trim.get("alpha"))} deg, elevator = ${to_deg(trim.get("elevator"))} deg, throttle = ${trim.get("throttle")}, thrust ${trim.get("thrust_left")} + ${trim.get("thrust_right")} N, fuel ${trim.get("fuel_kg")} kg (held), fuel flow ${ac.output(trim, "fuel_flow") * 3600.0} kg/h`);

// Straight flight on the right engine alone: rudder and sideslip.
let out = ac.trim(#{ tas: 60.0, altitude: 1000.0, gamma: 0.0, controls: #{ fail_left: 1.0 } });
print(`engine-out trim: rudder = ${to_deg(out.get("rudder"))} deg, beta = ${to_deg(out.get("beta"))} deg, throttle = ${out.get("throttle")}`);

let sim = simulation(ac, trim);
sim.input("fail_left", step(3.0, 1.0));
sim.integrator("rk4", 0.01);
sim.record(["V", "alpha", "beta", "p", "r", "phi", "psi", "H", "thrust_left", "thrust_right", "fail_left",
            "thrust", "thrust_1", "thrust_2", "fuel_flow", "fuel_flow_1", "fuel_flow_2", "running_1", "running_2",
            "fuel_kg", "m", "x_cg"], 0.05);
let res = sim.run(20.0);
res.write_csv("twin_engine_out.csv");
plot(res, #{
    file: "twin_engine_out.png",
    title: "Light twin: left engine fails at t = 3 s, controls held",
    panels: [["thrust_1", "thrust_2"], ["fuel_flow_1", "fuel_flow_2"], ["beta", "phi", "psi"], ["p", "r"], ["V"], ["H"], ["fuel_kg"]],
    height: 1400,
});
print(`after 20 s: psi = ${to_deg(res.last("psi"))} deg, phi = ${to_deg(res.last("phi"))} deg, thrust_1 = ${res.last("thrust_1")} N, thrust_2 = ${res.last("thrust_2")} N, fuel burnt ${res.first("fuel_kg") - res.last("fuel_kg")} kg`);

// The tanks nearly empty: 0.1 kg lasts about 8 s at both engines' cruise flow.
let dry = trim;
dry.set("fuel_kg", 0.1);
let s2 = simulation(ac, dry);
s2.integrator("rk4", 0.01);
s2.record(["thrust_1", "thrust_2", "fuel_flow", "running_1", "running_2", "fuel_kg", "m", "V"], 0.05);
let r2 = s2.run(15.0);
r2.write_csv("twin_fuel_exhaustion.csv");
print(`tank run dry: fuel ${r2.last("fuel_kg")} kg, thrust ${r2.last("thrust_1")} + ${r2.last("thrust_2")} N, running ${r2.last("running_1")} ${r2.last("running_2")}`);
