#!/usr/bin/env python3
"""The option lists of `fcgrasp VERB --help` and of docs/cli.md agree: every option the tool
accepts is documented, and the manual documents no option the tool lacks.
  cli_docs_test.py FCGRASP SOURCE_DIR
The tool's options are the lines of --help that start with one (each verb's --help lists its
options' declarations, cli/option_table.h). The manual's are, for plan and check, the first
column of its tables under the verb's section; for the benches, their row of docs/cli.md's bench
table."""
import re
import subprocess
import sys

OPTION = r"--[a-z][a-z0-9-]*"


def section(text, heading):
    """The lines under `heading` up to the next heading of the same or a higher level."""
    level = heading.split(" ")[0]
    lines = text.split("\n")
    start = lines.index(heading) + 1
    for end in range(start, len(lines)):
        if re.match(r"#{1,%d} " % len(level), lines[end]):
            return lines[start:end]
    return lines[start:]


def help_text(tool, verb):
    done = subprocess.run([tool, *verb.split(), "--help"], capture_output=True, text=True,
                          timeout=60)
    if done.returncode != 0:
        sys.exit(f"cli_docs_test: fcgrasp {verb} --help exited {done.returncode}: {done.stderr}")
    return done.stdout + done.stderr


def listed_options(text):
    """The options of --help: its lines that start with one after two spaces ("  --mu X ...",
    "  -h,--help"); a description's wrapped lines are indented further."""
    return set(re.findall(r"^  (?:-[a-z],)?(" + OPTION + ")", text, re.M))


def compare(verb, tool_options, doc_options, failures):
    missing = sorted(tool_options - doc_options)
    extra = sorted(doc_options - tool_options)
    if missing:
        failures.append(f"fcgrasp {verb}: in --help but not in docs/cli.md: {', '.join(missing)}")
    if extra:
        failures.append(f"fcgrasp {verb}: in docs/cli.md but not in --help: {', '.join(extra)}")
    print(f"fcgrasp {verb}: {len(tool_options)} options in --help, {len(doc_options)} in the "
          f"manual")


def main():
    tool, source = sys.argv[1], sys.argv[2]
    with open(f"{source}/docs/cli.md") as f:
        doc = f.read()
    failures = []
    for verb in ("plan", "check"):
        rows = [l for l in section(doc, f"## `fcgrasp {verb}`") if l.startswith("| `")]
        doc_options = {o for row in rows for o in re.findall(OPTION, row.split("|")[1])}
        compare(verb, listed_options(help_text(tool, verb)), doc_options, failures)
    for bench in ("paper", "frontend", "singleview", "hand"):
        row = [l for l in section(doc, "## `fcgrasp bench`") if l.startswith(f"| `fcgrasp bench {bench}`")]
        if len(row) != 1:
            failures.append(f"docs/cli.md: no row for fcgrasp bench {bench} in its bench table")
            continue
        doc_options = set(re.findall(OPTION, row[0].split("|")[2]))
        tool_options = listed_options(help_text(tool, f"bench {bench}"))
        compare(f"bench {bench}", tool_options - {"--help"}, doc_options, failures)
    for failure in failures:
        print(failure)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
