#!/usr/bin/env python3
"""Runs the DEM speed benchmark in LIGGGHTS and in pumpsim on the same machine, in one go, and
prints particle-steps per second, their ratio, and the sanity figures (contacts per particle,
centre-of-mass height of the settled bed).

LIGGGHTS: bench/liggghts/ beside this script (in.settle, then in.bench, common_materials.lig), copied
to a temporary folder; 1 rank, and 2 ranks with mpirun when it exists.
pumpsim:  pumpsim dem bench, 1 and 2 threads, from one settled bed saved with --state.
Each timing is repeated --repeat times, the two codes alternating run by run (the host drifts); the
best and the spread (min..max) are printed, because
the machine is shared.

usage: bench/compare_liggghts.py [--pumpsim build-dem/pumpsim] [--steps 20000] [--repeat 2]
                                 [--cases cohesion,no-cohesion] [--skip-liggghts]
                                 [--liggghts-restart settled.restart] [--pumpsim-state bed.state]
"""
import argparse
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile

LIGGGHTS_INPUTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "liggghts")
N_PARTICLES = 10088


LAST_CPU = [0.0]  # CPU seconds (user + system, all processes) of the last command


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run(cmd, cwd, log):
    before = children_cpu()
    with open(log, "w") as f:
        p = subprocess.run(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT)
    LAST_CPU[0] = children_cpu() - before
    if p.returncode != 0:
        sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}; see {log}")
    return open(log).read()


def run_json(cmd, cwd, log):
    """Runs a pumpsim --json command: stdout is the JSON, stderr (progress) goes to the log."""
    before = children_cpu()
    with open(log, "w") as f:
        p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=f, text=True)
    LAST_CPU[0] = children_cpu() - before
    if p.returncode != 0:
        sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}; see {log}")
    return p.stdout


def liggghts_figures(log_text):
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", log_text)
    if not m:
        sys.exit("no 'Loop time' line in the LIGGGHTS log")
    seconds, steps, atoms = float(m.group(1)), int(m.group(3)), int(m.group(4))
    # last thermo row before "Loop time": step atoms ke c_rke c_cnsum v_cpa v_zc cpu
    rows = [l.split() for l in log_text[: m.start()].splitlines()]
    rows = [r for r in rows if len(r) == 8 and r[0].isdigit()]
    last = rows[-1]
    return {"seconds": seconds, "rate": atoms * steps / seconds, "contacts_per_particle": float(last[5]),
            "zc": float(last[6])}


def no_cohesion_variant(folder):
    """The same input without sjkr cohesion and CDT rolling friction."""
    path = os.path.join(folder, "common_materials.lig")
    text = open(path).read()
    text = text.replace(" cohesion sjkr rolling_friction cdt", "")
    open(path, "w").write(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--pumpsim", default=os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "build", "pumpsim")))
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--cases", default="cohesion,no-cohesion")
    ap.add_argument("--parallel", default="1,2", help="thread / rank counts to run")
    ap.add_argument("--skip-liggghts", action="store_true")
    ap.add_argument("--keep", action="store_true", help="keep the temporary folder")
    ap.add_argument("--liggghts-restart", help="reuse a settled.restart from an earlier LIGGGHTS settle")
    ap.add_argument("--pumpsim-state", help="reuse (or write) pumpsim's settled bed at this path")
    args = ap.parse_args()
    # The commands run in a temporary folder: paths given relative to where the script was started
    # are made absolute first.
    args.pumpsim = os.path.abspath(args.pumpsim)
    for name in ("liggghts_restart", "pumpsim_state"):
        if getattr(args, name):
            setattr(args, name, os.path.abspath(getattr(args, name)))
    if not os.access(args.pumpsim, os.X_OK):
        sys.exit(f"compare_liggghts.py: no pumpsim executable at {args.pumpsim} (--pumpsim)")
    tmp = tempfile.mkdtemp(prefix="pumpsim_bench_")
    have_mpirun = shutil.which("mpirun") is not None
    results = []  # (case, code, parallel, [rates], contacts, zc)

    base = os.path.join(tmp, "liggghts")
    if not args.skip_liggghts:
        shutil.copytree(LIGGGHTS_INPUTS, base)
        if args.liggghts_restart:
            shutil.copy(args.liggghts_restart, os.path.join(base, "settled.restart"))
        else:
            print(f"LIGGGHTS: settling in {base} ...", flush=True)
            run(["liggghts", "-in", "in.settle"], base, os.path.join(base, "settle.log"))

    state = args.pumpsim_state or os.path.join(tmp, "pumpsim_bed.state")
    print("pumpsim: settling (or loading the settled bed) ...", flush=True)
    run_json([args.pumpsim, "dem", "bench", "--steps", "1", "--state", state, "--json"], tmp,
             os.path.join(tmp, "pumpsim_settle.log"))

    # The two codes alternate, run by run, at each thread/rank count: the host's speed drifts by
    # tens of percent over minutes, and a drift then falls on both codes alike.
    counts = [int(c) for c in args.parallel.split(",")]
    for case in args.cases.split(","):
        folder = os.path.join(tmp, f"liggghts_{case}")
        if not args.skip_liggghts:
            shutil.copytree(base, folder)
            if case == "no-cohesion":
                no_cohesion_variant(folder)
        for par in counts:
            if par == 1:
                launcher = ["liggghts"]
            elif have_mpirun:
                launcher = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(par), "liggghts"]
            else:
                launcher = None
            run_liggghts = not args.skip_liggghts and launcher is not None
            figs, rates, cpu_rates = [], [], []
            for k in range(args.repeat):
                if run_liggghts:
                    log = os.path.join(folder, f"bench_{par}_{k}.log")
                    figs.append(liggghts_figures(run(launcher + ["-in", "in.bench", "-var", "nsteps", str(args.steps)],
                                                     folder, log)))
                    figs[-1]["cpu_rate"] = N_PARTICLES * args.steps / LAST_CPU[0]
                    print(f"  LIGGGHTS {case} {par} rank(s): {figs[-1]['rate']:.3e} particle-steps/s", flush=True)
                cmd = [args.pumpsim, "dem", "bench", "--steps", str(args.steps), "--threads", str(par),
                       "--state", state, "--json"]
                if case == "no-cohesion":
                    cmd.append("--no-cohesion")
                log = os.path.join(tmp, f"pumpsim_{case}_{par}_{k}.json")
                out = json.loads(run_json(cmd, tmp, log))
                rates.append(out["particle_steps_per_second"])
                cpu_rates.append(N_PARTICLES * args.steps / LAST_CPU[0])
                print(f"  pumpsim {case} {par} thread(s): {rates[-1]:.3e} particle-steps/s", flush=True)
            if run_liggghts:
                results.append((case, "LIGGGHTS", par, [f["rate"] for f in figs], figs[-1]["contacts_per_particle"],
                                figs[-1]["zc"], [f["cpu_rate"] for f in figs]))
            results.append((case, "pumpsim", par, rates, out["contacts_per_particle"], out["centre_of_mass_z_m"],
                            cpu_rates))

    print()
    print(f"DEM benchmark, {N_PARTICLES} spheres, {args.steps} steps of 1e-5 s, best of {args.repeat} (min..max)")
    print(f"{'case':<12} {'code':<9} {'thr/ranks':>9} {'particle-steps/s':>17} {'spread':>23} "
          f"{'contacts/p':>10} {'zc_m':>8} {'ratio':>6} {'per CPU-s':>10} {'ratio':>6}")
    best = {(c, code, par): max(r) for c, code, par, r, _, _, _ in results}
    best_cpu = {(c, code, par): max(r) for c, code, par, _, _, _, r in results}
    for case, code, par, rates, cpp, zc, cpu in results:
        ref = best.get((case, "LIGGGHTS", par))
        ratio = f"{max(rates) / ref:.2f}" if ref else "-"
        ref_cpu = best_cpu.get((case, "LIGGGHTS", par))
        ratio_cpu = f"{max(cpu) / ref_cpu:.2f}" if ref_cpu else "-"
        print(f"{case:<12} {code:<9} {par:>9} {max(rates):>17.3e} {min(rates):>11.3e}..{max(rates):<11.3e} "
              f"{cpp:>10.3f} {zc:>8.4f} {ratio:>6} {max(cpu):>10.3e} {ratio_cpu:>6}")
    print("ratio: pumpsim / LIGGGHTS at the same thread/rank count (goal >= 4); 'per CPU-s': particle-steps")
    print("per second of CPU time (user + system, all threads/ranks, setup included), less sensitive to load")
    if args.keep:
        print(f"files kept in {tmp}")
    else:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
