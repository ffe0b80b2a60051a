"""drillbond from Python, notebook style: each block is one cell. Run it from the repository root
after the build (README):

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/python_example.py [OUT_DIR]

It writes OUT_DIR (default results/python_example/) with four PNG figures, and prints what it
finds. Matplotlib (Debian python3-matplotlib) makes the plots; without it only the numbers print.
"""
import os
import sys

import numpy as np

import drillbond

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("results", "python_example")
os.makedirs(out, exist_ok=True)
try:
    import matplotlib

    matplotlib.use("Agg")  # files only, no display needed
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
    print("matplotlib not installed: numbers only")

# %% 1. Load the single-span contact model (docs/studies/single-span-contact.md) below buckling.
model = drillbond.load("models/single_span_contact.xml", set={"WOB": 150e3})
print(model)
print("outputs:", model.outputs)
print("WOB =", model.parameters["WOB"], model.parameter_units["WOB"])

# %% 2. Simulate 4 s and look at the contact point's motion and the wall force.
result = model.simulate(t_end=4.0)
print(result, "energy audit:", result.energy_max_relative_residual)
df = result.to_pandas()
print(df.describe().loc[["min", "max"], ["w_c", "F_c"]])
if plt:
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(8, 5))
    ax1.plot(result.time, result["w_c"] * 1e3)
    clearance = model.parameters["clearance"] * 1e3
    for c in (clearance, -clearance):
        ax1.axhline(c, color="grey", lw=0.8, ls="--")
    ax1.set_ylabel("w_c [mm]")
    ax2.plot(result.time, result["F_c"] / 1e3, color="C3")
    ax2.set_ylabel("F_c [kN]")
    ax2.set_xlabel("time [s]")
    fig.suptitle("Contact point displacement and wellbore force, WOB = 150 kN")
    fig.savefig(os.path.join(out, "time_history.png"), dpi=120)

# %% 3. Phase plane of the contact point.
if plt:
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(result["w_c"] * 1e3, result["v_c"], lw=0.6)
    ax.set_xlabel("w_c [mm]")
    ax.set_ylabel(f"v_c [{result.units['v_c']}]")
    ax.set_title("Phase plane at the contact point")
    fig.savefig(os.path.join(out, "phase_plane.png"), dpi=120)

# %% 4. Natural frequencies and critical speeds (1x and 3x rotary speed).
modes = model.modes(orders=[1, 3])
for row in modes:
    print(f"mode {row.mode}: {row.frequency_hz:8.3f} Hz  zeta {row.damping_ratio:.3f}  "
          f"critical 1x {row.critical_rpm_1x:7.1f} rpm  3x {row.critical_rpm_3x:7.1f} rpm")

# %% 5. A modes sweep over the weight on bit: mode 1 falls to zero at the Euler buckling load.
sweep = drillbond.sweep("models/single_span_contact.xml", ranges={"WOB": np.linspace(0, 400e3, 41)}, analysis="modes")
print(sweep[["WOB", "f1_hz", "kind1"]].iloc[::10])
if plt:
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for k in range(1, 4):
        ax.plot(sweep["WOB"] / 1e3, sweep[f"f{k}_hz"], marker=".", label=f"mode {k}")
    ax.set_xlabel("WOB [kN]")
    ax.set_ylabel("frequency [Hz]")
    ax.set_title("Natural frequencies vs weight on bit")
    ax.legend()
    fig.savefig(os.path.join(out, "frequencies_vs_wob.png"), dpi=120)

# %% 6. A simulate sweep: peak wall force and impact count vs WOB (threads; client=... for Dask).
peaks = drillbond.sweep("models/single_span_contact.xml", ranges={"WOB": np.linspace(100e3, 400e3, 13)},
                        analysis="simulate", metrics={"peak_force": "max_abs(F_c)", "impacts": "final(impacts)"})
print(peaks[["WOB", "peak_force", "impacts", "status"]])
if plt:
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(peaks["WOB"] / 1e3, peaks["peak_force"] / 1e3, marker="o")
    ax.set_xlabel("WOB [kN]")
    ax.set_ylabel("peak contact force [kN]")
    ax.set_title("Peak wellbore contact force over 10 s vs WOB")
    fig.savefig(os.path.join(out, "peak_force_vs_wob.png"), dpi=120)
    print("figures in", out)
