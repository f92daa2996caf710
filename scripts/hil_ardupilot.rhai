// ArduPilot in the loop over its JSON SITL interface, lockstep: the Beaver is simulated here and
// ArduPilot (or the stand-in tests/python/ardupilot_json_fc.py) flies it. ArduPilot sends its
// servo packets (16 or 32 channels) at its frame rate to the simulator's port; the simulator
// steps 1/rate s on each and answers with the state as JSON (timestamp, IMU, position and
// velocity NED, attitude and quaternion, airspeed, wind vane, rangefinder).
//
//   dasmat run scripts/hil_ardupilot.rhai [-- BIND [SECONDS [RATE_HZ [KEY=VALUE ...]]]]
//
// BIND: where the simulator listens (default 127.0.0.1:9002, as ArduPilot's
// `--model JSON:127.0.0.1` expects). Options: mode=realtime (wall-clock pacing; default
// lockstep), timeout=S (the longest wait for a servo packet; the last controls are held),
// on_restart=stop (a restarted ArduPilot, whose frame counter starts again, stops the run;
// default resync: fly on with it), restart_silence=S (a restart from a new address is taken
// only after ArduPilot's address has been silent for S s; default 1, 0 at once).
// Channels as ArduPlane's defaults: SERVO1 aileron, SERVO2 elevator, SERVO3 throttle (manifold
// pressure), SERVO4 rudder; 1500 µs is the surfaces' trim. Every datagram both ways is
// recorded in hil_ardupilot.hil; `dasmat replay` re-runs the flight from it.

// `dasmat hil --protocol ardupilot-json` hands its flags over typed, as the map OPTIONS; from
// `dasmat run` they come as the text of ARGS, read here into the same map.
let o = if is_def_var("OPTIONS") {
    OPTIONS
} else {
    let o = #{ bind: if ARGS.len() > 0 { ARGS[0] } else { "127.0.0.1:9002" },
               seconds: if ARGS.len() > 1 { parse_float(ARGS[1]) } else { 60.0 },
               rate: if ARGS.len() > 2 { parse_float(ARGS[2]) } else { 400.0 },
               mode: "lockstep", timeout: 0.2, on_restart: "resync" };
    for i in 3..ARGS.len() {
        let a = ARGS[i];
        let kv = a.split("=");
        if kv.len() == 2 && (kv[0] == "mode" || kv[0] == "on_restart") {
            o[kv[0]] = kv[1];
        } else if kv.len() == 2 && (kv[0] == "timeout" || kv[0] == "restart_silence") {
            o[kv[0]] = parse_float(kv[1]);
        } else {
            throw `unknown option ${a}: use mode=realtime, timeout=S, on_restart=stop or restart_silence=S`;
        }
    }
    o
};
let bind = o.bind;
let seconds = o.seconds;
let rate = o.rate;
let options = #{ mode: o.mode, timeout: o.timeout, on_restart: o.on_restart };
if o.contains("restart_silence") {
    options.restart_silence = o.restart_silence;
}

let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });
let sim = simulation(ac, trim);
// One integration step per ArduPilot frame.
sim.integrator("rk4", 1.0 / rate);
sim.record(["theta", "phi", "psi", "p", "q", "r", "xe", "ye", "H", "xedot", "yedot", "Hdot", "V",
            "deltae", "deltaa", "deltar", "pz"], 0.1);
sim.ardupilot(options + #{ bind: bind, rate: rate, on_timeout: "hold", record: "hil_ardupilot.hil" });
let res = sim.run(seconds);
res.write_csv("hil_ardupilot.csv");
print(res.link_report());
