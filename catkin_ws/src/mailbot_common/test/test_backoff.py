import pytest

from mailbot_common.backoff import Backoff


def test_delays_grow_by_the_factor_up_to_the_cap_and_start_over_after_a_reset():
    b = Backoff(0.25, 1.5, factor=3.0)
    assert [b.next_delay() for _ in range(4)] == [0.25, 0.75, 1.5, 1.5]
    b.reset()
    assert b.next_delay() == 0.25


@pytest.mark.parametrize("args", [(0.0, 1.0), (2.0, 1.0), (0.5, 1.0, 0.5)])
def test_a_backoff_that_would_not_wait_or_not_grow_is_refused(args):
    with pytest.raises(ValueError, match="0 < initial <= maximum and factor >= 1"):
        Backoff(*args)
