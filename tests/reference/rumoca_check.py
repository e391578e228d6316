#!/usr/bin/env python3
"""Another Modelica compiler beside measbot's: tests/reference/vdp.mo (a forced Van der Pol
oscillator written as equations, with an algebraic variable and a parameter chain) simulated by
measbot-cli's equation compiler, by rumoca (a Modelica compiler from PyPI) and by scipy from the
same equations written by hand (DOP853, rtol 1e-12).

    pip install rumoca scipy numpy
    cargo build --release -p measbot-cli
    python3 tests/reference/rumoca_check.py

Not part of .ci/run (it needs rumoca and scipy). Prints each tool's largest error against scipy,
relative to the signal's range; exits 1 if measbot's is above 1e-9.
"""
import json, os, subprocess, sys
import numpy as np
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
CLI = os.environ.get("MEASBOT_CLI", os.path.join(HERE, "..", "..", "target", "release", "measbot-cli"))
MODEL = os.path.join(HERE, "vdp.mo")

mu, k = 1.5, 3.0
t = np.linspace(0, 10, 1001)
ref = solve_ivp(lambda tt, x: [x[1], mu * (1 - x[0] ** 2) * x[1] - x[0] + 0.1 * k * np.sin(tt)], (0, 10), [2, 0],
                t_eval=t, method="DOP853", rtol=1e-12, atol=1e-14).y
out = subprocess.run([CLI, "simulate", "--model", MODEL, "--output", "x,y", "--format", "json"], capture_output=True, text=True)
if out.returncode != 0:
    sys.exit(out.stderr)
mine = np.array([c["values"] for c in json.loads(out.stdout)["channels"]])
try:
    import rumoca
    r = rumoca.Session().loads(open(MODEL).read(), model="VdP").simulate(t=10.0, dt=0.01)
    theirs = np.array(r.to_numpy())
    rt = np.array(r.time)
except ImportError:
    theirs = None
worst = 0.0
for i, n in enumerate("xy"):
    span = np.ptp(ref[i])
    e_mine = np.max(np.abs(mine[i] - ref[i])) / span
    worst = max(worst, e_mine)
    line = f"{n}: measbot vs scipy {e_mine:.1e}"
    if theirs is not None:
        line += f", rumoca {rumoca.version()} (its defaults) vs scipy {np.max(np.abs(np.interp(t, rt, theirs[i]) - ref[i])) / span:.1e}"
    print(line)
sys.exit(0 if worst <= 1e-9 else 1)
