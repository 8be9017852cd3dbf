#!/usr/bin/python3
"""Writes nengo_test_unsupported's lines from a JUnit report of Nengo's suite on nefsim
(run_nengo_suite.sh BUILD --junitxml=FILE, with pytest.ini's list emptied): each failing test,
or each test function none of whose cases passed, with the reason its failure gives. The
list is for maintenance: every entry names what nefsim refuses or gets wrong, so the entries
shrink as the engine grows.

    unsupported_list.py REPORT.xml > list.txt
"""

import collections
import re
import sys
import xml.etree.ElementTree as ET


def reason(message):
    first = message.strip().splitlines()[0] if message.strip() else "fails"
    m = re.search(r"Unsupported: (.*?): (.*) is not supported by nefsim", first)
    if m:
        what = re.sub(r"\(.*\)", "", m.group(2))
        while re.search(r"<[^<>]*>", what):  # objects, by their kind: "<Connection from ...>"
            what = re.sub(r"<(\w+)[^<>]*>", r"a \1", what)
        return f"nefsim.nengo does not support {what.strip()}"
    first = re.sub(r"0x[0-9a-f]+", "", first)
    first = re.sub(r"<[^<>]*>", "<obj>", first)
    return "fails on nefsim: " + first[:100].replace('"', "'")


def main(path):
    by_function = collections.defaultdict(list)  # file::function -> [(id, outcome, reason)]
    for case in ET.parse(path).getroot().iter("testcase"):
        module = case.get("classname", "").replace(".", "/")
        name = case.get("name")
        node = f"{module}.py::{name}"  # nengo/tests/test_x.py::test_y[...]
        bad = case.find("failure")
        if bad is None:
            bad = case.find("error")
        outcome = "failed" if bad is not None else (
            "skipped" if case.find("skipped") is not None else "passed")
        why = reason(bad.get("message", "")) if bad is not None else ""
        by_function[node.split("[", 1)[0]].append((node, outcome, why))
    for function, cases in sorted(by_function.items()):
        failed = [c for c in cases if c[1] == "failed"]
        if not failed:
            continue
        if not any(c[1] == "passed" for c in cases):
            why = collections.Counter(c[2] for c in failed).most_common(1)[0][0]
            # Every case of a parametrized function, not another function named alike.
            pattern = function + "[*" if "[" in cases[0][0] else function
            print(f'    {pattern}\n        "{why}"')
        else:
            for node, _, why in failed:
                print(f'    {node}\n        "{why}"')


if __name__ == "__main__":
    main(sys.argv[1])
