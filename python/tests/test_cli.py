"""The binding against the command line of the same checkout: every shipped problem through
`simulate` / `inverse`, `optimize` with a seed, the MJCF export, and the errors of bad files."""
import math
import re

import numpy as np
import pytest

import spheredrive
from conftest import PROBLEMS, ROOT

TOL = 1e-12
DESIGN_ONLY = {p.name for p in PROBLEMS if "layout:" not in p.read_text() and "candidates:" not in p.read_text()}


def close(a, b, path="doc"):
    """Equal documents: same keys, same strings and bools, numbers within 1e-12 (relative above 1)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), f"{path}: keys {sorted(a)} vs {sorted(b)}"
        for k in a:
            close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), f"{path}: {a!r} vs {b!r}"
        for k, (x, y) in enumerate(zip(a, b)):
            close(x, y, f"{path}[{k}]")
    elif isinstance(a, bool) or a is None or isinstance(a, str):
        assert a == b, f"{path}: {a!r} vs {b!r}"
    else:
        assert not isinstance(b, bool) and isinstance(b, (int, float)), f"{path}: {a!r} vs {b!r}"
        assert type(a) is type(b), f"{path}: {type(a).__name__} vs {type(b).__name__}"
        assert abs(a - b) <= TOL * max(1.0, abs(a)), f"{path}: {a!r} vs {b!r}"


def columns(commands):
    """The CLI's `commands` list stacked into the binding's columns (null -> NaN)."""
    nan = float("nan")
    out = {}
    keys = {k for c in commands for k in c}
    for k in keys:
        values = [c.get(k) for c in commands]
        if k == "reason":
            out[k] = values
        elif k in ("sticking", "feasible"):
            out[k] = np.array(values, dtype=bool)
        else:
            out[k] = np.array([nan if x is None else x for x in values], dtype=float)
    return out


def same_simulation(py, doc):
    """A binding simulation object equals the CLI's JSON object."""
    commands = py.pop("commands")
    expected = columns(doc.pop("commands"))
    close(py, doc)
    assert set(commands) == set(expected), f"{sorted(commands)} vs {sorted(expected)}"
    for k, want in expected.items():
        got = commands[k]
        if k == "reason":
            assert got == want
            continue
        assert isinstance(got, np.ndarray) and got.shape == want.shape, f"{k}: {getattr(got, 'shape', got)} vs {want.shape}"
        if want.dtype == bool:
            assert (got == want).all(), k
        else:
            np.testing.assert_allclose(got, want, rtol=TOL, atol=TOL, equal_nan=True, err_msg=k)


def same_document(py, doc):
    if "candidates" in doc:
        assert set(py) == {"candidates"} and len(py["candidates"]) == len(doc["candidates"])
        for a, b in zip(py["candidates"], doc["candidates"]):
            same_simulation(a, b)
    else:
        same_simulation(py, doc)


@pytest.mark.parametrize("path", [p for p in PROBLEMS if p.name not in DESIGN_ONLY], ids=lambda p: p.name)
def test_simulate_equals_the_cli(path, cli_json):
    same_document(spheredrive.Problem.from_file(path).simulate(), cli_json("simulate", path))


@pytest.mark.parametrize("path", [p for p in PROBLEMS if p.name not in DESIGN_ONLY], ids=lambda p: p.name)
def test_inverse_equals_the_cli(path, cli, cli_json):
    problem = spheredrive.Problem.from_file(path)
    if "roller_speeds" in path.read_text():
        assert cli("inverse", path, "--json", check=False).returncode == 2
        with pytest.raises(ValueError, match="`inverse` needs wanted motions"):
            problem.inverse()
    else:
        same_document(problem.inverse(), cli_json("inverse", path))


def test_shapes_of_the_columns():
    doc = spheredrive.Problem.from_file(ROOT / "problems" / "paper-coulomb.yaml").simulate()
    sim = doc["candidates"][-1]
    c = sim["commands"]
    n, m = len(c["heading"]), len(sim["layout"]["rollers"])
    shapes = {"omega": (n, 3), "velocity": (n, 2), "roller_speeds": (n, m), "slip": (n, m, 3), "slip_speed": (n, m),
              "friction_force": (n, m, 3), "sticking": (n, m), "wanted_omega": (n, 3), "speed": (n,)}
    for k, shape in shapes.items():
        assert c[k].shape == shape, k
    assert c["sticking"].dtype == bool


@pytest.mark.parametrize("path", sorted(p for p in PROBLEMS if "design:" in p.read_text()), ids=lambda p: p.name)
def test_optimize_with_a_seed_equals_the_cli(path, cli):
    import json

    out = cli("optimize", path, "--seed", "1", "--json", check=False)
    assert out.returncode in (0, 1), out.stderr
    doc = json.loads(out.stdout)
    py = spheredrive.Problem.from_file(path).optimize(seed=1)
    assert py.pop("elapsed_s") >= 0 and doc.pop("elapsed_s") >= 0
    close(py, doc)


def test_tolerance_with_a_seed_equals_the_cli(cli):
    import json

    path = ROOT / "problems" / "holder-tolerances.yaml"
    doc = json.loads(cli("tolerance", path, "--samples", "64", "--seed", "3", "--json").stdout)
    py = spheredrive.Problem.from_file(path).tolerance(samples=64, seed=3)
    assert py.pop("elapsed_s") >= 0 and doc.pop("elapsed_s") >= 0
    close(py, doc)


def test_tolerance_without_tolerances():
    with pytest.raises(ValueError, match="no `tolerances:` section"):
        spheredrive.Problem.from_file(ROOT / "problems" / "paper.yaml").tolerance(samples=10)


def test_optimize_progress_goes_to_stderr(capsys):
    spheredrive.Problem.from_file(ROOT / "problems" / "design-paper-holder.yaml").optimize(seed=1, progress=True)
    assert re.search(r"optimize: \d+ evaluations in [\d.]+ s\n$", capsys.readouterr().err)


def test_optimize_sweep_equals_the_cli(cli):
    import json

    path = ROOT / "problems" / "design-paper-holder.yaml"
    sweep = "holding.min=25:35:5"
    doc = json.loads(cli("optimize", path, "--sweep", sweep, "--json").stdout)
    py = spheredrive.Problem.from_file(path).optimize(sweep=sweep)
    assert py.pop("elapsed_s") >= 0 and doc.pop("elapsed_s") >= 0
    close(py, doc)
    assert [p["value"] for p in py["points"]] == [25.0, 30.0, 35.0] and py["parameter"] == "holding.min"
    # A higher holding.min is tighter: the best never gets lower along the sweep.
    feasible = [p["objective"] for p in py["points"] if p["feasible"]]
    assert all(a <= b for a, b in zip(feasible, feasible[1:])), feasible
    with pytest.raises(ValueError, match="`tilt` cannot be swept"):
        spheredrive.Problem.from_file(path).optimize(sweep="tilt=1:2:1")


def test_layouts_by_name_and_by_position():
    layouts = spheredrive.Problem.from_file(ROOT / "problems" / "paper.yaml").layouts
    assert len(layouts) == 4 and "IV" in layouts and 3 not in layouts
    for k, name in enumerate(["I", "II", "III", "IV"]):
        assert layouts[k].rollers == layouts[name].rollers == layouts[k - 4].rollers
    assert [n for n, _ in layouts.items()] == layouts.keys() == ["I", "II", "III", "IV"]
    with pytest.raises(IndexError):
        layouts[4]
    with pytest.raises(KeyError):
        layouts["V"]


def test_optimize_without_a_design():
    with pytest.raises(ValueError, match="no `design:` section"):
        spheredrive.Problem.from_file(ROOT / "problems" / "paper.yaml").optimize()


@pytest.mark.parametrize(
    "path, command, candidate, regime",
    [("paper-coulomb.yaml", 1, "IV", "dry"), ("holder-exact.yaml", 2, None, "viscous"), ("paper.yaml", 0, None, "dry")],
)
def test_export_mjcf_equals_the_cli(path, command, candidate, regime, cli):
    args = ["export", "mjcf", ROOT / "problems" / path, "--command", command, "--regime", regime]
    if candidate:
        args += ["--candidate", candidate]
    problem = spheredrive.Problem.from_file(ROOT / "problems" / path)
    assert spheredrive.export_mjcf(problem, command, candidate, regime) == cli(*args).stdout
    scaled = cli(*args, "--speed-scale", "0.1").stdout
    assert spheredrive.export_mjcf(problem, command, candidate, regime, speed_scale=0.1) == scaled


def test_export_mjcf_errors():
    problem = spheredrive.Problem.from_file(ROOT / "problems" / "paper.yaml")
    with pytest.raises(IndexError, match="command 360: the file has 360 commands"):
        spheredrive.export_mjcf(problem, 360)
    with pytest.raises(ValueError, match="candidate `V` is not in the file; it has I, II, III, IV"):
        spheredrive.export_mjcf(problem, candidate="V")
    with pytest.raises(ValueError, match="regime `wet` is unknown; allowed: dry, viscous"):
        spheredrive.export_mjcf(problem, regime="wet")


S = "sphere: {radius: 0.1}\n"
OK = "layout: {symmetric: {count: 3, elevation: 20}}\n"
BAD = [  # (file text, the field the error is about)
    (f"sphere: {{radius: fast}}\n{OK}", "sphere.radius"),
    (f"{S}layout: {{symetric: {{count: 3, elevation: 20}}}}\n", "layout.symetric"),
    (f"{S}layout: {{rollers: [{{azimuth: 0, elevation: -95}}]}}\n", "layout.rollers[0].elevation"),
    (f"{S}commands: {{roller_speeds: [[1, 2]]}}\n{OK}", "commands.roller_speeds[0]"),
    (f"{S}model: {{slip: creep, creep_speed: 0.01, drive: exact}}\ncommands: {{spin: free}}\n{OK}", "commands.spin"),
    (f"{S}design: {{symmetric: {{count: 3, elevation: [60, 20]}}}}\n", "design.symmetric.elevation"),
    ("sphere: {radius: 0.1\n", "sphere"),
]


@pytest.mark.parametrize("text, field", BAD, ids=[f for _, f in BAD])
def test_problem_errors_are_the_clis(text, field, tmp_path, cli):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    out = cli("simulate", path, check=False)
    assert out.returncode == 2
    m = re.fullmatch(r"error: (.*):(\d+):(\d+): (.*)\n", out.stderr)
    assert m and m.group(1) == str(path), out.stderr
    for load in (lambda: spheredrive.Problem.from_file(path), lambda: spheredrive.Problem.from_yaml(text)):
        with pytest.raises(spheredrive.ProblemError) as e:
            load()
        assert (e.value.line, e.value.column, str(e.value)) == (int(m.group(2)), int(m.group(3)), m.group(4))
        assert e.value.field == field
        assert isinstance(e.value, ValueError)


def test_not_utf8_and_unreadable_files(tmp_path, cli):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(b"name: caf\xe9\nsphere: {radius: 0.1}\n")
    out = cli("simulate", path, check=False)
    with pytest.raises(spheredrive.ProblemError) as e:
        spheredrive.Problem.from_file(path)
    assert out.stderr == f"error: {path}:{e.value.line}:{e.value.column}: {e.value}\n"
    assert e.value.field is None
    with pytest.raises(FileNotFoundError):
        spheredrive.Problem.from_file(tmp_path / "missing.yaml")


def test_design_only_files_cannot_be_simulated(cli):
    path = ROOT / "problems" / "design-paper-holder.yaml"
    problem = spheredrive.Problem.from_file(path)
    assert len(problem.layouts) == 0 and list(problem.layouts) == []
    assert cli("simulate", path, check=False).returncode == 2
    with pytest.raises(ValueError, match="only a `design:`"):
        problem.simulate()


def test_problem_accessors():
    problem = spheredrive.Problem.from_file(ROOT / "problems" / "paper.yaml")
    assert problem.name == "Paper patterns I-IV" and problem.command_count == 360
    assert list(problem.layouts) == ["I", "II", "III", "IV"]
    assert [r["elevation"] for r in problem.layouts["IV"].rollers] == [30.0] * 3
    assert not math.isnan(problem.simulate()["candidates"][0]["summary"]["peak_slip"])


def test_the_examples_extra_declares_every_package_the_examples_import():
    import tomllib

    extra = tomllib.loads((ROOT / "python" / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    imported = set()
    for example in (ROOT / "python" / "examples").glob("*.py"):
        imported |= set(re.findall(r"^import (\w+)", example.read_text(), re.M))
    third_party = imported - {"argparse", "json", "math", "os", "subprocess", "sys", "tempfile", "numpy", "spheredrive"}
    assert third_party <= set(extra["examples"]), third_party
    assert "examples" in (ROOT / "python" / "README.md").read_text() and "[examples]" in (ROOT / "python" / "README.md").read_text()
