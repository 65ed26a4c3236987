"""pymavlink's DFReader reading a large DataFlash log, for the Rust reader's speed
comparison (docs/performance.md, "DataFlash logs").

    python3 benches/peers/dfreader_speed.py [--mb 100] [--log ../shared/data/dataflash/test.BIN]

The large log is test.BIN's whole records (its cut last record left out) repeated to
`--mb` megabytes, written to a temporary file; the time is DFReader's `recv_msg` over all
of it (its Python path, every record unpacked), as `wall_s`, with the message count.
The Rust side: `cargo bench -p tetherlyap-flightlog --bench dataflash`.
"""
import argparse
import os
import tempfile
import time

from pymavlink import DFReader

p = argparse.ArgumentParser()
p.add_argument("--mb", type=float, default=100.0)
p.add_argument("--log", default=os.path.join(os.path.dirname(__file__), "../../../shared/data/dataflash/test.BIN"))
a = p.parse_args()
data = open(a.log, "rb").read()[:65512]
reps = int(a.mb * 1e6 / len(data)) + 1
with tempfile.NamedTemporaryFile(suffix=".bin", delete=False) as f:
    for _ in range(reps):
        f.write(data)
    name = f.name
try:
    t0 = time.perf_counter()
    log = DFReader.DFReader_binary(name, zero_time_base=True)
    n = 0
    while log.recv_msg() is not None:
        n += 1
    wall = time.perf_counter() - t0
    print("bytes", reps * len(data), "messages", n)
    print("wall_s %.2f" % wall)
finally:
    os.unlink(name)
