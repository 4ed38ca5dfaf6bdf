"""The Ray backend on a local two-node cluster gives the rows the local pool gives (wall time
aside), and a task whose worker dies is an error row while the sweep goes on."""

import pytest

ray = pytest.importorskip("ray")

from ray.cluster_utils import Cluster  # noqa: E402

from ateks.files.resources import REPO_ROOT  # noqa: E402
from ateks.sweep.fly import fly  # noqa: E402
from ateks.sweep.local import fly_local, load_rows  # noqa: E402
from ateks.sweep.plan import Config, GeneratedWorlds, Run, grid  # noqa: E402
from ateks.sweep.ray_backend import fly_ray  # noqa: E402

SCENARIO1 = str(REPO_ROOT / "worlds" / "teknopark" / "scenario1.yaml")
WALL = ("wall_time", "real_time_factor")


@pytest.fixture(scope="module")
def cluster():
    nodes = Cluster(initialize_head=True, head_node_args={"num_cpus": 1})
    nodes.add_node(num_cpus=1)
    ray.init(address=nodes.address, log_to_driver=False)
    yield nodes
    ray.shutdown()
    nodes.shutdown()


def without_wall_time(rows):
    return {key: {k: v for k, v in row.items() if k not in WALL} for key, row in rows.items()}


def test_ray_tasks_give_the_local_pools_rows(cluster, tmp_path):
    """A generated world among them: each node draws it for itself."""
    runs = grid([SCENARIO1], [0, 1], [(160, 120)], [()], generated=[GeneratedWorlds("clutter", (4,))])
    fly_local(runs, tmp_path / "local", jobs=2)
    seen = []
    fly_ray(runs, tmp_path / "ray", cluster.address, done=seen.append)
    local, remote = load_rows(tmp_path / "local"), load_rows(tmp_path / "ray")
    assert sorted(remote) == sorted(run.key for run in runs) and len(seen) == 4
    assert all(row["status"] == "flown" and row["success"] for row in remote.values())
    assert without_wall_time(remote) == without_wall_time(local)


def _dies(run: Run):
    import os

    if run.seed == 1:
        os._exit(9)  # the worker is gone, as after kill -9
    return fly(run)


def test_a_task_whose_worker_dies_is_an_error_row(cluster, tmp_path, monkeypatch):
    import ateks.sweep.ray_backend as backend

    monkeypatch.setattr(backend, "_fly_one_thread", _dies)
    runs = [Run(Config(SCENARIO1, (160, 120)), 0), Run(Config(SCENARIO1, (160, 120)), 1)]
    fly_ray(runs, tmp_path, cluster.address)
    rows = load_rows(tmp_path)
    assert rows[runs[0].key]["status"] == "flown"
    assert rows[runs[1].key]["status"] == "error" and "worker died" in rows[runs[1].key]["reason"]
    assert rows[runs[1].key]["refly"].startswith("ateks run ")
