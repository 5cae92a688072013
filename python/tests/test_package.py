"""The Python package against the CLI: the same scenarios, the same runs to
the bit, the same comparison, the same MJCF; edits, errors and the GIL."""

import json
import threading
import time

import numpy as np
import pytest

import landfish

# Engines of every kind: the RK4 analytic model, rapier's multibody, MuJoCo.
ENGINES = ["analytic", "rapier", "rapier-impulse", "mujoco"]


def read_csv(path):
    """A `landfish run` CSV as {column: array}; an empty field is NaN."""
    data = np.genfromtxt(path, delimiter=",", names=True, missing_values="", filling_values=np.nan)
    return {name: data[name] for name in data.dtype.names}


def test_lists_the_builtins_and_engines_the_cli_lists(cli):
    names = cli("scenarios").stdout
    for name in landfish.scenarios():
        assert name in names
    assert {"locked", "sine", "heading-k5", "two-step"} <= set(landfish.scenarios())
    assert landfish.engines()[0] == "analytic-adaptive"
    assert set(ENGINES) <= set(landfish.engines())


def test_a_scenario_is_edited_through_its_keys():
    sc = landfish.load("two-step")
    assert sc.params.b == 1.0 and sc["params.b"] == 1.0
    sc.params.b = 1.2
    sc["initial.theta"] = 0.25
    sc.control.stages[1].k = 2  # an int becomes the float the schema has
    sc.control.stages[-1].theta_d = 0.1
    assert len(sc.control.stages) == 2
    text = sc.to_toml()
    assert "b = 1.2" in text and "theta = 0.25" in text and "k = 2.0" in text and "theta_d = 0.1" in text
    again = landfish.Scenario.from_toml(text)
    assert again == sc
    copy = sc.copy()
    copy.params.b = 3.0
    assert sc.params.b == 1.2
    assert "m_h" in dir(sc.params) and "control" in dir(sc)
    # A whole table at once, as a dict.
    sc.control = {"kind": "locked"}
    assert sc.control.kind == "locked"
    assert landfish.run(sc, engine="analytic", duration=0.1).phi[-1] == 0.0


def test_an_edit_is_the_same_as_the_edited_file(cli, tmp_path):
    sc = landfish.load("sine")
    sc.params.m_h = 3.0
    sc.control.omega = 2.0
    sc.duration = 2.0
    path = tmp_path / "edited.toml"
    path.write_text(sc.to_toml())
    assert "m_h = 3.0" in path.read_text() and "omega = 2.0" in path.read_text()
    out = tmp_path / "run.csv"
    cli("run", "--engine", "rapier", "--scenario", path, "--out", out)
    expected = read_csv(out)
    for source in (sc, str(path), path):
        run = landfish.run(source, engine="rapier")
        for column in run.columns:
            np.testing.assert_array_equal(run[column], expected[column], err_msg=column)


@pytest.mark.parametrize("engine", ENGINES)
def test_runs_are_the_clis_runs_to_the_bit(cli, tmp_path, engine):
    out = tmp_path / "run.csv"
    cli("run", "--engine", engine, "--scenario", "heading-k5", "--duration", "3", "--dt", "0.002", "--out", out)
    expected = read_csv(out)
    run = landfish.run("heading-k5", engine=engine, duration=3.0, dt=0.002)
    assert run.engine == engine and run.scenario == "heading-k5"
    assert run.columns == list(expected)
    assert len(run) == len(expected["t"]) == 301
    for column in run.columns:
        # The CSV carries 17 significant digits: every f64 reads back exactly.
        np.testing.assert_array_equal(run[column], expected[column], err_msg=column)
        assert getattr(run, column) is run[column]
    with pytest.raises(ValueError):
        run.j_lt[0] = 1.0  # results are read-only


def test_engine_names_with_settings_are_the_clis(cli, tmp_path):
    out = tmp_path / "run.csv"
    name = "mujoco[impratio=10]"
    cli("run", "--engine", name, "--scenario", "sine", "--duration", "1", "--out", out)
    expected = read_csv(out)
    run = landfish.run("sine", engine=name, duration=1.0)
    assert run.engine == name
    for column in run.columns:
        np.testing.assert_array_equal(run[column], expected[column], err_msg=column)
    default = landfish.run("sine", engine="mujoco", duration=1.0)
    assert not np.array_equal(run.j_lt, default.j_lt)
    result = landfish.compare("locked", engines=["mujoco[cone=pyramidal,impratio=10.0]", "rapier+m_h*1e+0"], refine=False)
    assert set(result["engines"]) == {"mujoco[impratio=10,cone=pyramidal]", "rapier+m_h*1e+0"}
    with pytest.raises(landfish.InputError, match="rapier has no setting `impratio`"):
        landfish.run("sine", engine="rapier[impratio=1]")
    with pytest.raises(landfish.InputError, match="not an engine's name"):
        landfish.compare("locked", engines=["mujoco[impratio=10],rapier"])


def test_a_two_step_run_says_where_it_switched(cli):
    run = landfish.run("two-step", engine="analytic")
    [switch] = run.switches
    stderr = cli("run", "--engine", "analytic", "--scenario", "two-step", "--out", "/dev/null").stderr
    assert f"stage 0 ended at t = {switch['t']:.3f} s ({switch['cause']})" in stderr
    assert switch["stage"] == 0 and 20 < switch["t"] < 30


def test_to_pandas_has_every_column():
    pandas = pytest.importorskip("pandas")
    run = landfish.run("sine", engine="analytic", duration=1.0)
    frame = run.to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == run.columns and len(frame) == len(run)
    np.testing.assert_array_equal(frame["j_lt"].to_numpy(), run.j_lt)


def without_run_facts(value):
    """A comparison's JSON without what differs between two identical runs:
    the provenance record and wall-clock speeds."""
    if isinstance(value, dict):
        return {
            k: without_run_facts(v)
            for k, v in value.items()
            if k not in ("provenance", "wall_time", "steps_per_second")
        }
    if isinstance(value, list):
        return [without_run_facts(v) for v in value]
    return value


def test_compare_gives_the_clis_metrics_and_gates(cli, schema_validator):
    args = ["--scenario", "heading-k5", "--duration", "10", "--engines", "rapier,mujoco", "--json"]
    done = cli("compare", *args, check=False)
    assert done.returncode in (0, 3, 4), done.stderr
    expected = json.loads(done.stdout)
    sc = landfish.load("heading-k5")
    sc.duration = 10.0
    got = landfish.compare(sc, engines=["rapier", "mujoco"])
    assert got["schema_version"] == expected["schema_version"] == 2
    assert set(got["provenance"]) == set(expected["provenance"])
    assert without_run_facts(got) == without_run_facts(expected)
    schema_validator("comparison.schema.json").validate(got)
    gates = got["engines"]["mujoco"]["gates"]
    assert gates and all({"quantity", "value", "limit", "judged", "passed", "binding"} <= set(g) for g in gates)
    binding = [g for g in gates if g["binding"]]
    judged = [g for g in binding if g["judged"]]
    # The verdict is derived from the binding checks: not judged never passes.
    expected_verdict = (
        "disagrees" if any(g["passed"] is False for g in judged) else "agrees" if judged else "inconclusive"
    )
    assert got["engines"]["mujoco"]["verdict"] == expected_verdict
    assert all(g["passed"] is None for g in gates if not g["judged"])


def without_times(value):
    """A fit's JSON without what differs between two identical fits: the
    provenance record and wall-clock times."""
    if isinstance(value, dict):
        return {k: without_times(v) for k, v in value.items() if k not in ("provenance", "seconds", "seconds_per_window")}
    if isinstance(value, list):
        return [without_times(v) for v in value]
    return value


def test_fit_gives_the_clis_fit(cli, schema_validator, tmp_path):
    engine = "rapier-impulse+m_h*1.02"
    done = cli("fit", "--scenario", "sine", "--duration", "3", "--engine", engine, "--json")
    expected = json.loads(done.stdout)
    sc = landfish.load("sine")
    sc.duration = 3.0
    got = landfish.fit(sc, engine=engine)
    assert without_times(got) == without_times(expected)
    schema_validator("fit.schema.json").validate(got)
    factors = {e["param"]: e["factor"] for e in got["refined"]["estimates"]}
    assert abs(factors["m_h"] - 1.02) < 1e-3, factors
    # A trajectory made elsewhere, with a subset of the parameters.
    path = tmp_path / "heavy.csv"
    cli("run", "--scenario", "sine", "--duration", "3", "--engine", "analytic+m_h*1.05", "--out", path)
    one = landfish.fit(sc, trajectory=path, params=["m_h"])
    assert one["subject"] == "heavy"
    assert abs(one["fit"]["identification"]["estimates"][0]["factor"] - 1.05) < 1e-6
    with pytest.raises(landfish.InputError, match="params: `m_x` is not a parameter"):
        landfish.fit(sc, engine="rapier", params=["m_x"])
    with pytest.raises(landfish.InputError, match="engine= or trajectory="):
        landfish.fit(sc)
    # Held to two iterations, the fit does not converge, and says so.
    with pytest.raises(landfish.RunError, match="did not converge in 2 iterations"):
        landfish.fit(sc, engine=engine, refine=False, max_iterations=2)
    for bound in (0, -1):
        with pytest.raises(landfish.InputError, match="max_iterations: .* must be at least 1"):
            landfish.fit(sc, engine=engine, max_iterations=bound)


def test_without_refinement_a_step_error_engine_is_inconclusive_unless_held(cli):
    # rapier states a step error: without its runs at dt/2 and dt/4 no
    # correctness check can be made; held to its stated accuracy, the
    # figures decide. The same as the CLI's --no-refine and --hold-accuracy.
    sc = landfish.load("locked")
    sc.duration = 2.0
    loose = landfish.compare(sc, engines=["rapier"], refine=False)
    held = landfish.compare(sc, engines=["rapier"], refine=False, hold_accuracy=True)
    assert loose["engines"]["rapier"]["verdict"] == "inconclusive"
    assert held["engines"]["rapier"]["verdict"] == "agrees"
    done = cli("compare", "--scenario", "locked", "--duration", "2", "--engines", "rapier",
               "--no-refine", "--hold-accuracy", "--json", check=False)
    assert done.returncode == 0, done.stderr
    expected = json.loads(done.stdout)
    assert without_run_facts(held) == without_run_facts(expected)
    assert cli("compare", "--scenario", "locked", "--duration", "2", "--engines", "rapier",
               "--no-refine", check=False).returncode == 4


def test_export_mjcf_is_the_clis_file(cli, tmp_path):
    for target in ("mujoco", "mjx"):
        out = tmp_path / f"{target}.xml"
        cli("export-mjcf", "--scenario", "sine", "--target", target, "--out", out)
        assert landfish.export_mjcf("sine", target=target) == out.read_text()
    # With an engine's settings, as `export-mjcf --engine` writes them.
    engine = "mujoco[impratio=10,cone=pyramidal]"
    out = tmp_path / "settings.xml"
    trace = tmp_path / "settings.csv"
    cli("export-mjcf", "--scenario", "sine", "--engine", engine, "--out", out, "--ctrl-trace", trace)
    xml = landfish.export_mjcf("sine", engine=engine)
    assert xml == out.read_text() and 'impratio="10.0"' in xml and 'cone="pyramidal"' in xml
    expected = np.loadtxt(trace, delimiter=",", skiprows=1)
    assert np.array_equal(landfish.ctrl_trace("sine", engine=engine), expected)
    with pytest.raises(landfish.InputError, match="engine: `rapier`"):
        landfish.export_mjcf("sine", engine="rapier")


@pytest.mark.parametrize("name", ["sine", "heading-k5"])
def test_the_exported_mjcf_steps_in_mujocos_python_to_the_same_numbers(name):
    """The official `mujoco` package loads the exported file and, written
    landfish's ctrl before each step (the open-loop gait's command, or the
    closed loop's command from MuJoCo's own states), reproduces
    `landfish.run(..., engine="mujoco")` exactly: same library, same model,
    same inputs."""
    mujoco = pytest.importorskip("mujoco")
    sc = landfish.load(name)
    sc.duration = 5.0
    run = landfish.run(sc, engine="mujoco")
    model = mujoco.MjModel.from_xml_string(landfish.export_mjcf(sc))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("initial").id)
    trace = landfish.ctrl_trace(sc)
    per_sample = round(sc.sample / model.opt.timestep)
    assert trace.shape == (round(sc.duration / model.opt.timestep), 2)
    qpos = [model.joint(j).qposadr[0] for j in ("x", "y", "theta", "phi")]
    dof = [model.joint(j).dofadr[0] for j in ("x", "y", "theta", "phi")]
    states = [np.concatenate([data.qpos[qpos], data.qvel[dof]])]
    for step, ctrl in enumerate(trace, start=1):
        data.ctrl[:] = ctrl
        mujoco.mj_step(model, data)
        if step % per_sample == 0:
            states.append(np.concatenate([data.qpos[qpos], data.qvel[dof]]))
    states = np.array(states)
    expected = np.stack([run.x, run.y, run.theta, run.phi, run.x_dot, run.y_dot, run.theta_dot, run.alpha], axis=1)
    assert states.shape == expected.shape
    np.testing.assert_array_equal(states, expected)
    # The replay is not trivially equal: the landfish moved and turned.
    assert np.ptp(run.theta) > 0.1 and np.ptp(run.x) > 0.01


def test_runs_release_the_gil():
    """A Python thread keeps counting while a run is in Rust; were the GIL
    held, it could not count at all until the run returned."""
    counts = []
    stop = threading.Event()

    def count():
        n = 0
        while not stop.is_set():
            n += 1
            if n % 1000 == 0:
                counts.append(time.perf_counter())

    thread = threading.Thread(target=count)
    thread.start()
    try:
        time.sleep(0.05)
        start = time.perf_counter()
        # Runs until half a second has passed, however fast the machine.
        while time.perf_counter() - start < 0.5:
            landfish.run("sine", engine="rapier", duration=5.0)
        end = time.perf_counter()
    finally:
        stop.set()
        thread.join()
    during = [t for t in counts if start < t < end]
    # With the GIL held, nothing is counted between start and end.
    assert len(during) > 10, f"{len(during)} counts in {end - start:.2f} s of run"


@pytest.mark.parametrize(
    "call, kind, message",
    [
        (lambda: landfish.load("no-such-scenario"), landfish.InputError, "no-such-scenario"),
        (lambda: landfish.run("sine", engine="nope"), landfish.InputError, "engine: unknown engine `nope`"),
        (lambda: landfish.run("sine", engine="rapier+q*2"), landfish.InputError, "unknown parameter `q`"),
        (lambda: landfish.run("sine", dt=-1.0), landfish.InputError, "dt:"),
        (lambda: landfish.run("sine", sample=0.0015), landfish.InputError, "sample"),
        (lambda: landfish.run(42), landfish.InputError, "scenario: a int is not"),
        (lambda: landfish.compare("sine", engines=["analytic-adaptive"]), landfish.InputError, "engines: `analytic-adaptive` is the reference"),
        (lambda: landfish.compare("sine", engines=["analytic"], window=0.0123), landfish.InputError, "window:"),
        (lambda: landfish.export_mjcf("sine", target="bullet"), landfish.InputError, "target: `bullet`"),
        (lambda: landfish.Scenario.from_toml("name = 1"), landfish.InputError, "line 1: invalid type: integer `1`, expected a string"),
        (lambda: landfish.compare("sine", engines=[]), landfish.InputError, "engines: the list is empty"),
        (lambda: landfish.compare("sine", engines=["analytic,rapier"]), landfish.InputError, "engines: `analytic,rapier` is not an engine's name"),
    ],
)
def test_bad_input_raises_one_line_naming_it(call, kind, message):
    with pytest.raises(kind) as caught:
        call()
    text = str(caught.value)
    assert message in text and "\n" not in text, text
    assert isinstance(caught.value, landfish.LandfishError)


def test_edits_are_refused_by_key_or_checked_when_used():
    sc = landfish.load("sine")
    with pytest.raises(AttributeError, match="`params.q` is not a key"):
        sc.params.q = 1.0
    with pytest.raises(landfish.InputError, match="^params.b: ") as caught:
        sc.params.b = "long"
    assert "\n" not in str(caught.value)
    assert sc.params.b == 1.0  # a refused edit changes nothing
    # A value the schema reads but the rules refuse is caught when used.
    sc.params.m_t = -1.0
    for use in (sc.validate, lambda: landfish.run(sc, engine="analytic"), sc.to_toml):
        with pytest.raises(landfish.InputError, match="^params.m_t: "):
            use()
    with pytest.raises(IndexError):
        landfish.load("two-step").control.stages[2]


def test_a_diverging_run_raises_run_error():
    sc = landfish.load("heading-k5")
    sc.control.k = 1e12
    with pytest.raises(landfish.RunError, match="diverged at t = 0.01 s") as caught:
        landfish.run(sc, engine="analytic")
    assert isinstance(caught.value, RuntimeError) and "\n" not in str(caught.value)


# A child started from a background job inherits SIGINT ignored, and Python
# then installs no handler of its own: install the one a terminal or a
# notebook has.
CTRL_C_CHILD = """
import signal
signal.signal(signal.SIGINT, signal.default_int_handler)
import landfish
print("go", flush=True)
landfish.run("sine", engine="rapier", duration=2000.0)
"""


def interrupted_within(script, settle, bound):
    """Runs `script` in a child Python, sends it SIGINT `settle` seconds
    after it prints "go", and asserts it ends with KeyboardInterrupt within
    `bound` seconds of the signal."""
    import signal
    import subprocess
    import sys

    child = subprocess.Popen(
        [sys.executable, "-c", script],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert child.stdout.readline() == "go\n"
        time.sleep(settle)
        sent = time.perf_counter()
        child.send_signal(signal.SIGINT)
        _, err = child.communicate(timeout=60)
        assert time.perf_counter() - sent < bound, err
        assert child.returncode != 0 and "KeyboardInterrupt" in err, err
    finally:
        child.kill()
        child.wait()


def test_ctrl_c_stops_a_run():
    """A run of minutes is stopped by SIGINT as Python code would be."""
    interrupted_within(CTRL_C_CHILD, 0.5, 2.0)


CTRL_C_COMPARE_CHILD = """
import signal
signal.signal(signal.SIGINT, signal.default_int_handler)
import landfish
sc = landfish.load("sine")
sc.duration = 2000.0
print("go", flush=True)
landfish.compare(sc, engines=["rapier", "mujoco"])
"""


def test_ctrl_c_stops_a_comparison():
    """A comparison of minutes (two engines, 2000 s with dt/2 and dt/4, on
    rayon's threads) is stopped by SIGINT as Python code would be; a
    reference run under way (about 1 s) finishes first."""
    interrupted_within(CTRL_C_COMPARE_CHILD, 1.0, 5.0)


def test_sections_are_views_that_iterate_and_copy():
    sc = landfish.load("two-step")
    assert list(sc.params) == sc.params.keys() and "b" in sc.params and "q" not in sc.params
    assert [stage.k for stage in sc.control.stages] == [10.0, 1.0]
    with pytest.raises(TypeError):
        sc.params[0]
    with pytest.raises(KeyError):
        sc.params["q"]
    with pytest.raises(KeyError):
        sc["params.q"]
    # A view of the same scenario assigned into it: read first, then written.
    sc.params = sc.params
    sc.control.stages[0] = sc.control.stages[1]
    assert sc.control.stages[0].k == 1.0 and sc.control.stages[0].theta_d == 0.0
    # Ints inside a dict are the schema's floats: equal scenarios are equal.
    a, b = landfish.load("sine"), landfish.load("sine")
    a.params = {"m_t": 1, "m_h": 2, "i_t": 1, "i_h": 1, "a": 1, "b": 1}
    assert a == b
    assert sc.params.to_python() == {"a": 1.0, "b": 1.0, "i_h": 1.0, "i_t": 1.0, "m_h": 2.0, "m_t": 1.0}
