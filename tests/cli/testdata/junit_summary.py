#!/usr/bin/env python3
"""Reads a JUnit XML file as a CI system does (xml.etree) and prints one line per
testcase: NAME PASS|FAIL [TYPE: MESSAGE]; then the counts the suite declares."""
import sys
import xml.etree.ElementTree as ET

root = ET.parse(sys.argv[1]).getroot()
assert root.tag == "testsuites", root.tag
for suite in root.findall("testsuite"):
    cases = suite.findall("testcase")
    failed = 0
    for case in cases:
        failure = case.find("failure")
        if failure is None:
            print(case.get("name"), "PASS")
        else:
            failed += 1
            print(case.get("name"), "FAIL", failure.get("type") + ":", failure.get("message"))
    print("declared", suite.get("tests"), suite.get("failures"), "counted", len(cases), failed)
