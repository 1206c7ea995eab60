"""ecpd.verify and ecpd.tune against `ecpd verify` and `ecpd tune` on the same files."""
import numpy as np
import pytest

from conftest import data, read_csv_columns, read_json


def comparable(document):
    """The document without what differs run to run (provenance, dates, wall times)."""
    if isinstance(document, dict):
        return {k: comparable(v) for k, v in document.items() if k not in ("provenance", "wall_s", "date")}
    if isinstance(document, list):
        return [comparable(v) for v in document]
    return document


@pytest.fixture(scope="module")
def verified(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli-verify")
    import subprocess
    from conftest import ECPD
    p = subprocess.run([ECPD, "verify", data("campaign.yaml"), "--out", str(out)], capture_output=True, text=True)
    assert p.returncode in (0, 1), p.stderr
    return out


def test_verify_returns_the_command_lines_verification_json(ecpd, verified, tmp_path):
    result = ecpd.verify(data("campaign.yaml"), out=tmp_path)
    expected = read_json(verified / "verification.json")
    assert comparable(result) == comparable(expected)
    assert result["verdict"] in ("pass", "fail") and len(result["properties"]) > 5
    # out= writes the folder as the command line does.
    assert comparable(read_json(tmp_path / "verification.json")) == comparable(expected)
    assert (tmp_path / "report.html").exists()
    for scenario in ("py-short", "py-short-pd"):
        np.testing.assert_array_equal(read_csv_columns(tmp_path / scenario / "trace.csv")["L"],
                                      read_csv_columns(verified / scenario / "trace.csv")["L"])
    # Without out= nothing is written, and the answer is the same.
    assert comparable(ecpd.verify(data("campaign.yaml"), threads=1)) == comparable(expected)


def test_verify_overrides_apply_to_every_scenario(ecpd, verified):
    changed = ecpd.verify(data("campaign.yaml"), controller__kd0=3)
    assert comparable(changed) != comparable(read_json(verified / "verification.json"))
    assert all(p["id"] for p in changed["properties"])


def test_bad_campaigns_raise_value_error(ecpd, tmp_path):
    with pytest.raises(ValueError, match="missing.yaml"):
        ecpd.verify(data("missing.yaml"))
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nscenarios: [nowhere.yaml]\n")
    with pytest.raises(ValueError, match="nowhere.yaml"):
        ecpd.verify(str(bad))
    with pytest.raises(ValueError, match="controller.kd0"):
        ecpd.verify(data("campaign.yaml"), controller__kd0="soft")
    with pytest.raises(ValueError, match="campaign"):
        ecpd.verify({"name": "inline"})


def test_tune_returns_the_command_lines_tuning_json(ecpd, tmp_path):
    # Two iterations: Ipopt stops at its iteration limit, which the command line reports with
    # exit 3 and Python with NumericalError, both keeping the best point found.
    import subprocess
    from conftest import ECPD
    p = subprocess.run([ECPD, "tune", data("tune.yaml"), "--out", str(tmp_path / "cli")], capture_output=True, text=True)
    assert p.returncode == 3, p.stderr
    expected = read_json(tmp_path / "cli" / "tuning.json")
    with pytest.raises(ecpd.NumericalError, match="Maximum_Iterations_Exceeded") as e:
        ecpd.tune(data("tune.yaml"), out=str(tmp_path / "py"))
    result = e.value.result
    assert comparable(result) == comparable(expected)
    assert comparable(read_json(tmp_path / "py" / "tuning.json")) == comparable(expected)
    assert (tmp_path / "py" / "tuned.yaml").read_text() == (tmp_path / "cli" / "tuned.yaml").read_text()
    assert result["parameters"][0]["name"] == "beta"


def test_bad_tuning_files_raise_value_error(ecpd, tmp_path):
    bad = tmp_path / "tune.yaml"
    bad.write_text("name: bad\ntraining: []\nparameters: {beta: {lower: 0.5, upper: 0.1}}\n")
    with pytest.raises(ValueError, match="tune.yaml"):
        ecpd.tune(str(bad))
