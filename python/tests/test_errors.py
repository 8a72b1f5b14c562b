"""Every refused input raises a FormationError that names the argument or key, and is also
the builtin exception that fits (so `except ValueError` keeps working)."""

import copy

import numpy as np
import pytest

import formation
from conftest import P0


@pytest.fixture()
def sim(p0_short):
    return formation.Simulation(p0_short)


@pytest.mark.parametrize(
    "call, builtin, named",
    [
        (lambda p0, sim: formation.Simulation(p0, seed=-1), ValueError, "`seed`"),
        (lambda p0, sim: formation.run(p0, seed=2**64), ValueError, "`seed`"),
        (lambda p0, sim: p0.replace(seed=-5), ValueError, "`seed`"),
        (lambda p0, sim: formation.run(p0, duration=0.1, record_every=-1), ValueError, "`record_every`"),
        (lambda p0, sim: formation.run(p0, duration=0.1, record_every=0), ValueError, "`record_every`"),
        (lambda p0, sim: sim.observation(-1), IndexError, "`i`"),
        (lambda p0, sim: sim.observation(10), IndexError, "`i`"),
        (lambda p0, sim: sim.observation("first"), ValueError, "`i`"),
        (lambda p0, sim: sim.step(-3), ValueError, "`n`"),
        (lambda p0, sim: sim.step(2.5), ValueError, "`n`"),
        (lambda p0, sim: formation.Scenario.shipped("no_such_scenario"), KeyError, P0),
        (lambda p0, sim: formation.shipped_scenario_text("no_such_scenario"), KeyError, P0),
        (lambda p0, sim: formation.Eso(200.0, l=[2.0, 0.1]), ValueError, "`l`"),
        (lambda p0, sim: formation.Eso(200.0, l="abc"), ValueError, "`l`"),
        (lambda p0, sim: formation.AntiWindup(initial=[1.0]), ValueError, "`initial`"),
        (lambda p0, sim: formation.DisturbanceObserver([1.0, 2.0]), ValueError, "`l`"),
        (lambda p0, sim: formation.FixedTimeDifferentiator(kappa=[1.0, 2.0]), ValueError, "`kappa`"),
        (lambda p0, sim: formation.FixedTimeDifferentiator(substeps=2**70), ValueError, "`substeps`"),
        (lambda p0, sim: formation.FixedTimeDifferentiator(substeps=-1), ValueError, "`substeps`"),
        (lambda p0, sim: formation.BarrierPotential().cutoff_distance(-1.0), ValueError, "`tolerance`"),
        (lambda p0, sim: formation.velocity_consensus([0, 0, 0], [[1, 0, 0]], [1.0, 2.0]), ValueError, "`weights`"),
        (lambda p0, sim: p0.replace(duration=-5), ValueError, "simulation.duration"),
    ],
)
def test_refused_arguments_are_formation_errors_naming_the_argument(p0_short, sim, call, builtin, named):
    with pytest.raises(formation.FormationError) as e:
        call(p0_short, sim)
    assert isinstance(e.value, builtin), type(e.value).__mro__
    assert named in str(e.value)


def test_an_unknown_shipped_name_lists_the_shipped_ones():
    with pytest.raises(formation.UnknownScenarioError) as e:
        formation.Scenario.shipped("p0_colision_free")
    assert isinstance(e.value, formation.ScenarioError) and isinstance(e.value, KeyError)
    assert str(e.value).startswith("no shipped scenario `p0_colision_free`; there are: ")  # not quoted as KeyError would
    for name in formation.scenarios():
        assert name in str(e.value)
    assert e.value.argument == "name" and e.value.line is None


def test_argument_errors_carry_the_argument(sim):
    with pytest.raises(formation.ArgumentIndexError) as e:
        sim.observation(-1)
    assert e.value.argument == "i"
    assert isinstance(e.value, formation.ArgumentError)


def test_stepping_after_summary_is_a_simulation_error(p0_short):
    sim = formation.Simulation(p0_short, duration=0.1)
    sim.summary()
    for later in (sim.step, lambda: sim.time, sim.positions, sim.summary, lambda: sim.observation(0)):
        with pytest.raises(formation.SimulationError, match=r"`summary\(\)` was called"):
            later()


@pytest.mark.parametrize("l", [[2.0, 0.1, 0.1], (2.0, 0.1, 0.1), np.array([2.0, 0.1, 0.1])])
def test_blocks_take_any_sequence_of_three(l):
    assert formation.Eso(200.0, l=l).gains == formation.Eso(200.0).gains
    assert formation.AntiWindup(initial=l).state.tolist() == list(l)
    assert formation.DisturbanceObserver(l) is not None
    ftd = formation.FixedTimeDifferentiator(kappa=np.array([15.0, 75.0, 125.0]), kappa_bar=[15.0, 75.0, 125.0])
    assert ftd.exponents == formation.FixedTimeDifferentiator().exponents


def test_overrides_name_the_key_and_argument_not_a_line(p0):
    with pytest.raises(formation.ScenarioError) as e:
        p0.replace(duration=-5)
    assert e.value.key == "simulation.duration"
    assert e.value.argument == "duration"
    assert e.value.line is None and e.value.column is None
    assert str(e.value).startswith(f"scenarios/{P0}.toml: `simulation.duration`: ")
    with pytest.raises(formation.ScenarioError) as e:
        formation.Simulation(p0, duration=float("nan"))
    assert e.value.key == "simulation.duration" and e.value.line is None


@pytest.mark.parametrize(
    "edit, key",
    [
        (lambda d: d["simulation"].__setitem__("duration", -5.0), "simulation.duration"),
        (lambda d: d["simulation"].__setitem__("warp_speed", 9), "simulation.warp_speed"),
        (lambda d: d["agents"][3].__setitem__("mass", "heavy"), "agents[3].mass"),
        (lambda d: d["simulation"].__setitem__("seed", 2**70), "simulation.seed"),
        (lambda d: d["simulation"].__setitem__("seed", {1: 2}), "simulation.seed"),
    ],
)
def test_dict_errors_name_the_key_path_not_a_line_of_an_internal_text(p0, edit, key):
    d = copy.deepcopy(p0.to_dict())
    edit(d)
    with pytest.raises(formation.ScenarioError) as e:
        formation.Scenario.from_dict(d)
    assert isinstance(e.value, ValueError)
    assert e.value.key == key
    assert e.value.line is None and e.value.column is None
    assert str(e.value).startswith(f"<dict>: `{key}`: ")


def test_files_and_text_still_locate_errors_by_line(p0):
    text = p0.to_toml().replace("[simulation]\n", "[simulation]\nwarp_speed = 9\n", 1)
    with pytest.raises(formation.ScenarioError) as e:
        formation.Scenario.from_toml(text, name="mine.toml")
    assert e.value.line == text.splitlines().index("warp_speed = 9") + 1
    assert e.value.argument is None
