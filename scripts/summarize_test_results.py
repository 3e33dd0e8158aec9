#!/usr/bin/env python3
"""Counts passed/failed/skipped test cases over every JUnit XML file below a
folder (gtest, rostest and pytest all write that format), lists the failures,
prints "N passed, N failed[, N skipped]" and exits 1 on any failure or when
nothing ran."""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path


def count(results_dir):
    passed, failed, skipped = 0, [], 0
    for xml in sorted(Path(results_dir).rglob("*.xml")):
        try:
            root = ET.parse(xml).getroot()
        except ET.ParseError as exc:
            failed.append(f"{xml.name}: unreadable result file ({exc})")
            continue
        cases = list(root.iter("testcase"))
        if not cases and (root.get("failures", "0") != "0" or root.get("errors", "0") != "0"):
            failed.append(f"{xml.name}: suite failed without test cases")
        for case in cases:
            name = f"{xml.stem}: {case.get('classname', '')}.{case.get('name', '')}"
            if case.find("failure") is not None or case.find("error") is not None:
                failed.append(name)
            elif case.find("skipped") is not None or case.get("status") == "notrun":
                skipped += 1
            else:
                passed += 1
    return passed, failed, skipped


def main():
    results_dir = sys.argv[1] if len(sys.argv) > 1 else "build/.ws/build/test_results"
    passed, failed, skipped = count(results_dir)
    for name in failed:
        print(f"FAILED  {name}")
    line = f"{passed} passed, {len(failed)} failed"
    if skipped:
        line += f", {skipped} skipped"
    print(line)
    return 1 if failed or passed == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
