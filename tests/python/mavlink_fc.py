#!/usr/bin/env python3
"""A stand-in PX4-style flight computer on MAVLink 2, built on pymavlink.

It announces itself with HEARTBEATs, then answers every HIL_SENSOR with one
HIL_ACTUATOR_CONTROLS (lockstep flag set, the sensor's time_usec echoed), closing a simple
loop: pitch-attitude hold (PI plus pitch-rate damping) with a pitch step at --step-at seconds
of simulation time, wings level, and a yaw damper. Attitude comes from HIL_STATE_QUATERNION,
rates from HIL_SENSOR's gyros. It checks what it receives (all sensor groups flagged,
monotonic time, a 3-D GPS fix) and prints one JSON summary line when the simulator goes quiet.

  mavlink_fc.py udpin:127.0.0.1:14560 | tcp:127.0.0.1:4560 | /dev/pts/N [--baud 921600]
"""
import argparse
import json
import math
import os
import sys
import time

os.environ["MAVLINK20"] = "1"
from pymavlink import mavutil  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("url")
ap.add_argument("--baud", type=int, default=921600)
ap.add_argument("--drop-every", type=int, default=0, help="leave every Nth HIL_SENSOR unanswered")
ap.add_argument("--pitch-step-deg", type=float, default=2.0)
ap.add_argument("--step-at", type=float, default=5.0)
ap.add_argument("--idle-timeout", type=float, default=2.0)
a = ap.parse_args()

conn = None
deadline = time.time() + 15
while conn is None:
    try:
        conn = mavutil.mavlink_connection(a.url, baud=a.baud, source_system=1, source_component=1)
    except Exception as e:  # the simulator may not listen yet
        if time.time() > deadline:
            print(f"cannot open {a.url}: {e}", file=sys.stderr)
            sys.exit(2)
        time.sleep(0.2)


def heartbeat():
    conn.mav.heartbeat_send(
        mavutil.mavlink.MAV_TYPE_FIXED_WING,
        mavutil.mavlink.MAV_AUTOPILOT_PX4,
        mavutil.mavlink.MAV_MODE_FLAG_HIL_ENABLED | mavutil.mavlink.MAV_MODE_FLAG_SAFETY_ARMED,
        0,
        mavutil.mavlink.MAV_STATE_ACTIVE,
    )


count = {"HIL_SENSOR": 0, "HIL_GPS": 0, "HIL_STATE_QUATERNION": 0, "HEARTBEAT": 0}
bad_flags = non_monotonic = no_fix = dropped = answered = 0
phi = theta = 0.0
theta_ref = None
integral = 0.0
last_us = None
last_heard = None
last_hb = 0.0
first = {}
start = time.time()
clip = lambda v: max(-1.0, min(1.0, v))  # noqa: E731
# pymavlink prints connection notices (such as "EOF on TCP socket") on stdout: keep stdout for
# the summary alone.
summary_out = sys.stdout
sys.stdout = sys.stderr

while True:
    now = time.time()
    if now - last_hb > 1.0:
        heartbeat()
        last_hb = now
    try:
        m = conn.recv_match(type=list(count), blocking=True, timeout=0.2)
    except ConnectionResetError:
        # The simulator ended its run and closed the TCP connection while a message of ours
        # was still unread on its side: the kernel says so with a reset instead of an EOF.
        # Either way the session is over.
        break
    if m is None:
        if last_heard is not None and time.time() - last_heard > a.idle_timeout:
            break
        time.sleep(0.01)
        if last_heard is None and time.time() - start > 30:
            print("no simulator within 30 s", file=sys.stderr)
            sys.exit(3)
        continue
    last_heard = time.time()
    kind = m.get_type()
    count[kind] += 1
    if kind not in first:
        first[kind] = m.to_dict()
    if kind == "HIL_STATE_QUATERNION":
        w, x, y, z = m.attitude_quaternion
        phi = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
        theta = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    elif kind == "HIL_GPS":
        if m.fix_type != 3:
            no_fix += 1
    elif kind == "HIL_SENSOR":
        if m.fields_updated & 0x1FFF != 0x1FFF:
            bad_flags += 1
        dt = 0.0 if last_us is None else (m.time_usec - last_us) * 1e-6
        if last_us is not None and m.time_usec <= last_us:
            non_monotonic += 1
        last_us = m.time_usec
        if theta_ref is None:
            theta_ref = theta
        t = m.time_usec * 1e-6
        ref = theta_ref + (math.radians(a.pitch_step_deg) if t >= a.step_at else 0.0)
        e = ref - theta
        integral += e * dt
        # Controls: positive = roll right, pitch up, yaw right.
        pitch = 6.1 * e + 0.95 * integral - 1.83 * m.ygyro
        roll = 2.3 * (0.0 - phi) - 0.23 * m.xgyro
        yaw = -1.9 * m.zgyro
        if a.drop_every and count["HIL_SENSOR"] % a.drop_every == 0:
            dropped += 1
            continue
        controls = [clip(roll), clip(pitch), clip(yaw)] + [0.0] * 13
        conn.mav.hil_actuator_controls_send(
            m.time_usec,
            controls,
            mavutil.mavlink.MAV_MODE_FLAG_SAFETY_ARMED | mavutil.mavlink.MAV_MODE_FLAG_HIL_ENABLED,
            1,  # HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP
        )
        answered += 1

summary = {
    "sensors": count["HIL_SENSOR"],
    "gps": count["HIL_GPS"],
    "states": count["HIL_STATE_QUATERNION"],
    "heartbeats": count["HEARTBEAT"],
    "answered": answered,
    "dropped": dropped,
    "bad_flags": bad_flags,
    "non_monotonic": non_monotonic,
    "no_fix": no_fix,
    "theta_ref_deg": math.degrees(theta_ref or 0.0),
    "first": first,
}
print(json.dumps(summary), file=summary_out, flush=True)
sys.exit(0 if count["HIL_SENSOR"] > 0 and bad_flags == 0 and non_monotonic == 0 and no_fix == 0 else 1)
