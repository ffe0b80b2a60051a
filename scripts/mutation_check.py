#!/usr/bin/env python3
"""Mutation check: does the test suite notice a wrong sign, factor or exponent in the physics?

Applies each mutation of a list (default tests/mutation/mutations.txt) to the source file, rebuilds
incrementally in a build folder with tests (default build/; ccache when configured), runs the test
suites that link the mutated library (the ones named in the entry's 'tests:' first, the rest only
while every suite passes) and reports each mutation as killed (a suite failed or timed out),
survived (every suite passed) or build error (the mutant does not compile; not counted). The file
is restored after every mutant, also on Ctrl-C or SIGTERM; a backup under BUILD/mutation-backup
lets the next run restore it if this one was killed hard. Don't edit or build the tree meanwhile.

Usage: scripts/mutation_check.py [--list FILE] [--build DIR] [--match TEXT] [--timeout S] [--jobs N]
Developer tool, not part of CI (a full run takes about an hour on 2 cores). See docs/reliability.md.
Standard library only.
"""
import argparse
import fnmatch
import glob
import os
import shutil
import signal
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Test executables (by glob under BUILD/build/tests) that link each library, i.e. can see a
# mutation in it. The CLI-level suites (app, reliability, plot) are left out: they need the whole
# program rebuilt per mutant.
SUITES = {
    "compiler": ["graph/graph_tests", "xml/codegen_tests", "xml/xml_tests", "sim/sim_tests", "components/component_*_tests"],
    "components": ["components/component_*_tests", "xml/xml_tests"],
    "graph": ["graph/graph_tests", "components/component_*_tests", "sim/sim_tests", "xml/xml_tests"],
    "sim": ["sim/sim_tests", "sim/sim_alloc_tests", "components/component_multi_span_xml_tests", "xml/xml_tests"],
}


class Interrupted(Exception):
    pass


def on_signal(signum, _frame):
    raise Interrupted(signal.Signals(signum).name)


def parse_list(path):
    """Blocks of 'key: value' lines separated by blank lines; keys file, find, replace, why, tests."""
    mutations, block, line_no = [], {}, 0
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    for raw in lines + [""]:
        line_no += 1
        if raw.startswith("#"):
            continue
        if not raw.strip():
            if block:
                for key in ("file", "find", "replace", "why"):
                    if key not in block:
                        sys.exit(f"{path}:{block['line']}: mutation without '{key}:'")
                mutations.append(block)
                block = {}
            continue
        key, sep, value = raw.partition(": ")
        if not sep or key not in ("file", "find", "replace", "why", "tests"):
            sys.exit(f"{path}:{line_no}: expected 'file|find|replace|why|tests: VALUE', got: {raw}")
        if not block:
            block["line"] = line_no
        block[key] = value
    return mutations


def restore_backup(backup):
    """Puts back a file left mutated by a run that was killed before it could restore it."""
    meta = os.path.join(backup, "path")
    if os.path.exists(meta):
        path = open(meta, encoding="utf-8").read()
        shutil.copyfile(os.path.join(backup, "original"), path)
        os.remove(meta)
        print(f"restored {path} left mutated by an earlier run", flush=True)


def run(cmd, timeout, log):
    """Runs cmd in its own process group; returns (exit code or 'timeout', output). Kills the group on exit."""
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
        code = proc.returncode
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, _ = proc.communicate()
        code = "timeout"
    except BaseException:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        raise
    text = out.decode(errors="replace")
    if log:
        with open(log, "a", encoding="utf-8") as f:
            f.write(f"$ {' '.join(cmd)}\n{text}\n")
    return code, text


def all_targets(build):
    out = subprocess.run(["cmake", "--build", build, "--target", "help"], capture_output=True, text=True).stdout
    names = []
    for line in out.splitlines():
        name = line.strip().lstrip(".").strip().split(":")[0].split(" ")[0]
        if name:
            names.append(name)
    return names


def suites_for(build, library, hint, targets):
    """Test executables (target names) for a library, the hinted ones first."""
    names = []
    for pattern in SUITES[library]:
        names += [t for t in sorted(targets) if fnmatch.fnmatch(t, os.path.basename(pattern)) and t not in names]
    first = [n for n in hint if n in names]
    return first + [n for n in names if n not in first]


def executable(build, name):
    hits = glob.glob(os.path.join(build, "tests", "*", name))
    return hits[0]


def build_targets(build, targets, jobs, log):
    return run(["cmake", "--build", build, "-j", str(jobs), "--target", *targets], 3600, log)


def test_suites(build, names, jobs, timeout, log):
    """Builds and runs suites in order; returns (failed suite or None, detail, build_failed)."""
    for name in names:
        code, text = build_targets(build, [name], jobs, log)
        if code != 0:
            return name, "build failed", True
        code, text = run([executable(build, name), "--gtest_brief=1"], timeout, log)
        if code != 0:
            failed = [l.split("]", 1)[1].strip().split(" ")[0] for l in text.splitlines() if l.startswith("[  FAILED  ]")]
            return name, ("timeout" if code == "timeout" else (failed[0] if failed else f"exit {code}")), False
    return None, "", False


def check_list(path, mutations):
    """Every entry names a file of a library in SUITES whose text contains its 'find' exactly once."""
    for m in mutations:
        lib = m["file"].split("/")[0]
        if lib not in SUITES:
            sys.exit(f"{path}:{m['line']}: {m['file']} is not under {', '.join(SUITES)}")
        text = open(os.path.join(REPO, m["file"]), encoding="utf-8").read()
        count = text.count(m["find"])
        if count != 1:
            sys.exit(f"{path}:{m['line']}: 'find' text occurs {count} times in {m['file']} (must be once)")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--list", default=os.path.join(REPO, "tests", "mutation", "mutations.txt"))
    ap.add_argument("--build", default=os.path.join(REPO, "build-mutation"), help="work folder (copy + build)")
    ap.add_argument("--match", default="", help="only mutations whose file or description contains TEXT")
    ap.add_argument("--timeout", type=float, default=300, help="seconds per test executable (default 300)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--skip-baseline", action="store_true", help="do not first check that the unmutated suites pass")
    ap.add_argument("--check-list", action="store_true",
                    help="only check that every entry still finds its text once in its file, then exit (ctest runs this)")
    args = ap.parse_args()

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    mutations = [m for m in parse_list(args.list) if args.match in m["file"] or args.match in m["why"]]
    check_list(args.list, mutations)
    if args.check_list:
        print(f"{len(mutations)} mutations: every 'find' text occurs once in its file")
        return
    build = os.path.abspath(args.build)
    if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
        sys.exit(f"{build} is not a configured build folder: source scripts/configure.sh && "
                 f"configure_build {args.build} -DDRILLBOND_BUILD_TESTS=ON")
    log = os.path.join(build, "mutation.log")
    backup = os.path.join(build, "mutation-backup")
    os.makedirs(backup, exist_ok=True)
    restore_backup(backup)
    open(log, "w").close()


    targets = all_targets(build)
    if not args.skip_baseline:
        names = []
        for lib in sorted({m["file"].split("/")[0] for m in mutations}):
            names += [n for n in suites_for(build, lib, [], targets) if n not in names]
        t0 = time.time()
        failed, detail, _ = test_suites(build, names, args.jobs, args.timeout, log)
        if failed:
            sys.exit(f"baseline: {failed} fails unmutated ({detail}); see {log}")
        print(f"baseline: {len(names)} suites build and pass unmutated ({time.time() - t0:.0f} s)", flush=True)

    results = []
    interrupted = False
    try:
        for k, m in enumerate(mutations, 1):
            path = os.path.join(REPO, m["file"])
            original = open(path, encoding="utf-8").read()
            t0 = time.time()
            shutil.copyfile(path, os.path.join(backup, "original"))
            with open(os.path.join(backup, "path"), "w", encoding="utf-8") as f:
                f.write(path)
            try:
                with open(path, "w", encoding="utf-8") as f:
                    f.write(original.replace(m["find"], m["replace"], 1))
                hint = m.get("tests", "").split()
                names = suites_for(build, m["file"].split("/")[0], hint, targets)
                failed, detail, build_failed = test_suites(build, names, args.jobs, args.timeout, log)
            finally:
                with open(path, "w", encoding="utf-8") as f:
                    f.write(original)
                os.remove(os.path.join(backup, "path"))
            status = "build-error" if build_failed else ("killed" if failed else "SURVIVED")
            results.append((m, status, failed or "", detail))
            print(f"[{k}/{len(mutations)}] {status:11s} {m['file']}: {m['why']}"
                  f"{f'  <- {failed}: {detail}' if failed else ''} ({time.time() - t0:.0f} s)", flush=True)
    except Interrupted as e:
        print(f"\ninterrupted ({e}); sources restored, {len(results)} of {len(mutations)} mutations run", flush=True)
        interrupted = True

    killed = sum(1 for r in results if r[1] == "killed")
    survived = [r for r in results if r[1] == "SURVIVED"]
    errors = sum(1 for r in results if r[1] == "build-error")
    counted = killed + len(survived)
    print(f"\n{killed} killed, {len(survived)} survived, {errors} build errors of {len(results)} run"
          f" ({len(mutations)} listed); kill rate {100.0 * killed / counted if counted else 0:.1f} %")
    for m, _, _, _ in survived:
        print(f"  survived: {m['file']} (list line {m['line']}): {m['why']}")
    print(f"build and test output: {log}")
    # Leave the build matching the restored sources (ccache makes this quick).
    try:
        build_targets(build, [n for lib in SUITES for n in suites_for(build, lib, [], targets)], args.jobs, log)
    except Interrupted:
        print("interrupted while rebuilding the unmutated suites; rebuild before using them", flush=True)
        return 130
    return 130 if interrupted else (1 if survived else 0)


if __name__ == "__main__":
    sys.exit(main())
