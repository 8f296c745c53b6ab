#!/usr/bin/python3
"""Every figure the README quotes, regenerated in one run (`./dev.sh bench`), into one file.

Runs, in this order, on the build in BUILD (default build/):
  1. `fcgrasp bench paper` three times (the ratio of means, the thread speed-up and the times
     per grasp are the median of the three runs; everything else is the first run's);
  2. `fcgrasp bench frontend`, `fcgrasp bench singleview` and `fcgrasp bench hand` once each
     (the first two's figures are counts over fixed seeds: a rerun gives the same counts, only
     the times move; the hand bench's counts are what fits in its time limits);
  3. the Python module's benchmark (bench/python/python_bench.py) once;
  4. the nodelet's latency bench (ros/bench/run_latency_bench.sh) once;
  5. the whole process `fcgrasp plan --object sphere --grasps 20000 --json FILE` 8 times on one
     thread (the default) and 8 times on 2, the JSON written to a file on disk (BUILD/figures/),
     never to /dev/shm: grasps per second from the mean wall time, with the median beside it.
Writes docs/figures.md with the machine (CPU model, cores, SIMD target), the commit and each
bench's own output. --quick runs every bench in its quick mode, 2 whole-process runs of 2,000
grasps, and writes BUILD/figures/figures.md instead: it checks that the script runs (CI does),
not the figures. The JSON and text outputs go to BUILD/figures/.

usage: figures.py [--quick] [--build DIR] [--data DIR]
"""
import argparse
import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd, out_txt, env=None):
    """Runs cmd, echoes a line, saves its stdout + stderr to out_txt; returns (text, seconds)."""
    print("figures: " + " ".join(cmd), flush=True)
    t0 = time.monotonic()
    p = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True, env=env)
    seconds = time.monotonic() - t0
    with open(out_txt, "w") as f:
        f.write(p.stdout)
    if p.returncode != 0:  # a target not met is printed, not an exit code
        sys.exit("figures: '%s' failed with exit code %d; its output is in %s"
                 % (" ".join(cmd), p.returncode, out_txt))
    return p.stdout, seconds


def machine(simd):
    model = "unknown"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    def git(*args):
        # A source tree without git (an exported archive, a machine without it) has no commit.
        try:
            return subprocess.run(["git", *args], cwd=ROOT, stdout=subprocess.PIPE,
                                  stderr=subprocess.DEVNULL, text=True).stdout.strip()
        except FileNotFoundError:
            return ""
    commit = git("rev-parse", "--short", "HEAD") or "unknown (no git)"
    dirty = git("status", "--porcelain", "--untracked-files=no")
    return {"cpu": model, "cores": os.cpu_count(), "simd": simd, "commit": commit,
            "dirty": bool(dirty), "kernel": platform.release(),
            "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")}


def whole_process(fcgrasp, out_dir, grasps, runs, threads):
    """Wall times of the whole `plan` process, JSON to a file on disk."""
    json_path = os.path.join(out_dir, "whole_process_%d_threads.json" % threads)
    times = []
    for _ in range(runs):
        t0 = time.monotonic()
        p = subprocess.run([fcgrasp, "plan", "--object", "sphere", "--grasps", str(grasps),
                            "--threads", str(threads), "--json", json_path],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        times.append(time.monotonic() - t0)
        if p.returncode != 0:
            sys.exit("figures: fcgrasp plan failed: " + p.stderr)
    with open(json_path) as f:
        found = len(json.load(f)["grasps"])
    mean = statistics.mean(times)
    return {"threads": threads, "runs": runs, "grasps": found, "mean_s": mean,
            "median_s": statistics.median(times), "grasps_per_s": found / mean,
            "grasps_per_s_from_median": found / statistics.median(times)}


def scan_process(fcgrasp, out_dir, scan, runs):
    """Wall times of `plan` on a scan from file, the pipeline plugin's load included."""
    json_path = os.path.join(out_dir, "scan_process.json")
    times = []
    for _ in range(runs):
        t0 = time.monotonic()
        p = subprocess.run([fcgrasp, "plan", scan, "--remove-plane", "--cluster", "largest",
                            "--grasps", "10", "--json", json_path],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        times.append(time.monotonic() - t0)
        if p.returncode != 0:
            sys.exit("figures: fcgrasp plan %s failed: %s" % (scan, p.stderr))
    with open(json_path) as f:
        found = len(json.load(f)["grasps"])
    return {"input": os.path.relpath(scan, ROOT), "runs": runs, "grasps": found,
            "mean_s": statistics.mean(times), "median_s": statistics.median(times)}


def met(ok):
    return "met" if ok else "NOT met"


def target_lines(text):
    """The lines where a bench says whether a target is met: its '(target ...: met)' lines, and
    the rows of the paper bench's table of targets."""
    out, table = [], False
    for line in text.splitlines():
        line = line.strip()
        if line.startswith("| target | measured"):
            table = True
        elif table and line.startswith("|") and not line.startswith("|---"):
            out.append(line.strip("| ").replace(" | ", ": ", 1))
        elif table and not line.startswith("|"):
            table = False
        elif "target" in line and "met" in line:
            out.append(line)
    return out


def block(title, text):
    return "### %s\n\n```\n%s\n```\n" % (title, text.rstrip())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--build", default="build")
    parser.add_argument("--data", default=os.path.join("..", "shared", "data"))
    args = parser.parse_args()
    build = os.path.join(ROOT, args.build) if not os.path.isabs(args.build) else args.build
    out_dir = os.path.join(build, "figures")
    os.makedirs(out_dir, exist_ok=True)
    fcgrasp = os.path.join(build, "bin", "fcgrasp")
    quick = ["--quick"] if args.quick else []
    start = time.monotonic()
    sections, stage_seconds = [], []

    # 1. The paper bench, three runs (one quick).
    papers, paper_texts = [], []
    for r in range(1 if args.quick else 3):
        out = os.path.join(out_dir, "paper_%d.json" % (r + 1))
        text, s = run([fcgrasp, "bench", "paper", "--out", os.path.join(out_dir, "paper"),
                       "--json", out] + quick, os.path.join(out_dir, "paper_%d.txt" % (r + 1)))
        stage_seconds.append(("bench paper, run %d" % (r + 1), s))
        with open(out) as f:
            papers.append(json.load(f))
        paper_texts.append(text)
    ratio = statistics.median(p["ratio_new_classic"] for p in papers)
    speedup = statistics.median(p["threads_speedup"] for p in papers)
    new_us = statistics.median(p["per_grasp_us"]["new"]["mean"] for p in papers)
    classic_us = statistics.median(p["per_grasp_us"]["classic"]["mean"] for p in papers)

    # 2. Front end and single views.
    texts = {"frontend": "", "singleview": "", "hand": ""}
    have_data = os.path.isdir(os.path.join(ROOT, args.data, "ycb"))
    if not have_data:
        print("figures: SKIPPED: no shared data at %s (bench frontend, singleview, hand)" %
              args.data)
    for bench in ("frontend", "singleview", "hand") if have_data else ():
        text, s = run([fcgrasp, "bench", bench, "--data", args.data, "--json",
                       os.path.join(out_dir, bench + ".json")] + quick,
                      os.path.join(out_dir, bench + ".txt"))
        stage_seconds.append(("bench " + bench, s))
        texts[bench] = text

    # 3. Python.
    env = dict(os.environ)
    env["PYTHONPATH"] = os.path.join(build, "python") + os.pathsep + env.get("PYTHONPATH", "")
    text, s = run([sys.executable, os.path.join("bench", "python", "python_bench.py"), "--json",
                   os.path.join(out_dir, "python.json")] + quick,
                  os.path.join(out_dir, "python.txt"), env)
    stage_seconds.append(("python bench", s))
    texts["python"] = text

    # 4. Latency.
    scan = os.path.join(args.data, "scans", "table_scene_mug_stereo_textured.pcd")
    text, s = run(["bash", os.path.join("ros", "bench", "run_latency_bench.sh"), build, scan,
                   "--json", os.path.join(out_dir, "latency.json")] + quick,
                  os.path.join(out_dir, "latency.txt"))
    stage_seconds.append(("latency bench", s))
    texts["latency"] = "\n".join(l for l in text.splitlines() if "[ INFO]" not in l)

    # 5. The whole process.
    grasps, runs = (2000, 2) if args.quick else (20000, 8)
    t0 = time.monotonic()
    whole = [whole_process(fcgrasp, out_dir, grasps, runs, t) for t in (1, 2)]
    # The tool on the scan from file: what a user waits for, the plugin's load included.
    scan_whole = (scan_process(fcgrasp, out_dir, os.path.join(ROOT, scan), 2 if args.quick else 5)
                  if have_data else None)
    stage_seconds.append(("whole process", time.monotonic() - t0))

    m = machine(papers[0].get("simd_target", "unknown"))
    total = time.monotonic() - start
    lines = ["# fcgrasp: measured figures", "",
             "Written by `./dev.sh bench` (bench/figures.py) from one run, %s. Do not edit: rerun "
             "it. The README's figures come from here." % m["date"], "",
             "| | |", "|---|---|",
             "| commit | `%s`%s |" % (m["commit"], " (with uncommitted changes)" if m["dirty"] else ""),
             "| CPU | %s |" % m["cpu"],
             "| cores | %d |" % m["cores"],
             "| SIMD target of the kernels | %s |" % m["simd"],
             "| Linux | %s |" % m["kernel"],
             "| the run | %.0f s%s |" % (total, ", quick (figures rough)" if args.quick else ""),
             "",
             "## Protocol", "",
             "- `fcgrasp bench paper` runs %d time(s). The ratio of means (ours over the classic "
             "method on the same input), the 2-thread speed-up and the mean times per grasp are "
             "the median of the runs; the rest is the first run's. Within a run, the speed-up "
             "is the median of three alternating 1- and 2-thread plans of 20,000 grasps, after "
             "one pair that the run reports on its own (the process's first parallel plan "
             "touches its helper thread's fresh memory)." % len(papers),
             "- `fcgrasp bench frontend`, `fcgrasp bench singleview`, `fcgrasp bench hand`, the "
             "Python bench and the latency bench run once. Their counts come from fixed seeds (a "
             "rerun gives the same counts; the hand bench's are what fits in its 1 s per object); "
             "their times are one run's.",
             "- The whole process (`fcgrasp plan --object sphere --grasps %d --json FILE`, the "
             "JSON to a file on disk in build/figures/) runs %d times per thread count; grasps "
             "per second divide the grasps by the mean wall time, the median beside it." %
             (grasps, runs),
             "- `fcgrasp plan SCAN --remove-plane --cluster largest --grasps 10 --json FILE` on "
             "the mug scan runs %d times as a whole process (the pipeline plugin's load "
             "included); mean and median wall time." % (2 if args.quick else 5),
             "- Each bench's JSON and full output are in build/figures/; the outputs are copied "
             "below.", "",
             "## Targets", "",
             "| figure | measured | target | |", "|---|---|---|---|",
             "| ratio of means, ours / classic (median of %d) | %.4f | <= 0.02 | %s |" %
             (len(papers), ratio, met(ratio <= 0.02)),
             "| 2 threads over 1 (median of %d) | %.2fx | >= 1.85x | %s |" %
             (len(papers), speedup, met(speedup >= 1.85)),
             "| whole process, %d grasps, 1 thread | %.0f grasps/s (%.3f s mean, %.3f s median)"
             " | >= 50,000 | %s |" % (whole[0]["grasps"], whole[0]["grasps_per_s"],
                                      whole[0]["mean_s"], whole[0]["median_s"],
                                      met(whole[0]["grasps_per_s"] >= 50000)),
             "| whole process, %d grasps, 2 threads | %.0f grasps/s (%.3f s mean, %.3f s "
             "median) | >= 50,000 | %s |" % (whole[1]["grasps"], whole[1]["grasps_per_s"],
                                             whole[1]["mean_s"], whole[1]["median_s"],
                                             met(whole[1]["grasps_per_s"] >= 50000)),
             ""]
    lines.append("Per grasp on the paper's sphere (median of the runs' means): ours %.2f us, "
                 "the classic method %.1f us." % (new_us, classic_us))
    if scan_whole:
        lines.append("")
        lines.append("`fcgrasp plan` on %s, from file to %d grasps as a whole process: %.3f s "
                     "mean, %.3f s median (%d runs)." %
                     (scan_whole["input"], scan_whole["grasps"], scan_whole["mean_s"],
                      scan_whole["median_s"], scan_whole["runs"]))
    lines.append("")
    lines.append("What each bench prints of its own targets:")
    lines.append("")
    for name, text in [("bench paper", paper_texts[0]), ("bench frontend", texts["frontend"]),
                       ("bench singleview", texts["singleview"]), ("bench hand", texts["hand"]),
                       ("latency", texts["latency"])]:
        for t in target_lines(text):
            lines.append("- %s: %s" % (name, t))
    lines += ["", "## Outputs", ""]
    for r, text in enumerate(paper_texts):
        sections.append(block("fcgrasp bench paper, run %d" % (r + 1), text))
    sections.append(block("fcgrasp bench frontend", texts["frontend"]))
    sections.append(block("fcgrasp bench singleview", texts["singleview"]))
    sections.append(block("fcgrasp bench hand", texts["hand"]))
    sections.append(block("Python bench", texts["python"]))
    sections.append(block("latency bench (ros/bench/run_latency_bench.sh)", texts["latency"]))
    sections.append(block("whole process", json.dumps(whole + ([scan_whole] if scan_whole else []),
                                                      indent=2)))
    sections.append(block("time of each step of this run",
                          "\n".join("%-22s %6.0f s" % (n, s) for n, s in stage_seconds)))
    text = "\n".join(lines) + "\n" + "\n".join(sections)
    target = os.path.join(out_dir, "figures.md") if args.quick else os.path.join(ROOT, "docs",
                                                                                  "figures.md")
    with open(target, "w") as f:
        f.write(text)
    print("figures: wrote %s in %.0f s" % (os.path.relpath(target, ROOT), total))


if __name__ == "__main__":
    main()
