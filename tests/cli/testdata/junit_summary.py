#!/usr/bin/env python3
"""Reads a JUnit XML file as a CI system does (xml.etree) and prints one line per
testcase: NAME PASS|FAIL|ERROR [TYPE: MESSAGE] time=SECONDS; then one line per
suite property, "property NAME VALUE"; then the counts the suite declares (tests,
failures, errors) beside the counts of the elements it holds."""
import sys
import xml.etree.ElementTree as ET

root = ET.parse(sys.argv[1]).getroot()
assert root.tag == "testsuites", root.tag
for suite in root.findall("testsuite"):
    cases = suite.findall("testcase")
    failed = errored = 0
    for case in cases:
        failure, error = case.find("failure"), case.find("error")
        time = "time=%s" % case.get("time")
        if failure is not None:
            failed += 1
            print(case.get("name"), "FAIL", failure.get("type") + ":", failure.get("message"), time)
        elif error is not None:
            errored += 1
            print(case.get("name"), "ERROR", error.get("type") + ":", error.get("message"), time)
        else:
            print(case.get("name"), "PASS", time)
    for prop in suite.findall("properties/property"):
        print("property", prop.get("name"), prop.get("value"))
    print("declared", suite.get("tests"), suite.get("failures"), suite.get("errors"),
          "counted", len(cases), failed, errored)
