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


def test_a_successor_resumes_from_the_state_and_says_where_the_robot_came_from():
    before = PostTracker(load_map(default_map_path()))
    assert before.state() is None
    before.see("post1")
    before.see("post2")
    after = PostTracker(load_map(default_map_path()))
    assert after.resume(before.state()) == PostPoint("post2", "post1")
    # at the next post it knows the way it came: the navigator can tell a turn from straight on
    assert after.see("post3").literal == "postPoint(post3,post2)"


@pytest.mark.parametrize("state, says", [
    ({"current": "post9", "previous": "post1"}, "current post 'post9' is not a post of map 'analogue'"),
    ({"current": "post2", "previous": "lab"}, "previous post 'lab' is not a post"),
    ({"current": "post2"}, "expected {current: POST"),
    ("post2", "expected {current: POST"),
])
def test_a_state_this_map_cannot_have_is_refused_and_changes_nothing(state, says):
    t = PostTracker(load_map(default_map_path()))
    with pytest.raises(ValueError, match=says.replace("{", r"\{")):
        t.resume(state)
    assert t.state() is None
