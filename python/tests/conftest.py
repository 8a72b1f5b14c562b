"""Shared fixtures: the shipped P0 scenario and a short version of it."""

import pathlib

import pytest

import formation

REPO = pathlib.Path(__file__).resolve().parents[2]
P0 = "p0_collision_free_formation"


@pytest.fixture(scope="session")
def p0():
    return formation.Scenario.shipped(P0)


@pytest.fixture(scope="session")
def p0_short(p0):
    return p0.replace(duration=3.0)


@pytest.fixture(scope="session")
def p0_run(p0_short):
    return formation.run(p0_short)
