#!/usr/bin/python3
"""The api_reference test fails on an undocumented public name: a scratch copy of the public
headers, one of them given a function without a doc comment, must make api_reference_test.py
exit 1 naming that function (and the same copy without it must pass).

usage: api_reference_catches_test.py DOXYGEN SOURCE_DIR SCRATCH_DIR
"""
import pathlib
import shutil
import subprocess
import sys

HEADER = "core/include/fcgrasp/builtin_objects.h"
NAME = "UndocumentedScratchFunction"


def run(doxygen, tree, output):
    script = pathlib.Path(__file__).with_name("api_reference_test.py")
    return subprocess.run([sys.executable, str(script), doxygen, str(tree), str(output)],
                          capture_output=True, text=True)


def main():
    doxygen, source, scratch = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
    shutil.rmtree(scratch, ignore_errors=True)
    tree = scratch / "tree"
    for part in ("core/include", "pcl_frontend/include", "hand/include", "docs"):
        shutil.copytree(source / part, tree / part)
    shutil.copy(source / "Doxyfile", tree / "Doxyfile")
    (tree / "build").mkdir()
    clean = run(doxygen, tree, scratch / "clean")
    if clean.returncode != 0:
        print("the scratch copy of the headers fails as it is:\n" + clean.stdout + clean.stderr)
        return 1
    header = tree / HEADER
    text = header.read_text()
    cut = text.rindex("}  // namespace fcgrasp")
    header.write_text(text[:cut] + f"int {NAME}(int value);\n\n" + text[cut:])
    caught = run(doxygen, tree, scratch / "caught")
    said = caught.stdout + caught.stderr
    if caught.returncode != 1 or NAME not in said:
        print(f"api_reference_test.py did not fail on {NAME}() without a doc comment "
              f"(exit {caught.returncode}):\n{said}")
        return 1
    print(f"api_reference_test.py fails on an undocumented {NAME}() in {HEADER}: "
          + next(line for line in said.splitlines() if NAME in line))
    return 0


if __name__ == "__main__":
    sys.exit(main())
