"""ecpd.Model against `ecpd model --json` on the same state, and its argument checks."""
import numpy as np
import pytest

from conftest import cli, source
import json

Q = np.array([0.3, -0.9, 0.4, -1.2, 0.5, 0.2, -0.1])
QD = np.array([0.5, -0.3, 0.8, 0.2, -0.6, 1.1, 0.4])


def model_json(q, qd, *extra):
    csv = lambda v: ",".join(repr(float(x)) for x in v)  # repr: the shortest text that reads back exactly
    return json.loads(cli("model", "--json", "--q", csv(q), "--qd", csv(qd), *extra))


@pytest.fixture(scope="module")
def arm(ecpd):
    return ecpd.Model()


@pytest.fixture(scope="module")
def reference():
    return model_json(Q, QD)


def test_dynamics_equal_the_command_line_bit_for_bit(arm, reference):
    assert arm.joints == reference["joints"]
    assert arm.dof == 7
    np.testing.assert_array_equal(arm.mass_matrix(Q), np.array(reference["M"]))
    np.testing.assert_array_equal(arm.gravity(Q), np.array(reference["G"]))
    np.testing.assert_array_equal(arm.coriolis(Q, QD), np.array(reference["coriolis"]))
    np.testing.assert_array_equal(arm.coriolis_matrix(Q, QD), np.array(reference["C"]))
    # The negative twin: another state gives other numbers, so the equalities above can fail.
    other = Q + 0.1
    assert not np.array_equal(arm.mass_matrix(other), np.array(reference["M"]))
    assert not np.array_equal(arm.coriolis(Q, -QD * 2), np.array(reference["coriolis"]))


def test_model_options_reach_the_library(ecpd):
    # Another tip and gravity, as `ecpd model --tip --gravity` takes them.
    short = ecpd.Model(tip="arm_right_4_link", gravity=[0, 0, -1.62])
    ref = model_json(Q[:4], QD[:4], "--tip", "arm_right_4_link", "--gravity", "0,0,-1.62")
    assert short.joints == ref["joints"] and short.dof == 4
    np.testing.assert_array_equal(short.gravity(Q[:4]), np.array(ref["G"]))
    np.testing.assert_array_equal(ecpd.Model(urdf=source("model/talos/talos_right_arm.urdf")).mass_matrix(Q),
                                  ecpd.Model().mass_matrix(Q))
    assert not np.array_equal(short.gravity(Q[:4]), ecpd.Model(tip="arm_right_4_link").gravity(Q[:4]))


def test_kinetic_energy_is_half_qd_M_qd(arm, reference):
    M = np.array(reference["M"])
    assert arm.kinetic_energy(Q, QD) == pytest.approx(0.5 * QD @ M @ QD, rel=1e-12)
    assert arm.kinetic_energy(Q, QD) != pytest.approx(0.5 * (2 * QD) @ M @ (2 * QD), rel=1e-3)


def test_forward_dynamics_solves_the_equation_of_motion(arm, reference):
    # M q̈ + c(q, q̇) + G(q) = τ, with M, c, G from the command line.
    M, c, G = (np.array(reference[k]) for k in ("M", "coriolis", "G"))
    tau = np.array([1.0, -2.0, 0.5, 3.0, -0.2, 0.1, 0.05])
    qdd = arm.forward_dynamics(Q, QD, tau)
    np.testing.assert_allclose(M @ qdd + c + G, tau, rtol=0, atol=1e-9 * np.abs(tau).max() + 1e-9)
    # Holding torque at rest: no acceleration; without it the arm falls.
    np.testing.assert_allclose(arm.forward_dynamics(Q, np.zeros(7), G), np.zeros(7), atol=1e-9)
    assert np.abs(arm.forward_dynamics(Q, np.zeros(7), np.zeros(7))).max() > 1.0


def test_jacobian_is_the_derivative_of_the_point_position(arm):
    point = np.array([0.02, -0.01, 0.05])
    J = arm.jacobian("arm_right_5_link", point, Q)
    assert J.shape == (3, 7)
    h = 1e-6
    numeric = np.column_stack([(arm.point_position("arm_right_5_link", point, Q + h * e)
                                - arm.point_position("arm_right_5_link", point, Q - h * e)) / (2 * h)
                               for e in np.eye(7)])
    np.testing.assert_allclose(J, numeric, atol=1e-8)
    # A point on a proximal link does not move with the distal joints; another link differs.
    assert np.all(arm.jacobian("arm_right_2_link", point, Q)[:, 2:] == 0)
    assert np.abs(arm.jacobian("arm_right_7_link", point, Q) - numeric).max() > 1e-3


def test_accepts_lists_and_integer_arrays(arm, reference):
    np.testing.assert_array_equal(arm.mass_matrix(list(Q)), np.array(reference["M"]))
    np.testing.assert_array_equal(arm.mass_matrix(np.zeros(7, dtype=int)), arm.mass_matrix(np.zeros(7)))


@pytest.mark.parametrize("call, argument", [
    (lambda a: a.mass_matrix(np.zeros(6)), "q"),
    (lambda a: a.mass_matrix(np.zeros((7, 1))), "q"),
    (lambda a: a.mass_matrix("seven"), "q"),
    (lambda a: a.gravity([0, 0, 0, float("nan"), 0, 0, 0]), "q"),
    (lambda a: a.coriolis(np.zeros(7), np.zeros(8)), "qd"),
    (lambda a: a.coriolis_matrix(np.zeros(7), None), "qd"),
    (lambda a: a.kinetic_energy(np.zeros(7), np.zeros((2, 7))), "qd"),
    (lambda a: a.forward_dynamics(np.zeros(7), np.zeros(7), np.zeros(3)), "tau"),
    (lambda a: a.jacobian("arm_right_5_link", [0, 0], np.zeros(7)), "point"),
    (lambda a: a.jacobian("arm_right_5_link", [0, 0, 0], np.zeros(5)), "q"),
    (lambda a: a.jacobian("no_such_link", [0, 0, 0], np.zeros(7)), "no_such_link"),
])
def test_bad_arguments_raise_value_error_naming_them(arm, call, argument):
    with pytest.raises(ValueError, match=argument):
        call(arm)


def test_bad_models_raise_value_error_with_ecpds_message(ecpd, tmp_path):
    with pytest.raises(ValueError, match="missing.urdf"):
        ecpd.Model(urdf=str(tmp_path / "missing.urdf"))
    with pytest.raises(ValueError, match="no_such_tip"):
        ecpd.Model(tip="no_such_tip")
    with pytest.raises(ValueError, match="gravity"):
        ecpd.Model(gravity=[0, -9.81])
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='x'><link name='a'/>")
    with pytest.raises(ValueError, match="broken.urdf"):
        ecpd.Model(urdf=str(broken), base="a", tip="a")
    # The same message as the command line's (its one line on stderr, after "ecpd: ").
    import subprocess
    from conftest import ECPD
    p = subprocess.run([ECPD, "model", "--tip", "no_such_tip"], capture_output=True, text=True)
    assert p.returncode == 2
    with pytest.raises(ValueError) as e:
        ecpd.Model(tip="no_such_tip")
    assert p.stderr.strip() == "ecpd: " + str(e.value)


def test_armature_equals_the_command_lines(ecpd):
    with_armature = model_json(Q, QD, "--armature", "0.1")
    arm = ecpd.Model(armature=0.1)
    np.testing.assert_array_equal(arm.mass_matrix(Q), np.array(with_armature["M"]))
    per_joint = ecpd.Model(armature=[0.1] * 7)
    np.testing.assert_array_equal(per_joint.mass_matrix(Q), arm.mass_matrix(Q))
    # The twin: without it M differs by the armature on the diagonal.
    np.testing.assert_allclose(arm.mass_matrix(Q) - ecpd.Model().mass_matrix(Q), 0.1 * np.eye(7), atol=1e-12)
    with pytest.raises(ValueError, match="armature"):
        ecpd.Model(armature=[0.1, 0.2])
    with pytest.raises(ValueError, match="armature"):
        ecpd.Model(armature=-1.0)
