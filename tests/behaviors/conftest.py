import numpy as np

from ateks.perception import PerceptionParams

LIMITS = PerceptionParams()


def assert_within_limits(result):
    """Every tick's command respects Vmax and wmax and is finite."""
    assert np.isfinite(result.command).all()
    assert np.abs(result.command[:, 0]).max() <= LIMITS.v_max + 1e-9
    assert np.abs(result.command[:, 1]).max() <= LIMITS.w_max + 1e-9
