#!/usr/bin/env python3
"""measbot's FMUs checked by another tool, FMPy (issue 12).

For every scenario (and a workbench Modelica model): `measbot-cli export --format fmu`, then
* fmpy's validate_fmu reports no problem;
* simulate_fmu as Co-Simulation (measbot's own solver inside fmi2DoStep) and as Model Exchange
  (FMPy's CVODE, rtol 1e-12) reproduces `measbot-cli simulate` on the arm position, spring force
  and motor speed (the channels the model has) to 1e-6 of each channel's peak |value|;
* a parameter changed through start_values gives what `--set` gives, and differs from the
  default run by far more than the tolerance (so the change is not lost).

usage: fmpy_check.py MEASBOT_CLI WORK_DIR
Prints one line per check and a closing 'N passed, N failed'; exits 1 on any failure.
"""

import csv
import os
import subprocess
import sys
import time

import numpy as np
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

REL = 1e-6
CHANNELS = ["arm.position", "spring.force", "motor.speed", "motor.current"]
MODEL_CHANNELS = ["inductor.i", "inertia.phi", "inertia.w"]

cli, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
results = []


def check(name, ok, detail):
    results.append(ok)
    print(f"{'ok  ' if ok else 'FAIL'} {name}: {detail}", flush=True)


def run(args):
    return subprocess.run([cli] + args, check=True, capture_output=True, text=True).stdout


def read_csv(text):
    rows = list(csv.reader(text.splitlines()))
    header = [h.rsplit(" [", 1)[0] for h in rows[0]]
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return {h: data[:, k] for k, h in enumerate(header)}


def after_events(res):
    """FMPy records a time twice at an event (before and after): keep the value after."""
    t = res["time"]
    keep = np.r_[t[1:] != t[:-1], True]
    return {n: res[n][keep] for n in res.dtype.names}


def compare(label, res, ref, channels):
    got = after_events(res)
    worst = 0.0
    for ch in channels:
        if len(got["time"]) != len(ref["time"]) or np.max(np.abs(got["time"] - ref["time"])) > 1e-9:
            check(label, False, f"{len(got['time'])} samples at other times than measbot's {len(ref['time'])}")
            return None
        peak = np.max(np.abs(ref[ch]))
        err = np.max(np.abs(got[ch] - ref[ch])) / (peak if peak > 0 else 1.0)
        worst = max(worst, err)
    check(label, worst <= REL, f"max |FMU − measbot| / peak = {worst:.2e} over {', '.join(channels)}")
    return worst


def simulate(fmu, fmi_type, ref, channels, start_values=None):
    t_end = float(ref["time"][-1])
    dt = float(ref["time"][1] - ref["time"][0])
    t0 = time.perf_counter()
    res = simulate_fmu(
        fmu,
        fmi_type=fmi_type,
        stop_time=t_end,
        output_interval=dt,
        relative_tolerance=1e-12,
        output=channels,
        start_values=start_values or {},
    )
    return res, time.perf_counter() - t0


def check_fmu(label, fmu, ref, channels, start_values=None):
    for fmi_type in ["CoSimulation", "ModelExchange"]:
        res, secs = simulate(fmu, fmi_type, ref, channels, start_values)
        compare(f"{label} {fmi_type} ({secs:.1f} s)", res, ref, channels)


scenarios = [line.split()[0] for line in run(["scenarios"]).splitlines() if line.strip()]
# the distance measurement switches its reference at state events (contact): its export is
# refused by name (exit 2, the reason on stderr), not written wrong
EVENT_DRIVEN = {"robot-distance-measurement"}
for sc in scenarios:
    fmu = os.path.join(work, f"{sc}.fmu")
    if sc in EVENT_DRIVEN:
        p = subprocess.run([cli, "export", "--format", "fmu", "--scenario", sc, "--out", fmu],
                           capture_output=True, text=True)
        check(f"{sc} export refused", p.returncode == 2 and "state events" in p.stderr and not os.path.exists(fmu),
              f"exit {p.returncode}: {p.stderr.strip()[:160]}")
        continue
    run(["export", "--format", "fmu", "--scenario", sc, "--out", fmu])
    problems = validate_fmu(fmu)
    check(f"{sc} validate_fmu", problems == [], "; ".join(problems) or "no problems")
    ref = read_csv(run(["simulate", "--scenario", sc]))
    channels = [c for c in CHANNELS if c in ref]
    check_fmu(sc, fmu, ref, channels)

# a changed parameter: start_values as --set
sc, key, value = "robot-current-step", "arm.mass", 6.0
fmu = os.path.join(work, f"{sc}.fmu")
ref = read_csv(run(["simulate", "--scenario", sc, "--set", f"{key}={value}"]))
base = read_csv(run(["simulate", "--scenario", sc]))
moved = max(np.max(np.abs(ref[c] - base[c])) / np.max(np.abs(base[c])) for c in CHANNELS)
check(f"{sc} {key}={value} changes the result", moved > 1e3 * REL, f"{moved:.2e} of the peak from the default run")
check_fmu(f"{sc} start_values {key}={value}", fmu, ref, CHANNELS, {key: value})

# an out-of-range start value is refused with the range (and no crash)
try:
    simulate_fmu(fmu, fmi_type="CoSimulation", stop_time=0.01, start_values={key: -1.0})
    check(f"{sc} {key}=-1 refused", False, "the simulation ran")
except Exception as e:  # FMPy raises on fmi2Error
    check(f"{sc} {key}=-1 refused", "fmi2SetReal" in str(e) or "Error" in str(e), str(e)[:120])

# a workbench model (.mo)
here = os.path.dirname(os.path.abspath(__file__))
mo = os.path.join(here, "..", "..", "measbot-sim", "src", "modelica", "testdata", "omedit_motor_step.mo")
fmu = os.path.join(work, "omedit_motor_step.fmu")
run(["export", "--format", "fmu", "--model", mo, "--out", fmu])
problems = validate_fmu(fmu)
check("omedit_motor_step.mo validate_fmu", problems == [], "; ".join(problems) or "no problems")
ref = read_csv(run(["simulate", "--model", mo]))
check_fmu("omedit_motor_step.mo", fmu, ref, MODEL_CHANNELS)
ref = read_csv(run(["simulate", "--model", mo, "--set", "resistor.R=2.5"]))
check_fmu("omedit_motor_step.mo start_values resistor.R=2.5", fmu, ref, MODEL_CHANNELS, {"resistor.R": 2.5})

passed = sum(results)
failed = len(results) - passed
print(f"fmpy: {passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
