"""ecpd.falsify against `ecpd falsify` on the same spec, and its argument checks."""
import pytest

from conftest import cli, read_json

SPEC = """name: py-falsify
base:
  name: base
  controller: {type: adaptive, rate_hz: 0}
  initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0]}
  duration: 0.6
class:
  magnitude: [-40, -5]
  onset: [0.05, 0.2]
  duration: [0.1, 0.3]
  link: [arm_right_4_link]
  direction: {tangent_of: [arm_right_2_joint]}
requirements: [energy]
sampling: {design: sobol, runs: 4, seed: 1}
search: {evaluations: 0}
"""


def without_provenance(result):
    return {k: v for k, v in result.items() if k != "provenance"}


def test_falsify_equals_the_command_line(ecpd, tmp_path):
    spec = tmp_path / "spec.yaml"
    spec.write_text(SPEC)
    result = ecpd.falsify(spec, tmp_path / "py")
    assert result["runs"] == 4
    cli("falsify", spec, "--quiet", "--out", tmp_path / "cli", expect=1 if result["violations"] else 0)
    assert without_provenance(result) == without_provenance(read_json(tmp_path / "cli" / "falsification.json"))
    # The twin: another seed draws other pushes, so the equality above can fail.
    other = ecpd.falsify(spec, tmp_path / "other", seed=2)
    assert without_provenance(other) != without_provenance(result)


def test_a_bad_spec_raises_value_error_naming_the_field(ecpd, tmp_path):
    spec = tmp_path / "bad.yaml"
    spec.write_text(SPEC.replace("magnitude: [-40, -5]", "magnitude: [-5, -40]"))
    with pytest.raises(ValueError, match="class.magnitude"):
        ecpd.falsify(spec, tmp_path / "out")
    with pytest.raises(ValueError, match="out"):
        ecpd.falsify(spec, None)
