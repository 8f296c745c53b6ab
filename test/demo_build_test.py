#!/usr/bin/env python3
"""The demo's build (`./dev.sh demo`) configures and compiles only what it runs.
  demo_build_test.py SOURCE_DIR SCRATCH_DIR CXX_COMPILER
It configures SOURCE_DIR in SCRATCH_DIR as dev.sh's demo does (no tests, no hand library, no
benchmarks), then checks that the target `fcgrasp` compiles no file of hand/, bench/, ros/,
python/ or test/, and that the tool's own files (apps/: its main, the plugin's entry, the linked pipeline, the hand
placer, whose code depends on those options) compile in that configuration, in every target that
compiles them (syntax only: a full build of the demo's 50 files takes minutes on a cold CI
machine; every other file compiles the same as in the normal build)."""
import json
import os
import re
import shlex
import shutil
import subprocess
import sys

EXCLUDED = ("hand/", "bench/", "ros/", "python/", "test/")
OPTION_DEPENDENT = ("apps/main.cc", "apps/pipeline_linked.cc", "apps/hand_placer.cc")


def run(command, **kwargs):
    done = subprocess.run(command, capture_output=True, text=True, **kwargs)
    if done.returncode != 0:
        sys.exit(f"demo_build_test: {' '.join(command)} exited {done.returncode}:\n"
                 f"{done.stdout}{done.stderr}")
    return done.stdout


def main():
    source, scratch, cxx = sys.argv[1:4]
    shutil.rmtree(scratch, ignore_errors=True)
    with open(os.path.join(source, "dev.sh")) as f:
        dev = f.read()
    # The options dev.sh gives the demo's configure: "$tests" is OFF for the demo.
    demo_options = re.findall(r"-D(FCGRASP_BUILD_\w+)=\"\$tests\"", dev)
    if sorted(demo_options) != ["FCGRASP_BUILD_BENCH", "FCGRASP_BUILD_HAND", "FCGRASP_BUILD_TESTS"]:
        sys.exit(f"demo_build_test: dev.sh's demo sets {demo_options}, expected the tests, the "
                 "hand and the benchmarks")
    run(["cmake", "-S", source, "-B", scratch, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
         f"-DCMAKE_CXX_COMPILER={cxx}", "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON",
         *[f"-D{o}=OFF" for o in demo_options]])
    commands = run(["ninja", "-C", scratch, "-t", "commands", "fcgrasp"])
    compiled = sorted({os.path.relpath(m, source) for m in re.findall(r" -c (\S+)", commands)})
    wrong = [f for f in compiled if f.startswith(EXCLUDED)]
    print(f"demo_build_test: the target fcgrasp compiles {len(compiled)} files")
    if wrong:
        sys.exit(f"demo_build_test: the demo's build compiles {', '.join(wrong)}")
    for needed in ("apps/main.cc", "pcl_frontend/src/cloud_pipeline.cc", "core/src/synthesis.cc"):
        if needed not in compiled:
            sys.exit(f"demo_build_test: the demo's build does not compile {needed}")
    with open(os.path.join(scratch, "compile_commands.json")) as f:
        entries = json.load(f)
    # Every target's compilation of the tool's own files (the plugin compiles some of them too).
    checked = 0
    for entry in entries:
        rel = os.path.relpath(entry["file"], source)
        if not rel.startswith("apps/"):
            continue
        args = shlex.split(entry["command"])
        out = args.index("-o")
        del args[out:out + 2]
        if args[0].endswith("ccache"):
            del args[0]
        run(args + ["-fsyntax-only"], cwd=entry["directory"])
        checked += 1
    print(f"demo_build_test: the {checked} compilations of apps/ files compile without the hand "
          "and the benchmarks")
    if checked < len(OPTION_DEPENDENT):
        sys.exit(f"demo_build_test: only {checked} compilations of apps/ files")


if __name__ == "__main__":
    main()
