"""Dumps a DataFlash log as pymavlink's DFReader reads it, for the Rust reader's test.

    python3 dfreader_dump.py LOG.bin > dump.txt

One line per message, in file order: the type name, then each field as `i:` (integer),
`f:` (float, Python's repr), `s:` (characters, repr-escaped) or `a:` (int16 array), tab
separated. The last line is `end <offset>`: where DFReader stopped.
"""
import sys

from pymavlink import DFReader


def show(v):
    if isinstance(v, bool):
        return "i:%d" % int(v)
    if isinstance(v, int):
        return "i:%d" % v
    if isinstance(v, float):
        return "f:" + repr(v)
    if isinstance(v, str):
        return "s:" + v.encode("unicode_escape").decode("ascii")
    if isinstance(v, bytes):
        return "s:" + v.decode("latin-1").encode("unicode_escape").decode("ascii")
    return "a:" + ",".join(str(x) for x in v)


log = DFReader.DFReader_binary(sys.argv[1], zero_time_base=True)
out = sys.stdout
while True:
    m = log.recv_msg()
    if m is None:
        break
    f = m.fmt
    vals = [show(m.__getattr__(c)) for c in f.columns]
    out.write(f.name + "\t" + "\t".join(vals) + "\n")
out.write("end %d\n" % log.offset)
