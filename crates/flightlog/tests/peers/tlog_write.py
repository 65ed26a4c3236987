"""Writes a MAVLink telemetry log with pymavlink's own encoders, for the Rust reader's test.

    python3 tlog_write.py OUT.tlog MODE     (MODE: local, odometry or global)

Records alternate between MAVLink v1 and v2 frames (ODOMETRY, whose id is above 255, is
v2 only), each after an 8-byte big-endian time in µs; a ground station's HEARTBEAT
(system 255) is mixed in. Prints what it encoded, one line per message: the name, the
record time (µs), then the fields read (as float32 values where the message stores them).
"""
import math
import struct
import sys

from pymavlink.dialects.v10 import common as v1
from pymavlink.dialects.v20 import common as v2

path, mode = sys.argv[1], sys.argv[2]
m1 = v1.MAVLink(None, srcSystem=1, srcComponent=1)
m2 = v2.MAVLink(None, srcSystem=1, srcComponent=1)
gcs = v2.MAVLink(None, srcSystem=255, srcComponent=190)
f32 = lambda v: struct.unpack("<f", struct.pack("<f", v))[0]
t0 = 1_700_000_000_000_000
with open(path, "wb") as out:
    def put(t, buf):
        out.write(struct.pack(">Q", t) + bytes(buf))
    for k in range(50):
        t = t0 + k * 20_000
        mav, dia = (m1, v1) if k % 2 == 0 else (m2, v2)
        roll, pitch, yaw = 0.1 * math.sin(0.3 * k), -0.05 * k / 50, 3.0 - 0.02 * k
        put(t, gcs.heartbeat_encode(6, 8, 0, 0, 4, 3).pack(gcs))
        if mode == "local":
            x, y, z = 1.0 + 0.1 * k, -2.0, -10.0 - 0.05 * k
            put(t + 1, mav.local_position_ned_encode(k * 20, x, y, z, 0, 0, 0).pack(mav))
            print("POS\t%d\t%r\t%r\t%r" % (t + 1, f32(x), f32(y), f32(z)))
        elif mode == "global":
            lat, lon, rel = 473_977_420 + 10 * k, 85_455_940 - 7 * k, 10_000 + 50 * k
            put(t + 1, mav.global_position_int_encode(k * 20, lat, lon, 500_000, rel, 0, 0, 0, 0).pack(mav))
            print("FIX\t%d\t%r\t%r\t%r" % (t + 1, lat * 1e-7, lon * 1e-7, rel * 1e-3))
        if mode == "odometry":
            x, y, z = 3.0, 0.5 * k, -20.0
            cr, sr = math.cos(roll / 2), math.sin(roll / 2)
            q = [cr, sr, 0.0, 0.0]
            cov = [float("nan")] * 21
            put(t + 2, m2.odometry_encode(t, 1, 12, x, y, z, q, 0, 0, 0, 0, 0, 0, cov, cov, 0, 0, 0).pack(m2))
            print("ODO\t%d\t%r\t%r\t%r\t%r" % (t + 2, f32(x), f32(y), f32(z), f32(roll)))
        else:
            put(t + 3, mav.attitude_encode(k * 20, roll, pitch, yaw, 0, 0, 0).pack(mav))
            print("ATT\t%d\t%r\t%r\t%r" % (t + 3, f32(roll), f32(pitch), f32(yaw)))
