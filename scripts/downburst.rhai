// The Beaver flies through a microburst (Oseguera–Bowles downburst, 600 m core radius, 12 m/s
// peak outflow) at 300 m without a pilot: first the headwind of the outflow, then the downdraft,
// then the tailwind.
//
//   dasmat run scripts/downburst.rhai

let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 300.0, controls: #{ n: 1800.0 } });
trim.set("xe", -3000.0);                     // 3 km before the core, flying north toward it

let sim = simulation(ac, trim);
sim.wind_field(#{ kind: "downburst", x: 0.0, y: 0.0, radius: 600.0, z_star: 800.0, epsilon: 60.0, max_outflow: 12.0 });
sim.record(["xe", "Vw_n", "Vw_d", "V", "alpha", "gamma", "H", "Vgs"], 0.1);
sim.stop_when("H", "<", 20.0);
let res = sim.run(140.0);

res.write_csv("downburst.csv");
plot(res, #{
    file: "downburst.png",
    title: "Beaver through a downburst at 300 m (no pilot)",
    panels: [["Vw_n", "Vw_d"], ["V", "Vgs"], ["alpha", "gamma"], ["H"]],
    height: 1100,
});
print(`airspeed ${res.min("V")} .. ${res.max("V")} m/s, lowest altitude ${res.min("H")} m; ${res.ended}`);
