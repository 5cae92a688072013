"""The JSON Schemas in docs/schemas against real outputs of the `landfish` binary.

Each output is made once per module in a temporary directory with the
smallest arguments that exercise its branches (closed and open loop, a
refined and an unrefined comparison, a failed engine run, a report with and
without --power, open-loop, closed-loop and diverged sweep cells), then
validated; mutated copies (a required field dropped, a field renamed, a
string for a number, schema_version 3) must fail. Needs only the binary
(conftest.py's `cli`) and jsonschema.
"""

import copy
import json

import jsonschema
import pytest
from conftest import SCHEMAS, load_schemas

ID_BASE = "https://landfish.invalid/schemas/"

# The exit codes of `landfish compare`: every engine agrees, one disagrees,
# none disagrees but one is inconclusive.
AGREES, DISAGREES, INCONCLUSIVE = 0, 3, 4

# A sweep spec with diverged rows (α0 past max_alpha from the start) and
# integer coordinates beside float ones.
MINI_SPEC = """\
name = "schema-mini"
base = "sine"
set = { duration = 1.0 }
max_alpha = 1.5

[[axes]]
key = "initial.alpha"
values = [0.5, 2.0]

[[axes]]
key = "params.m_h"
values = [1, 2]
"""


@pytest.fixture(scope="module")
def schemas() -> dict:
    found = load_schemas()
    assert found, f"no schemas in {SCHEMAS}"
    return found


@pytest.fixture(scope="module")
def validator(schema_validator):
    """validator(file name) -> a Draft 2020-12 validator resolving refs among all schemas."""
    return schema_validator


def assert_valid(v, instance, what: str):
    errors = sorted(v.iter_errors(instance), key=lambda e: list(e.absolute_path))
    detail = "\n".join(f"  at {'/'.join(map(str, e.absolute_path)) or '(root)'}: {e.message[:300]}" for e in errors[:10])
    assert not errors, f"{what}: {len(errors)} schema errors\n{detail}"


def compare_json(cli, *args) -> dict:
    done = cli("compare", *args, "--json", check=False)
    assert done.returncode in (AGREES, DISAGREES, INCONCLUSIVE), f"compare {' '.join(args)} exited {done.returncode}: {done.stderr.strip()}"
    return json.loads(done.stdout)


# --- the outputs, made once per module -------------------------------------


@pytest.fixture(scope="module")
def outputs(cli, tmp_path_factory) -> dict:
    """Every output by a name, as (schema file, parsed JSON)."""
    tmp = tmp_path_factory.mktemp("schemas")
    out = {}

    out["compare-closed"] = ("comparison.schema.json", compare_json(cli, "--scenario", "heading-k5", "--duration", "10", "--engines", "rapier,mujoco"))
    out["compare-open"] = ("comparison.schema.json", compare_json(cli, "--scenario", "sine", "--duration", "5", "--engines", "analytic,rapier-impulse", "--no-refine"))
    # Refined from coarser steps, and falling back to dt/2 and dt/4 where the
    # sample grid has no coarser steps.
    out["compare-coarse"] = ("comparison.schema.json", compare_json(cli, "--scenario", "sine", "--duration", "5", "--engines", "rapier", "--refinement", "coarse"))
    out["compare-coarse-fallback"] = (
        "comparison.schema.json",
        compare_json(cli, "--scenario", "sine", "--duration", "2", "--sample", "0.001", "--engines", "rapier", "--refinement", "coarse"),
    )
    # MuJoCo cannot rest the wheel on the ground at a 50 ms step: held to
    # its accuracy there, a failed engine run beside one that finished;
    # not held, judged at a quarter of the step (failed_at_dt).
    out["compare-failed"] = (
        "comparison.schema.json",
        compare_json(cli, "--scenario", "sine", "--duration", "1", "--dt", "0.05", "--sample", "0.05", "--engines", "mujoco,analytic", "--hold-accuracy"),
    )
    out["compare-quarter"] = (
        "comparison.schema.json",
        compare_json(cli, "--scenario", "sine", "--duration", "1", "--dt", "0.05", "--sample", "0.05", "--engines", "mujoco"),
    )

    report = tmp / "report"
    cli("report", "--engines", "analytic", "--out", report)
    out["metrics"] = ("metrics.schema.json", json.loads((report / "metrics.json").read_text(encoding="utf-8")))
    for cells in sorted((report / "sweeps").glob("*/cells.json")):
        out[f"report-cells-{cells.parent.name}"] = ("cells.schema.json", json.loads(cells.read_text(encoding="utf-8")))
    power_report = tmp / "report-power"
    cli("report", "--engines", "analytic", "--power", "--out", power_report)
    out["metrics-power"] = ("metrics.schema.json", json.loads((power_report / "metrics.json").read_text(encoding="utf-8")))

    converge = cli("converge", "--scenario", "sine", "--duration", "1", "--engines", "analytic,rapier", "--dts", "4e-3,2e-3", "--json")
    out["converge"] = ("converge.schema.json", json.loads(converge.stdout))
    # A locked head: i_t and i_h are not separable.
    power = cli("power", "--scenario", "locked", "--duration", "2", "--engines", "analytic", "--json")
    out["power"] = ("power.schema.json", json.loads(power.stdout))

    # An engine's fit at three steps, and a trajectory's at its own.
    fit = cli("fit", "--scenario", "sine", "--duration", "2", "--engine", "rapier-impulse+m_h*1.02", "--json")
    out["fit-refined"] = ("fit.schema.json", json.loads(fit.stdout))
    trajectory = tmp / "fit-run.csv"
    cli("run", "--scenario", "locked", "--duration", "2", "--engine", "analytic", "--out", trajectory)
    fit = cli("fit", "--scenario", "locked", "--duration", "2", "--trajectory", trajectory, "--no-torque", "--json")
    out["fit-trajectory"] = ("fit.schema.json", json.loads(fit.stdout))

    spec = tmp / "mini.toml"
    spec.write_text(MINI_SPEC, encoding="utf-8")
    for name, args in {
        "gaits-small": ["--spec", "gaits-small", "--engines", "analytic"],
        "two-step-design-small": ["--spec", "two-step-design-small", "--engines", "analytic"],
        "mini": ["--spec", spec, "--engines", "analytic,rapier"],
    }.items():
        sweep = tmp / f"sweep-{name}"
        cli("sweep", *args, "--out", sweep)
        if name == "gaits-small":
            # A resumed sweep adds its own provenance record.
            cli("sweep", *args, "--out", sweep, "--resume")
        out[f"cells-{name}"] = ("cells.schema.json", json.loads((sweep / "cells.json").read_text(encoding="utf-8")))
        out[f"sweep-provenance-{name}"] = ("sweep-provenance.schema.json", json.loads((sweep / "provenance.json").read_text(encoding="utf-8")))
    return out


OUTPUTS = [
    "compare-closed",
    "compare-open",
    "compare-failed",
    "metrics",
    "metrics-power",
    "converge",
    "power",
    "fit-refined",
    "fit-trajectory",
    "cells-gaits-small",
    "cells-two-step-design-small",
    "cells-mini",
    "sweep-provenance-gaits-small",
    "sweep-provenance-two-step-design-small",
    "sweep-provenance-mini",
]


# --- the schemas themselves ------------------------------------------------


def test_every_schema_is_a_valid_draft_2020_12_schema(schemas):
    from jsonschema import Draft202012Validator

    expected = {
        "provenance.schema.json",
        "comparison.schema.json",
        "metrics.schema.json",
        "converge.schema.json",
        "power.schema.json",
        "cells.schema.json",
        "sweep-provenance.schema.json",
    }
    assert expected <= set(schemas), f"missing: {sorted(expected - set(schemas))}"
    for name, schema in schemas.items():
        Draft202012Validator.check_schema(schema)
        assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema", name
        assert schema["$id"] == ID_BASE + name, f"{name}: $id {schema['$id']}"


def property_schemas(node, path=""):
    """(path, subschema) of every entry of every `properties` in a schema."""
    if isinstance(node, dict):
        for key, value in node.items():
            if key == "properties" and isinstance(value, dict):
                for name, sub in value.items():
                    yield f"{path}/properties/{name}", sub
                    yield from property_schemas(sub, f"{path}/properties/{name}")
            else:
                yield from property_schemas(value, f"{path}/{key}")
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from property_schemas(value, f"{path}/{i}")


def test_every_property_is_described(schemas):
    # Properties under if/then/else only narrow ones described beside them.
    conditional = ("/if/", "/then/", "/else/")
    missing = [
        f"{name}{path}"
        for name, schema in schemas.items()
        for path, sub in property_schemas(schema)
        if not any(c in path + "/" for c in conditional) and not (isinstance(sub, dict) and sub.get("description"))
    ]
    assert not missing, "properties without a description:\n" + "\n".join(missing)


def test_every_top_level_output_pins_schema_version(schemas):
    for name, schema in schemas.items():
        if name == "provenance.schema.json":
            continue
        assert schema["properties"]["schema_version"]["const"] == 2, name
        assert "schema_version" in schema["required"], name


# --- real outputs validate -------------------------------------------------


@pytest.mark.parametrize("name", OUTPUTS)
def test_real_output_validates(outputs, validator, name):
    schema, instance = outputs[name]
    assert_valid(validator(schema), instance, name)


def test_report_sweeps_validate(outputs, validator):
    report_cells = [n for n in outputs if n.startswith("report-cells-")]
    assert report_cells, "the report wrote no sweeps/*/cells.json"
    for name in report_cells:
        schema, instance = outputs[name]
        assert_valid(validator(schema), instance, name)


def test_the_outputs_exercise_the_branches(outputs):
    """The runs above cover what the schemas make conditional; say so if a run stops doing it."""
    closed = outputs["compare-closed"][1]
    assert closed["kind"] == "closed_loop" and closed["amplification"] is not None
    assert all(e["model_error"] is not None for e in closed["engines"].values()), "heading-k5 is refined"
    open_ = outputs["compare-open"][1]
    assert open_["kind"] == "open_loop" and open_["amplification"] is None
    assert all(e["model_error"] is None for e in open_["engines"].values()), "--no-refine"
    failed = outputs["compare-failed"][1]["engines"]
    assert failed["mujoco"]["failure"] and "wall_time" not in failed["mujoco"], (
        "expected MuJoCo's run at dt = 0.05 s to fail (the failed-run branch of engine_outcome)"
    )
    assert failed["analytic"]["failure"] is None
    quarter = outputs["compare-quarter"][1]["engines"]["mujoco"]
    assert quarter["failure"] is None and quarter["failed_at_dt"]["judged_at"] == 0.0125, (
        "expected MuJoCo to be judged at a quarter of the 50 ms step (the failed_at_dt branch)"
    )
    assert "power" not in outputs["metrics"][1] and outputs["metrics-power"][1]["power"]
    params = [p for entry in outputs["power"][1]["power"] for p in entry["params"]]
    assert any(p["not_separable_from"] for p in params), "a locked head: i_t and i_h not separable"
    statuses = {r["status"] for r in outputs["cells-mini"][1]["rows"]}
    assert {"ok", "diverged"} <= statuses, statuses
    assert outputs["cells-two-step-design-small"][1]["closed_loop"]
    assert len(outputs["sweep-provenance-gaits-small"][1]["runs"]) == 2, "a resumed sweep adds a record"


# --- mutated outputs fail --------------------------------------------------


def at(instance, path):
    for key in path:
        instance = instance[key]
    return instance


def first_engine(instance, finished=True):
    """The name of the first engine whose run finished (or did not)."""
    return next(n for n, e in instance["engines"].items() if (e["failure"] is None) == finished)


# Per output: a required field to drop, a field to rename and a number to
# make a string, each a path of keys (an int is a list index; "<engine>" the
# first engine whose run finished).
TARGETS = {
    "compare-closed": {
        "drop": ["provenance", "git_commit"],
        "rename": ["engines", "<engine>", "max_abs_error"],
        "string": ["engines", "<engine>", "wall_time"],
    },
    "compare-open": {
        "drop": ["engines", "<engine>", "shadow"],
        "rename": ["engines", "<engine>", "gates", 0, "limit"],
        "string": ["dt"],
    },
    "compare-failed": {
        "drop": ["amplification"],
        "rename": ["engines", "<engine>", "torque", "max_rate"],
        "string": ["engines", "<engine>", "max_abs_error", "j_lt"],
    },
    "metrics": {
        "drop": ["reference"],
        "rename": ["scenarios", 2, "engines", "analytic", "outcomes", "final_heading"],
        "string": ["convergence", "sine", 0, "points", 0, "dt"],
    },
    "metrics-power": {
        "drop": ["power", 0, "params", 0, "undetectable"],
        "rename": ["claims", "analytic", 0, "evidence"],
        "string": ["power", 0, "params", 0, "up", "evaluations"],
    },
    "converge": {
        "drop": ["studies", 0, "floor_dt"],
        "rename": ["studies", 1, "points", 0, "shadow"],
        "string": ["studies", 0, "points", 1, "error"],
    },
    "power": {
        "drop": ["provenance", "time"],
        "rename": ["power", 0, "params", 2, "not_separable_from"],
        "string": ["power", 0, "params", 0, "threshold"],
    },
    "fit-refined": {
        "drop": ["refined", "remaining", "falls_like_step_error"],
        "rename": ["refined", "fits", 2, "identification", "unseen", 0, "derived"],
        "string": ["refined", "estimates", 0, "factor"],
    },
    "fit-trajectory": {
        "drop": ["fit", "identification", "held"],
        "rename": ["fit", "residual", "rms"],
        "string": ["fit", "identification", "coefficients", 0, "value"],
    },
    "cells-gaits-small": {
        "drop": ["rows", 0, "figures", "gait", "cycles"],
        "rename": ["closed_loop"],
        "string": ["rows", 1, "errors", "max_error"],
    },
    "cells-mini": {
        "drop": ["rows", 0, "detail"],
        "rename": ["rows", 0, "figures", "final_j_rw"],
        "string": ["rows", 2, "duration"],
    },
    "sweep-provenance-gaits-small": {
        "drop": ["runs", 1, "mujoco_library"],
        "rename": ["runs", 0, "git_dirty"],
        "string": ["runs", 0, "threads"],
    },
}


def resolve(instance, path):
    engine = first_engine(instance) if "<engine>" in path else None
    return [engine if key == "<engine>" else key for key in path]


def mutated(instance, kind, path):
    copy_ = copy.deepcopy(instance)
    if kind == "schema_version":
        copy_["schema_version"] = 3
        return copy_
    *parent, last = resolve(copy_, path)
    container = at(copy_, parent)
    assert last in container, f"{'/'.join(map(str, path))} not in the output: the test's targets need updating"
    if kind == "drop":
        del container[last]
    elif kind == "rename":
        container[last + "_renamed"] = container.pop(last)
    elif kind == "string":
        value = container[last]
        assert isinstance(value, (int, float)) and not isinstance(value, bool), f"{path}: {value!r} is not a number"
        container[last] = str(value)
    return copy_


MUTATIONS = [(name, kind) for name in TARGETS for kind in ("drop", "rename", "string", "schema_version")]


@pytest.mark.parametrize("name,kind", MUTATIONS, ids=[f"{n}-{k}" for n, k in MUTATIONS])
def test_mutated_output_fails(outputs, validator, name, kind):
    schema, instance = outputs[name]
    v = validator(schema)
    assert v.is_valid(instance), f"{name} must validate before it is mutated"
    bad = mutated(instance, kind, TARGETS[name].get(kind))
    assert not v.is_valid(bad), f"{name}: {kind} {TARGETS[name].get(kind)} still validates"


def test_closed_sets_and_conditions_fail(outputs, validator):
    """Values outside an enum, and fields that contradict each other, fail."""
    c = outputs["compare-closed"][1]
    engine = first_engine(c)
    f = outputs["compare-failed"][1]
    failed = first_engine(f, finished=False)
    cells = outputs["cells-mini"][1]
    m = outputs["metrics"][1]
    checks = [
        ("a gate quantity not in the enum", "comparison.schema.json", c,
         lambda x: x["engines"][engine]["gates"][0].__setitem__("quantity", "momentum_error")),
        ("a kind not in the enum", "comparison.schema.json", c, lambda x: x.__setitem__("kind", "closed")),
        ("a failure text beside a finished run's metrics", "comparison.schema.json", c,
         lambda x: x["engines"][engine].__setitem__("failure", "stopped")),
        ("a failed run with a metric", "comparison.schema.json", f,
         lambda x: x["engines"][failed].__setitem__("wall_time", 0.1)),
        ("git_dirty as a boolean", "comparison.schema.json", c, lambda x: x["provenance"].__setitem__("git_dirty", True)),
        ("a cell status not in the enum", "cells.schema.json", cells, lambda x: x["rows"][0].__setitem__("status", "done")),
        ("a diverged row with figures", "cells.schema.json", cells, lambda x: x["rows"][0].__setitem__("status", "diverged")),
        ("a figure error misnamed", "cells.schema.json", outputs["cells-gaits-small"][1],
         lambda x: x["rows"][1]["errors"]["errors"][0].__setitem__(0, "displacment")),
        ("a claim id not in the enum", "metrics.schema.json", m, lambda x: x["claims"]["analytic"][0].__setitem__("id", "made-up")),
        ("an unknown field in a scenario", "metrics.schema.json", m, lambda x: x["scenarios"][0].__setitem__("extra", 1)),
    ]
    for what, schema, instance, change in checks:
        bad = copy.deepcopy(instance)
        change(bad)
        assert not validator(schema).is_valid(bad), f"{schema}: {what} still validates"
