"""susp.sweep: parameter studies in-process, on executors (threads, processes, a dask
LocalCluster), and against the CLI, bit for bit."""

from __future__ import annotations

import json
import math
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import susp
from conftest import Cli
from support import ROOT

MC = """
name = "py-study"
[sim]
duration = 0.5
dt = 1e-3
[vehicle]
model = "quarter-car"
preset = "alleyne-hedrick"
[road]
kind = "sine"
amplitude = 0.01
frequency = 1.5
[controller]
kind = "skyhook"
[perturbation]
sampling = "monte-carlo"
samples = 30
seed = 5
ms = { rel = 0.3 }
kt = { dist = "normal", rel_std = 0.1 }
"""

# The Lyapunov law on a lighter body with a softer tyre than its model, unlimited spool:
# unstable for the softer tyres, stable on the nominal one.
DIVERGING = """
name = "py-div"
[sim]
duration = 1.0
dt = 1e-4
[vehicle]
model = "quarter-car-hydraulic"
preset = "hashemipour-2014"
tyre_contact = "bilateral"
ms = 190.0
[road]
kind = "bump"
height = 0.05
length = 5.0
speed = 10.0
start = 0.25
[controller]
kind = "lyapunov"
[perturbation]
sampling = "grid"
levels = 4
kt = { min = 114000.0, max = 190000.0 }
"""


def same(a: susp.SweepResult, b: susp.SweepResult) -> None:
    assert a.report == b.report


@pytest.fixture(scope="module")
def in_process() -> susp.SweepResult:
    return susp.sweep(MC)


def test_result_arrays_and_statistics(in_process: susp.SweepResult) -> None:
    r = in_process
    assert len(r) == r.total == r.completed == 30 and r.failed == 0
    assert r.parameter_names == ["ms", "kt"]
    assert np.all((r.parameters["ms"] >= 0.7 * 290) & (r.parameters["ms"] <= 1.3 * 290))
    x = r.metrics["sprung_accel_rms"]
    st = r.statistics["sprung_accel_rms"]
    # Independent truth: numpy's mean, std (ddof = 1) and default (linear) percentiles.
    assert st["mean"] == pytest.approx(x.mean(), rel=1e-12)
    assert st["std"] == pytest.approx(x.std(ddof=1), rel=1e-9)
    for q, p in (("p5", 5), ("p50", 50), ("p95", 95)):
        assert st[q] == pytest.approx(np.percentile(x, p), rel=1e-12)
    assert r.worst is not None and r.worst["index"] == int(np.argmax(x))
    assert st["nominal"] == susp.run(MC.split("[perturbation]")[0]).metrics["sprung_accel_rms"]


def test_thread_count_does_not_matter(in_process: susp.SweepResult) -> None:
    same(in_process, susp.sweep(MC, jobs=1))
    same(in_process, susp.sweep(MC, jobs=2))


def test_any_executor_gives_the_same_result(in_process: susp.SweepResult) -> None:
    with ThreadPoolExecutor(3) as ex:
        same(in_process, susp.sweep(MC, executor=ex, chunk=7))
        same(in_process, susp.sweep(MC, executor=ex, chunk=1))


def test_dask_local_cluster_equals_in_process(in_process: susp.SweepResult) -> None:
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        r = susp.sweep(MC, executor=client.get_executor(), chunk=4)
    same(in_process, r)


def test_cli_and_python_agree_bit_for_bit(
    in_process: susp.SweepResult, cli: Cli, tmp_path: Path
) -> None:
    f = tmp_path / "mc.toml"
    f.write_text(MC)
    for jobs in ("1", "2"):
        doc = json.loads(cli("run", f, "--json", "--no-log", "--jobs", jobs).stdout)
        assert doc == in_process.report


def test_a_diverging_sample_is_reported_and_the_others_returned() -> None:
    r = susp.sweep(DIVERGING)
    assert r.completed == 4 and 0 < r.failed < 4
    assert list(r.status[:1]) == ["failed"] and r.errors[0] and "not finite" in r.errors[0]
    assert math.isnan(r.metrics["sprung_accel_rms"][0])
    assert np.all(np.isfinite(r.metrics["sprung_accel_rms"][r.ok]))
    assert r.statistics["sprung_accel_rms"]["count"] == 4 - r.failed
    with ThreadPoolExecutor(2) as ex:
        same(r, susp.sweep(DIVERGING, executor=ex, chunk=3))


def test_corners_from_a_file_and_errors() -> None:
    r = susp.sweep(ROOT / "scenarios/hashemipour-2014/sliding-bump-corners.toml")
    assert r.total == 5
    assert list(r.parameters["ms"]) == [290.0, 203.0, 377.0, 203.0, 377.0]
    assert list(r.parameters["kt"]) == [190000.0, 114000.0, 114000.0, 266000.0, 266000.0]
    with pytest.raises(ValueError, match="no \\[perturbation\\]"):
        susp.sweep(MC.split("[perturbation]")[0])
    with pytest.raises(susp.ScenarioError) as e:
        susp.sweep(MC.replace("ms = {", "mss = {"))
    assert e.value.key == "perturbation.mss"


# A choice key studied: the ISO 8608 class crossed with the sky-hook gain.
CLASSES = """
name = "py-classes"
[sim]
duration = 0.4
dt = 1e-3
[vehicle]
model = "quarter-car"
[road]
kind = "iso8608"
class = "C"
speed = 20.0
[controller]
kind = "skyhook"
c_sky = 2000.0
[perturbation]
sampling = "grid"
levels = 2
road.class = { values = ["B", "D", "E"] }
controller.c_sky = { min = 1000.0, max = 3000.0 }
"""


def test_a_choice_key_names_its_options_and_each_sample_is_its_single_run(
    cli: Cli, tmp_path: Path
) -> None:
    r = susp.sweep(CLASSES)
    assert r.total == 6 and r.failed == 0
    assert r.parameters["road.class"].tolist() == ["B", "D", "E"] * 2
    assert r.parameters["controller.c_sky"].tolist() == [1000.0] * 3 + [3000.0] * 3
    assert r.report["parameters"][0]["values"] == ["B", "D", "E"]
    base = CLASSES.split("[perturbation]")[0]
    for i in range(r.total):
        cls, c_sky = r.parameters["road.class"][i], r.parameters["controller.c_sky"][i]
        alone = susp.run(
            base.replace('class = "C"', f'class = "{cls}"').replace("2000.0", repr(float(c_sky)))
        ).metrics
        for name in r.metric_names:
            assert r.metrics[name][i] == alone[name] or (
                math.isnan(r.metrics[name][i]) and name not in alone
            ), (i, name)
    # Executors (the chunks' values go through Python and back), threads and the CLI agree.
    with ThreadPoolExecutor(2) as ex:
        same(r, susp.sweep(CLASSES, executor=ex, chunk=4))
    same(r, susp.sweep(CLASSES, jobs=1))
    f = tmp_path / "classes.toml"
    f.write_text(CLASSES)
    assert json.loads(cli("run", f, "--json", "--no-log").stdout) == r.report
    # A Python controller over the same study (no force: the passive car on each sample's road).
    py = susp.sweep(CLASSES, controller=lambda t, m: 0.0)
    assert py.parameters["road.class"].tolist() == r.parameters["road.class"].tolist()
    passive = base.replace('kind = "skyhook"\nc_sky = 2000.0', 'kind = "passive"')
    for i in (0, 4):
        cls = py.parameters["road.class"][i]
        want = susp.run(passive.replace('class = "C"', f'class = "{cls}"')).metrics
        assert py.metrics["sprung_accel_rms"][i] == pytest.approx(want["sprung_accel_rms"], rel=1e-12)


def test_an_option_a_choice_key_lacks_is_a_located_error() -> None:
    with pytest.raises(susp.ScenarioError) as e:
        susp.sweep(CLASSES.replace('"E"]', '"J"]'))
    assert e.value.key == "perturbation.road.class.values[2]"
    assert e.value.line == 18
    assert 'expected one of "A", "B", "C", "D", "E", "F", "G", "H"' in str(e.value)
