import pytest

from tests.ros.bags import RecordedRun, record_scenario1


@pytest.fixture(scope="session")
def scenario1_run(tmp_path_factory) -> RecordedRun:
    """Scenario 1 at 160x120 with its bag (points too), flown once per test process."""
    return record_scenario1(tmp_path_factory.mktemp("run"), points=True)
