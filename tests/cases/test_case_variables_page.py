#!/usr/bin/python3
"""docs/reference/case_variables.md is generated (run_ship_case.py --list-variables from
icefoam.case.VARIABLES), never hand-kept: the page in the repository must be the one the
code generates now. Usage: test_case_variables_page.py"""
from icefoam import case_interface, testing

with open(case_interface.PAGE) as f:
    current = f.read()
testing.check(current.rstrip("\n") == case_interface.markdown().rstrip("\n"),
              "docs/reference/case_variables.md is current (else: scripts/run_ship_case.py --list-variables > "
              "docs/reference/case_variables.md)")
testing.finish()
