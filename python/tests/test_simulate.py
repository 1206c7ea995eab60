"""ecpd.simulate against `ecpd simulate` on the same scenario and overrides."""
import os

import numpy as np
import pytest

from conftest import cli, data, read_csv_columns, read_json, without

SHORT = data("short.yaml")
SHORT_DICT = {  # short.yaml's content
    "name": "py-short",
    "controller": {"type": "adaptive", "rate_hz": 0, "kp0": 10, "kd0": 6, "kd_max": 20, "energy_limit": 0.8,
                   "alpha": 10, "beta": 0.6},
    "initial": {"q": [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0]},
    "disturbances": [{"type": "force", "link": "arm_right_4_link", "direction": {"tangent_of": "arm_right_2_joint"},
                      "magnitude": -30, "start": 0.2, "end": 0.7}],
    "duration": 1.2,
    "settle": {"joint": "arm_right_2_joint", "band": 0.05, "relative_to": "deflection"},
    "integrator": {"method": "cvode-bdf", "rtol": 1.0e-8, "atol": 1.0e-10},
}
RUN_TO_RUN = ("integrator.wall_s",)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    cli("simulate", SHORT, "--out", out)
    return out


def slurp(path):
    with open(path, "rb") as f:
        return f.read()


def test_trace_summary_and_budget_equal_the_command_lines(ecpd, reference, tmp_path):
    run = ecpd.simulate(SHORT, out=tmp_path)
    trace = read_csv_columns(reference / "trace.csv")
    assert list(run.trace) == list(trace)  # trace.csv's columns, in order
    for name, column in trace.items():
        assert run.trace[name].dtype == np.float64
        np.testing.assert_array_equal(run.trace[name], column, err_msg=name)
    budget = read_csv_columns(reference / "budget.csv")
    assert list(run.budget) == list(budget)
    for name, column in budget.items():
        np.testing.assert_array_equal(run.budget[name], column, err_msg=name)
    assert without(run.summary, *RUN_TO_RUN) == without(read_json(reference / "summary.json"), *RUN_TO_RUN)
    # out= writes the command line's files, byte for byte (summary.json but its wall time).
    for name in ("trace.csv", "budget.csv"):
        assert slurp(tmp_path / name) == slurp(reference / name), name
    assert without(read_json(tmp_path / "summary.json"), *RUN_TO_RUN) == without(run.summary, *RUN_TO_RUN)
    assert run.summary["peak_energy_J"] == pytest.approx(run.trace["L"].max(), rel=1e-6)
    assert "py-short" in repr(run)


def test_overrides_as_keywords_or_a_dict_are_the_command_lines_set(ecpd, reference, tmp_path):
    cli("simulate", SHORT, "--out", tmp_path, "--set", "controller.kd_max=30", "--set", "disturbances.0.magnitude=-20")
    expected = read_csv_columns(tmp_path / "trace.csv")
    by_keyword = ecpd.simulate(SHORT, controller__kd_max=30, disturbances__0__magnitude=-20)
    by_dict = ecpd.simulate(SHORT, {"controller.kd_max": 30, "disturbances.0.magnitude": -20})
    for name in ("L", "q_arm_right_2_joint", "kd_arm_right_4_joint"):
        np.testing.assert_array_equal(by_keyword.trace[name], expected[name])
        np.testing.assert_array_equal(by_dict.trace[name], expected[name])
    # The negative twin: without the overrides the run is another one.
    assert not np.array_equal(read_csv_columns(reference / "trace.csv")["L"][-50:], expected["L"][-50:])


def test_a_dict_scenario_runs_as_its_file(ecpd, reference):
    run = ecpd.simulate(SHORT_DICT)
    np.testing.assert_array_equal(run.trace["L"], read_csv_columns(reference / "trace.csv")["L"])
    changed = dict(SHORT_DICT, duration=0.6)
    assert ecpd.simulate(changed).trace["t"][-1] == pytest.approx(0.6)
    # numpy values are taken as their numbers.
    with_numpy = dict(SHORT_DICT, initial={"q": np.array(SHORT_DICT["initial"]["q"])},
                      controller=dict(SHORT_DICT["controller"], kd_max=np.int64(20)), duration=0.3)
    np.testing.assert_array_equal(ecpd.simulate(with_numpy).trace["L"], ecpd.simulate(SHORT, duration=0.3).trace["L"])
    kp = ecpd.simulate(SHORT, controller__kp0=np.arange(7) + 5.0, duration=0.1).trace
    assert [kp[f"kp_arm_right_{j}_joint"][0] for j in (1, 7)] == [5.0, 11.0]


def test_to_pandas(ecpd):
    pandas = pytest.importorskip("pandas")
    run = ecpd.simulate(SHORT, duration=0.3)
    frame = run.trace.to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == list(run.trace)
    np.testing.assert_array_equal(frame["L"].to_numpy(), run.trace["L"])


@pytest.mark.parametrize("call, message", [
    (lambda e: e.simulate(data("missing.yaml")), "missing.yaml"),
    (lambda e: e.simulate(SHORT, controller__kd_max="high"), "controller.kd_max"),
    (lambda e: e.simulate(SHORT, controller__colour=1), "colour"),
    (lambda e: e.simulate(SHORT, {"disturbances.5.magnitude": 1}), "index 5"),
    (lambda e: e.simulate(SHORT, duration=float("nan")), "duration"),
    (lambda e: e.simulate(dict(SHORT_DICT, duration=-1)), "duration"),
    (lambda e: e.simulate({"controller": {"type": "adaptive"}}), "duration"),
    (lambda e: e.simulate(42), "scenario"),
    (lambda e: e.simulate(SHORT, out="/proc/ecpd-out"), "/proc/ecpd-out"),
    (lambda e: e.simulate(SHORT, out=3), "out"),
    (lambda e: e.simulate(dict(SHORT_DICT, duration=object())), "scenario"),
    (lambda e: e.simulate(SHORT, duration=object()), "duration"),
    (lambda e: e.simulate(SHORT, ["controller.kd_max=30"]), "overrides"),
])
def test_bad_input_raises_value_error_with_ecpds_message(ecpd, call, message):
    with pytest.raises(ValueError, match=message):
        call(ecpd)


def test_the_message_is_the_command_lines(ecpd):
    import subprocess
    from conftest import ECPD
    p = subprocess.run([ECPD, "simulate", SHORT, "--set", "controller.kd_max=high", "--out", os.devnull + "/x"],
                       capture_output=True, text=True)
    assert p.returncode == 2
    with pytest.raises(ValueError) as e:
        ecpd.simulate(SHORT, controller__kd_max="high")
    assert p.stderr.strip() == "ecpd: " + str(e.value)


def test_an_integrator_failure_raises_numerical_error_keeping_the_run(ecpd, tmp_path):
    blow_up = data("blow-up.yaml")
    cli("simulate", blow_up, "--out", tmp_path, expect=3)
    with pytest.raises(ecpd.NumericalError) as e:
        ecpd.simulate(blow_up)
    assert isinstance(e.value, RuntimeError)
    summary = e.value.result.summary
    assert summary["failure"] == read_json(tmp_path / "summary.json")["failure"]
    np.testing.assert_array_equal(e.value.result.trace["t"], read_csv_columns(tmp_path / "trace.csv")["t"])
