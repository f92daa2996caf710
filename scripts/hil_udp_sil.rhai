// Flight computer in the loop over UDP, lockstep: the Beaver is simulated here, the autopilot
// runs in the flight computer on the other end of the link. Start it first, e.g. the software-
// in-the-loop stand-in:  dasmat fc-sil --bind 127.0.0.1:9001
//
//   dasmat run scripts/hil_udp_sil.rhai [-- PEER [TIMEOUT_S]]
//
// PEER is a UDP address, or a serial device (/dev/..., COMn) at 921600 baud: the example firmware
// in QEMU, started with `-serial pty`, or a real board on a USB-serial adapter.
//
// The flight computer holds altitude and heading, then captures +50 m and a 30° heading change
// commanded at t = 40 s. Every frame is recorded; `dasmat replay` re-runs the session.

let peer = if ARGS.len() > 0 { ARGS[0] } else { "127.0.0.1:9001" };
let timeout = if ARGS.len() > 1 { parse_float(ARGS[1]) } else { 0.2 };
let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });

let transport = if peer.starts_with("/dev/") || peer.starts_with("COM") {
    #{ transport: "serial", device: peer, baud: 921600 }
} else {
    #{ peer: peer }
};

let sim = simulation(ac, trim);
sim.record(["H", "psi", "theta", "phi", "V", "deltae", "deltaa", "deltar", "pz"], 0.1);
sim.link(transport + #{
    period: 0.02,
    timeout: timeout,
    on_timeout: "hold",
    on_restart: "resync",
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
