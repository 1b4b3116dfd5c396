#!/usr/bin/env python3
"""Fly the PythonVehicleSimulator export with PVS's own main loop beside hydrosim.

Usage:
    python3 scripts/pvs_side_by_side.py --pvs PVS_SRC [--hydrofit BIN]
        [--coefficients FILE] [--out DIR] [--dt S]

PVS_SRC is the `src` folder of a PythonVehicleSimulator checkout (the folder that holds
`python_vehicle_simulator`). Needs Python 3 and numpy; the test suite does not use it.

Two runs, both wholly submerged at 5 m and neutrally buoyant (ballast water making the
weight equal to the buoyancy, the centre of gravity 5 mm below the centre of buoyancy: roll
and pitch are stable), the analytic lift off in hydrosim (the export has only the file's
manoeuvring derivatives), the thrust at 20 N from rest:
- a straight run at rudder 0 for 120 s: the steady surge speed;
- a turning circle at rudder -10 degrees for 240 s: the steady turning diameter (the
  mean diameter of the last full turn's path) and speed.
Prints both simulators' numbers and their differences, and writes the trajectories.
"""

import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

SCENARIO = """name = "{name}"
description = "PVS side by side: submerged, no restoring, no analytic lift"
duration_s = {duration}
output_rate_hz = 10.0
damping = "cfd"
coefficients = "{coefficients}"
restoring = "quadrature"
integrator = "rk4"
step_s = {step}

[lift]
body_lift = "off"
rudder_effective_angle = false

[initial]
position_m = [0.0, 0.0, 5.0]
ballast_l = {ballast_l}

[[event]]
t_s = 0.0
action = "thrust"
value = 20.0

[[event]]
t_s = 0.0
action = "rudder"
value = {rudder}
"""


def steady_circle(x, y, heading):
    """Diameter of the last full turn: twice the mean distance from the centre of its points.
    None when the heading has not turned 720 degrees (two full turns)."""
    turned = np.unwrap(heading)
    total = abs(turned[-1] - turned[0])
    if total < 4 * math.pi:
        return None
    last = np.abs(turned - turned[-1]) <= 2 * math.pi
    xs, ys = x[last], y[last]
    # Least-squares circle (Kasa): x^2 + y^2 = 2 a x + 2 b y + c.
    a = np.column_stack([2 * xs, 2 * ys, np.ones_like(xs)])
    sol, *_ = np.linalg.lstsq(a, xs ** 2 + ys ** 2, rcond=None)
    r = math.sqrt(sol[2] + sol[0] ** 2 + sol[1] ** 2)
    return 2 * r


def hydrosim(args, name, rudder, duration, tmp):
    exported = os.path.join(tmp, name + ".toml")
    coeffs = os.path.abspath(args.coefficients)
    with open(exported, "w") as f:
        f.write(SCENARIO.format(name=name, duration=duration, coefficients=coeffs,
                                step=args.hydrosim_step, rudder=rudder,
                                ballast_l=repr(args.ballast_l)))
    out = os.path.join(args.out, name + "-hydrosim.csv")
    subprocess.run([args.hydrofit, "simulate", exported, "-o", out], check=True,
                   stdout=subprocess.DEVNULL)
    rows = list(csv.DictReader(open(out)))
    col = lambda k: np.array([float(r[k]) for r in rows])
    return col("t_s"), col("x_m"), col("y_m"), np.radians(col("yaw_deg")), col("u_mps"), col("v_mps")


def pvs(args, name, rudder, duration, tmp):
    module = os.path.join(tmp, "hydrofit_" + name.replace("-", "_") + ".py")
    subprocess.run([args.hydrofit, "export", "--to", "pvs", "--rudder", str(rudder),
                    "--ballast-l", repr(args.ballast_l), args.coefficients, "-o", module],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    sys.path.insert(0, tmp)
    sys.path.insert(0, args.pvs)
    mod = __import__(os.path.basename(module)[:-3])
    from python_vehicle_simulator.lib.mainLoop import simulate
    vehicle = mod.HydrofitRobot("stepInput", thrust_n=20.0, restoring=True)
    print("%s: PVS vehicle weight %.4f N, buoyancy %.4f N" % (
        name, mod.MASS * mod.GRAVITY, mod.DENSITY * mod.GRAVITY * mod.VOLUME))
    n = int(round(duration / args.dt))
    t, data = simulate(n, args.dt, vehicle)
    t = t[:, 0]
    eta, nu = data[:, 0:6], data[:, 6:12]
    with open(os.path.join(args.out, name + "-pvs.csv"), "w") as f:
        f.write("t_s,x_m,y_m,yaw_rad,u_mps,v_mps\n")
        for k in range(0, len(t), max(1, int(round(0.1 / args.dt)))):
            f.write("%g,%g,%g,%g,%g,%g\n" % (t[k], eta[k, 0], eta[k, 1], eta[k, 5], nu[k, 0], nu[k, 1]))
    return t, eta[:, 0], eta[:, 1], eta[:, 5], nu[:, 0], nu[:, 1]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--pvs", required=True)
    p.add_argument("--hydrofit", default=os.path.join(ROOT, "target", "release", "hydrofit"))
    p.add_argument("--coefficients", default=os.path.join(ROOT, "coefficients", "example.json"))
    p.add_argument("--out", default=os.path.join(ROOT, "reports", "pvs"))
    p.add_argument("--dt", type=float, default=0.02, help="PVS sample time, s")
    p.add_argument("--hydrosim-step", type=float, default=0.005, help="hydrosim RK4 step, s")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    # Neutral buoyancy: the water that makes the robot's weight its buoyancy wholly submerged
    # (the export with an empty tank gives the mass, the volume and the density).
    with tempfile.TemporaryDirectory() as tmp:
        probe = os.path.join(tmp, "hydrofit_probe.py")
        subprocess.run([args.hydrofit, "export", "--to", "pvs", args.coefficients, "-o", probe],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        sys.path.insert(0, tmp)
        m = __import__("hydrofit_probe")
        args.ballast_l = (m.DENSITY * m.VOLUME - m.MASS) / m.DENSITY * 1e3
        sys.path.remove(tmp)
    print("ballast water for neutral buoyancy: %.6f L" % args.ballast_l)
    with tempfile.TemporaryDirectory() as tmp:
        results = []
        for name, rudder, duration in [("straight", 0.0, 120.0), ("turn-10", -10.0, 240.0)]:
            h = hydrosim(args, name, rudder, duration, tmp)
            v = pvs(args, name, rudder, duration, tmp)
            for who, (t, x, y, psi, u, vv) in [("hydrosim", h), ("pvs", v)]:
                speed = math.hypot(u[-1], vv[-1])
                d = steady_circle(x, y, psi) if rudder != 0 else None
                results.append((name, who, speed, d))
        print("run        simulator  speed (m/s)  turning diameter (m)")
        for name, who, speed, d in results:
            print("%-10s %-10s %11.4f  %s" % (name, who, speed, "-" if d is None else "%.3f" % d))
        for name in ["straight", "turn-10"]:
            (_, _, sh, dh), (_, _, sp, dp) = [r for r in results if r[0] == name]
            line = "%s: speed differs by %+.2f %%" % (name, 100 * (sp - sh) / sh)
            if dh and dp:
                line += ", turning diameter by %+.2f %%" % (100 * (dp - dh) / dh)
            print(line)


if __name__ == "__main__":
    main()
