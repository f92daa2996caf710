// A Monte Carlo batch: the Beaver released from its cruise trim with random attitude and
// sideslip disturbances and a random steady wind, 60 s each, on all cores. With
// `dasmat run --shard K/N` each machine runs its share; `dasmat merge` joins the tables.
//
//   dasmat run scripts/monte_carlo.rhai [-- RUNS]

let runs = if ARGS.len() > 0 { parse_int(ARGS[0]) } else { 64 };
let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });

let sim = simulation(ac, trim);
sim.integrator("rk4", 0.02);
sim.record(["H", "phi", "V", "beta"], 0.2);

let b = batch(sim);
b.monte_carlo(runs, 20261213);
b.vary("x0.theta", "normal", 0.0, deg(2.0));
b.vary("x0.phi", "normal", 0.0, deg(5.0));
b.vary("x0.beta", "normal", 0.0, deg(2.0));
b.vary("wind.speed", "uniform", 0.0, 8.0);
b.vary("wind.from", "uniform", 0.0, deg(360.0));
b.metric("max_abs", "phi");
b.metric("min", "H");
b.metric("max", "V");
b.metric("final", "H");
b.metric("final", "xe");
let seconds = 60.0;
let r = b.run(seconds);
r.write_csv("monte_carlo.csv");

let phi = r.metric("max_abs:phi");
let worst = 0.0;
for p in phi { if p > worst { worst = p; } }
let north = r.metric("final:xe");
let flown = 0.0;
for x in north { flown += x / north.len(); }
print(`${r.len} of ${r.jobs} runs done here, ${seconds} s each; worst bank excursion ${to_deg(worst)} deg; mean distance north ${flown} m`);
