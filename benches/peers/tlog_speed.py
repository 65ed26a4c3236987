"""pymavlink reading a 100 MB MAVLink telemetry log, for the Rust reader's speed
comparison (docs/performance.md, "Telemetry logs").

    python3 benches/peers/tlog_speed.py [--mb 100]

The log is the records of the Rust bench (`cargo bench -p tetherlyap-flightlog --bench
dataflash -- tlog`): per 20 ms step a ground station's HEARTBEAT, a LOCAL_POSITION_NED and
an ATTITUDE, MAVLink v2, each after its 8-byte big-endian time, written with pymavlink's
encoders; the time is `mavutil.mavlink_connection(path).recv_match()` over all of it.
"""
import argparse
import os
import struct
import tempfile
import time

from pymavlink import mavutil
from pymavlink.dialects.v20 import common as v2

p = argparse.ArgumentParser()
p.add_argument("--mb", type=float, default=100.0)
a = p.parse_args()
veh = v2.MAVLink(None, srcSystem=1, srcComponent=1)
gcs = v2.MAVLink(None, srcSystem=255, srcComponent=1)
with tempfile.NamedTemporaryFile(suffix=".tlog", delete=False) as f:
    size, k = 0, 0
    while size < a.mb * 1e6:
        t = 1_700_000_000_000_000 + k * 20_000
        x = k * 0.01
        for buf in (
            gcs.heartbeat_encode(6, 8, 0, 0, 3, 3).pack(gcs),
            veh.local_position_ned_encode(k * 20, x, -2.0, -10.0, 0.1, 0.0, 0.0).pack(veh),
            veh.attitude_encode(k * 20, 0.01, -0.02, 1.5 + x * 1e-3, 0.0, 0.0, 0.0).pack(veh),
        ):
            rec = struct.pack(">Q", t) + bytes(buf)
            f.write(rec)
            size += len(rec)
        k += 1
    name = f.name
try:
    t0 = time.perf_counter()
    m = mavutil.mavlink_connection(name)
    n = 0
    while m.recv_match() is not None:
        n += 1
    wall = time.perf_counter() - t0
    print("bytes", size, "messages", n)
    print("wall_s %.2f" % wall)
finally:
    os.unlink(name)
