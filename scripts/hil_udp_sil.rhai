// Flight computer in the loop over UDP, lockstep: the Beaver is simulated here, the autopilot
// runs in the flight computer on the other end of the link. Start it first, e.g. the software-
// in-the-loop stand-in:  dasmat fc-sil --bind 127.0.0.1:9001
//
//   dasmat run scripts/hil_udp_sil.rhai [--wind 8@270] [-- PEER [TIMEOUT_S] [KEY=VALUE ...]]
//
// PEER is a UDP address (host:port); tcp:host:port (the example firmware in QEMU with
// `-serial tcp:127.0.0.1:PORT,server=on,wait=off,nodelay=on`); or a serial device (a character
// device such as /dev/ttyUSB0 or a pty, a link to one such as socat's, or COMn) at 921600 baud: the firmware in QEMU with `-serial pty`, or a real board on a USB-serial
// adapter. Options: mode=realtime (wall-clock pacing; default lockstep), drop=N and corrupt=M
// (inject faults: drop every Nth sensor frame, corrupt every Mth), on_restart=stop.
//
// The flight computer holds altitude and heading, then captures +50 m and a 30° heading change
// commanded at t = 40 s. Every frame is recorded; `dasmat replay` re-runs the session.

// `dasmat hil` hands its flags over typed, as the map OPTIONS; from `dasmat run` they come as
// the text of ARGS, read here into the same map.
let o = if is_def_var("OPTIONS") {
    OPTIONS
} else {
    let o = #{ peer: if ARGS.len() > 0 { ARGS[0] } else { "127.0.0.1:9001" }, timeout: 0.2,
               mode: "lockstep", on_restart: "resync" };
    let rest = ARGS; if rest.len() > 0 { rest.remove(0); }
    for a in rest {
        let kv = a.split("=");
        if kv.len() == 1 {
            o.timeout = parse_float(a);
        } else if kv[0] == "drop" {
            o.drop_every = parse_int(kv[1]);
        } else if kv[0] == "corrupt" {
            o.corrupt_every = parse_int(kv[1]);
        } else if kv[0] == "mode" || kv[0] == "on_restart" {
            o[kv[0]] = kv[1];
        } else {
            throw `unknown option ${a}: use TIMEOUT_S, mode=realtime, drop=N, corrupt=M or on_restart=stop`;
        }
    }
    o
};
let peer = o.peer;
let faults = #{};
if "drop_every" in o { faults.drop_every = o.drop_every; }
if "corrupt_every" in o { faults.corrupt_every = o.corrupt_every; }
let options = #{ mode: o.mode, on_restart: o.on_restart };
let timeout = o.timeout;
let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });

// A serial device is told by what it is (a character device, or a link to one as socat makes,
// wherever it lies and whatever its name); a path that is none is opened as one, so that the
// error names the device that could not be opened.
let transport = if is_serial_device(peer) || peer.starts_with("/") || peer.starts_with("COM") {
    #{ transport: "serial", device: peer, baud: 921600 }
} else if peer.starts_with("tcp:") {
    #{ transport: "tcp", peer: peer.sub_string(4) }
} else {
    #{ peer: peer }
};

let sim = simulation(ac, trim);
sim.record(["H", "psi", "theta", "phi", "V", "xe", "ye", "deltae", "deltaa", "deltar", "pz"], 0.1);
sim.link(transport + options + #{
    period: 0.02,
    timeout: timeout,
    on_timeout: "hold",
    faults: faults,
    record: "hil_udp.hil",
    commands: [
        #{ t: 40.0, kind: "altitude", value: trim.get("H") + 50.0 },
        #{ t: 40.0, kind: "heading", value: deg(30.0) },
    ],
});
let res = sim.run(140.0);
res.write_csv("hil_udp.csv");
plot(res, #{ file: "hil_udp.png", title: "Beaver flown by the flight computer over UDP", panels: [["H"], ["psi"], ["V"], ["deltae", "deltaa", "deltar"]], height: 1000 });
print(res.link_report());
