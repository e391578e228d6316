#!/usr/bin/env python3
"""Independent check of measbot-cli against hand-written equations solved by scipy (DOP853,
rtol 1e-13): the robot (linear spring, tan spring, PI controller) and the saturating inductor.

    pip install scipy numpy
    cargo build --release -p measbot-cli
    python3 tests/reference/scipy_check.py

Not part of .ci/run (it needs scipy); prints the largest relative error of each channel.
"""
import io, os, subprocess, sys
import numpy as np
from scipy.integrate import solve_ivp

CLI = os.environ.get("MEASBOT_CLI", os.path.join(os.path.dirname(__file__), "..", "..", "target", "release", "measbot-cli"))
k, Jm, bm, R, L = 0.056, 3.88e-5, 3e-5, 1.15, 3.39e-3
J1 = 0.5 * 2700 * np.pi * 0.01**4 * 0.01
J2 = 0.5 * 2700 * np.pi * 0.04**4 * 0.015
b1, b2, r1, r2, kb = 2e-5, 5e-5, 0.01, 0.04, 200 / (0.004 * 0.75)
Js = 5.2e-5 * (0.45359 / 16 * 9.81) * 0.0254 / 0.0254
n = 2 * np.pi / 0.0254
ka, m, ba, g, w = 75e3, 5.5, 25, 9.81, 0.0012
kp, ki, umax = L * 2000, R * 2000, 60


def cli(scenario, dt):
    out = subprocess.run([CLI, "simulate", "--scenario", scenario, "--dt", str(dt)], capture_output=True, text=True, check=True).stdout
    return np.genfromtxt(io.StringIO(out), delimiter=",", names=True, deletechars="")


def solve(f, y0, t_step, t_end, ts):
    s1 = solve_ivp(f, (0, t_step), y0, method="DOP853", rtol=1e-13, atol=1e-15, dense_output=True)
    s2 = solve_ivp(f, (t_step, t_end), s1.y[:, -1], method="DOP853", rtol=1e-13, atol=1e-15, dense_output=True)
    return np.array([s1.sol(t) if t <= t_step else s2.sol(t) for t in ts])


def report(name, got, ref):
    err = np.max(np.abs(got - ref)) / np.max(np.abs(ref))
    print(f"  {name:<14} max |error| / max |value| = {err:.2e}")
    return err


def robot(scen):
    def f(t, y):
        pm, wm, pl, wl, x, v, i, z = y
        iref = 3.9 if t >= 2 else 0.0
        fb = kb * (r1 * pm - r2 * pl)
        d = pl / n - x
        fs = w * ka / np.pi * np.tan(np.pi * d / w) if scen == "robot-nonlinear-spring" else ka * d
        di = dz = 0.0
        cur = iref
        if scen == "robot-current-controller":
            e = iref - i
            uv = kp * e + ki * z
            u = min(max(uv, -umax), umax)
            dz = e + (u - uv) / kp
            di = (u - R * i - k * wm) / L
            cur = i
        return [wm, (k * cur - (bm + b1) * wm - r1 * fb) / (Jm + J1), wl, (r2 * fb - b2 * wl - fs / n) / (J2 + Js), v, (fs - ba * v - m * g) / m, di, dz]

    ts = np.arange(0, 10 + 1e-9, 0.01)
    y = solve(f, [0.0] * 8, 2.0, 10.0, ts)
    d = cli(scen, 0.01)
    dd = y[:, 2] / n - y[:, 4]
    fs = w * ka / np.pi * np.tan(np.pi * dd / w) if scen == "robot-nonlinear-spring" else ka * dd
    print(scen)
    return max(report("arm.position", d["arm.position"], y[:, 4]), report("arm.velocity", d["arm.velocity"], y[:, 5]),
               report("motor.speed", d["motor.speed"], y[:, 1]), report("spring.force", d["spring.force"], fs),
               report("belt.force", d["belt.force"], kb * (r1 * y[:, 0] - r2 * y[:, 2])))


def inductor():
    u = 4.485

    def f(t, y):
        i, om = y
        lv = 3.39e-3 / (1 + i * i)
        return [((u if t >= 0.01 else 0) - R * i - k * om) / lv, (k * i - bm * om) / Jm]

    ts = np.arange(0, 0.1 + 1e-12, 1e-4)
    y = solve(f, [0.0, 0.0], 0.01, 0.1, ts)
    d = cli("motor-nonlinear-inductor", 1e-4)
    print("motor-nonlinear-inductor")
    return max(report("motor.current", d["motor.current"], y[:, 0]), report("motor.speed", d["motor.speed"], y[:, 1]))


worst = max([robot(s) for s in ("robot-current-step", "robot-nonlinear-spring", "robot-current-controller")] + [inductor()])
print(f"worst: {worst:.2e}")
sys.exit(0 if worst < 1e-6 else 1)
