"""``ateks bench scenario``'s start-up figure is measured in a fresh interpreter that stops at its
first tick: what a user's ``ateks run`` meets, not a warm process's second run."""

import pytest

from ateks.bench import startup


def test_the_startup_child_says_flying_at_its_first_tick_and_stops_there():
    seconds = startup._seconds_until("flying")
    assert 0.0 < seconds < 60.0
    with pytest.raises(RuntimeError, match="before it said 'never'"):
        startup._seconds_until("never")
