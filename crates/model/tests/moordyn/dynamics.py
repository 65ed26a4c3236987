"""MoorDyn 2.7.2's tension history at a cable's top end driven on a prescribed path.

stdin: one JSON case as for static_shapes.py plus "path" ("ramp": drawn out 10 m in 10 s on
a cosine profile; "oscillation": x = x0 + 2 (1 − cos 2π·0.5 t), both from rest), "t_end",
"dt" (the coupling step) and "every" (output every so many steps). Air density 1.225 for
the drag, with the cable's mass raised by the air it displaces so that its net weight is
the given one. stdout: [[t, |F|], ...], the force the line puts on the top end.
"""

import json
import math
import os
import sys
import tempfile

import moordyn

import static_shapes as ss


def path_at(kind, top, t):
    if kind == "oscillation":
        w = 2.0 * math.pi * 0.5
        return [top[0] + 2.0 * (1.0 - math.cos(w * t)), top[1], top[2]], [2.0 * w * math.sin(w * t), 0.0, 0.0]
    u = min(t / 10.0, 1.0)
    v = 5.0 * math.pi / 10.0 * math.sin(math.pi * u) if t < 10.0 else 0.0
    return [top[0] + 5.0 * (1.0 - math.cos(math.pi * u)), top[1], top[2]], [v, 0.0, 0.0]


def run(case, folder):
    top = case["top"]
    path = os.path.join(folder, "line.txt")
    displaced = 1.225 * math.pi / 4.0 * case["diameter"] ** 2
    text = ss.TEMPLATE.format(
        d=case["diameter"], mass=case["weight"] / case["gravity"] + displaced, ea=case["ea"],
        z0=-ss.DEPTH, x=top[0], y=top[1], z=top[2] - ss.DEPTH, length=case["length"],
        segments=case["segments"], g=case["gravity"], depth=ss.DEPTH, tmax=case["tmax"],
        **ss.seabed(case))
    with open(path, "w") as f:
        f.write(text.replace("1e-9          rho", "1.225         rho"))
    system = moordyn.Create(path)
    shift = lambda p: [p[0], p[1], p[2] - ss.DEPTH]
    x, v = path_at(case["path"], top, 0.0)
    moordyn.Init(system, shift(x), v)
    point = moordyn.GetPoint(system, 2)
    t, dt, out = 0.0, case["dt"], []
    steps = int(round(case["t_end"] / dt))
    for i in range(1, steps + 1):
        x, v = path_at(case["path"], top, i * dt)
        moordyn.Step(system, shift(x), v, t, dt)
        t = i * dt
        if i % case["every"] == 0:
            f = moordyn.GetPointForce(point)
            out.append([t, math.sqrt(sum(c * c for c in f))])
    moordyn.Close(system)
    return out


def main():
    case = json.load(sys.stdin)
    sys.stdout.flush()
    saved = os.dup(1)
    os.dup2(2, 1)
    try:
        with tempfile.TemporaryDirectory() as folder:
            out = run(case, folder)
    finally:
        os.dup2(saved, 1)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
