#!/usr/bin/env python3
"""Real MSL 4.0 example files, opened as they are, simulated by measbot-cli's equation compiler
and checked against the same drive train written by hand and solved by scipy (DOP853,
rtol 1e-12).

    pip install scipy numpy
    cargo build --release -p measbot-cli
    python3 tests/reference/msl_examples_check.py /path/to/ModelicaStandardLibrary   # a v4.0.0 checkout

Not part of .ci/run (it needs scipy and an MSL checkout, which is not part of this project);
prints the largest error of each channel relative to its range (max − min), and exits 1 above 1e-6.
"""
import io, json, os, subprocess, sys
import numpy as np
from scipy.integrate import solve_ivp

CLI = os.environ.get("MEASBOT_CLI", os.path.join(os.path.dirname(__file__), "..", "..", "target", "release", "measbot-cli"))


def simulate(msl, example, outputs):
    path = os.path.join(msl, "Modelica", *example.split(".")) + ".mo"
    out = subprocess.run([CLI, "simulate", "--model", path, "--output", ",".join(outputs), "--format", "json"],
                         capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"{example}: {out.stderr.strip()}")
    data = json.loads(out.stdout)
    return np.array(data["times"]), {c["name"]: np.array(c["values"]) for c in data["channels"]}, data["notes"]


def first(t):
    """Mechanics.Rotational.Examples.First: τ = 10·sin(2π·5·t) on J1 = 0.1 through a gear of 10
    to J2 = 2, a spring c = 1e4 to the load J3 = 2, a damper d = 10 from J2 to the housing.
    Reflected to J2: (J1·n² + J2)·φ2'' = n·τ − d·φ2' − c·(φ2 − φ3), J3·φ3'' = c·(φ2 − φ3);
    φ2(0) = 0, φ_rel(0) = 0, w3(0) = 0 (fixed), w2(0) = its start value 0."""
    J1, J2, J3, n, c, d = 0.1, 2.0, 2.0, 10.0, 1e4, 10.0
    def f(tt, x):
        p2, w2, p3, w3 = x
        tau = 10 * np.sin(2 * np.pi * 5 * tt)
        return [w2, (n * tau - d * w2 - c * (p2 - p3)) / (J1 * n * n + J2), w3, c * (p2 - p3) / J3]
    s = solve_ivp(f, (0, t[-1]), [0, 0, 0, 0], t_eval=t, method="DOP853", rtol=1e-12, atol=1e-14)
    return {"inertia2.w": s.y[1], "inertia3.w": s.y[3], "inertia1.w": n * s.y[1], "spring.tau": 1e4 * (s.y[2] - s.y[0])}


def oscillator(t):
    """Mechanics.Translational.Examples.Oscillator: two masses m = 1 of length L = 1 (s0 = −0.5,
    at rest, fixed), each on a spring c = 1e4 with s_rel0 = 1 to a frame at s0 = 1, forced by
    sin(2π·15.9155·t) (resonance); the second with a damper d = 10 across its spring."""
    w, c, m, d = 2 * np.pi * 15.9155, 1e4, 1.0, 10.0
    def f(tt, x):
        F = np.sin(w * tt)
        return [x[1], (F - c * x[0]) / m, x[3], (F - c * x[2] - d * x[3]) / m]
    s = solve_ivp(f, (0, t[-1]), [0, 0, 0, 0], t_eval=t, method="DOP853", rtol=1e-12, atol=1e-14)
    return {"mass1.s": -0.5 + s.y[0], "mass2.s": -0.5 + s.y[2], "mass1.v": s.y[1], "mass2.v": s.y[3]}


def main():
    msl = sys.argv[1] if len(sys.argv) > 1 else sys.exit(__doc__)
    worst = 0.0
    for example, reference, names in [
        ("Mechanics.Rotational.Examples.First", first, ["inertia1.w", "inertia2.w", "inertia3.w", "spring.tau"]),
        ("Mechanics.Translational.Examples.Oscillator", oscillator, ["mass1.s", "mass2.s", "mass1.v", "mass2.v"]),
    ]:
        t, got, notes = simulate(msl, example, names)
        ref = reference(t)
        for n in names:
            # relative to the range of the motion (the positions sit at −0.5 + a small x)
            span = max(np.max(ref[n]) - np.min(ref[n]), 1e-300)
            err = np.max(np.abs(got[n] - ref[n])) / span
            worst = max(worst, err)
            print(f"{example} {n}: max |error| / range = {err:.2e}")
        print("  notes:", "; ".join(notes))
    sys.exit(0 if worst <= 1e-6 else 1)


main()
