"""The batched final check finds exactly what the per-statement terms find."""
from __future__ import annotations

import numpy as np
import pytest

from rapt.pipeline import check_source
from rapt.solve.batch_check import batched_violations
from rapt.solve.check import violations
from tests.support.generator import ALL_KINDS, generate


@pytest.mark.parametrize("seed", range(8))
def test_batched_check_agrees_with_terms(seed):
    task = generate(seed, 7, kinds=ALL_KINDS, family="mix", situations=3, with_actions=True)
    model = check_source(task.source).model
    assert model is not None
    rng = np.random.default_rng(seed)
    poses = dict(task.true_poses)
    assert batched_violations(model, poses, 100.0) == []
    assert violations(model, poses, 100.0) == []
    # move a few instances: both must name the same statements
    for key in list(poses)[:: 3]:
        T = poses[key].copy()
        T[:3, 3] += rng.normal(0, 1.0, 3)
        poses[key] = T
    a = sorted((v.line, v.text) for v in batched_violations(model, poses, 100.0))
    b = sorted((v.line, v.text) for v in violations(model, poses, 100.0))
    assert a == b and a
