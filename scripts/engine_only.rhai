// The engine-only shell: the Beaver's powerplant alone at the cruise condition, with the common
// atmosphere, through a manifold-pressure ramp and an engine-speed step; once with FDC's static
// engine and once with the dynamic engine (a 0.5 s manifold-pressure lag).
//
//   dasmat run scripts/engine_only.rhai

for kind in ["static", "dynamic"] {
    let ac = aircraft("beaver", #{ engine: kind, engine_time_constant: 0.5 });
    let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });
    let res = engine_run(ac, trim, #{ pz: ramp(1.0, 3.0, 4.0), n: step(5.0, 200.0) }, 8.0, 0.01);
    res.write_csv(`engine_${kind}.csv`);
    plot(res, #{ file: `engine_${kind}.png`, title: `Beaver engine only (${kind})`, panels: [["pz"], ["n"], ["P"], ["dpt"]], height: 900 });
    print(`${kind}: power ${res.first("P") / 1000.0} kW -> ${res.last("P") / 1000.0} kW`);
}
