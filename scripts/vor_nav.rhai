// A VOR-NAV leg flown by the flight computer (APILOT3): a VOR-DME at the origin (2° east
// declination); the Beaver starts 17 km south-west of it at 1000 m heading 060° true in
// heading and altitude hold; VOR-NAV on the 045° magnetic course captures the course inbound
// (TO), flies over the station (cone of confusion: station passage, the course held) and
// tracks it outbound (FROM).
//
//   dasmat run scripts/vor_nav.rhai [-- PEER]     (PEER as in ils_approach.rhai)

let peer = if ARGS.len() > 0 { ARGS[0] } else { "internal" };
let transport = if peer == "internal" { #{ transport: "internal" } }
    else if peer.starts_with("tcp:") { #{ transport: "tcp", peer: peer.sub_string(4) } }
    else if peer.starts_with("/dev/") { #{ transport: "serial", device: peer, baud: 921600 } }
    else { #{ peer: peer } };

let ac = aircraft("beaver");
ac.clear_nav();
let course = deg(45.0);
ac.add_vor(#{ position: [0.0, 0.0], elevation: 0.0, declination: deg(2.0), course: course });
let trim = ac.trim(#{ tas: 45.0, altitude: 1000.0, heading: deg(60.0), controls: #{ n: 1800.0 } });
trim.set("xe", -12000.0);
trim.set("ye", -12000.0 + 1500.0);

let sim = simulation(ac, trim);
sim.record(["vor_radial", "vor_dev_dots", "vor_to_from", "vor_valid", "vor_distance", "dme_range", "xe", "ye", "H", "psi", "phi"], 0.1);
sim.link(transport + #{ period: 0.02, timeout: 0.5, on_timeout: "abort",
    commands: [#{ t: 1.0, kind: "vor_nav", value: course }] });
let r = sim.run(700.0);
r.write_csv("vor_nav.csv");
plot(r, #{ file: "vor_nav.png", title: "VOR-NAV on the 045 course: inbound, station passage, outbound", panels: [["vor_dev_dots"], ["vor_to_from", "vor_valid"], ["vor_distance"], ["psi", "phi"]], height: 1000 });

let seq = [];
let t_track = -1.0; let t_pass = -1.0; let t_out = -1.0;
for m in r.link_modes() {
    if seq.len() == 0 || seq[seq.len() - 1] != m.lateral { seq.push(m.lateral); }
    if t_track < 0.0 && m.lateral == "VOR track" { t_track = m.t; }
    if t_pass < 0.0 && m.lateral == "VOR station passage" { t_pass = m.t; }
    if t_pass > 0.0 && t_out < 0.0 && m.t > t_pass && m.lateral == "VOR track" { t_out = m.t; }
}
let t = r.get("t"); let dv = r.get("vor_dev_dots"); let dist = r.get("vor_distance");
let max_in = 0.0; let max_out = 0.0;
for i in 0..t.len() {
    // Inbound from track + 30 s to 3 km before the station; outbound from 30 s after passage.
    if t_track > 0.0 && t[i] > t_track + 30.0 && t[i] < t_pass && dist[i] > 3000.0 && abs(dv[i]) > max_in { max_in = abs(dv[i]); }
    if t_out > 0.0 && t[i] > t_out + 30.0 && abs(dv[i]) > max_out { max_out = abs(dv[i]); }
}
print(`vor_nav: modes ${seq}; track t=${t_track} s, station passage t=${t_pass} s, outbound track t=${t_out} s; max |dev| inbound ${max_in} dot, outbound ${max_out} dot`);
