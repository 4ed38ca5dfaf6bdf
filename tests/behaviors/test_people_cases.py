"""Generated people cases that once failed, flown whole through the shipped chart: each holds a
situation the purpose-built worlds of ``test_yield_to_people`` do not stage."""

import pytest

from ateks.bench.people import PeopleCase, fly


@pytest.mark.parametrize(("seed", "situation"), [
    (22, "someone stands at the chair's front corner, lost to the Kinect, heard by a sonar: kept "
         "where last seen (MoverTracker.hear), the chair does not turn into them"),
    (17, "someone stands at the chair's front, nearer than the Kinect sees, then walks off: what "
         "the memory held there was them (MoverTracker.people_in_view), not an obstacle for good"),
])  # fmt: skip
def test_a_corridor_traffic_case_is_accomplished_without_a_chair_contact(seed, situation):
    outcome = fly(PeopleCase("corridor", seed))
    assert not outcome.chair_contact, situation
    assert outcome.success, f"{outcome.reason}: {situation}"
