#!/usr/bin/python3
"""The API reference: Doxygen over the public headers (the Doxyfile at the root) must print no
warning; the Doxyfile makes every warning an error, an undocumented public class, function, field
or constant among them. Every namespace and enum value must have a doc comment too, which this
reads from Doxygen's XML: Doxygen 1.9.4 warns about neither (1.9.6 added WARN_IF_UNDOC_ENUM_VAL).
The HTML goes to OUTPUT_DIR/html, the XML to OUTPUT_DIR/xml.

usage: api_reference_test.py DOXYGEN SOURCE_DIR OUTPUT_DIR
"""

import pathlib
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET


def documented(element):
    """True when the element's brief or detailed description has any text."""
    return any("".join(element.find(tag).itertext()).strip()
               for tag in ("briefdescription", "detaileddescription")
               if element.find(tag) is not None)


def source_path(name, source_dir):
    """The header of the XML's `name` (STRIP_FROM_PATH leaves fcgrasp/...), from the source dir."""
    found = sorted(source_dir.glob(f"*/include/{name}"))
    return str(found[0].relative_to(source_dir)) if len(found) == 1 else name


def undocumented_names(xml_dir, source_dir):
    """'file:line: what' for each namespace and enum value without a doc comment."""
    found = set()
    for path in sorted(xml_dir.glob("*.xml")):
        for compound in ET.parse(path).getroot().iter("compounddef"):
            location = compound.find("location")
            if location is None or location.get("file") == "[generated]":
                continue  # std, say: named by our headers, not declared in them
            where = source_path(location.get("file"), source_dir)
            if compound.get("kind") == "namespace" and not documented(compound):
                found.add(f"{where}: namespace {compound.findtext('compoundname')} is not "
                          "documented (document it once, before its namespace in its main header)")
            for enum in compound.iter("memberdef"):
                if enum.get("kind") != "enum":
                    continue
                location = enum.find("location")
                where = f"{source_path(location.get('file'), source_dir)}:{location.get('line')}"
                for value in enum.iter("enumvalue"):
                    if not documented(value):
                        found.add(f"{where}: enum value {enum.findtext('qualifiedname')}::"
                                  f"{value.findtext('name')} is not documented")
    return sorted(found)


def main():
    if len(sys.argv) != 4:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    doxygen, source_dir, output_dir = sys.argv[1], pathlib.Path(sys.argv[2]).resolve(), \
        pathlib.Path(sys.argv[3]).resolve()
    if doxygen.endswith("-NOTFOUND") or shutil.which(doxygen) is None:
        print("api_reference: doxygen not found: install Debian's doxygen package "
              "(apt-get install doxygen; ./dev.sh installs it) and configure again")
        return 1
    # The Doxyfile as it is, with this output directory and the XML as well (`doxygen -` reads
    # the configuration from standard input; the later setting of a name wins). Relative paths in
    # it are from the source directory. The XML of an earlier run could name what is gone.
    config = (source_dir / "Doxyfile").read_text()
    config += f'\nOUTPUT_DIRECTORY = "{output_dir}"\nGENERATE_XML = YES\nXML_PROGRAMLISTING = NO\n'
    output_dir.mkdir(parents=True, exist_ok=True)
    shutil.rmtree(output_dir / "xml", ignore_errors=True)
    run = subprocess.run([doxygen, "-"], input=config, text=True, cwd=source_dir)
    if run.returncode != 0:
        print(f"api_reference: doxygen failed (exit code {run.returncode}): every warning above "
              "is an error (Doxyfile: WARN_AS_ERROR)")
        return 1
    missing = undocumented_names(output_dir / "xml", source_dir)
    for line in missing:
        print(line)
    if missing:
        print(f"api_reference: public names without a doc comment: {len(missing)}")
        return 1
    print(f"api_reference: no warning, no undocumented name; the HTML is "
          f"{output_dir / 'html' / 'index.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
