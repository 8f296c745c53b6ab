#!/usr/bin/env python3
"""Every example in README.md and docs/*.md runs as written: each `fcgrasp` command line in a
code block (from the repository root, `build/bin/fcgrasp` for `fcgrasp`), each Python block
(against the build tree's module), and each C++ block compiles against the public headers.
  doc_examples_test.py BUILD_DIR SOURCE_DIR CXX
A command line exits 0, or exits 1 or 2 with the line its block shows (the documented refusal or
error, word for word); a usage synopsis (a line with placeholders such as FILE or [--mu X]) is
not a command. A whole benchmark (`fcgrasp bench NAME` over all its objects: 1-5 minutes each,
which `./dev.sh bench` runs) runs as written with `--quick` added, its sizes cut to seconds: its
options, data and output files are the page's; one limited by `--only` runs as written. Not run,
and listed as such: commands on ../shared/data when it is absent, and docs/figures.md and
docs/measurements.md, whose blocks are recorded outputs."""
import os
import re
import shutil
import subprocess
import sys
import tempfile

RECORDS = {"figures.md", "measurements.md"}
# Words that mark a synopsis rather than a command: placeholders of the tool's usage lines.
PLACEHOLDER = re.compile(r"\b(FILE|URDF|SCAN|DIR|PREFIX|NAME|VERB|ARGS)\b|\[--|\.\.\.|\bX,Y,Z\b")


def blocks(path):
    """(language, first line number, text) of each fenced block."""
    out, lines = [], open(path).read().split("\n")
    i = 0
    while i < len(lines):
        m = re.match(r"^```(\w*)\s*$", lines[i])
        if m:
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            out.append((m.group(1), i + 2, "\n".join(lines[i + 1:j])))
            i = j
        i += 1
    return out


def commands(text):
    """The fcgrasp command lines of a plain block, with their continuation lines joined: in a
    block with `$ ` prompts, the prompted lines alone (the others are their output)."""
    joined = re.sub(r"\\\n\s*", " ", text)
    lines = [l.strip() for l in joined.split("\n")]
    if any(l.startswith("$ ") for l in lines):
        lines = [l[2:] for l in lines if l.startswith("$ ")]
    found = []
    for line in lines:
        line = re.split(r"\s+#\s", line)[0].strip()  # a trailing comment
        if re.match(r"^(build/bin/)?fcgrasp(\s+(plan|check|bench)(\s|$)|\s+--help|$)", line):
            found.append(re.sub(r"^fcgrasp(?=\s|$)", "build/bin/fcgrasp", line))
        elif re.search(r"(&&|;|\|)\s*(build/bin/)?fcgrasp\s", line):
            found.append(line)  # a command that prepares its input first (printf ... && fcgrasp)
    return found


def main():
    build, source, cxx = sys.argv[1], sys.argv[2], sys.argv[3]
    pages = [os.path.join(source, "README.md")] + sorted(
        os.path.join(source, "docs", f) for f in os.listdir(os.path.join(source, "docs"))
        if f.endswith(".md") and f not in RECORDS)
    shared = os.path.isdir(os.path.join(source, "..", "shared", "data"))
    env = dict(os.environ, PYTHONPATH=os.path.join(build, "python"))
    tool = os.path.join(build, "bin", "fcgrasp")
    failures, ran, skipped, quickened = [], {"command": 0, "python": 0, "cpp": 0}, [], []
    scratch = tempfile.mkdtemp(prefix="fcgrasp_doc_")
    for page in pages:
        name = os.path.relpath(page, source)
        text = open(page).read()
        for language, line, body in blocks(page):
            where = f"{name}:{line}"
            if language == "python":
                if "../shared/data" in body and not shared:
                    skipped.append(f"{where}: needs ../shared/data")
                    continue
                done = subprocess.run([sys.executable, "-c", body], cwd=source, env=env,
                                      capture_output=True, text=True, timeout=300)
                ran["python"] += 1
                if done.returncode != 0:
                    failures.append(f"{where}: the Python block exits {done.returncode}: "
                                    f"{done.stderr.strip().splitlines()[-1:]}")
            elif language == "cpp":
                code = body if "int main" in body else (
                    "#include <fcgrasp/frontend/cloud_pipeline.h>\n#include <fcgrasp/frontend/surface.h>\n"
                    "#include <fcgrasp/synthesis.h>\n#include <fcgrasp/exact_checker.h>\n"
                    "int main() {\n" + body + "\n}\n")
                path = os.path.join(scratch, "block.cc")
                with open(path, "w") as f:
                    f.write(code)
                includes = [f"-I{source}/{d}" for d in ("core/include", "pcl_frontend/include",
                                                         "hand/include")]
                done = subprocess.run([cxx, "-std=c++17", "-fsyntax-only", *includes,
                                       "-isystem", "/usr/include/eigen3", path],
                                      capture_output=True, text=True, timeout=300)
                ran["cpp"] += 1
                if done.returncode != 0:
                    failures.append(f"{where}: the C++ block does not compile: "
                                    f"{done.stderr.strip().splitlines()[:3]}")
            elif language in ("", "sh", "bash", "console"):
                for command in commands(body):
                    if PLACEHOLDER.search(command):
                        skipped.append(f"{where}: {command} (a synopsis with placeholders)")
                        continue
                    # `; echo "exit $?"` shows the status on the page: the test checks it itself.
                    command = re.sub(r";\s*echo\s+\"?exit \$\?\"?\s*$", "", command)
                    whole_bench = (" bench " in command and
                                   not re.search(r"--(quick|help|only)\b", command))
                    # The benches but the paper's read ../shared/data by default.
                    reads_data = "shared/data" in command or re.search(
                        r" bench (frontend|singleview|hand)\b(?!.*--help)", command)
                    if reads_data and not shared:
                        skipped.append(f"{where}: {command} (needs ../shared/data)")
                        continue
                    # Output files the page names under build/ go to the scratch folder instead.
                    argv = command.replace("build/bin/fcgrasp", tool, 1)
                    argv = re.sub(r"(?<=\s)build/(?!bin/)", scratch + "/", argv)
                    if whole_bench:
                        argv += " --quick"
                        quickened.append(f"{where}: {command}")
                    done = subprocess.run(argv, shell=True, cwd=source, env=env,
                                          capture_output=True, text=True, timeout=300)
                    ran["command"] += 1
                    # A command that fails passes when its block shows what it says: the
                    # documented error, as the tool prints it.
                    said = (done.stderr.strip() or done.stdout.strip()).splitlines()[-1:]
                    shown = bool(said) and said[0].replace(scratch + "/", "build/") in body
                    if done.returncode not in (0, 1, 2) or (done.returncode != 0 and not shown):
                        failures.append(f"{where}: `{command}` exits {done.returncode}: {said}")
    shutil.rmtree(scratch, ignore_errors=True)
    print(f"doc examples: {ran['command']} fcgrasp command lines, {ran['python']} Python blocks, "
          f"{ran['cpp']} C++ blocks run; {len(skipped)} not run:")
    for s in skipped:
        print(f"  not run: {s}")
    print(f"{len(quickened)} whole benchmarks ran with --quick added:")
    for q in quickened:
        print(f"  with --quick: {q}")
    for f in failures:
        print(f"FAILED {f}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
