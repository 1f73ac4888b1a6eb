"""graspstab.plan, Planner and PlanResult: the CLI's JSON (`graspstab plan`), the best
grasps re-evaluated, the landscape arrays, a plan split into parts, pickling and bad input."""

from __future__ import annotations

import json
import pickle
import subprocess
from pathlib import Path
from typing import Any, Dict, List

import numpy as np
import pytest

import graspstab as gs
from conftest import REPO, cli_binary

PLAN_FILE = REPO / "examples" / "plan" / "yamada-example-1-plan.toml"
STADIUM = REPO / "examples" / "yamada-example-1-stadium.toml"
# Small but not trivial: a 7 x 7 grid of the two tip angles, two refined grasps.
SMALL: Dict[str, Any] = dict(samples=49, top=2, refine=12)


def run_cli(path: Path, *args: str) -> Dict[str, Any]:
    exe = cli_binary()
    if exe is None:
        pytest.skip("the graspstab CLI is not built (set GRASPSTAB_CLI or cargo build -p graspstab-cli)")
    out = subprocess.run([str(exe), "plan", str(path), *args], capture_output=True, text=True, check=True)
    result: Dict[str, Any] = json.loads(out.stdout)
    return result


@pytest.fixture(scope="module")
def small() -> gs.PlanResult:
    return gs.plan(PLAN_FILE, **SMALL)


def test_to_dict_equals_the_cli_json_on_the_plan_file(small: gs.PlanResult) -> None:
    cli = run_cli(PLAN_FILE, "--samples", "49", "--top", "2", "--refine", "12")
    assert small.to_dict() == cli
    assert json.loads(small.to_json()) == cli


def test_to_dict_equals_the_cli_json_with_options() -> None:
    args = ["--samples", "30", "--top", "3", "--refine", "5", "--rank", "epsilon", "--mu", "0.3", "--length", "0.05"]
    cli = run_cli(PLAN_FILE, *args)
    py = gs.plan(PLAN_FILE, samples=30, top=3, refine=5, rank="epsilon", mu=0.3, length=0.05).to_dict()
    assert py == cli
    assert py["rank"] == "epsilon" and py["mu"] == 0.3 and py["length"] == 0.05


def test_ranges_from_python_equal_the_same_ranges_in_a_file(tmp_path: Path) -> None:
    # The stadium example with finger 1's tip angle and the grip as ranges in the file, for
    # the CLI; the same ranges given to gs.plan with the grasp file read by gs.load.
    text = STADIUM.read_text().replace("tip_angle_deg = 45.0", "tip_angle_deg = [20.0, 70.0]", 1)
    text = text.replace("grip = 10.0 ", "grip = [5.0, 15.0] ", 1)
    assert text.count("[20.0, 70.0]") == 1 and text.count("[5.0, 15.0]") == 1
    path = tmp_path / "ranges.toml"
    path.write_text(text)
    cli = run_cli(path, "--samples", "25", "--top", "2", "--refine", "8")
    ranges = {"finger[1].place.tip_angle_deg": (20.0, 70.0), "forces.grip": [5.0, 15.0]}
    result = gs.plan(gs.load(STADIUM), ranges, samples=25, top=2, refine=8)
    assert result.to_dict() == cli
    assert result.keys == ["finger[1].place.tip_angle", "forces.grip"]
    assert result.parameters[0]["low"] == pytest.approx(np.radians(20.0), rel=1e-15)
    # A Python range replaces the file's: the plan file's tip angle of finger 2 fixed.
    fixed = gs.plan(PLAN_FILE, {"finger[2].place.tip_angle_deg": -45.0}, samples=9, top=1, refine=0)
    assert fixed.keys == ["finger[1].place.tip_angle"]
    assert fixed.values.shape == (9, 1)


def test_top_grasps_reproduce_their_margins(small: gs.PlanResult) -> None:
    # Refinements that climb to the same corner are one grasp.
    assert 1 <= len(small.top) <= 2
    previous = np.inf
    for i, best in enumerate(small.top):
        assert best.rank == i + 1
        margin = best.metrics["margin"]
        assert 0 < margin <= previous
        previous = margin
        analysis = best.grasp.evaluate()
        assert analysis.stable
        assert analysis.margin == pytest.approx(margin, rel=1e-12, abs=0.0)
        assert analysis.length == small.length
        assert best.analysis.margin == pytest.approx(margin, rel=1e-12, abs=0.0)
        assert set(best.values) == {
            "finger[1].place.at.angle",
            "finger[1].place.tip_angle",
            "finger[2].place.at.angle",
            "finger[2].place.tip_angle",
            "forces.grip",
        }
        assert best.values["forces.grip"] == 10.0
        assert best.gain == pytest.approx(best.metrics["margin"] - best.sampled["margin"], rel=1e-12, abs=1e-15)
        assert best.gain >= 0.0 and 0 < best.evaluations <= SMALL["refine"]
        assert best.grasp.forces_mode == "explicit"
        assert len(best.placements) == 2 and all(p is not None for p in best.placements)
        # The sampled candidate is a row of the landscape, with the sampled metrics.
        assert small.margin[best.sample] == best.sampled["margin"]
        assert small.rejection[best.sample] == 0


def test_counts_add_up(small: gs.PlanResult) -> None:
    counts = small.counts
    assert list(counts) == list(gs.REJECTIONS) and len(gs.REJECTIONS) == 9
    assert sum(counts.values()) + small.accepted == small.candidates == len(small) == 49
    for i, code in enumerate(gs.REJECTIONS):
        mask = small.rejected(code)
        assert mask.dtype == np.bool_ and int(mask.sum()) == counts[code]
        np.testing.assert_array_equal(mask, small.rejection == i + 1)
    assert int(small.stable.sum()) == small.accepted
    assert small.to_dict()["rejected"] == counts
    assert small.accepted > 0 and small.accepted < small.candidates  # both kinds in this grid


def test_landscape_shapes_and_nan_pattern(small: gs.PlanResult) -> None:
    n, d = small.candidates, len(small.keys)
    assert small.values.shape == (n, d) == (49, 2) and small.values.dtype == np.float64
    assert small.rejection.shape == (n,) and small.rejection.dtype == np.uint8
    assert small.sampling == {"kind": "grid", "per_axis": 7, "seed": None}
    # The grid: 7 tip angles of finger 1 in [0, 90] deg, 7 of finger 2 in [-90, 0] deg.
    np.testing.assert_allclose(np.unique(small.values[:, 0]), np.radians(np.linspace(0.0, 90.0, 7)), rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(np.unique(small.values[:, 1]), np.radians(np.linspace(-90.0, 0.0, 7)), rtol=1e-14, atol=1e-15)
    rejected = small.rejection != 0
    for name in ("margin", "finger_margin", "epsilon", "sigma_min"):
        column = getattr(small, name)
        assert column.shape == (n,) and column.dtype == np.float64
        np.testing.assert_array_equal(np.isnan(column), rejected)
    assert np.all(small.margin[~rejected] > 0)  # accepted candidates are stable
    # The refined best is at least the best sample (it may have been refined from another
    # sample that climbed higher; --distinct keeps one of grasps that meet).
    assert small.top[0].metrics["margin"] >= np.nanmax(small.margin)
    with pytest.raises(ValueError, match="read-only"):
        small.margin[0] = 1.0  # the result's arrays are the plan's


def test_a_plan_split_into_parts_equals_one_run(small: gs.PlanResult) -> None:
    planner = gs.Planner(PLAN_FILE, **SMALL)
    assert planner.candidates == 49 and planner.keys == small.keys
    bounds = [(30, 49), (0, 10), (10, 30)]
    parts = [planner.sample(a, b) for a, b in bounds]
    assert [(p.start, p.stop, len(p)) for p in parts] == [(30, 49, 19), (0, 10, 10), (10, 30, 20)]
    whole = planner.finish(parts)
    assert whole.to_json() == small.to_json()  # byte-equal
    assert whole.to_dict() == small.to_dict()
    np.testing.assert_array_equal(whole.margin, small.margin)
    np.testing.assert_array_equal(whole.values, small.values)
    assert planner.run().to_json() == small.to_json()
    # One part's arrays are the rows of the landscape.
    np.testing.assert_array_equal(parts[2].values, small.values[10:30])
    np.testing.assert_array_equal(parts[2].rejection, small.rejection[10:30])
    np.testing.assert_array_equal(parts[2].epsilon, small.epsilon[10:30])
    # stop past the end is clamped; an empty part is allowed.
    assert len(planner.sample(40, 10**6)) == 9 and len(planner.sample(49)) == 0
    np.testing.assert_array_equal(planner.sample(np.int64(3), np.int64(5)).margin, small.margin[3:5])


def test_parts_that_do_not_tile_the_plan_are_refused() -> None:
    planner = gs.Planner(PLAN_FILE, samples=16, top=1, refine=0)
    a, b = planner.sample(0, 8), planner.sample(8, 16)
    with pytest.raises(gs.GraspError, match="cover candidates 0..8, the plan has 16") as e:
        planner.finish([a])
    assert e.value.key == "parts"
    with pytest.raises(gs.GraspError, match="leave out candidates from 8"):
        planner.finish([a, planner.sample(10, 16)])
    with pytest.raises(gs.GraspError, match="repeat"):
        planner.finish([a, planner.sample(4, 16)])
    other = gs.Planner(PLAN_FILE, {"finger[1].place.tip_angle_deg": (10.0, 80.0)}, samples=16, top=1, refine=0)
    with pytest.raises(gs.GraspError, match="not of this plan"):
        planner.finish([a, other.sample(8, 16)])
    with pytest.raises(TypeError):
        planner.finish([a, "b"])  # type: ignore[list-item]
    assert planner.finish([b, a]).to_json() == planner.run().to_json()


def test_pickling_round_trips(small: gs.PlanResult) -> None:
    planner = gs.Planner(gs.load(STADIUM), {"finger[2].place.at.angle_deg": (150.0, 210.0)}, samples=9, top=1, refine=4, seed=3)
    again = pickle.loads(pickle.dumps(planner))
    assert again.keys == planner.keys == ["finger[2].place.at.angle"] and again.candidates == 9
    part = pickle.loads(pickle.dumps(planner.sample(0, 5)))
    assert (part.start, part.stop) == (0, 5)
    assert again.finish([part, planner.sample(5, 9)]).to_json() == planner.run().to_json()
    restored = pickle.loads(pickle.dumps(small))
    assert restored.to_json() == small.to_json()
    np.testing.assert_array_equal(restored.sigma_min, small.sigma_min)
    from_file = pickle.loads(pickle.dumps(gs.Planner(PLAN_FILE, samples=4, top=1, refine=0)))
    assert from_file.run().to_dict() == gs.plan(PLAN_FILE, samples=4, top=1, refine=0).to_dict()


def test_the_same_seed_gives_the_same_plan() -> None:
    # Three searched parameters: the Kronecker sequence, whose offset is the seed.
    ranges = {"forces.grip": (5.0, 15.0)}
    a = gs.plan(PLAN_FILE, ranges, samples=40, top=1, refine=5, seed=7)
    b = gs.plan(PLAN_FILE, ranges, samples=40, top=1, refine=5, seed=7)
    c = gs.plan(PLAN_FILE, ranges, samples=40, top=1, refine=5, seed=8)
    assert a.sampling == {"kind": "kronecker", "per_axis": None, "seed": 7}
    assert a.to_json() == b.to_json()
    np.testing.assert_array_equal(a.values, b.values)
    assert not np.array_equal(a.values, c.values)
    assert a.values.shape == (40, 3)
    grid = gs.plan(PLAN_FILE, ranges, samples=40, top=1, refine=0, sampling="grid")
    assert grid.sampling == {"kind": "grid", "per_axis": 3, "seed": None} and grid.candidates == 27


def test_an_explicit_grasp_needs_placed_fingers_and_a_grip(small: gs.PlanResult) -> None:
    explicit = small.top[0].grasp  # explicit forces, no [finger.place]
    with pytest.raises(gs.GraspError) as e:
        gs.plan(explicit)
    assert e.value.key == "forces.mode" and "balance" in e.value.reason
    with pytest.raises(gs.GraspError) as e:
        gs.plan(explicit, {"finger[1].place.tip_angle": (0.0, 1.0)})
    assert e.value.key == "finger[1].place.tip_angle" and "not placed" in e.value.reason
    # With a grip range it is a plan over the grip alone, the fingers where they are.
    grip = gs.plan(explicit, {"forces.grip": (5.0, 15.0)}, samples=5, top=1, refine=0)
    assert grip.keys == ["forces.grip"] and grip.candidates == 5
    np.testing.assert_allclose(grip.values[:, 0], np.linspace(5.0, 15.0, 5), rtol=1e-15)


@pytest.mark.parametrize(
    "kwargs, error, key, words",
    [
        (dict(samples=-1), gs.GraspError, "samples", ">= 0"),
        (dict(samples=2**70), gs.GraspError, "samples", "at most"),
        (dict(samples=2**40), gs.GraspError, "samples", "at most"),
        (dict(samples=0), gs.GraspError, "samples", "at least 1"),
        (dict(top=-3), gs.GraspError, "top", ">= 0"),
        (dict(refine=10**30), gs.GraspError, "refine", "at most"),
        (dict(seed=-1), gs.GraspError, "seed", ">= 0"),
        (dict(seed=2**64), gs.GraspError, "seed", "at most"),
        (dict(mu=-0.1), gs.GraspError, "mu", ">= 0"),
        (dict(mu=float("nan")), gs.GraspError, "mu", "finite"),
        (dict(length=0.0), gs.GraspError, "length", "> 0"),
        (dict(distinct=-0.1), gs.GraspError, "distinct", "[0, 1]"),
        (dict(distinct=float("nan")), gs.GraspError, "distinct", "[0, 1]"),
        (dict(samples=True), TypeError, None, "bool"),
        (dict(samples=4.0), TypeError, None, "integer"),
        (dict(top="5"), TypeError, None, "integer"),
        (dict(rank="best"), ValueError, None, "margin"),
        (dict(sampling="random"), ValueError, None, "kronecker"),
        (dict(mu="0.5"), TypeError, None, "mu"),
    ],
)
def test_bad_options(kwargs: Dict[str, Any], error: type, key: Any, words: str) -> None:
    with pytest.raises(error) as e:
        gs.plan(PLAN_FILE, **kwargs)
    assert words in str(e.value), str(e.value)
    if key is not None:
        assert e.value.key == key  # type: ignore[attr-defined]
        assert isinstance(e.value, ValueError) and not isinstance(e.value, OverflowError)


@pytest.mark.parametrize(
    "ranges, error, key, words",
    [
        ({"finger[3].place.at.s": 0.5}, gs.GraspError, "finger[3].place.at.s", "2 fingers"),
        ({"finger[1].place.at.side": 0.5}, gs.GraspError, "finger[1].place.at.side", "not a key"),
        ({"object.mass": (0.0, 1.0)}, gs.GraspError, "object.mass", "not a key"),
        ({"forces.grip": (15.0, 5.0)}, gs.GraspError, "forces.grip", "reversed"),
        ({"forces.grip": (5.0, float("inf"))}, gs.GraspError, "forces.grip", "finite"),
        ({"forces.grip": (1.0, 2.0, 3.0)}, gs.GraspError, "forces.grip", "two numbers"),
        ({"forces.grip": float("nan")}, gs.GraspError, "forces.grip", "finite"),
        ({"finger[1].place.at.s": 0.2, "finger[1].place.at.angle": 0.1}, gs.GraspError, "finger[1].place.at.angle", "same value"),
        ({"forces.grip": "10"}, TypeError, None, "forces.grip"),
        ({"forces.grip": ("a", 2.0)}, TypeError, None, "forces.grip"),
        ({1: 2.0}, TypeError, None, "keys are strings"),
        ([("forces.grip", 1.0)], TypeError, None, "mapping"),
    ],
)
def test_bad_ranges(ranges: Any, error: type, key: Any, words: str) -> None:
    with pytest.raises(error) as e:
        gs.plan(PLAN_FILE, ranges, samples=4)
    assert words in str(e.value), str(e.value)
    if key is not None:
        assert e.value.key == key  # type: ignore[attr-defined]


def test_bad_grasps_and_indices(tmp_path: Path) -> None:
    with pytest.raises(TypeError, match="Grasp"):
        gs.plan(42)  # type: ignore[arg-type]
    with pytest.raises(gs.GraspError):
        gs.plan(tmp_path / "missing.toml")
    # A grasp without placed fingers has nothing to search but the grip; without a shape
    # it cannot be planned at all.
    with pytest.raises(gs.GraspError) as e:
        gs.plan(gs.load(REPO / "examples" / "yamada-example-1.toml"), {"forces.grip": (5.0, 15.0)})
    assert e.value.key == "object.shape"
    with pytest.raises(gs.GraspError) as e:
        gs.plan(gs.load(STADIUM), {"finger[1].place.at.angle": (0.0, 7.0)})
    assert e.value.key == "finger[1].place.at.angle" and "one turn" in e.value.reason
    planner = gs.Planner(PLAN_FILE, samples=4, top=1, refine=0)
    with pytest.raises(gs.GraspError, match=">= 0") as e:
        planner.sample(-1, 2)
    assert e.value.key == "start"
    with pytest.raises(gs.GraspError, match="at most") as e:
        planner.sample(0, 2**64)
    assert e.value.key == "stop"
    with pytest.raises(ValueError, match="unreachable"):
        gs.plan(PLAN_FILE, samples=1, top=0, refine=0).rejected("far")


def test_the_result_describes_itself(small: gs.PlanResult) -> None:
    assert small.rank == "margin" and small.mu == 0.5 and small.length == pytest.approx(0.02, rel=1e-15)  # R of the stadium
    assert "PlanResult(" in repr(small) and "candidates=49" in repr(small)
    assert "rank=1" in repr(small.top[0])
    planner = gs.Planner(PLAN_FILE, samples=4)
    assert "Planner(" in repr(planner) and planner.sampling == {"kind": "grid", "per_axis": 2, "seed": None}
    assert planner.length == small.length and planner.parameters == small.parameters
    parts: List[gs.PlanSamples] = [planner.sample()]
    assert "PlanSamples(start=0, stop=4" in repr(parts[0])


def test_top_grasps_say_where_they_stand() -> None:
    # Example 1's best is the corner theta = +-90 deg: both tip angles at a bound, the
    # refinement converged, no fragile contact (kappa_o L = 100 * 0.02 = 2 on the stadium).
    p = gs.plan(PLAN_FILE, samples=49, top=3)
    best = p.top[0]
    assert best.converged and best.evaluations > 0
    assert best.at_bounds == [
        {"key": "finger[1].place.tip_angle", "bound": "high", "value": best.values["finger[1].place.tip_angle"]},
        {"key": "finger[2].place.tip_angle", "bound": "low", "value": best.values["finger[2].place.tip_angle"]},
    ]
    assert best.fragile == []
    d = p.to_dict()
    assert d["distinct"] == 0.05
    assert d["top"][0]["converged"] is True
    assert d["top"][0]["at_bounds"] == best.at_bounds
    assert d["top"][0]["fragile_contacts"] == []
    # Not refined: not converged.
    assert not gs.plan(PLAN_FILE, samples=49, top=1, refine=0).top[0].converged


def test_distinct_keeps_the_top_apart() -> None:
    keys = None
    for distinct in (0.0, 0.3):
        p = gs.plan(PLAN_FILE, samples=100, top=5, refine=0, distinct=distinct)
        keys = p.parameters
        width = [k["high"] - k["low"] for k in keys]
        points = [[g.values[k["key"]] for k in keys] for g in p.top]
        for i, a in enumerate(points):
            for b in points[:i]:
                gap = max(abs(x - y) / w for x, y, w in zip(a, b, width))
                assert gap >= distinct, (distinct, a, b)
        if distinct == 0.0:
            assert len(p.top) == 5
    pickled = pickle.loads(pickle.dumps(gs.plan(PLAN_FILE, samples=16, top=2, refine=0, distinct=0.4)))
    assert pickled.to_dict()["distinct"] == 0.4
