"""The HTML report renders valid SVG: every figure parses as XML and holds finite numbers."""

import os
import re
import xml.etree.ElementTree as ET

import pytest


@pytest.fixture(scope="module")
def html():
    path = os.environ.get("FORMATION_TEST_REPORT")
    assert path, "set FORMATION_TEST_REPORT to a report.html written by `formation run --report`"
    with open(path, encoding="utf-8") as f:
        return f.read()


def test_every_svg_is_well_formed_xml(html):
    svgs = re.findall(r"<svg .*?</svg>", html, flags=re.S)
    assert len(svgs) >= 10
    for svg in svgs:
        root = ET.fromstring(svg)
        assert root.tag.endswith("svg")
        assert root.get("id")


def test_paths_hold_finite_coordinates(html):
    for d in re.findall(r' d="([^"]*)"', html):
        for number in re.findall(r"[-+]?[0-9]*\.?[0-9]+(?:e[-+]?[0-9]+)?|nan|inf", d, flags=re.I):
            assert number.lower() not in ("nan", "inf"), d[:80]
