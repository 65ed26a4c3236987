"""MoorDyn 2.7.2's tension history at a cable's top end driven on a prescribed path.

stdin: one JSON case as for static_shapes.py plus "path" ("ramp": drawn out 10 m in 10 s on
a cosine profile; "oscillation": x = x0 + 2 (1 − cos 2π·0.5 t), both from rest), "t_end",
"dt" (the coupling step) and "every" (output every so many steps). Air density 1.225 for
the drag, with the cable's mass raised by the air it displaces so that its net weight is
the given one. stdout: [[t, |F|], ...], the force the line puts on the top end.
"""

import json
import math
import sys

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
    system = moordyn.Create(ss.write_input(case, folder, rho=1.225))
    shift = lambda p: [p[0], p[1], p[2] - ss.DEPTH]
    x, v = path_at(case["path"], top, 0.0)
    moordyn.Init(system, shift(x), v)
    point = moordyn.GetPoint(system, 2)
    t, dt, out = 0.0, case["dt"], []
    steps = int(round(case["t_end"] / dt))
    for i in range(1, steps + 1):
        # MoorDyn moves a coupled point over a step as r + v (t' - t) from the position and
        # velocity it is given: those at the step's start.
        x, v = path_at(case["path"], top, t)
        moordyn.Step(system, shift(x), v, t, dt)
        t = i * dt
        if i % case["every"] == 0:
            f = moordyn.GetPointForce(point)
            out.append([t, math.sqrt(sum(c * c for c in f))])
    moordyn.Close(system)
    return out


def main():
    case = json.load(sys.stdin)
    out = ss.in_scratch(lambda folder: run(case, folder))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
