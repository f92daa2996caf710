// A run shown in FlightGear as it goes (DASMAT's animation): the trimmed Beaver flies an
// aileron doublet and an elevator step while every 0.04 s of simulated time goes to FlightGear
// as a net_fdm packet, paced by the wall clock. Start FlightGear first, e.g.
//
//   fgfs --aircraft=dhc2W --native-fdm=socket,in,25,,5502,udp --fdm=null
//   dasmat run scripts/flightgear_view.rhai [-- PEER [VERSION [SECONDS [fast]]]]
//
// PEER defaults to 127.0.0.1:5502, VERSION to 25 (FlightGear 2020.3 and later; 24 for older
// FlightGear and JSBSim's viewer), SECONDS to 60; `fast` sends as fast as the run goes.

let peer = if ARGS.len() > 0 { ARGS[0] } else { "127.0.0.1:5502" };
let version = if ARGS.len() > 1 { parse_int(ARGS[1]) } else { 25 };
let seconds = if ARGS.len() > 2 { parse_float(ARGS[2]) } else { 60.0 };
let realtime = !(ARGS.len() > 3 && ARGS[3] == "fast");

let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });
let sim = simulation(ac, trim);
sim.input("deltaa", doublet(1.0, 1.0, deg(2.0)));
sim.input("deltae", step(2.0, deg(-1.0)));
sim.record(["theta", "phi", "psi", "H", "xe", "ye", "alpha", "beta", "Vi", "Hdot", "deltae", "deltaa", "deltar"], 0.04);
sim.flightgear(#{ peer: peer, version: version, rate: 25.0, realtime: realtime, site: #{ lat: 52.0, lon: 4.37 } });
let res = sim.run(seconds);
res.write_csv("flightgear_view.csv");
print(`sent ${(seconds * 25.0).round().to_int() + 1} net_fdm v${version} packets to ${peer}`);
