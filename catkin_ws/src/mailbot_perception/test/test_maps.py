"""The shared map loader: the two maps of the repository, and every kind of broken map refused with file:line."""
import math
import subprocess
from pathlib import Path

import pytest

from mailbot_perception.map_schema import atom_problem
from mailbot_perception.maps import MapError, default_map_path, load_map, parse_map

REPO = Path(__file__).resolve().parents[4]


def test_analogue_map_is_the_papers_t():
    m = load_map(default_map_path())
    assert [(p.name, p.x, p.y) for p in m.posts.values()] == [
        ("post1", 0.0, 3.0), ("post2", 0.0, 1.5), ("post3", 1.5, 1.5), ("post4", 1.5, 0.0), ("post5", 1.5, 3.0)]
    assert sorted(m.neighbours("post3")) == ["post2", "post4", "post5"]
    assert m.dock == "post5"
    assert all(math.isclose(e.length, 1.5) for e in m.edges)
    assert m.post_for_qr("post4").name == "post4"
    assert m.post_for_qr("http://example.com") is None


def test_tunnels_map_has_loops_dead_ends_and_several_docks():
    m = load_map(REPO / "maps" / "tunnels.yaml")
    assert 35 <= len(m.posts) <= 45
    assert len(m.docks) >= 3
    dead_ends = [n for n in m.posts if len(m.neighbours(n)) == 1]
    assert len(dead_ends) >= 3
    assert len(m.edges) >= len(m.posts)  # more edges than a tree: there are loops
    curved = [e for e in m.edges if len(e.tape) > 2]
    assert curved and curved[0].length > math.dist(curved[0].tape[0], curved[0].tape[-1])


def test_tape_is_walked_from_either_end():
    m = load_map(REPO / "maps" / "tunnels.yaml")
    e = next(e for e in m.edges if len(e.tape) > 2)
    assert e.tape_from(e.b) == tuple(reversed(e.tape))
    assert e.other(e.a) == e.b


TWO_POSTS = "posts:\n  - {name: a, x: 0, y: 0}\n  - {name: b, x: 1, y: 0}\nedges:\n  - {from: a, to: b}\n"

BROKEN = {
    "unknown_post": ("posts:\n  - {name: a, x: 0, y: 0}\n  - {name: b, x: 1, y: 0}\nedges:\n  - {from: a, to: c}\n",
                     5, "edge #1: unknown post 'c'"),
    "duplicate": ("posts:\n  - {name: a, x: 0, y: 0}\n  - {name: a, x: 1, y: 0}\nedges:\n  - {from: a, to: a}\n",
                  3, "duplicate post name 'a' (first at line 2)"),
    "missing_field": ("posts:\n  - {name: a, x: 0}\nedges:\n  - {from: a, to: b}\n", 2, "post 'a': missing field 'y'"),
    "unreachable": ("posts:\n  - {name: a, x: 0, y: 0}\n  - {name: b, x: 1, y: 0}\n  - {name: c, x: 2, y: 0}\n"
                    "edges:\n  - {from: a, to: b}\n", 4, "post 'c' is unreachable"),
    "bad_number": ("posts:\n  - {name: a, x: zero, y: 0}\nedges: []\n", 2, "post 'a': 'x' must be a finite number, not 'zero'"),
    "no_edges": ("posts:\n  - {name: a, x: 0, y: 0}\n", 1, "missing field 'edges'"),
    "bad_dock": (TWO_POSTS + "docks: [z]\n", 6, "dock at unknown post 'z'"),
    "bad_yaml": ("posts: [\n  {name: a\n", 3, "not valid YAML"),
    # the list: typos of keys, non-finite numbers, names that are no atoms, wrong types
    "typo_docks": (TWO_POSTS + "dokcs: [a]\n", 6, "unknown key 'dokcs' (did you mean 'docks'?)"),
    "typo_cost": ("posts:\n  - {name: a, x: 0, y: 0}\n  - {name: b, x: 1, y: 0}\nedges:\n  - {from: a, to: b, cots: 2}\n",
                  5, "edge a-b: unknown key 'cots' (did you mean 'cost'?)"),
    "nan": ("posts:\n  - {name: a, x: .nan, y: 0}\n  - {name: b, x: 1, y: 0}\nedges:\n  - {from: a, to: b}\n",
            2, "post 'a': 'x' must be a finite number, not nan"),
    "inf_block_style": ("posts:\n  - name: a\n    x: 0\n    y: -.inf\n  - {name: b, x: 1, y: 0}\nedges:\n"
                        "  - {from: a, to: b}\n", 4, "post 'a': 'y' must be a finite number, not -inf"),
    "variable_name": ("posts:\n  - {name: a, x: 0, y: 0}\n  - {name: Lab, x: 1, y: 0}\nedges:\n  - {from: a, to: Lab}\n",
                      3, "post 'Lab': 'Lab' is not an AgentSpeak atom"),
    "name_with_space": ("posts:\n  - {name: a, x: 0, y: 0}\n  - {name: post 1, x: 1, y: 0}\nedges:\n"
                        "  - {from: a, to: post 1}\n", 3, "post 'post 1': 'post 1' is not an AgentSpeak atom"),
    "name_is_number": ("posts:\n  - {name: 1, x: 0, y: 0}\n  - {name: b, x: 1, y: 0}\nedges:\n  - {from: b, to: 1}\n",
                       2, "post #1: 'name' must be a string, not a number (1)"),
    "map_name_is_number": ("name: 1\n" + TWO_POSTS, 1, "'name' must be a string, not a number (1)"),
    "posts_as_mapping": ("posts:\n  a: {x: 0, y: 0}\nedges:\n  - {from: a, to: b}\n", 1,
                         "'posts' must be a list, not a mapping"),
    "edge_as_list": (TWO_POSTS + "  - [a, b]\n", 6, "edge #2: expected an edge {from: ..., to: ...}, not a list"),
    "bool_coordinate": ("posts:\n  - {name: a, x: yes, y: 0}\n  - {name: b, x: 1, y: 0}\nedges:\n  - {from: a, to: b}\n",
                        2, "post 'a': 'x' must be a finite number, not True"),
    "key_twice": ("posts:\n  - {name: a, x: 0, y: 0, x: 1}\n  - {name: b, x: 1, y: 0}\nedges:\n  - {from: a, to: b}\n",
                  2, "key 'x' given twice"),
    "bad_tape_point": ("posts:\n  - {name: a, x: 0, y: 0}\n  - {name: b, x: 1, y: 0}\nedges:\n"
                       "  - {from: a, to: b, tape: [[0, 0], [0.5], [1, 0]]}\n", 5, "tape point 2 must be [x, y]"),
    "tape_off_its_posts": ("posts:\n  - {name: a, x: 0, y: 0}\n  - {name: b, x: 1, y: 0}\nedges:\n"
                           "  - {from: a, to: b, tape: [[0, 0], [2, 0]]}\n", 5, "its last point is (2.0, 0.0)"),
    "negative_cost": ("posts:\n  - {name: a, x: 0, y: 0}\n  - {name: b, x: 1, y: 0}\nedges:\n"
                      "  - {from: a, to: b, cost: -1}\n", 5, "edge a-b: 'cost' must be positive, not -1"),
    "exponent_without_dot": ("posts:\n  - {name: a, x: 1e3, y: 0}\n  - {name: b, x: 1, y: 0}\nedges:\n"
                             "  - {from: a, to: b}\n", 2, "'x' must be a finite number, not '1e3' (YAML reads 1e3 as "
                             "text: write 1000.0)"),
    "docks_as_string": (TWO_POSTS + "docks: a\n", 6, "'docks' must be a list, not a string"),
    "not_a_mapping": ("- a\n- b\n", 1, "a map is a mapping with 'posts' and 'edges'"),
    "empty": ("", 1, "a map is a mapping with 'posts' and 'edges'"),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_broken_map_is_refused_with_file_line_and_reason(tmp_path, case):
    text, line, message = BROKEN[case]
    f = tmp_path / f"{case}.yaml"
    f.write_text(text)
    with pytest.raises(MapError) as err:
        load_map(f)
    assert str(err.value).startswith(f"{f}:{line}: ")
    assert message in str(err.value)


def test_missing_file_is_a_map_error(tmp_path):
    with pytest.raises(MapError, match="cannot read map"):
        load_map(tmp_path / "nope.yaml")


def test_every_schema_problem_is_reported_in_file_order(tmp_path):
    f = tmp_path / "many.yaml"
    f.write_text("posts:\n  - {name: Lab, x: .nan, y: 0}\n  - {name: b, x: 1, y: 0, cots: 1}\n"
                 "edges:\n  - {from: Lab, to: b}\ndokcs: [b]\n")
    with pytest.raises(MapError) as err:
        load_map(f)
    lines = str(err.value).splitlines()
    assert [line.split(": ", 1)[0] for line in lines] == [f"{f}:2", f"{f}:2", f"{f}:3", f"{f}:5", f"{f}:6"]
    assert [p[0] for p in err.value.problems] == [2, 2, 3, 5, 6]
    assert "unknown key 'cots'" in lines[2] and "unknown key 'dokcs'" in lines[4]


def test_post_names_must_read_back_as_one_atom():
    assert atom_problem("post1") is None
    assert atom_problem("mail_room2") is None
    for name in ("Lab", "_x", "post 1", "post-1", "1", "not", "x(1)", "a,b", "'q'"):
        assert atom_problem(name), name


def test_plain_data_without_a_file_is_checked_too():
    # what the tests build by hand: no line numbers to give, the same checks
    with pytest.raises(MapError) as err:
        parse_map({"posts": [{"name": "a", "x": 0.0, "y": 0.0, "z": 1}], "edges": [{"from": "a", "to": "a"}]})
    assert err.value.problems == ((None, "post 'a': unknown key 'z'; a post has name, x, y, qr"),)


def test_the_default_map_is_the_repositorys_through_the_package_share():
    assert default_map_path().resolve() == (REPO / "maps" / "analogue.yaml").resolve()


@pytest.mark.parametrize("case", ["nan", "variable_name", "typo_docks", "posts_as_mapping"])
def test_check_map_refuses_a_broken_map_with_file_line_and_exit_1(tmp_path, case):
    text, line, message = BROKEN[case]
    f = tmp_path / f"{case}.yaml"
    f.write_text(text)
    res = subprocess.run(["rosrun", "mailbot_perception", "check_map", str(f)], capture_output=True, text=True,
                         timeout=60)
    assert res.returncode == 1
    assert res.stdout == ""
    first = res.stderr.splitlines()[0]
    assert first.startswith(f"{f}:{line}: ") and message in first


def test_check_map_summarises_a_good_map():
    res = subprocess.run(["rosrun", "mailbot_perception", "check_map", str(REPO / "maps" / "tunnels.yaml")],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith("tunnels: 39 posts, 48 edges, docks mailroom,t24,t46")


def test_a_name_that_is_not_a_post_is_answered_with_the_valid_posts():
    m = load_map(default_map_path())
    assert m.not_a_post("post3") is None
    assert m.not_a_post("post9") == "'post9' is not a post of map 'analogue'; valid posts: post1, post2, post3, post4, post5"
