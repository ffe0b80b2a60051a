"""scripts/slurm_sweep.sh run as a Slurm job array would run it (the array variables set per task),
then its merge step: the merged sweep.csv is the single-machine sweep.csv, byte for byte."""
import os
import subprocess

import pytest

from conftest import run_cli

RANGES = ["--range", "K=100:400:7", "--range", "M=1:2:2"]


def slurm_task(script, cli, env_array, *args):
    env = dict(os.environ, DRILLBOND=cli, **{k: str(v) for k, v in env_array.items()})
    return subprocess.run(["bash", script, *map(str, args)], env=env, capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("first,step", [(1, 1), (3, 1), (10, 2)])
def test_array_shards_merge_to_the_single_machine_sweep(cli, source_dir, mass_spring, tmp_path, first, step):
    script = os.path.join(source_dir, "scripts", "slurm_sweep.sh")
    run_cli(cli, "sweep", mass_spring, *RANGES, "-q", "--no-plots", "-o", tmp_path / "single")
    out = tmp_path / "array"
    count = 3  # --array=first-(first+2*step):step
    ids = [first + i * step for i in range(count)]
    for task in ids:
        r = slurm_task(script, cli, {"SLURM_ARRAY_TASK_ID": task, "SLURM_ARRAY_TASK_COUNT": count,
                                     "SLURM_ARRAY_TASK_MIN": first, "SLURM_ARRAY_TASK_MAX": ids[-1],
                                     "SLURM_ARRAY_TASK_STEP": step, "SLURM_CPUS_PER_TASK": 1},
                       out, mass_spring, *RANGES)
        assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in out.iterdir()) == [f"sweep.shard-{k}-of-3.csv" for k in (1, 2, 3)]
    m = slurm_task(script, cli, {}, "--merge", out)
    assert m.returncode == 0, m.stderr
    assert (out / "sweep.csv").read_text() == (tmp_path / "single" / "sweep.csv").read_text()


def test_merge_step_fails_on_a_missing_shard_and_names_the_points(cli, source_dir, mass_spring, tmp_path):
    script = os.path.join(source_dir, "scripts", "slurm_sweep.sh")
    for task in (1, 3):  # task 2 of 3 never ran: points 1, 4, 7, 10, 13 of 14 are missing
        r = slurm_task(script, cli, {"SLURM_ARRAY_TASK_ID": task, "SLURM_ARRAY_TASK_COUNT": 3, "SLURM_ARRAY_TASK_MIN": 1},
                       tmp_path, mass_spring, *RANGES)
        assert r.returncode == 0, r.stderr
    m = slurm_task(script, cli, {}, "--merge", tmp_path)
    assert m.returncode == 1
    assert "5 of 14 points missing: 1, 4, 7, 10, 13" in m.stderr


def test_tasks_outside_the_array_are_refused(cli, source_dir, mass_spring, tmp_path):
    script = os.path.join(source_dir, "scripts", "slurm_sweep.sh")
    r = slurm_task(script, cli, {"SLURM_ARRAY_TASK_ID": 4, "SLURM_ARRAY_TASK_COUNT": 3, "SLURM_ARRAY_TASK_MIN": 1},
                   tmp_path, mass_spring, *RANGES)
    assert r.returncode == 2 and "not in an evenly stepped array" in r.stderr
    r = slurm_task(script, cli, {}, tmp_path, mass_spring, *RANGES)
    assert r.returncode != 0 and "not in a Slurm job array" in r.stderr
