"""postPoint(CURRENT,PREVIOUS): previous unknown until a second post, changes only with the current."""
import pytest
from jasonpy import wire

from mailbot_perception.maps import default_map_path, load_map
from mailbot_perception.navigation import parse_post_point
from mailbot_perception.post_tracker import PostPoint, PostTracker


def test_previous_is_unknown_until_a_second_post_and_changes_only_with_the_current():
    t = PostTracker(load_map(default_map_path()))
    assert t.see("post4").literal == "postPoint(post4,unknown)"
    assert t.see("post4").literal == "postPoint(post4,unknown)"
    assert t.see("post3").literal == "postPoint(post3,post4)"
    assert t.see("post3").literal == "postPoint(post3,post4)"
    assert t.see("post2") == PostPoint("post2", "post3")


def test_codes_that_are_not_posts_are_ignored_and_change_nothing():
    t = PostTracker(load_map(default_map_path()))
    t.see("post1")
    assert t.see("https://example.com/menu") is None
    assert t.see("post2").literal == "postPoint(post2,post1)"


def test_a_post_point_reads_back_as_the_agent_sees_it_and_a_non_atom_name_is_refused():
    assert parse_post_point(PostPoint("post2", "post1").literal) == ("post2", "post1")
    with pytest.raises(wire.WireError, match="'Lab' is not an AgentSpeak atom"):
        PostPoint("Lab", "post1").literal
