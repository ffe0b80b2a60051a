#!/usr/bin/env python3
"""Markdown tables (ratios first) from drillbond_bench JSON output and the SciPy result.

  ./drillbond_bench --benchmark_out=bench.json --benchmark_out_format=json
  python3 bench/scripts/summarize.py bench.json [scipy_contact.json]
"""
import json
import sys


def load(path):
    with open(path) as f:
        return {b["name"].replace("/iterations:1", ""): b for b in json.load(f)["benchmarks"]}


def t(b, unit="ns"):  # CPU time of one iteration in `unit`
    scale = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}
    return b["cpu_time"] * scale[b["time_unit"]] / scale[unit]


def main():
    B = load(sys.argv[1])
    scipy = json.load(open(sys.argv[2])) if len(sys.argv) > 2 else None
    print("## RHS evaluation (CPU ns per f(t,x))\n")
    print("| model | ratio framework/hand | framework ns | hand ns | allocs/eval |")
    print("|---|---|---|---|---|")
    for model, fw, hand in [("contact5 (11 states)", "Rhs/contact5/framework", "Rhs/contact5/hand"),
                            ("contact5, raw elements + ExpressionLaw", "Rhs/contact5/framework_raw_expressionlaw", "Rhs/contact5/hand"),
                            ("modal50x3 (103 states)", "Rhs/modal50x3/framework", "Rhs/modal50x3/hand"),
                            ("chain 1000 masses (2000 states)", "Rhs/chain/framework/1000", "Rhs/chain/hand/1000")]:
        if fw in B and hand in B:
            print(f"| {model} | **{t(B[fw]) / t(B[hand]):.2f}x** | {t(B[fw]):.1f} | {t(B[hand]):.1f} | {B[fw].get('allocs_per_eval', 0):.0f} |")
    print("\n## Allocations per integrator step (after set-up)\n")
    print("| method | allocs/step | allocs/RHS | set-up allocs |")
    print("|---|---|---|---|")
    for k, b in B.items():
        if k.startswith("AllocStep/"):
            print(f"| {k.split('/')[1]} | {b['allocs_per_step']:.2f} | {b['allocs_per_rhs']:.2f} | {b['allocs_setup']:.0f} |")
    print("\n## Whole runs, contact model, 100 s, output 1 ms (CPU s)\n")
    print("| run | ratio | CPU s | steps | RHS | events |")
    print("|---|---|---|---|---|---|")
    pairs = [("Run/rk-merson/framework/events", "Run/rk-merson/hand_simbody/events"),
             ("Run/rk-merson/framework/no_events", "Run/rk-merson/hand_simbody/no_events"),
             ("Run/rk-merson/framework/events+audit", "Run/rk-merson/hand_simbody/events"),
             ("Run/dopri5/framework/no_events", "Run/dopri5/hand_odeint/no_events"),
             ("Run/dopri5/framework/events", "Run/dopri5/hand_odeint/no_events")]
    for fw, ref in pairs:
        if fw in B and ref in B:
            b = B[fw]
            print(f"| {fw} vs {ref} | **{t(b, 's') / t(B[ref], 's'):.2f}x** | {t(b, 's'):.3f} | {b['steps']:.0f} | {b['rhs']:.0f} | {b['events']:.0f} |")
    for ref in ["Run/rk-merson/hand_simbody/events", "Run/rk-merson/hand_simbody/no_events", "Run/dopri5/hand_odeint/no_events"]:
        if ref in B:
            b = B[ref]
            print(f"| {ref} (reference) | 1 | {t(b, 's'):.3f} | {b['steps']:.0f} | {b['rhs']:.0f} | {b['events']:.0f} |")
    if scipy and "Run/dopri5/framework/events" in B:
        print(f"\nSciPy RK45: {scipy['wall_seconds']:.1f} s wall, {scipy['rhs_evaluations']} RHS; "
              f"framework dopri5 (events) is **{scipy['wall_seconds'] / t(B['Run/dopri5/framework/events'], 's'):.0f}x** faster, "
              f"rk-merson (events) **{scipy['wall_seconds'] / t(B['Run/rk-merson/framework/events'], 's'):.0f}x**.")
    e = B.get("Ensemble/dopri5/contact5")
    if e:
        print(f"\n## Whole runs over an ensemble of {e['members']:.0f} initial amplitudes, dopri5, 100 s each (CPU ms, mean)\n")
        print("| contender | ratio to hand odeint | CPU ms per run | mean steps (+- s.e.) |")
        print("|---|---|---|---|")
        print(f"| generated f, sim/'s driver | **{e['codegen_over_hand']:.3f}x** | {e['codegen_ms']:.1f} +- {e['codegen_ms_sem']:.1f} | "
              f"{e['codegen_steps']:.0f} +- {e['codegen_steps_sem']:.0f} |")
        print(f"| interpreter, sim/'s driver | **{e['framework_over_hand']:.3f}x** | {e['framework_ms']:.1f} | "
              f"{e['framework_steps']:.0f} +- {e['framework_steps_sem']:.0f} |")
        print(f"| hand f, sim/'s driver (odeint's steps exactly) | {e['driver_on_hand_over_hand']:.3f}x | {e['driver_on_hand_ms']:.1f} | = hand |")
        print(f"| hand f, odeint `integrate_times` (reference) | 1 | {e['hand_ms']:.1f} +- {e['hand_ms_sem']:.1f} | "
              f"{e['hand_steps']:.0f} +- {e['hand_steps_sem']:.0f} |")
    d = B.get("Divergence/dopri5/contact5")
    if d:
        print(f"\nHand and generated trajectories part (|w| difference > 1e-3 c) at t = {d['t_split']:.3f} s; over the first half of that "
              f"{d['steps_hand_before']:.0f} against {d['steps_codegen_before']:.0f} steps, w within {d['max_w_diff_before']:.2e} m.")
    print("\n## Integrator catalog, contact model, 1 s, accuracy 1e-6\n")
    print("| method | events | CPU ms | steps | RHS | failed | located events | max abs err w [m] | completed |")
    print("|---|---|---|---|---|---|---|---|---|")
    for k, b in B.items():
        if k.startswith("Catalog/"):
            m, ev = k.split("/")[1:3]
            print(f"| {m} | {ev} | {t(b, 'ms'):.1f} | {b['steps']:.0f} | {b['rhs']:.0f} | {b['failed']:.0f} | {b['events']:.0f} | "
                  f"{b['max_err_w']:.2e} | {'yes' if b['completed'] else 'no (t=%.3g s)' % b['t_stop']} |")
    print("\n## Build and RHS vs size (chains)\n")
    print("| elements | build ms | graph us/elem | compile us/elem | RHS ns/elem (framework) | RHS framework/hand |")
    print("|---|---|---|---|---|---|")
    for k, b in B.items():
        if k.startswith("Build/chain/"):
            n = k.split("/")[-1]
            fw, hd = B.get(f"ChainRhs/framework/{n}"), B.get(f"ChainRhs/hand/{n}")
            rhs = f"{fw['ns_per_element'] * 1e9:.2f}" if fw else "-"
            ratio = f"{t(fw) / t(hd):.1f}x" if fw and hd else "-"
            print(f"| {b['elements']:.0f} | {t(b, 'ms'):.2f} | {b['graph_us_per_element']:.2f} | {b['compile_us_per_element']:.2f} | {rhs} | {ratio} |")


if __name__ == "__main__":
    main()
