"""The parts of Jason's standard library a recorded trace cannot pin down: what depends on the clock
(ask and .wait timeouts, .at), what jasonpy refuses by name, and the stdlib's coverage of Jason's list."""
import logging

import pytest

from jasonpy import Agent, ScriptedArchitecture
from jasonpy.check_asl import main as check_asl
from jasonpy.semantics.plan_library import label_key
from jasonpy.stdlib import REGISTRY
from jasonpy.stdlib.refused import REFUSED


class Clock:
    """A clock the test moves by hand (Agent's clock parameter), so no test waits."""

    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def _agent(src, inbox=None, cycles=40):
    clock = Clock()
    arch = ScriptedArchitecture([""] * cycles, inbox or {})
    return Agent.from_text(src, arch=arch, clock=clock), arch, clock


def _actions(arch):
    return [t.split(" ", 3)[3] for t in arch.trace if " action " in t]


def _cycles(ag, n):
    for _ in range(n):
        ag.reasoning_cycle()


def test_an_unanswered_ask_binds_timeout_once_its_time_is_up():
    ag, arch, clock = _agent("!a.\n+!a <- .send(bob, askOne, v(X), A, 2000); report(got(A)).\n")
    _cycles(ag, 5)
    assert _actions(arch) == []           # still waiting: the clock has not moved
    clock.now += 2.5
    _cycles(ag, 3)
    assert _actions(arch) == ["report(got(timeout))"]


def test_an_answer_in_time_wins_over_the_timeout():
    inbox = {3: ["<r1->samid2,bob,tell,0,v(4)>"]}
    ag, arch, clock = _agent("!a.\n+!a <- .send(bob, askOne, v(X), A, 2000); report(got(A)).\n", inbox)
    _cycles(ag, 5)
    clock.now += 10
    _cycles(ag, 5)
    assert _actions(arch) == ["report(got(v(4)[source(bob)]))"]


def test_a_list_ask_that_times_out_binds_the_answers_so_far():
    inbox = {3: ["<r1->samid2,bob,tell,0,w(1)>"]}
    ag, arch, clock = _agent("!a.\n+!a <- .send([bob, carol], askOne, w(X), A, 500); report(got(A)).\n",
                             inbox)
    _cycles(ag, 5)
    assert _actions(arch) == []
    clock.now += 1
    _cycles(ag, 3)
    assert _actions(arch) == ["report(got([w(1)[source(bob)]]))"]


def test_wait_for_an_event_times_out_as_a_failure_and_with_elapsed_time_goes_on():
    src = ("!a.\n!b.\n+!a <- .wait({+never}, 300); report(a_unreached).\n"
           "-!a[error(E)] <- report(a_failed(E)).\n"
           "+!b <- .wait({+never}, 300, T); report(b_waited(T)).\n")
    ag, arch, clock = _agent(src)
    _cycles(ag, 4)
    clock.now += 0.5
    _cycles(ag, 6)
    assert sorted(_actions(arch)) == ["report(a_failed(wait_timeout))", "report(b_waited(500))"]


def test_at_adds_its_event_when_the_time_comes():
    ag, arch, clock = _agent('!a.\n+!a <- .at("now +2 s", {+!later(7)}); report(scheduled).\n'
                             '+!later(N) <- report(later(N)).\n')
    _cycles(ag, 5)
    assert _actions(arch) == ["report(scheduled)"]
    clock.now += 1.9
    _cycles(ag, 3)
    assert _actions(arch) == ["report(scheduled)"]
    clock.now += 0.2
    _cycles(ag, 3)
    assert _actions(arch) == ["report(scheduled)", "report(later(7))"]


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_check_asl_refuses_each_action_jasonpy_cannot_run(tmp_path, capsys, name):
    path = tmp_path / "prog.asl"
    path.write_text(f"!g.\n+!g <- .print(start);\n   {name}(x).\n")
    assert check_asl([str(path)]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"{path}:3:4: error: internal action '{name}' is not supported by jasonpy")


def test_a_refused_action_fails_its_plan_at_run_time_with_its_name(caplog):
    ag, arch, _ = _agent("!g.\n+!g <- .all_names(L); report(unreached).\n"
                         "-!g[error(E), error_msg(M)] <- report(failed(E, M)).\n")
    _cycles(ag, 6)
    [failed] = _actions(arch)
    assert failed.startswith('report(failed(unsupported_internal_action,"internal action \'.all_names\'')
    assert "multi-agent" in failed


def test_every_action_of_jasons_stdlib_is_implemented_or_refused():
    # Jason 3.3.2's jason.stdlib (the list of its source files), with the set/map/queue packages
    jason = """abolish add_annot add_nested_source add_plan all_names asserta assertz at atom belief
        broadcast clone concat copy_term count create_agent current_intention date delete desire
        df_deregister df_register df_search df_subscribe difference done drop_all_desires
        drop_all_events drop_all_intentions drop_desire drop_event drop_future_intention
        drop_intention empty eval fail fail_goal findall foreach fork get_src_info ground
        if_then_else include intend intention internal_action intersection join kill_agent length
        list list_files list_plans list_rules literal log loop lower_case max member min my_name
        namespace namespace_get_prop namespace_set_prop nano_time nth number perceive plan_label
        prefix print print_unifier printf println puts random range relevant_plan relevant_plans
        relevant_rules remove_plan remove_source_annot rename_apart replace resume reverse
        save_agent send set_random_seed setof shuffle signal sort stopMAS string structure sublist
        substring succeed_goal suffix suspend suspended term2string time type union upper_case
        verbose version wait""".split()
    jason += [f"set.{n}" for n in "add add_all clear copy create difference intersection remove "
              "to_list union".split()]
    jason += [f"map.{n}" for n in "clear copy create get key put remove value".split()]
    jason += [f"queue.{n}" for n in "add add_all clear copy create head remove to_list".split()]
    missing = [n for n in jason if "." + n not in REGISTRY]
    assert missing == []
    assert set(REFUSED) <= set(REGISTRY)


def test_unknown_action_at_run_time_fails_the_plan_and_the_agent_goes_on(caplog):
    caplog.set_level(logging.WARNING)
    ag, arch, _ = _agent("!g.\n!h.\n+!g <- .nosuch(1); report(unreached).\n+!h <- report(h).\n")
    _cycles(ag, 6)
    assert _actions(arch) == ["report(h)"]


# -- fuzzing: the string and term library raises only its own error, whatever it is given --------

from hypothesis import given, settings, strategies as st  # noqa: E402

from jasonpy import Num, Str, Struct, Var  # noqa: E402
from jasonpy.semantics.java_order import bucket, capacity  # noqa: E402
from jasonpy.semantics.reasoning_cycle import IAError  # noqa: E402

_terms = st.recursive(
    st.one_of(st.text(max_size=8).map(Str), st.integers(-5, 5).map(Num),
              st.sampled_from(["a", "b1", "x"]).map(Struct), st.just(Var("V"))),
    lambda inner: st.lists(inner, max_size=3).map(lambda xs: Struct("f", tuple(xs))),
    max_leaves=6)

_STRING_ACTIONS = [".substring", ".upper_case", ".lower_case", ".replace", ".concat", ".delete",
                   ".term2string", ".length", ".type", ".range", ".nth", ".puts", ".add_annot"]


@settings(max_examples=300, deadline=None)
@given(name=st.sampled_from(_STRING_ACTIONS), args=st.lists(_terms, min_size=1, max_size=4))
def test_string_and_term_actions_raise_only_their_own_error(name, args):
    ag = Agent.from_text("", arch=ScriptedArchitecture([""]))
    try:
        res = REGISTRY[name](ag, tuple(args), {})
        if res not in (True, False, None):
            for _ in zip(range(50), res):
                pass
    except IAError:
        pass


@settings(max_examples=200, deadline=None)
@given(_terms)
def test_every_percept_has_a_bucket_inside_the_table(t):
    lit = t if type(t) is Struct else Struct("p", (t,))
    for n in (1, 13, 100):
        assert 0 <= bucket(lit, capacity(n)) < capacity(n)


def test_a_wrong_number_of_arguments_fails_the_plan_with_jasons_reason():
    ag, arch, _ = _agent("!g1.\n!g2.\n+!g1 <- .length([a]).\n+!g2 <- .upper_case(\"a\", B, c).\n"
                         "-!G[error(E), error_msg(M)] <- report(failed(G, E, M)).\n")
    _cycles(ag, 8)
    assert _actions(arch) == [
        "report(failed(g1,wrong_arguments,\"The internal action 'length' has not received the "
        "required number of argument(s). 2 arguments are expected.\"))",
        "report(failed(g2,wrong_arguments,\"The internal action 'upper_case' has not received the "
        "required number of argument(s). 2 arguments are expected.\"))"]


def test_two_plans_with_one_label_are_refused_at_load_with_file_and_line(tmp_path, capsys):
    path = tmp_path / "prog.asl"
    path.write_text("@a +!g <- x.\n// another\n@a +!h <- y.\n")
    assert check_asl([str(path)]) == 1
    # Jason's own message (PlanLibrary.add)
    assert capsys.readouterr().err.startswith(f"agent program error: {path}:3:1: There already is a plan "
                                              "with label a")


def test_one_label_in_two_namespaces_is_two_plans(tmp_path, capsys):
    # a module's `@a` is m::a (Jason's plan_annotation): no clash with the default namespace's `@a`
    path = tmp_path / "prog.asl"
    path.write_text("@a +!g <- x.\n{ begin namespace(m) }\n@a +!g <- y.\n{ end }\n")
    assert check_asl([str(path)]) == 0
    ag = Agent.from_file(path)
    assert sorted(label_key(p.label) for p in ag.pl if p.source == "self") == ["a", "m::a"]
