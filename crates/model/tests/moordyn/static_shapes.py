"""MoorDyn 2.7.2's static cable for each case on stdin (JSON list), as JSON on stdout.

Each case: unstretched length L (m), segments, weight per metre (N/m), EA (N), diameter
(m), gravity (m/s^2), our segment damping ratio and the top end (E, m; the winch at the
origin, the ground at z = 0).
MoorDyn puts the seabed at z = -depth: every z is shifted by `depth`. Its fluid density
is set negligible (the cable hangs in air: no buoyancy). Its seabed is given our ground's
contact: a critically damped 20 Hz spring per unit node mass (kbot, cbot are per unit of
the projected area D l). Our axial damping ratio zeta sets a segment's damper to
2 zeta sqrt(k m) = 2 zeta sqrt(EA w) (k = EA/l, m = w l, w the mass per metre); MoorDyn's
BA = -zeta_md gives zeta_md sqrt(EA w), so BA = -2 zeta is the same damper. The top end
is a coupled point held still; MoorDyn's initial-condition solve (dynamic relaxation) gives the static shape.
"""

import json
import math
import os
import sys
import tempfile

import moordyn

DEPTH = 500.0

TEMPLATE = """--------------------- MoorDyn Input File ------------------------------------
tetherlyap comparison: one cable from a fixed anchor to a coupled top end
----------------------- LINE TYPES ------------------------------------------
TypeName   Diam    Mass/m     EA      BA/-zeta  EI      Cd    Ca    CdAx   CaAx
(name)     (m)     (kg/m)     (N)     (N-s/-)   (N-m^2) (-)   (-)   (-)    (-)
cable      {d}     {mass}     {ea}    {ba}      0       1.2   0.0   0.008  0.0
---------------------- POINTS --------------------------------
ID    Attachment  X       Y     Z      Mass   Volume  CdA    Ca
(#)   (-)         (m)     (m)   (m)    (kg)   (m^3)   (m^2)  (-)
1     Fixed       0       0     {z0}   0      0       0      0
2     Coupled     {x}     {y}   {z}    0      0       0      0
---------------------- LINES --------------------------------------
ID    LineType   AttachA  AttachB  UnstrLen  NumSegs  Outputs
(#)   (name)     (#)      (#)      (m)       (-)      (-)
1     cable      1        2        {length}  {segments}  -
---------------------- OPTIONS -----------------------------------------
0             writeLog
{dtm}        dtM
{g}           g
{rho}         rho
{depth}       WtrDpth
{kbot}         kbot
{cbot}         cbot
1.0           dtIC
{tmax}        TmaxIC
1e-7          threshIC
------------------------- need this line -------------------------------------
"""


def seabed(case):
    """kbot (Pa/m) and cbot (Pa s/m) of our ground: m (2π·20)² and 2 m (2π·20) per node."""
    mass_per_area = case["weight"] / case["gravity"] / case["diameter"]
    omega = 2.0 * math.pi * 20.0
    return {"kbot": mass_per_area * omega**2, "cbot": 2.0 * mass_per_area * omega}


def write_input(case, folder, rho=1e-9):
    """MoorDyn's input file for `case` in `folder`, with fluid density `rho` (kg/m^3); the
    cable's mass is raised by the fluid it displaces so that its net weight is the given
    one. Returns the file's path."""
    top = case["top"]
    path = os.path.join(folder, "line.txt")
    displaced = rho * math.pi / 4.0 * case["diameter"] ** 2
    with open(path, "w") as f:
        f.write(TEMPLATE.format(
            d=case["diameter"], mass=case["weight"] / case["gravity"] + displaced,
            ea=case["ea"], ba=-2.0 * case["damping_ratio"], rho=rho, z0=-DEPTH, x=top[0],
            y=top[1], z=top[2] - DEPTH, length=case["length"], segments=case["segments"],
            g=case["gravity"], depth=DEPTH, tmax=case["tmax"], dtm=case.get("dtm", 5e-4),
            **seabed(case)))
    return path


def solve(case, folder):
    top = case["top"]
    system = moordyn.Create(write_input(case, folder))
    moordyn.Init(system, [top[0], top[1], top[2] - DEPTH], [0.0, 0.0, 0.0])
    force = moordyn.GetPointForce(moordyn.GetPoint(system, 2))
    line = moordyn.GetLine(system, 1)
    z = [moordyn.GetLineNodePos(line, i)[2] + DEPTH
         for i in range(moordyn.GetLineNumberNodes(line))]
    moordyn.Close(system)
    return {"force": list(force), "z": z}


def in_scratch(work):
    """`work(folder)` in a scratch folder, with file descriptor 1 sent to stderr: MoorDyn's
    library prints its progress there, and stdout is kept for the JSON."""
    sys.stdout.flush()
    saved = os.dup(1)
    os.dup2(2, 1)
    try:
        with tempfile.TemporaryDirectory() as folder:
            return work(folder)
    finally:
        os.dup2(saved, 1)


def main():
    cases = json.load(sys.stdin)
    results = in_scratch(lambda folder: [solve(c, folder) for c in cases])
    print(json.dumps(results))


if __name__ == "__main__":
    main()
