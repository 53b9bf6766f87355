import math

import numpy as np

from densegrasp_train.metrics import PoseEvaluator, add, adds, auc, share_below


def test_auc_as_the_ycb_toolbox_integrates_it():
    assert math.isclose(auc([0.01] * 10), 91.0)
    # five at 5 cm, five missed: rec steps 0 → 0.05 at prec 0.1 (the first instance's
    # accuracy, the toolbox's quirk), then 0.05 → 0.1 at prec 0.5: (0.005 + 0.025) / 0.1
    assert math.isclose(auc([0.05] * 5 + [float("inf")] * 5), 30.0)
    assert auc([0.2, 0.3]) == 0.0
    assert math.isclose(auc([0.0] * 4), 100.0)


def test_add_and_adds():
    pts = np.array([[0.1, 0, 0], [-0.1, 0, 0]])
    half_turn = np.diag([-1.0, -1.0, 1.0])
    eye, zero = np.eye(3), np.zeros(3)
    assert math.isclose(add(half_turn, zero, eye, zero, pts), 0.2)
    assert math.isclose(adds(half_turn, zero, eye, zero, pts), 0.0, abs_tol=1e-12)
    assert math.isclose(add(eye, np.array([0, 0.03, 0.04]), eye, zero, pts), 0.05)
    assert share_below([0.01, 0.03], 0.02) == 50.0


def test_evaluator_per_object_and_pooled():
    ev = PoseEvaluator({1: 0.1, 2: 0.2}, {1: False, 2: True})
    ev.process(1, 0.005, 0.004, 0.1)
    ev.process(1, 0.05, 0.01, 0.2)
    ev.process(2, 0.3, 0.015, 0.3)
    out = ev.evaluate()
    assert out["pooled"]["instances"] == 3
    assert out["obj_000001"]["addx_below_0.1d"] == 50.0  # ADD 0.005 < 0.01, 0.05 not
    assert out["obj_000002"]["addx_below_0.1d"] == 100.0  # symmetric: ADD-S 0.015 < 0.02
    assert math.isclose(out["pooled"]["adds_below_2cm"], 100.0)
