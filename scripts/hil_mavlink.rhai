// MAVLink 2 HIL, PX4-style lockstep: the Beaver is simulated here and a MAVLink flight computer
// flies it. The simulator sends HIL_STATE_QUATERNION, HIL_GPS (10 Hz) and HIL_SENSOR (100 Hz)
// and waits for HIL_ACTUATOR_CONTROLS after every HIL_SENSOR. Channels 0, 1, 2 (roll, pitch,
// yaw; positive rolls right, pitches up, yaws right) drive the aileron, elevator and rudder,
// ±1 = ±15° about the trim.
//
//   dasmat run scripts/hil_mavlink.rhai -- PEER [SECONDS [TIMEOUT_S]]
//
// PEER: udp:HOST:PORT (the flight computer listens there, e.g. pymavlink `udpin:`),
// tcp-server:HOST:PORT (the simulator listens, as PX4 SITL's simulator does on port 4560),
// tcp:HOST:PORT (the simulator connects), or a serial device (/dev/..., COMn) at 921600 baud.
// A stand-in flight computer: tests/python/mavlink_fc.py (pymavlink). Every byte both ways is
// recorded in hil_mavlink.hil; `dasmat replay` re-runs the flight from it.

let peer = if ARGS.len() > 0 { ARGS[0] } else { "tcp-server:127.0.0.1:4560" };
let seconds = if ARGS.len() > 1 { parse_float(ARGS[1]) } else { 30.0 };
let timeout = if ARGS.len() > 2 { parse_float(ARGS[2]) } else { 0.5 };

let link = if peer.starts_with("udp:") {
    #{ transport: "udp", peer: peer.sub_string(4) }
} else if peer.starts_with("tcp-server:") {
    #{ transport: "tcp_server", listen: peer.sub_string(11) }
} else if peer.starts_with("tcp:") {
    #{ transport: "tcp", peer: peer.sub_string(4) }
} else if peer.starts_with("/dev/") || peer.starts_with("COM") {
    #{ transport: "serial", device: peer, baud: 921600 }
} else {
    throw `unknown peer ${peer}: use udp:HOST:PORT, tcp-server:HOST:PORT, tcp:HOST:PORT or a serial device`;
};

let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });
let sim = simulation(ac, trim);
sim.record(["theta", "phi", "psi", "q", "p", "H", "V", "deltae", "deltaa", "deltar"], 0.1);
sim.mavlink(link + #{ period: 0.01, gps_period: 0.1, timeout: timeout, on_timeout: "hold", record: "hil_mavlink.hil" });
let res = sim.run(seconds);
res.write_csv("hil_mavlink.csv");
print(res.link_report());
