// ILS approach flown by the flight computer's approach autopilot (APILOT2): the Beaver starts
// 10 NM out, 1.5 km left of the localizer course at 2000 ft above the runway, heading 30° into
// the course in heading and altitude hold; the approach command arms LOC and G/S, the
// autopilot captures the localizer (1.5 dots) and then the glideslope from below (0.4 dot)
// and tracks both to the decision height (200 ft), where the run stops. Three flights: calm
// air, a 15 kt crosswind from the right, moderate turbulence (Dryden, seeded).
//
//   dasmat run scripts/ils_approach.rhai [-- PEER [CASE]]
//
// CASE (calm, crosswind or turbulence) flies only that flight: a flight computer that stops at
// the end of a session (`dasmat fc-sil`, the firmware) serves one flight.
// Without PEER the flight computer's logic runs in this process (transport "internal");
// PEER as in hil_udp_sil.rhai: host:port (`dasmat fc-sil`), tcp:host:port or /dev/pts/N (the
// firmware in QEMU). Writes ils_<case>.csv, ils_deviations*.png, ils_track.png (the ground
// tracks with the localizer beam) and ils_profile.png (with the glide path), and prints
// per flight the capture times and the largest deviations from G/S capture + 20 s to the
// decision height.

let peer = if ARGS.len() > 0 { ARGS[0] } else { "internal" };
let transport = if peer == "internal" {
    #{ transport: "internal" }
} else if peer.starts_with("/dev/") || peer.starts_with("COM") {
    #{ transport: "serial", device: peer, baud: 921600 }
} else if peer.starts_with("tcp:") {
    #{ transport: "tcp", peer: peer.sub_string(4) }
} else {
    #{ peer: peer }
};

// Runway 24: threshold 2 km north and 1 km west of the origin, 10 m elevation, 1600 m long,
// 3° glide path; its DME at the glideslope antenna.
let ac = aircraft("beaver");
ac.clear_nav();
let course = deg(240.0);
let rw = ac.add_runway(#{ threshold: [2000.0, -1000.0], elevation: 10.0, heading: course, glide_path: deg(3.0), length: 1600.0 });
let setback = 15.0 / tan(deg(3.0));
ac.add_dme(#{ position: [2000.0 + setback * cos(course), -1000.0 + setback * sin(course)], elevation: 10.0 });

// 10 NM before the threshold, 1.5 km left of the course, 2000 ft above the runway.
let nm10 = 10.0 * 1852.0;
let x0 = 2000.0 - nm10 * cos(course) - 1500.0 * (-sin(course));
let y0 = -1000.0 - nm10 * sin(course) - 1500.0 * cos(course);
let trim = ac.trim(#{ tas: 45.0, altitude: 10.0 + feet(2000.0), heading: course + deg(30.0), controls: #{ n: 1800.0 } });
trim.set("xe", x0);
trim.set("ye", y0);

let signals = ["loc_dev_dots", "gs_dev_dots", "loc_valid", "gs_valid", "loc_offset", "gs_offset",
               "thr_distance", "H_thr", "xe", "ye", "H", "psi", "phi", "theta", "V", "deltae", "deltaa", "pz"];
let cases = [
    #{ name: "calm" },
    // From the right of the approach: 90° clockwise of the course.
    #{ name: "crosswind", wind: [knots(15.0), course + deg(90.0)] },
    // Moderate turbulence, with ICAO Category I beam bends and receiver noise (seeded).
    #{ name: "turbulence", turbulence: #{ severity: "moderate", seed: 7 },
       bends: #{ seed: 3, loc_ddm: 0.031, gs_ddm: 0.035 }, noise: #{ seed: 5, loc_ddm: 0.002, gs_ddm: 0.004 } },
];
let only = if ARGS.len() > 1 { ARGS[1] } else { "" };
if only != "" && !cases.some(|c| c.name == only) { throw `unknown case ${only}: use calm, crosswind or turbulence`; }
let results = [];
for c in cases {
    if only != "" && c.name != only { continue; }
    if "bends" in c { ac.set_ils_bends(c.bends); }
    let sim = simulation(ac, trim);
    if "wind" in c { sim.wind(c.wind[0], c.wind[1]); }
    if "turbulence" in c { sim.turbulence(c.turbulence); }
    sim.record(signals, 0.1);
    // A little below the decision height, so the flight computer's own DH flag reaches a status frame.
    sim.stop_when("H_thr", "<", 50.0);
    let link = transport + #{
        period: 0.02,
        timeout: 0.5,
        on_timeout: "abort",
        commands: [#{ t: 1.0, kind: "approach", decision_height: 60.96 }],
    };
    if "noise" in c { link.nav_noise = c.noise; }
    sim.link(link);
    let r = sim.run(900.0);
    r.write_csv(`ils_${c.name}.csv`);
    // Capture times from the status frames' mode words (about once a second).
    let loc_cap = -1.0; let gs_cap = -1.0; let loc_trk = -1.0; let gs_trk = -1.0; let dh = -1.0;
    for m in r.link_modes() {
        if loc_cap < 0.0 && (m.lateral == "LOC capture" || m.lateral == "LOC track") { loc_cap = m.t; }
        if loc_trk < 0.0 && m.lateral == "LOC track" { loc_trk = m.t; }
        if gs_cap < 0.0 && (m.vertical == "G/S capture" || m.vertical == "G/S track") { gs_cap = m.t; }
        if gs_trk < 0.0 && m.vertical == "G/S track" { gs_trk = m.t; }
        if dh < 0.0 && m.decision_height { dh = m.t; }
    }
    let t = r.get("t"); let ld = r.get("loc_dev_dots"); let gd = r.get("gs_dev_dots");
    let lv = r.get("loc_valid"); let gv = r.get("gs_valid"); let hh = r.get("H_thr");
    let t_dh = -1.0;
    let loc_max = 0.0; let gs_max = 0.0; let invalid = 0;
    for i in 0..t.len() {
        if t_dh < 0.0 && hh[i] < 60.96 { t_dh = t[i]; }
        if gs_cap >= 0.0 && t[i] >= gs_cap + 20.0 && hh[i] >= 60.96 {
            if abs(ld[i]) > loc_max { loc_max = abs(ld[i]); }
            if abs(gd[i]) > gs_max { gs_max = abs(gd[i]); }
            if lv[i] < 0.5 || gv[i] < 0.5 { invalid += 1; }
        }
    }
    // At capture: the deviations the criteria saw (interpolated at the reported times).
    let loc_at = if loc_cap >= 0.0 { r.at("loc_dev_dots", loc_cap) } else { 0.0 };
    let gs_at = if gs_cap >= 0.0 { r.at("gs_dev_dots", gs_cap) } else { 0.0 };
    print(`${c.name}: LOC capture t=${loc_cap} s (dev ${loc_at} dot), LOC track t=${loc_trk} s, G/S capture t=${gs_cap} s (dev ${gs_at} dot), G/S track t=${gs_trk} s, DH (200 ft) t=${t_dh} s (FC flag t=${dh} s); from G/S capture + 20 s: max |loc| ${loc_max} dot, max |gs| ${gs_max} dot, invalid samples ${invalid}`);
    results.push(r);
}
if results.len() < 3 { return; }
plot(results[0], #{ file: "ils_deviations.png", title: "ILS approach, calm air: deviations (dots) and height", panels: [["loc_dev_dots", "gs_dev_dots"], ["H_thr"], ["phi", "theta"], ["V"], ["pz"]], height: 1100 });
// The ground track (east, north) of the three flights with the localizer beam: its course line
// and its full-scale edges (2 dots, the runway's half-width seen from the localizer antenna),
// and the vertical profile with the glide path and its full-scale edges (±0.24 θ).
let half = atan(105.0 / (1600.0 + 300.0)); if half > deg(3.0) { half = deg(3.0); }
let loc_n = 2000.0 + 1900.0 * cos(course); let loc_e = -1000.0 + 1900.0 * sin(course);
let reach = nm10 + 1900.0 + 1000.0;
let curves = [];
for k in 0..3 {
    curves.push(#{ x: results[k].get("ye"), y: results[k].get("xe"), label: cases[k].name });
}
for e in [[0.0, "localizer course"], [half, "full scale (2 dots)"], [-half, "full scale (2 dots)"]] {
    let a = course + deg(180.0) + e[0];
    curves.push(#{ x: [loc_e, loc_e + reach * sin(a)], y: [loc_n, loc_n + reach * cos(a)], label: e[1], dashed: true });
}
plot_xy(#{ file: "ils_track.png", title: "ILS approach to runway 24: ground track and the localizer beam", x_label: "east [m]", y_label: "north [m]", equal: true, width: 1100, height: 900, curves: curves });
let profile = [];
for k in 0..3 {
    profile.push(#{ x: results[k].get("thr_distance"), y: results[k].get("H_thr"), label: cases[k].name });
}
for f in [[1.0, "glide path"], [1.24, "full scale (2 dots)"], [0.76, "full scale (2 dots)"]] {
    let d = [-setback, nm10];
    profile.push(#{ x: d, y: [0.0, (nm10 + setback) * tan(f[0] * deg(3.0))], label: f[1], dashed: true });
}
plot_xy(#{ file: "ils_profile.png", title: "ILS approach: height above the threshold and the glide path", x_label: "distance to the threshold [m]", y_label: "height above the threshold [m]", width: 1100, height: 700, curves: profile });
plot(results[1], #{ file: "ils_deviations_crosswind.png", title: "ILS approach, 15 kt crosswind", panels: [["loc_dev_dots", "gs_dev_dots"], ["loc_offset"], ["psi"], ["phi"]], height: 1000 });
plot(results[2], #{ file: "ils_deviations_turbulence.png", title: "ILS approach, moderate turbulence", panels: [["loc_dev_dots", "gs_dev_dots"], ["gs_offset"], ["phi", "theta"], ["V"]], height: 1000 });
