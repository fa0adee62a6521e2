"""The command-line contract, case by case (issue 12, "the contract, broken in places").

Bad input: exit 2, one stderr line naming the problem, found before any expensive work,
nothing written. A run that fails: exit 1 and one line. Every command says what it wrote.
"""

from __future__ import annotations

import ast
import json
import os
import re
import shlex
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import REPO

import motorider_pin.cli.eigen as eigen_cli
import motorider_pin.cli.main as cli
import motorider_pin.cli.simulate as simulate_cli
import motorider_pin.studies.tune as studies_tune
from motorider_pin import sweep
from motorider_pin.cli.args import JSON, Output, check_output_folder, check_outputs
from motorider_pin.control.gains import ControlGains
from motorider_pin.errors import UsageError
from motorider_pin.formats import MAX_SPEEDS, did_you_mean, parse_speeds, plain
from motorider_pin.params import ParameterError, available_sets, load_parameter_set
from motorider_pin.params.parse import parse_parameter_text
from motorider_pin.studies.tune import TuneResult
from motorider_pin.sweep import store as sweep_store


def run(args, capsys):
    code = cli.main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


def one_line(err: str) -> bool:
    return err.startswith("error: ") and err.count("\n") == 1 and "Traceback" not in err


@pytest.fixture
def no_model(monkeypatch):
    """Fail loudly (exit 1, not 2) if a command gets as far as building its model."""

    def refuse(args):
        raise AssertionError("the model was built before the input was checked")

    for module in (eigen_cli, simulate_cli):
        monkeypatch.setattr(module, "build_from_args", refuse)


def _files(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


# ------------------------------------------------------------------ outputs, before any work


@pytest.mark.parametrize(
    ("args", "pattern"),
    [
        (["eigen", "benchmark", "--plot", "{tmp}/o.txt"], "--plot .*: the output is a plot"),
        (
            ["eigen", "benchmark", "--json", "{tmp}/o.json", "--plot", "{tmp}/o.txt"],
            "name it \\*.png",
        ),
        (["eigen", "benchmark", "--json", "{tmp}/o.png"], "the output is JSON; name it \\*.json"),
        (
            ["simulate", "benchmark", "--maneuver", "passive", "--out", "{tmp}/o.json"],
            "the output is a run file \\(NPZ\\); name it \\*.npz",
        ),
        (
            ["simulate", "benchmark", "--maneuver", "passive", "--out", "{tmp}/o"],
            "name it \\*.npz",
        ),
        (
            [
                "simulate",
                "benchmark",
                "--maneuver",
                "passive",
                "--out",
                "{tmp}/r.npz",
                "--plot",
                "{tmp}/r.npz",
            ],
            "--plot .*the output is a plot",
        ),
        (["tune", "benchmark", "--out", "{tmp}/g.json"], "name it \\*.yaml"),
        (["eigen", "benchmark", "--json", "/proc/o.json"], "'/proc' is not writable"),
        (["eigen", "benchmark", "--plot", "/proc/self/o.png"], "is not writable"),
        (["eigen", "benchmark", "--json", "{tmp}"], "--json .*: the output is JSON"),
        (["eigen", "benchmark", "--json", "{tmp}/sub.json"], "is a folder"),
        (
            ["simulate", "benchmark", "--maneuver", "passive", "--out", "/proc/r.npz"],
            "not writable",
        ),
        (["snapshot", "benchmark", "--out", "/proc/b.html"], "not writable"),
        (["animate", "{tmp}/r.npz", "--out", "/proc/b.html"], "not writable"),
    ],
)
def test_outputs_checked_before_any_work(tmp_path, capsys, no_model, args, pattern):
    (tmp_path / "sub.json").mkdir()
    before = _files(tmp_path)
    code, _, err = run([a.replace("{tmp}", str(tmp_path)) for a in args], capsys)
    assert code == 2, err
    assert re.search(pattern, err), err
    assert one_line(err), err
    assert _files(tmp_path) == before  # nothing written, not even the JSON


@pytest.mark.parametrize("out", ["/proc/seed", "/proc", "/no/such/dir/seed"])
def test_reproduce_seed_unwritable_out_is_exit_2(capsys, monkeypatch, out):
    import motorider_pin.studies.reproduce as rep

    def refuse(*args, **kwargs):
        raise AssertionError("reproduce_seed ran")

    monkeypatch.setattr(rep, "reproduce_seed", refuse)
    code, _, err = run(["reproduce-seed", "--out", out], capsys)
    assert code == 2 and one_line(err), err
    assert "--out" in err


@pytest.mark.skipif(
    not hasattr(os, "geteuid") or os.geteuid() == 0, reason="root writes into read-only folders"
)
def test_read_only_folder_is_exit_2(tmp_path, capsys, no_model):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        code, _, err = run(["eigen", "benchmark", "--json", ro / "o.json"], capsys)
        assert code == 2 and "not writable" in err and one_line(err)
        code, _, err = run(["reproduce-seed", "--out", ro / "seed"], capsys)
        assert code == 2 and "not writable" in err and one_line(err)
    finally:
        ro.chmod(0o755)


def test_output_may_not_be_an_input(tmp_path, capsys, no_model):
    """``--json`` naming the parameter file would overwrite the input: refused."""
    values = dict(load_parameter_set("benchmark").values)
    params = tmp_path / "bike.json"
    params.write_text(json.dumps(values))
    text = params.read_text()
    code, _, err = run(["eigen", params, "--json", params], capsys)
    assert code == 2 and "input file" in err and one_line(err), err
    # The same file by another name (a symbolic link) is the same file.
    link = tmp_path / "link.json"
    link.symlink_to(params)
    code, _, err = run(["eigen", params, "--json", link], capsys)
    assert code == 2 and "input file" in err, err
    assert params.read_text() == text  # exact: the input file must be left untouched


def test_simulate_output_may_not_be_its_gains_or_emg(tmp_path, capsys, no_model):
    gains = tmp_path / "g.npz"
    gains.write_bytes(b"not gains")
    args = ["simulate", "benchmark", "--maneuver", "passive", "--gains", gains, "--out", gains]
    code, _, err = run(args, capsys)
    assert code == 2 and "input file" in err and one_line(err), err
    assert gains.read_bytes() == b"not gains"  # exact: the input file must be left untouched


def test_animate_output_may_not_be_its_run_file(tmp_path, capsys):
    run_file = tmp_path / "r.html"
    run_file.write_text("x")
    code, _, err = run(["animate", run_file, "--out", run_file], capsys)
    assert code == 2 and "input file" in err and one_line(err), err


def test_check_outputs_same_file_twice_and_special_files(tmp_path):
    a = tmp_path / "a.json"
    with pytest.raises(UsageError, match=r"--b .*--a writes the same file"):
        check_outputs(Output("--a", str(a), JSON), Output("--b", f"{tmp_path}/./a.json", JSON))
    with pytest.raises(UsageError, match="not a regular file"):
        check_outputs(Output("--x", "/dev/null"))
    a.write_text("{}")
    with pytest.raises(UsageError, match="exists and is not a folder"):
        check_output_folder("--out", a)
    assert check_output_folder("--out", tmp_path / "new") == tmp_path / "new"
    assert not (tmp_path / "new").exists()
    assert _files(tmp_path) == ["a.json"]  # the writability probe leaves nothing


# --------------------------------------------------------------------- stated resource limits


@pytest.mark.parametrize(
    ("args", "pattern"),
    [
        (["eigen", "benchmark", "--speeds", "0:10:1000000000"], f"at most {MAX_SPEEDS}"),
        (["eigen", "benchmark", "--speeds", "0:10:100001"], f"at most {MAX_SPEEDS}"),
        (
            [
                "simulate",
                "benchmark",
                "--maneuver",
                "passive",
                "--duration",
                "1e9",
                "--out",
                "{tmp}/r.npz",
            ],
            "--duration 1000000000: at most 600 s",
        ),
        (
            [
                "simulate",
                "benchmark",
                "--maneuver",
                "passive",
                "--duration",
                "601",
                "--out",
                "{tmp}/r.npz",
            ],
            "at most 600 s",
        ),
        (["tune", "benchmark", "--speeds", "1:10:51", "--out", "{tmp}/g.yaml"], "at most 50"),
        (["tune", "benchmark", "--maxiter", "100000", "--out", "{tmp}/g.yaml"], "1, 1000"),
    ],
)
def test_resource_limits_checked_up_front(tmp_path, capsys, no_model, args, pattern):
    code, _, err = run([a.replace("{tmp}", str(tmp_path)) for a in args], capsys)
    assert code == 2 and re.search(pattern, err) and one_line(err), err
    assert _files(tmp_path) == []


def test_limits_are_stated_in_help_and_docs():
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices
    assert f"N <= {MAX_SPEEDS}" in sub["eigen"].format_help()
    assert "at most 600" in sub["simulate"].format_help()
    tune_help = sub["tune"].format_help()
    assert "N <= 50" in tune_help and "1 to 1000" in tune_help
    # The limits moved with the reference text from the README to the tutorial.
    tutorial = (REPO / "docs" / "tutorial.md").read_text()
    assert "100,000 speeds" in tutorial and "600 s" in tutorial


def test_parse_speeds_limit_is_cheap():
    with pytest.raises(UsageError, match="at most 10"):
        parse_speeds("0:1:11", max_n=10)
    assert parse_speeds("0:1:10", max_n=10).size == 10


# ------------------------------------------------------------------------------------- tune


@pytest.mark.parametrize(
    ("args", "pattern"),
    [
        (["--seed", "-1"], "--seed -1: must be an integer in \\[0, 2\\^32\\)"),
        (["--maxiter", "0"], "--maxiter 0: must be in \\[1, 1000\\]"),
        (["--speeds", "40:10:4"], "speeds must increase"),
        (["--speeds", "10:10:4"], "speeds must increase"),
        (["--speeds", "0:10:4"], "tune speeds must be > 0"),
        (["--speeds", "-5"], "tune speeds must be > 0"),
        (["--loops", "steer,wobble"], "loops are steer, lean, lateral, leg"),
    ],
)
def test_tune_bad_input_exit_2(tmp_path, capsys, no_model, args, pattern):
    code, _, err = run(["tune", "seed-motorcycle", *args, "--out", tmp_path / "g.yaml"], capsys)
    assert code == 2 and re.search(pattern, err) and one_line(err), err
    assert _files(tmp_path) == []


def test_tune_loop_the_model_lacks_is_exit_2(tmp_path, capsys, monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("tune ran")

    monkeypatch.setattr(studies_tune, "tune", refuse)
    out = tmp_path / "g.yaml"
    code, _, err = run(
        ["tune", "seed-motorcycle", "--rider", "rigid", "--loops", "lean", "--out", out], capsys
    )
    assert code == 2 and one_line(err), err
    assert "loop 'lean' needs the coordinate rider_lean or waist_lean" in err
    assert "rigid rider" in err and not out.exists()


def _fake_tune(stable: bool):
    def tune(rd, speeds, loops, seed, maxiter):
        eig = [np.array([-1.0 + 0j, (0.5 if not stable else -0.5) + 2j]) for _ in speeds]
        gains = ControlGains(steer_kp=1.0, source="test")
        return TuneResult(gains, 1.25, np.asarray(speeds), eig, stable, 7)

    return tune


def test_tune_unstable_result_exit_1_one_line_and_says_what_it_wrote(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(studies_tune, "tune", _fake_tune(stable=False))
    out = tmp_path / "g.yaml"
    code, stdout, err = run(
        ["tune", "benchmark", "--loops", "steer", "--speeds", "2:4:3", "--out", out], capsys
    )
    assert code == 1 and one_line(err), err
    assert "unstable" in err and str(out) in err and "0.5 1/s at 2 m/s" in err
    assert f"wrote {out}" in stdout
    text = out.read_text()
    assert "stable at every speed: False" in text
    assert ControlGains.from_file(out).steer_kp == 1.0


def test_tune_default_loops_follow_the_model(tmp_path, capsys, monkeypatch):
    seen = {}

    def tune(rd, speeds, loops, seed, maxiter):
        seen["loops"] = loops
        return _fake_tune(True)(rd, speeds, loops, seed, maxiter)

    monkeypatch.setattr(studies_tune, "tune", tune)
    out = tmp_path / "g.yaml"
    code, stdout, err = run(["tune", "benchmark", "--speeds", "3", "--out", out], capsys)
    assert code == 0, err
    assert seen["loops"] == ("steer",)  # no lean joint on the benchmark: steer only
    assert f"wrote {out}" in stdout and err == ""


# ---------------------------------------------------------------------- animate, bad URDF


def test_animate_bad_urdf_is_one_line(tmp_path, capfd):
    """urdfdom prints its parse error on file descriptor 2; the user sees only ours."""
    run_file = tmp_path / "bad.npz"
    np.savez(
        run_file,
        t=np.array([0.0, 1.0]),
        q=np.zeros((2, 1)),
        q_names=np.array(["a"]),
        urdf=np.array("<robot name='x'><link name='a'><joint></robot>"),
    )
    code = cli.main(["animate", str(run_file), "--out", str(tmp_path / "o.html")])
    err = capfd.readouterr().err
    assert code == 2, err
    assert one_line(err) and "'urdf' does not parse" in err, err
    assert not (tmp_path / "o.html").exists()


# ------------------------------------------------------------------- sweep --scheduler


def test_failed_scheduler_leaves_no_store(tmp_path, capsys, monkeypatch):
    def unreachable(workers, scheduler):
        raise UsageError(f"--scheduler {scheduler}: cannot connect (refused)")

    monkeypatch.setattr(sweep_store, "_start_client", unreachable)
    grid = tmp_path / "grid.yaml"
    grid.write_text("model: benchmark\nspeeds: 0:10:3\nparameters: {c: [0.06, 0.08]}\n")
    store = tmp_path / "store.zarr"
    args = ["sweep", grid, "--out", store, "--scheduler", "tcp://127.0.0.1:9"]
    code, _, err = run(args, capsys)
    assert code == 2 and one_line(err) and "cannot connect" in err, err
    assert not store.exists()
    assert _files(tmp_path) == ["grid.yaml"]


def test_grid_duplicate_key_names_file_and_line(tmp_path, capsys):
    grid = tmp_path / "grid.yaml"
    grid.write_text("model: benchmark\nspeeds: 0:10:3\nspeeds: 0:10:4\nparameters: {c: [0.1]}\n")
    code, _, err = run(["sweep", grid, "--out", tmp_path / "s.zarr"], capsys)
    assert code == 2 and one_line(err) and "grid.yaml:3: duplicate key 'speeds'" in err, err


# ------------------------------------------------------------------------ parameter files


@pytest.mark.parametrize("trail", [2.0, -1.5, 5.0, 0.6, -0.8])
def test_trail_outside_physical_bounds_is_refused(trail):
    with pytest.raises(ParameterError, match=r"--set c: parameter 'c': trail"):
        load_parameter_set("benchmark").with_overrides({"c": trail})
    for name in ("seed-motorcycle", "sharp1971"):
        with pytest.raises(ParameterError, match=r"parameter 'trail': trail"):
            load_parameter_set(name).with_overrides({"trail": trail})


def test_trail_rules_name_the_rule(capsys):
    code, _, err = run(["info", "benchmark", "--set", "c=2"], capsys)
    assert code == 2 and one_line(err)
    assert "trail 2 m must be shorter than the wheelbase (1.02 m)" in err
    code, _, err = run(["info", "benchmark", "--set", "c=0.6"], capsys)
    assert "fork offset" in err and "front wheel" in err and "0.35 m" in err


def test_shipped_sets_and_examples_load():
    for name in ("benchmark", "seed-motorcycle", "sharp1971"):
        load_parameter_set(name)
    # negative trail within the bounds is a (bad-handling but) physical bicycle
    load_parameter_set("benchmark").with_overrides({"c": -0.05})
    load_parameter_set(REPO / "examples" / "my_bicycle.yaml")
    sweep.load_grid(REPO / "examples" / "trail_tilt.yaml")


def test_swingarm_pivot_within_the_wheelbase():
    with pytest.raises(ParameterError, match=r"'suspension\.rear_pivot_x' must be less than"):
        load_parameter_set("seed-motorcycle").with_overrides({"suspension.rear_pivot_x": 1.5})


_BENCH_DOC = "name: b\nconvention: meijaard2007\nparameters:\n"


def _bench_lines(**extra: float) -> list[str]:
    values = {**load_parameter_set("benchmark").values, **extra}
    return [f"  {k}: {v!r}" for k, v in values.items()]


def test_duplicate_yaml_key_is_an_error_with_file_and_line():
    lines = _bench_lines()
    lines.insert(3, "  c: 0.1")  # after w, c, lam: c again on line 7 of the file
    text = _BENCH_DOC + "\n".join(lines) + "\n"
    with pytest.raises(ParameterError, match=r"^bike.yaml:7: duplicate key 'parameters.c'"):
        parse_parameter_text(text, "bike.yaml", "bike")
    bare = "\n".join(line.strip() for line in lines) + "\n"
    with pytest.raises(ParameterError, match=r"^bare.yaml:4: duplicate key 'c'"):
        parse_parameter_text(bare, "bare.yaml", "bare")
    top = "name: a\nname: b\nconvention: meijaard2007\nparameters: {}\n"
    with pytest.raises(ParameterError, match=r"^t.yaml:2: duplicate key 'name'"):
        parse_parameter_text(top, "t.yaml", "t")


def test_duplicate_yaml_key_nested_vehicle_convention(tmp_path, capsys):
    text = (REPO / "examples" / "my_bicycle.yaml").read_text()
    text = text.replace("    mass: 2.0 ", "    mass: 2.0\n    mass: 2.5 ", 1)
    path = tmp_path / "dup.yaml"
    path.write_text(text)
    code, _, err = run(["info", path], capsys)
    assert code == 2 and one_line(err), err
    assert re.search(r"dup.yaml:\d+: duplicate key 'parameters.rear_wheel.mass'", err), err


def test_duplicate_json_key_is_an_error():
    values = load_parameter_set("benchmark").values
    body = ",\n".join(f'"{k}": {v!r}' for k, v in values.items())
    text = "{\n" + body + ',\n"mB": 90.0\n}\n'
    with pytest.raises(ParameterError, match=r"^b.json:28: duplicate key 'mB'"):
        parse_parameter_text(text, "b.json", "b")


@pytest.mark.parametrize(
    ("name", "suggestion"),
    [("ibxx", "IBxx"), ("IBXX", "IBxx"), ("mbb", "mB"), ("RR", "rR"), ("Lam", "lam")],
)
def test_did_you_mean_is_case_insensitive(name, suggestion):
    with pytest.raises(ParameterError, match=f"did you mean '{suggestion}'"):
        load_parameter_set("benchmark").with_overrides({name: 1.0})
    assert did_you_mean(name, load_parameter_set("benchmark").values)[0] == suggestion


def test_did_you_mean_in_a_file(tmp_path):
    text = _BENCH_DOC + "\n".join(_bench_lines()).replace("  IBxx:", "  ibxx:") + "\n"
    with pytest.raises(ParameterError, match=r"b.yaml:15: unknown parameter 'ibxx'.*'IBxx'"):
        parse_parameter_text(text, "b.yaml", "b")


@pytest.mark.parametrize(
    ("model", "change", "shown"),
    [
        ("seed-motorcycle", "rear_frame.com_z=-0.5", "(height -0.5 m)"),
        ("benchmark", "zH=0.5", "(height -0.5 m)"),
        ("benchmark", "mF=-0.5", "got -0.5 kg"),
        ("benchmark", "rF=-0.25", "got -0.25 m"),
        ("seed-motorcycle", "rider.lean_damping=-0.5", "got -0.5"),
    ],
)
def test_messages_show_numbers_plainly(capsys, model, change, shown):
    code, _, err = run(["info", model, "--set", change], capsys)
    assert code == 2 and one_line(err), err
    assert shown in err and "np." not in err and "float64" not in err, err


def test_plain():
    assert plain(np.float64(-0.5)) == "-0.5"
    assert plain(2.0) == "2" and plain(np.int64(3)) == "3"
    assert plain(0.1 + 0.2) == "0.3"


# ----------------------------------------------------------- every command says what it wrote


def test_eigen_json_says_what_it_wrote(tmp_path, capsys):
    out = tmp_path / "b.json"
    code, stdout, err = run(["eigen", "benchmark", "--speeds", "0:10:11", "--json", out], capsys)
    assert code == 0 and err == "", err
    assert stdout.strip() == f"wrote {out} (11 speeds, 4 states)"
    assert json.loads(out.read_text())["speeds"][-1] == 10.0


# ------------------------------------------------------------------ one home, no upward imports


def _package_imports() -> dict[str, set[str]]:
    """``module -> package modules it imports`` (module and function level)."""
    root = REPO / "motorider_pin"
    graph: dict[str, set[str]] = {}
    for path in root.rglob("*.py"):
        rel = path.relative_to(root.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        name = ".".join(parts)
        package = parts if path.name == "__init__.py" else parts[:-1]
        found = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                base = package[: len(package) - node.level + 1] if node.level else []
                mod = ".".join([*base, node.module] if node.module else base)
                found.add(mod)
                found.update(f"{mod}.{a.name}" for a in node.names)
            elif isinstance(node, ast.Import):
                found.update(a.name for a in node.names)
        graph[name] = {m for m in found if m.startswith("motorider_pin")}
    return graph


def test_nothing_below_the_cli_imports_it():
    graph = _package_imports()
    users = sorted(
        m for m, deps in graph.items()
        if "motorider_pin.cli.main" in deps and not m.startswith("motorider_pin.cli.")
    )
    assert users == [], users
    for module in (
        "motorider_pin.studies.reproduce", "motorider_pin.sweep", "motorider_pin.cli.viz"
    ):
        assert module in graph and "motorider_pin.cli.main" not in graph[module]


def test_one_parser_module_for_the_text_formats():
    """``START:STOP:N``, ``NAME=VALUE`` and finite numbers are parsed in formats.py only."""
    graph = _package_imports()
    for module in (
        "motorider_pin.cli.eigen", "motorider_pin.cli.simulate", "motorider_pin.cli.viz",
        "motorider_pin.sweep",
    ):
        deps = set().union(
            *(d for m, d in graph.items() if m == module or m.startswith(module + "."))
        )
        assert any(d.startswith("motorider_pin.formats") for d in deps), module
    for path in (REPO / "motorider_pin").rglob("*.py"):
        if path.name == "formats.py":
            continue
        text = path.read_text()
        assert "def parse_speeds" not in text and "def parse_sets" not in text, path
        assert not re.search(r"def _number\(flag", text), path


def test_commands_registered_statically():
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices
    for name in ("eigen", "info", "simulate", "tune", "reproduce-seed", "snapshot", "animate"):
        assert name in sub
    assert "sweep" in sub
    assert "importlib" not in (REPO / "motorider_pin" / "cli" / "main.py").read_text()


# ------------------------------------------------------------------------------ the README


def _doc_pages() -> list[Path]:
    """The README and every hand-written page of the documentation (not its build output)."""
    docs = REPO / "docs"
    pages = [p for p in sorted(docs.rglob("*.md"))
             if not {"_build", "_generated", "gallery"} & set(p.relative_to(docs).parts)]
    return [REPO / "README.md", *pages]


def _quick_start_commands(page: Path) -> list[list[str]]:
    blocks = re.findall(r"```console\n(.*?)```", page.read_text(), flags=re.S)
    commands = []
    for block in blocks:
        block = re.sub(r"\\\n\s*", " ", block)  # continuation lines
        for line in block.splitlines():
            if line.startswith("$ motorider "):
                commands.append(shlex.split(line[2:], comments=True))
    return commands


@pytest.mark.parametrize("page", _doc_pages(), ids=lambda p: str(p.relative_to(REPO)))
def test_readme_examples_use_only_files_that_exist(page):
    """Every input file a command of the README or a docs page names is shipped or made by an
    earlier command of the same page."""
    made: set[str] = set()
    commands = _quick_start_commands(page)
    if page.name == "README.md":
        assert len(commands) >= 10  # the tour
    sets = set(available_sets())
    for args in commands:
        command = args[1]
        positional = []
        skip = False
        for k, a in enumerate(args[2:], start=2):
            if skip:
                skip = False
                continue
            if a.startswith("--"):
                if a in ("--out", "--json", "--plot"):
                    made.add(args[k + 1].rstrip("/"))
                    skip = True
                elif a not in ("--quick", "--ideal-torque"):
                    skip = True
                continue
            positional.append(a)
        for a in positional:
            if command in ("eigen", "info", "simulate", "tune", "snapshot") and a in sets:
                continue
            assert a in made or (REPO / a).is_file(), f"{' '.join(args)}: {a} does not exist"


def test_docs_show_many_commands():
    assert sum(len(_quick_start_commands(p)) for p in _doc_pages()) > 30


def test_readme_states_the_real_number_of_tests():
    """The README's "The tests (N) take about ..." counts what pytest collects."""
    import re
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "pytest", "--collect-only", "-q", "-p",
                          "no:cacheprovider"], cwd=REPO, capture_output=True, text=True,
                         check=True).stdout
    collected = int(re.search(r"(\d+) tests? collected", out).group(1))
    readme = (REPO / "README.md").read_text()
    stated = re.search(r"The tests \((\d+)\) take about \d+ minutes", readme)
    assert stated is not None and int(stated.group(1)) == collected


def test_example_grid_is_the_docs_grid():
    """The grid the sweep how-to shows is examples/trail_tilt.yaml, but for the keys it marks
    optional."""
    grid = yaml.safe_load((REPO / "examples" / "trail_tilt.yaml").read_text())
    assert grid["model"] == "benchmark" and set(grid["parameters"]) == {"c", "lam"}
    page = (REPO / "docs" / "howto" / "sweep.md").read_text()
    block = re.findall(r"```yaml\n(.*?)```", page, flags=re.S)[0]
    shown = "\n".join(line for line in block.splitlines() if "# optional" not in line)
    assert yaml.safe_load(shown) == grid


def test_sweep_unwritable_store_folder_is_exit_2(tmp_path, capsys):
    grid = tmp_path / "grid.yaml"
    grid.write_text("model: benchmark\nspeeds: 0:10:3\nparameters: {c: [0.06]}\n")
    code, _, err = run(["sweep", grid, "--out", "/proc/s.zarr", "--workers", "0"], capsys)
    assert code == 2 and one_line(err) and "'/proc' is not writable" in err, err


def test_huge_integer_parameter_is_one_line(tmp_path, capsys):
    text = _BENCH_DOC + "\n".join(_bench_lines()).replace("  mB: 85.0", "  mB: 1" + "0" * 400)
    path = tmp_path / "b.yaml"
    path.write_text(text + "\n")
    code, _, err = run(["info", path], capsys)
    assert code == 2 and one_line(err) and "'mB' must be finite" in err, err


@pytest.mark.parametrize(
    "args",
    [
        ["--maneuver", "passive", "--target-roll", "20"],
        ["--maneuver", "corner", "--target-roll", "85"],
        ["--maneuver", "corner", "--gains", "/no/such.yaml"],
        ["--maneuver", "corner", "--emg", "/no/such.csv"],
    ],
)
def test_simulate_inputs_checked_before_the_model_is_built(tmp_path, capsys, no_model, args):
    code, _, err = run(["simulate", "benchmark", *args, "--out", tmp_path / "r.npz"], capsys)
    assert code == 2 and one_line(err), err
    assert _files(tmp_path) == []


@pytest.mark.parametrize(
    ("exc", "shown"),
    [
        (
            OSError(28, "No space left on device", "/data/b.json"),
            "error: No space left on device: /data/b.json",
        ),
        (MemoryError(), "error: out of memory"),
    ],
)
def test_environment_failure_is_exit_1_one_line(tmp_path, capsys, monkeypatch, exc, shown):
    def fail(*args, **kwargs):
        raise exc

    monkeypatch.setattr(eigen_cli, "write_json", fail)
    code, _, err = run(
        ["eigen", "benchmark", "--speeds", "0:1:2", "--json", tmp_path / "b.json"], capsys
    )
    assert code == 1 and one_line(err) and err.strip() == shown, err


def test_grid_did_you_mean_is_case_insensitive():
    with pytest.raises(UsageError, match=r"g.yaml:2: unknown key 'SPEEDS' \(did you mean 'speeds'"):
        sweep.parse_grid("model: benchmark\nSPEEDS: 0:10:3\nparameters: {c: [0.1]}\n", "g.yaml")
    with pytest.raises(UsageError, match="close matches: IBxx"):
        sweep.parse_grid("model: benchmark\nspeeds: 0:10:3\nparameters: {ibxx: [9]}\n", "g.yaml")


def test_grid_axis_num_is_limited_before_allocation():
    text = (
        "model: benchmark\nspeeds: 0:10:3\nparameters:\n"
        "  c: {start: 0.05, stop: 0.1, num: 2000000000}\n"
    )
    with pytest.raises(
        UsageError, match=r"g.yaml:4: parameter 'c': num 2,000,000,000 is more than"
    ):
        sweep.parse_grid(text, "g.yaml")


@pytest.mark.parametrize("flag", ["--json", "--plot"])
def test_empty_output_name_is_exit_2(tmp_path, capsys, no_model, flag):
    code, _, err = run(["eigen", "benchmark", "--speeds", "0:1:2", flag, ""], capsys)
    assert code == 2 and one_line(err) and f"{flag}: empty file name" in err, err


def test_over_long_output_name_is_exit_2_before_work(tmp_path, capsys, no_model):
    """A name the file system cannot hold (with atomic_write's temporary suffix) is refused
    up front, naming the limit, instead of 'File name too long' after the work (exit 1)."""
    from motorider_pin.io import TEMPORARY_EXTRA

    most = os.pathconf(tmp_path, "PC_NAME_MAX") - TEMPORARY_EXTRA  # 241 on ext4
    name = tmp_path / ("a" * 300 + ".json")
    code, _, err = run(["eigen", "benchmark", "--speeds", "0:1:2", "--json", name], capsys)
    assert code == 2 and one_line(err) and f"bytes; at most {most}" in err, err
    ok = tmp_path / ("b" * (most - 5) + ".json")  # the longest name that fits
    code, _, err = run(["eigen", "benchmark", "--speeds", "0:1:2", "--json", ok], capsys)
    assert code == 1 and "model" in err  # got past the checks to the (refused) model build
