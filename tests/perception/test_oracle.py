"""The vectorised pipeline equals the paper's Table II loop on random clouds."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from ateks.perception import PerceptionParams, grid_counts, oracle, perceive, sector_table

# Coordinates drawn from a mix of arbitrary values and values exactly on cell borders (every multiple
# of 0.5 m), grid borders and the height cuts, so every boundary rule is exercised.
P = PerceptionParams(alpha=3)
CELL_BORDERS = [k * 0.5 for k in range(-4, 9)]  # every cell and grid border, -2 to 4 m
border = st.sampled_from([*CELL_BORDERS, 0.1, 1.4])
coordinate = st.one_of(st.floats(-4.5, 4.5, width=32), border)
height = st.one_of(st.floats(-0.25, 2.0, width=32), st.sampled_from([0.1, 1.4, 0.5]))
point = st.tuples(st.one_of(st.floats(-0.5, 4.5, width=32), border), coordinate, height)
clouds = st.lists(point, min_size=0, max_size=300)


def dense(points):
    """Repeat each point so some cells pass the alpha threshold."""
    array = np.array(points, dtype=np.float32).reshape(-1, 3)
    return np.repeat(array, 2, axis=0)


@settings(max_examples=150, deadline=None)
@given(clouds, st.sampled_from([1.5, 2.5, 4.0]))
def test_fast_pipeline_equals_table2_oracle(points, reach):
    cloud = dense(points)
    counts = grid_counts(cloud, P).counts
    assert counts.tolist() == oracle.grid_matrix(cloud, P)

    table = sector_table(counts, P, reach)
    rows = oracle.sector_matrix(oracle.grid_matrix(cloud, P), P, reach)
    assert table.count.tolist() == [int(row[0]) for row in rows]
    for mean, row in zip(table.mean_range, rows, strict=True):
        if row[0]:
            assert np.isclose(mean, sum(row[1:]) / row[0], rtol=1e-12)
        else:
            assert mean == np.inf

    np.testing.assert_allclose(
        perceive(cloud, P, reach=reach).repulsion, oracle.repulsion(rows, P, reach), atol=1e-12
    )


@settings(max_examples=30, deadline=None)
@given(arrays(np.float32, (500, 3), elements=st.floats(-1, 5, width=32)))
def test_camera_frame_cloud_matches_transform_then_bin(camera_points):
    to_robot = np.array(
        [[0.0, -0.17, 0.98, 0.35], [-1.0, 0.0, 0.0, 0.0], [0.0, -0.98, -0.17, 1.0], [0, 0, 0, 1]]
    )
    fused = grid_counts(camera_points, P, to_robot).counts
    robot = camera_points.astype(np.float64) @ to_robot[:3, :3].T + to_robot[:3, 3]
    assert fused.tolist() == oracle.grid_matrix(robot, P)
