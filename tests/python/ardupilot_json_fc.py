#!/usr/bin/env python3
"""A stand-in for ArduPilot's side of its JSON SITL interface, from ArduPilot's published
description (libraries/SITL/examples/JSON/readme.md), standard library only.

It sends servo packets (uint16 magic 18458 with 16 channels or 29569 with 32, uint16 frame_rate,
uint32 frame_count, uint16 pwm[], little-endian) over UDP to the physics backend, one per state
it gets back, and decodes the JSON state that answers each (timestamp, imu.gyro, imu.accel_body,
position, velocity, attitude or quaternion, optional airspeed, windvane, rng_N). Until the first
state comes it re-sends its first frame without counting up, as ArduPilot does. It flies a simple
closed loop: pitch hold (the first pitch it decodes, 2 degrees more from --step-at s), wings
level, a yaw damper and an airspeed hold on the throttle, with ArduPlane's default channels
(SERVO1 aileron, SERVO2 elevator, SERVO3 throttle, SERVO4 rudder; above 1500 us, the surfaces'
neutral, rolls right, pitches up, yaws right; the throttle opens from 1000 to 2000 us).

  ardupilot_json_fc.py [--sim 127.0.0.1:9002] [--rate 400] [--channels 16|32] [--print-every 40]
                       [--hostile] [--stop-after N] [--restart-at N]

Prints every --print-every-th decoded state as `STATE {json}` (the values as decoded, in
Python's shortest repr, which reads back to the same double) and a summary line of JSON at the
end. --hostile first sends what a simulator must refuse (a bad magic number, wrong sizes, a
zero frame rate, absurd PWM) between good frames. --restart-at N restarts at frame N as ArduPilot
does when it is restarted: from a new socket, its frame counter starting again.
"""

import argparse
import json
import math
import socket
import struct
import sys
import time

MAGIC_16 = 18458
MAGIC_32 = 29569
MANDATORY = ("timestamp", "imu", "position", "velocity")


def packet(rate, frame, pwm, channels, magic=None):
    magic = magic if magic is not None else (MAGIC_32 if channels == 32 else MAGIC_16)
    pwm = (list(pwm) + [0] * channels)[:channels]
    return struct.pack("<HHI%dH" % channels, magic, rate, frame, *pwm)


def decode(datagram):
    """The JSON states in one datagram (newline-separated)."""
    out = []
    for line in datagram.decode("utf-8").split("\n"):
        line = line.strip()
        if line:
            out.append(json.loads(line))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sim", default="127.0.0.1:9002")
    ap.add_argument("--rate", type=int, default=400)
    ap.add_argument("--channels", type=int, default=16, choices=[16, 32])
    ap.add_argument("--print-every", type=int, default=40)
    ap.add_argument("--step-at", type=float, default=5.0)
    ap.add_argument("--connect-timeout", type=float, default=30.0)
    ap.add_argument("--quiet-timeout", type=float, default=2.0)
    ap.add_argument("--hostile", action="store_true")
    ap.add_argument("--stop-after", type=int, default=0, help="stop answering after N frames")
    ap.add_argument("--restart-at", type=int, default=0,
                    help="at frame N, restart as ArduPilot does: a new socket (new port), the frame counter from 1")
    a = ap.parse_args()
    host, port = a.sim.rsplit(":", 1)
    sim = (host, int(port))
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))

    frame = 1
    pwm = [1500] * a.channels
    pwm[2] = 1500
    summary = {"frames": 0, "resends": 0, "states": 0, "duplicates": 0, "missing": [],
               "hostile_sent": 0, "first": None, "theta_ref_deg": None}

    def send(p):
        try:
            sock.sendto(p, sim)
        except OSError:
            pass

    # Until the backend answers, the first frame again every 0.2 s (ArduPilot: every 10 s).
    started = time.monotonic()
    send(packet(a.rate, frame, pwm, a.channels))
    summary["frames"] += 1
    sock.settimeout(0.2)
    first = None
    while first is None:
        try:
            data, _ = sock.recvfrom(65536)
            states = decode(data)
            if states:
                first = states[-1]
        except socket.timeout:
            if time.monotonic() - started > a.connect_timeout:
                print("no state from the physics backend at %s" % a.sim, file=sys.stderr)
                sys.exit(2)
            send(packet(a.rate, frame, pwm, a.channels))
            summary["resends"] += 1

    missing = [k for k in MANDATORY if k not in first]
    if "attitude" not in first and "quaternion" not in first:
        missing.append("attitude or quaternion")
    summary["missing"] = missing
    summary["first"] = first
    summary["fields"] = sorted(first.keys())

    theta_ref = None
    integ_theta = 0.0
    v_ref = None
    integ_v = 0.0
    last_ts = None
    dt = 1.0 / a.rate
    state = first
    # Printed at the end: a pipe that fills while the flight goes would stall the loop.
    printed = []
    sock.settimeout(a.quiet_timeout)
    while True:
        # The loop on the newest state.
        ts = state["timestamp"]
        if last_ts is not None and ts <= last_ts:
            summary["duplicates"] += 1
        else:
            last_ts = ts
            summary["states"] += 1
            if summary["states"] % a.print_every == 0:
                printed.append("STATE " + json.dumps(state))
            phi, theta, _ = state["attitude"]
            p, q, r = state["imu"]["gyro"]
            v = state.get("airspeed", 0.0)
            if theta_ref is None:
                theta_ref, v_ref = theta, v
                summary["theta_ref_deg"] = math.degrees(theta_ref)
            ref = theta_ref + (math.radians(2.0) if ts >= a.step_at else 0.0)
            e = ref - theta
            integ_theta += e * dt
            # 1500 us is the surfaces' trim; 375 us about 15 degrees of the Beaver's ailerons.
            pitch = 6.1 * e + 0.95 * integ_theta - 1.83 * q
            roll = 2.3 * (0.0 - phi) - 0.23 * p
            yaw = -1.9 * r
            ev = v_ref - v
            integ_v += ev * dt
            thr = 1.0 * ev + 0.2 * integ_v
            clip = lambda x, lo, hi: max(lo, min(hi, x))
            pwm[0] = int(round(1500 + 375 * clip(roll, -1, 1)))
            pwm[1] = int(round(1500 + 375 * clip(pitch, -1, 1)))
            pwm[2] = int(round(clip(1500 + 50 * thr, 1000, 2000)))
            pwm[3] = int(round(1500 + 375 * clip(yaw, -1, 1)))
            frame += 1
            if a.stop_after and frame > a.stop_after:
                break
            if a.restart_at and frame == a.restart_at and not summary.get("restarted"):
                sock.close()
                sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                sock.bind(("127.0.0.1", 0))
                sock.settimeout(a.quiet_timeout)
                frame = 1
                summary["restarted"] = True
            if a.hostile and frame == 100:
                good = packet(a.rate, frame, pwm, a.channels)
                bad = [
                    packet(a.rate, frame, pwm, a.channels, magic=0x1234),  # bad magic
                    good[:-3],  # cut short
                    good + b"\x00\x00",  # too long
                    good[:6],  # shorter than the header
                    packet(a.rate, frame, pwm, 16, magic=MAGIC_32),  # 32-channel magic, 16 channels
                    packet(0, frame, pwm, a.channels),  # zero rate
                    packet(a.rate, frame, [0] + pwm[1:], a.channels),  # an undriven (0 us) aileron
                    packet(a.rate, frame, [1500, 65535] + pwm[2:], a.channels),  # absurd elevator
                    b"",
                    b"\xff" * 3000,  # oversized
                ]
                for b in bad:
                    send(b)
                summary["hostile_sent"] = len(bad)
                send(good)
            else:
                send(packet(a.rate, frame, pwm, a.channels))
            summary["frames"] += 1
        try:
            data, _ = sock.recvfrom(65536)
        except socket.timeout:
            break
        states = decode(data)
        if not states:
            continue
        state = states[-1]
    summary["last_timestamp"] = last_ts
    for line in printed:
        print(line)
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
