"""Property tests (hypothesis) of every Python entry point on hostile input.

Random grasps built through the Python API, random grasp and constant-force file texts,
random values (any float incl. NaN, infinities, huge and negative, wrong types, numpy
arrays of every dtype and of wrong shapes) and batch and boundary calls. The property:
a call either succeeds, with finite results, or raises one of the documented exceptions
(`GraspError`, a `ValueError` with a non-empty reason; `ValueError` for a bad option or
shape; `TypeError` for a value of the wrong type) with a message. Anything else (a panic
surfacing as `pyo3_runtime.PanicException`, a `RuntimeError`, an `OverflowError`, a
`KeyError`, ...) fails the test. The example counts keep the file well under 60 s.
"""

from __future__ import annotations

import math
import os
import re
from pathlib import Path
from typing import Any, Callable, List, Optional, Sequence, Tuple

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import graspstab as gs
from conftest import REPO, yamada_finger

EXAMPLES = REPO / "examples"
GRASP_FILES = sorted(p for p in EXAMPLES.glob("*.toml") if not p.name.startswith("constant-force"))
CONSTANT_FORCE_FILES = sorted(EXAMPLES.glob("constant-force-*.toml"))
ERROR_FILES = sorted((REPO / "tests" / "data" / "errors").glob("*.toml"))

# The documented exceptions of the API (GraspError is a ValueError).
DOCUMENTED = (ValueError, TypeError)

# Derandomized: the test suite (CI) runs the same examples every time, so a verdict does not
# depend on the day; GRASPSTAB_HYPOTHESIS_RANDOM=1 explores new ones (run it by hand, with
# a larger GRASPSTAB_HYPOTHESIS_EXAMPLES, and turn what it finds into a regression test).
SETTINGS = settings(
    max_examples=int(os.environ.get("GRASPSTAB_HYPOTHESIS_EXAMPLES", "40")),
    derandomize=os.environ.get("GRASPSTAB_HYPOTHESIS_RANDOM") != "1",
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
    database=None,
)


def call(f: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """`f(*args, **kwargs)`, or `None` when it raises a documented exception with a
    message; any other exception (a panic included: pyo3's PanicException is a
    BaseException) becomes an AssertionError naming it."""
    try:
        return f(*args, **kwargs)
    except DOCUMENTED as e:
        assert str(e), f"{type(e).__name__} without a message"
        if isinstance(e, gs.GraspError):
            assert e.reason, f"GraspError without a reason: {e!r}"
        return None
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as e:  # noqa: BLE001 - the point of the test
        raise AssertionError(f"undocumented exception {type(e).__module__}.{type(e).__name__}: {e}") from e


def finite(x: Any, what: str) -> None:
    """Every number in `x` (nested dicts, lists, arrays) is finite."""
    if isinstance(x, dict):
        for k, v in x.items():
            finite(v, f"{what}.{k}")
    elif isinstance(x, (list, tuple)):
        for i, v in enumerate(x):
            finite(v, f"{what}[{i}]")
    elif isinstance(x, np.ndarray):
        if x.dtype.kind == "f":
            assert np.isfinite(x).all(), f"{what} holds non-finite numbers: {x}"
    elif isinstance(x, float):
        assert math.isfinite(x), f"{what} = {x}"


# ---- values -------------------------------------------------------------------------

HOSTILE_FLOATS = st.sampled_from(
    [0.0, -0.0, -1.0, 1e-320, -1e-300, 1e300, -1e300, 1.7976931348623157e308, math.inf, -math.inf, math.nan]
)
ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True) | HOSTILE_FLOATS


def near(value: float) -> st.SearchStrategy[float]:
    """Mostly `value` changed a little (so analyses succeed and reach deep code),
    sometimes any float at all."""
    scaled = st.floats(-2.0, 2.0).map(lambda k: value * (1.0 + k))
    return st.one_of(st.just(value), scaled, scaled, ANY_FLOAT)


NUMPY_DTYPES = st.sampled_from(
    [np.float64, np.float32, np.float16, np.int64, np.int8, np.uint8, np.bool_, np.complex128, np.str_, np.object_]
)


def arrays(shape: Optional[Sequence[int]] = None) -> st.SearchStrategy[Any]:
    """Numpy arrays of any dtype, of `shape` (or of any small shape), NaN and infinities
    included; and the same as plain lists."""
    shapes = st.just(tuple(shape)) if shape is not None else hnp.array_shapes(min_dims=0, max_dims=4, max_side=4)

    def build(dtype: Any, shp: Any) -> st.SearchStrategy[Any]:
        if dtype is np.str_:
            return hnp.arrays(np.dtype("U3"), shp)
        if dtype is np.object_:
            return hnp.arrays(object, shp, elements=st.one_of(st.none(), st.text(max_size=2), ANY_FLOAT))
        return hnp.arrays(dtype, shp)

    as_array = st.tuples(NUMPY_DTYPES, shapes).flatmap(lambda t: build(*t))
    as_float64 = shapes.flatmap(lambda shp: hnp.arrays(np.float64, shp, elements=ANY_FLOAT))
    return st.one_of(as_float64, as_float64, as_array, as_float64.map(lambda a: a.tolist()))


ANY_VALUE = st.one_of(
    ANY_FLOAT,
    st.integers(),
    st.integers(min_value=2**62, max_value=2**80),
    st.booleans(),
    st.none(),
    st.text(max_size=8),
    st.lists(ANY_FLOAT, max_size=4),
    arrays(),
    st.builds(dict),
)


# ---- grasps built through the API ---------------------------------------------------


@st.composite
def built_grasps(draw: st.DrawFn) -> Optional[gs.Grasp]:
    """A grasp built from `Joint`, `Tip`, `Contact`, `Finger`, `Object` (mostly Example 1's
    values changed a little; 0-3 fingers of 0-4 joints), or `None` when the API refused
    it with a documented exception."""
    # Each grasp is exact (Example 1), mildly changed (it still analyses) or hostile.
    mode = draw(st.sampled_from(["exact", "mild", "mild", "hostile"]))

    def num(value: float) -> float:
        if mode == "exact":
            return value
        if mode == "mild":
            return draw(st.floats(-0.05, 0.05).map(lambda k: value * (1.0 + k)))
        return draw(near(value))

    n_fingers = draw(st.sampled_from([2, 2, 2, 2, 1, 3, 0]))
    fingers = []
    for k in range(n_fingers):
        side = 1.0 if k % 2 == 0 else -1.0
        n_joints = draw(st.sampled_from([3, 3, 3, 2, 1, 0, 4]))
        # Example 1's finger (Table 2) on this side: 45° joints, 3 cm links.
        q = [math.pi / 4 if side > 0 else 3 * math.pi / 4] + [side * math.pi / 4] * 3
        joints = [
            call(
                gs.Joint,
                draw(st.sampled_from(["revolute", "revolute", "revolute", "prismatic"])),
                num(q[j]),
                offset=(num(0.03 if j else 0.0), num(0.0)),
                stiffness=num(1.0),
                mass=num(0.04),
                com=[num(0.015), num(0.0)],
            )
            for j in range(n_joints)
        ]
        tip = call(
            gs.Tip,
            offset=(num(0.03), num(0.0)),
            contact_angle=num(side * math.pi / 4),
            radius=num(0.005),
        )
        contact = call(
            gs.Contact,
            draw(st.sampled_from(["rolling", "sliding"])),
            num(100.0),
            friction=None if mode == "exact" else draw(st.none() | st.just(num(0.5))),
        )
        if any(x is None for x in [*joints, tip, contact]):
            return None
        finger = call(gs.Finger, joints, tip, contact, base=(num(side * 0.025), num(0.0)))
        if finger is None:
            return None
        fingers.append(finger)
    obj = call(gs.Object, num(0.5), com=[num(0.0), num(0.0)])
    if obj is None:
        return None
    return call(
        gs.Grasp,
        fingers,
        gravity=(num(0.0), num(-9.8)),
        object=obj,
        grip=num(10.0),
        # The name is the user's own text and the SVG shows it as a title: a name that
        # spells "NaN" or "inf" is not a non-finite number, so the SVG oracle skips those.
        name=draw(st.text(max_size=6).filter(lambda s: re.search(r"NaN|inf", s) is None)),
    )


def check_analysis(a: Any) -> None:
    """An analysis that was returned is finite everywhere and serialises."""
    if a is None:
        return
    for name in ("wrench", "stiffness", "eigenvalues", "eigenvectors", "scaled_eigenvalues"):
        finite(getattr(a, name), name)
    finite(a.margin, "margin")
    d = a.to_dict()
    finite(d, "to_dict()")
    assert a.to_json().startswith("{")
    for f in a.fingers:
        finite(f.force, "finger.force")
        finite(f.joint_torques, "finger.joint_torques")


def exercise(g: gs.Grasp, data: st.DataObject) -> None:
    """Everything a user calls on a grasp, with hostile arguments."""
    check_analysis(call(g.evaluate, sensitivity=data.draw(st.booleans()), terms=data.draw(st.sampled_from(["full", "structural", "Full", ""]))))
    check_analysis(call(g.evaluate, length=data.draw(st.none() | ANY_FLOAT)))
    text = call(g.to_toml)
    if text is not None:
        again = call(gs.loads, text)
        if again is not None:
            assert again.to_toml() == text, "to_toml does not read back to itself"
    keys = call(g.keys) or []
    key = data.draw(st.sampled_from(keys) if keys else st.text(max_size=20))
    key = data.draw(st.sampled_from([key, key + "x", "object.mas", "finger[99].joint[1].mass", "", "finger[*]"]))
    call(g.get, key)
    h = g.copy()
    if call(h.set, key, data.draw(ANY_VALUE)) is not None:
        check_analysis(call(h.evaluate))
    for attr in (
        "gravity",
        "object_mass",
        "grip",
        "joint_positions",
        "link_masses",
        "forces",
        "object_curvatures",
        "finger_curvatures",
    ):
        h = g.copy()
        old = call(getattr, h, attr)
        value = data.draw(
            st.one_of(ANY_VALUE, arrays(np.shape(old)) if old is not None else ANY_VALUE),
            label=attr,
        )
        call(setattr, h, attr, value)
        check_analysis(call(h.evaluate))
    svg = call(
        g.draw,
        stiffness=data.draw(st.booleans()),
        width=data.draw(st.sampled_from([1000, 400, 200, 1, 10**6])),
        height=data.draw(st.sampled_from([680, 200, 1])),
        labels=data.draw(st.booleans()),
        force_scale=data.draw(st.none() | ANY_FLOAT),
    )
    if svg is not None:
        assert re.search(r"\b(NaN|inf)\b", svg) is None, "the SVG holds NaN or inf"


@SETTINGS
@given(grasp=built_grasps(), data=st.data())
def test_grasps_built_through_the_api(grasp: Optional[gs.Grasp], data: st.DataObject) -> None:
    assume(grasp is not None)
    assert grasp is not None
    exercise(grasp, data)


# ---- file texts ---------------------------------------------------------------------

NUMBER = re.compile(r"(?<![\w.\-])-?\d+(\.\d+)?([eE][-+]?\d+)?(?![\w.])")
LITERALS = st.sampled_from(
    ["nan", "-inf", "+inf", "1e400", "-1e400", "0", "-0.0", "1e-320", "-1", "9223372036854775808", '"x"', "true", "[1.0, 2.0]", "{ x = 1 }", "", "0x10"]
)


@st.composite
def file_texts(draw: st.DrawFn, files: List[Path]) -> str:
    """A file of `files` with a few numbers replaced (any float, a hostile literal),
    lines deleted or duplicated, or random text spliced in."""
    text = files[draw(st.integers(0, len(files) - 1))].read_text()
    for _ in range(draw(st.integers(0, 4))):
        how = draw(st.integers(0, 5))
        lines = text.split("\n")
        if how <= 1:
            numbers = list(NUMBER.finditer(text))
            if numbers:
                m = numbers[draw(st.integers(0, len(numbers) - 1))]
                new = draw(LITERALS) if how == 0 else repr(draw(ANY_FLOAT))
                text = text[: m.start()] + new + text[m.end() :]
        elif how == 2 and lines:
            del lines[draw(st.integers(0, len(lines) - 1))]
            text = "\n".join(lines)
        elif how == 3 and lines:
            i = draw(st.integers(0, len(lines) - 1))
            lines.insert(i, lines[i])
            text = "\n".join(lines)
        else:
            at = draw(st.integers(0, len(text)))
            text = text[:at] + draw(st.text(max_size=12)) + text[at:]
    return text


@SETTINGS
@given(text=file_texts(GRASP_FILES + ERROR_FILES), data=st.data())
def test_grasp_file_texts(text: str, data: st.DataObject, tmp_path_factory: pytest.TempPathFactory) -> None:
    g = call(gs.loads, text, data.draw(st.sampled_from(["<string>", "x.toml", ""])))
    path = tmp_path_factory.mktemp("t") / "grasp.toml"
    path.write_text(text)
    h = call(gs.load, path)
    assert (g is None) == (h is None), "loads and load disagree"
    if g is not None:
        exercise(g, data)


@settings(SETTINGS, max_examples=80)
@given(table=st.recursive(
    st.none() | ANY_FLOAT | st.integers() | st.text(max_size=6) | st.booleans(),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.sampled_from(["format", "gravity", "object", "mass", "finger", "joint", "type", "forces", "mode", "grip", "tip", "contact", "x"]), inner, max_size=4),
    max_leaves=12,
))
def test_from_dict_of_anything(table: Any) -> None:
    g = call(gs.from_dict, table)
    if g is not None:
        check_analysis(call(g.evaluate))


@SETTINGS
@given(text=file_texts(CONSTANT_FORCE_FILES))
def test_constant_force_file_texts(text: str) -> None:
    r = call(gs.constant_force_loads, text)
    if r is not None:
        finite(r.to_dict(), "to_dict()")


@SETTINGS
@given(
    n=st.integers(0, 5),
    dim=st.sampled_from([2, 3, 1, 4]),
    data=st.data(),
)
def test_constant_force_of_any_arrays(n: int, dim: int, data: st.DataObject) -> None:
    points = data.draw(st.one_of(arrays((n, dim)), arrays((n, dim)), arrays()))
    forces = data.draw(st.none() | arrays((n, dim)) | arrays())
    alpha = data.draw(st.none() | arrays((max(n - 1, 0),)) | arrays())
    r = call(
        gs.constant_force,
        points,
        forces,
        alpha=alpha if forces is None else None,
        mass=data.draw(near(0.1)),
        gravity=data.draw(st.none() | arrays((dim,))),
    )
    if r is not None:
        finite(r.to_dict(), "to_dict()")
        assert r.dim in (1, 3)


# ---- batch and boundary calls -------------------------------------------------------


@pytest.fixture(scope="module")
def examples() -> List[gs.Grasp]:
    return [gs.load(p) for p in GRASP_FILES]


@SETTINGS
@given(data=st.data())
def test_evaluate_batch_of_any_arrays(examples: List[gs.Grasp], data: st.DataObject) -> None:
    g = data.draw(st.sampled_from(examples))
    n = data.draw(st.integers(0, 4))
    f, j = len(g.n_joints), max(g.n_joints)
    shapes = {
        "joint_positions": (n, f, j),
        "object_mass": (n,),
        "link_masses": (n, f, j),
        "grip": (n,),
        "forces": (n, f, 2),
    }
    inputs = {}
    for name, shape in shapes.items():
        value = data.draw(st.one_of(st.none(), st.none(), arrays(shape), arrays(shape), ANY_VALUE), label=name)
        if value is not None:
            inputs[name] = value
    on_error = data.draw(st.sampled_from(["raise", "mask", "mask", "ignore"]))
    r = call(gs.evaluate_batch, g, terms=data.draw(st.sampled_from(["full", "structural"])), on_error=on_error, **inputs)
    if r is not None:
        rows = len(r)
        assert r.eigenvalues.shape == (rows, 3)
        ok = r.ok
        finite(r.eigenvalues[ok], "eigenvalues of the ok rows")
        finite(r.stiffness[ok], "stiffness of the ok rows")
        assert len(r.errors) == rows - int(ok.sum())
        r.to_dict()


@SETTINGS
@given(data=st.data())
def test_sweep_and_sweep_plot_of_any_values(examples: List[gs.Grasp], data: st.DataObject) -> None:
    g = data.draw(st.sampled_from(examples))
    key = data.draw(st.sampled_from(g.keys()) | st.sampled_from(["object.mas", "finger[9].joint[1].mass", "", "forces.grip"]))
    values = data.draw(st.one_of(arrays((data.draw(st.integers(0, 5)),)), arrays(), ANY_VALUE))
    r = call(gs.sweep, g, key, values, on_error=data.draw(st.sampled_from(["raise", "mask"])))
    if r is not None:
        finite(r.eigenvalues[r.ok], "eigenvalues of the ok rows")
        assert r.key == key
    svg = call(gs.sweep_plot, g, key, values, font_size=data.draw(st.sampled_from([12, 1, 0, 400])))
    if svg is not None:
        assert re.search(r"\b(NaN|inf)\b", svg) is None, "the sweep plot holds NaN or inf"


@settings(SETTINGS, max_examples=40)
@given(data=st.data())
def test_boundaries_of_any_interval(examples: List[gs.Grasp], data: st.DataObject) -> None:
    g = data.draw(st.sampled_from(examples))
    key = data.draw(st.sampled_from(g.keys()) | st.sampled_from(["object.mas", "forces.grip", ""]))
    start = float(np.ravel(call(g.get, key) if call(g.get, key) is not None else [1.0])[:1].sum()) if key else 1.0
    r = call(
        gs.boundaries,
        g,
        key,
        data.draw(near(start * 0.5)),
        data.draw(near(start * 2.0 + 1.0)),
        samples=data.draw(st.integers(0, 40) | st.sampled_from([1_000_001, 10**9])),
        tolerance=data.draw(st.sampled_from([1e-3, 1e-12]) | ANY_FLOAT),
    )
    if r is not None:
        lo, hi = r["lower"], r["upper"]
        for b in r["boundaries"]:
            assert lo <= b["value"] <= hi
            assert b["below"]["state"] != b["above"]["state"]
        finite(r, "boundaries")


@settings(SETTINGS, max_examples=10)
@given(data=st.data())
def test_negative_counts_are_value_errors(examples: List[gs.Grasp], data: st.DataObject) -> None:
    """Integers out of range for the count arguments (negative, beyond 64 bits) are a
    GraspError (a ValueError) keyed by the argument, not pyo3's OverflowError."""
    g = examples[0]
    count = data.draw(st.integers(max_value=-1) | st.integers(min_value=2**64))
    calls: List[Tuple[str, Callable[[], Any]]] = [
        ("samples", lambda: gs.boundaries(g, "object.mass", 0.0, 1.0, samples=count)),
        ("width", lambda: g.draw(width=count)),
        ("height", lambda: g.draw(height=count)),
        ("font_size", lambda: g.draw(font_size=count)),
        ("font_size", lambda: gs.sweep_plot(g, "object.mass", [0.0, 1.0], font_size=count)),
        ("finger", lambda: g.place(count, angle=0.0)),
        ("n", lambda: gs.Shape.circle(0.05).polyline(count)),
    ]
    for name, f in calls:
        with pytest.raises(gs.GraspError) as e:
            f()
        assert isinstance(e.value, ValueError) and not isinstance(e.value, OverflowError)
        assert e.value.key == name, e.value
        assert re.fullmatch(rf"must be an integer in 0\.\.=\d+ \((>= 0|at most \d+)\), not {count}", e.value.reason), e.value
