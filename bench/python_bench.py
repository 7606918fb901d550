"""Benchmarks of the Python package vdyn (the figures go to docs/performance.md).

    maturin develop --release -m crates/vdyn-py/Cargo.toml   # into a venv with the peer package
                                                             # (not target/venv: tools/test's)
    python bench/python_bench.py [--quick]

1. One call of vdyn.commonroad.vehicle_dynamics_st against the package's function: with vdyn's own
   parameters_vehicle2() and with the package's parameter object (read again on every call).
2. Batch.step with n = 4096 st vehicles, RK4, 1 ms steps, in vehicle-steps per second, beside a
   Python RK4 loop over the package's vehicle_dynamics_st in the same run.
3. vdyn.simulate of a 10 s st run (RK4, 1 ms) against the CLI's in-process time for the same
   scenario (its wall time minus that of a 1 ms run: process start, parsing and writing); the CLI
   is target/release/vdyn (cargo build --release) or VDYN_CLI.

Timings are best-of-repeats wall clock (time.perf_counter); no result is asserted.
"""
import json
import os
import sys
import time

import numpy as np

import vdyn
import vdyn.commonroad as vc


def best(f, number, repeat):
    """Best time per call [s] of `number` calls, over `repeat` repeats."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        f(number)
        times.append((time.perf_counter() - start) / number)
    return min(times)


def single_call(quick):
    from vehiclemodels.parameters_vehicle2 import parameters_vehicle2
    from vehiclemodels.vehicle_dynamics_st import vehicle_dynamics_st

    x = [2.0233348142065677, 0.0041907137716636, 0.0197545248559617, 15.7216236334290116,
         0.0025857914776859, 0.0529001056654038, 0.0033012170610298]
    u = [0.15, 0.63 * 9.81]
    theirs, ours = parameters_vehicle2(), vc.parameters_vehicle2()
    assert vc.vehicle_dynamics_st(x, u, ours) == vehicle_dynamics_st(x, u, theirs)

    def loop(f, p):
        def run(n):
            for _ in range(n):
                f(x, u, p)
        return run

    n, r = (20000, 3) if quick else (200000, 7)
    package = best(loop(vehicle_dynamics_st, theirs), n, r)
    own = best(loop(vc.vehicle_dynamics_st, ours), n, r)
    foreign = best(loop(vc.vehicle_dynamics_st, theirs), n, r)
    return {
        "package_us": package * 1e6,
        "vdyn_own_parameters_us": own * 1e6,
        "vdyn_package_parameters_us": foreign * 1e6,
        "speedup_own_parameters": package / own,
        "speedup_package_parameters": package / foreign,
    }


def rk4(f, x, u, p, h):
    k1 = f(x, u, p)
    k2 = f([xi + 0.5 * h * ki for xi, ki in zip(x, k1)], u, p)
    k3 = f([xi + 0.5 * h * ki for xi, ki in zip(x, k2)], u, p)
    k4 = f([xi + h * ki for xi, ki in zip(x, k3)], u, p)
    return [xi + h / 6.0 * (a + 2.0 * b + 2.0 * c + d) for xi, a, b, c, d in zip(x, k1, k2, k3, k4)]


def batch_step(quick):
    from vehiclemodels.parameters_vehicle2 import parameters_vehicle2
    from vehiclemodels.vehicle_dynamics_st import vehicle_dynamics_st

    n, steps = 4096, (50 if quick else 500)
    rng = np.random.default_rng(1)
    x0 = np.zeros((n, 7))
    x0[:, 3] = rng.uniform(5.0, 30.0, n)
    u = np.column_stack([rng.uniform(-0.1, 0.1, n), rng.uniform(-2.0, 2.0, n)])
    out = np.empty((n, 7))
    result = {"n": n, "steps": steps}
    for threads in (None, 1):
        b = vdyn.Batch("st", "bmw-320i", n, threads=threads)
        b.reset(x0)
        b.step(u, 0.001, out=out)  # warm-up (thread pool start)
        best_rate, best_cpu = 0.0, 0.0
        for _ in range(3):
            start, cpu = time.perf_counter(), time.process_time()
            for _ in range(steps):
                b.step(u, 0.001, out=out)
            best_rate = max(best_rate, n * steps / (time.perf_counter() - start))
            best_cpu = max(best_cpu, n * steps / (time.process_time() - cpu))
        suffix = "" if threads is None else "_1_thread"
        result["vdyn_vehicle_steps_per_s" + suffix] = best_rate
        # Per second of CPU time of this process (all its threads): what a core gives the loop
        # when other processes take a share of it.
        result["vdyn_vehicle_steps_per_cpu_s" + suffix] = best_cpu
    # The package under a plain Python RK4 loop, a few vehicles (it is slow).
    p = parameters_vehicle2()
    vehicles, py_steps = 4, (50 if quick else 250)
    start = time.perf_counter()
    for i in range(vehicles):
        x = [float(v) for v in x0[i]]
        for _ in range(py_steps):
            x = rk4(vehicle_dynamics_st, x, list(u[i]), p, 0.001)
    result["package_python_loop_vehicle_steps_per_s"] = vehicles * py_steps / (time.perf_counter() - start)
    result["speedup"] = result["vdyn_vehicle_steps_per_s"] / result["package_python_loop_vehicle_steps_per_s"]
    return result


SIMULATE_KEYS = {
    "vehicle": "bmw-320i",
    "model": "st",
    "duration": "10 s",
    "initial": {"init": [0.0, 0.0, 0.0, 15.0, 0.0, 0.0, 0.0]},
    "inputs": [0.05, 0.5],
    "integrator": {"method": "rk4", "step": "1 ms"},
    "record": {"every": 100},
}


def simulate(quick):
    """vdyn.simulate of a 10 s st run (RK4, 1 ms, every 100th step recorded) against the CLI's
    in-process time for the same scenario file: the best wall time of `vdyn simulate FILE -o
    OUT` minus the best of the same with a 1 ms duration (process start, parsing, writing)."""
    import pathlib
    import subprocess
    import tempfile

    run = vdyn.simulate(**SIMULATE_KEYS)
    n, r = (3, 5) if quick else (10, 10)
    python = best(lambda k: [vdyn.simulate(**SIMULATE_KEYS) for _ in range(k)], n, r)
    scenario = vdyn.Scenario(**SIMULATE_KEYS)
    from_object = best(lambda k: [vdyn.simulate(scenario) for _ in range(k)], n, r)
    root = pathlib.Path(__file__).resolve().parents[1]
    cli = pathlib.Path(os.environ.get("VDYN_CLI", root / "target" / "release" / "vdyn"))
    result = {
        "steps": run.summary["steps"],
        "python_simulate_keywords_ms": python * 1e3,
        "python_simulate_scenario_object_ms": from_object * 1e3,
    }
    if not cli.exists():
        result["cli"] = f"skipped: no {cli} (cargo build --release, or set VDYN_CLI)"
        return result
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        (tmp / "long.toml").write_text(scenario.to_toml())
        (tmp / "short.toml").write_text(scenario.replace(duration="1 ms").to_toml())

        def wall(name, k):
            for _ in range(k):
                subprocess.run([str(cli), "simulate", str(tmp / name), "-o", str(tmp / "out.csv")], check=True,
                               stdout=subprocess.DEVNULL)

        repeats = 10 if quick else 30
        long = best(lambda k: wall("long.toml", k), 1, repeats)
        short = best(lambda k: wall("short.toml", k), 1, repeats)
        out = (tmp / "out.csv").read_text()
    assert out.startswith("# vdyn run 1")
    in_process = long - short
    result.update({
        "cli_wall_10s_ms": long * 1e3,
        "cli_wall_1ms_ms": short * 1e3,
        "cli_in_process_ms": in_process * 1e3,
        "python_over_cli": python / in_process,
    })
    return result


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            return next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), "?")
    except OSError:
        return "?"


def main():
    quick = "--quick" in sys.argv
    load = os.getloadavg()
    report = {
        "vdyn": vdyn.__version__,
        "python": sys.version.split()[0],
        "cpus": os.cpu_count(),
        "cpu_model": cpu_model(),
        "loadavg_1_5_15": [round(v, 2) for v in load],
        "vehicle_dynamics_st": single_call(quick),
        "batch_step_st_rk4_1ms": batch_step(quick),
        "simulate_st_10s": simulate(quick),
    }
    report["loadavg_after"] = [round(v, 2) for v in os.getloadavg()]
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
