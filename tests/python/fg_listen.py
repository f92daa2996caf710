#!/usr/bin/env python3
"""Receives FlightGear net_fdm datagrams on a UDP port and decodes them with flightgear-python's
own structs (fdm_v24 / fdm_v25, big-endian), as FlightGear would read them; prints one JSON
list of the decoded packets (the fields the tests compare), then exits.

  fg_listen.py PORT VERSION COUNT
"""
import json
import socket
import sys

from flightgear_python import fdm_v24, fdm_v25

port, version, count = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
struct = {24: fdm_v24, 25: fdm_v25}[version].fdm_struct
sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
sock.bind(("127.0.0.1", port))
sock.settimeout(20)
print("ready", flush=True)
keys = [
    "version", "lon_rad", "lat_rad", "alt_m", "agl_m", "phi_rad", "theta_rad", "psi_rad",
    "alpha_rad", "beta_rad", "vcas", "climb_rate_ft_per_s", "v_north_ft_per_s",
    "v_east_ft_per_s", "v_down_ft_per_s", "num_engines", "rpm", "elevator", "left_aileron",
    "right_aileron", "rudder", "visibility_m",
]
out = []
for _ in range(count):
    data, _ = sock.recvfrom(4096)
    p = struct.parse(data)
    d = {k: (list(p[k]) if k == "rpm" else p[k]) for k in keys}
    d["bytes"] = len(data)
    out.append(d)
print(json.dumps(out), flush=True)
