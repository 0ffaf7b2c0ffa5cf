"""Unit tests of AgentSpeak language and semantic rules, written from Jason's documented behaviour."""
import logging

import pytest
from hypothesis import given, settings, strategies as st

from jasonpy import (Agent, AgentArchitecture, AslSyntaxError, Message,
                                      ScriptedArchitecture, parse_literal, parse_program)


def run(src, cycles=30, percepts=None, inbox=None, **kw):
    lines = percepts if percepts is not None else [""] * cycles
    arch = ScriptedArchitecture(lines + [""] * (cycles - len(lines)), inbox or {})
    ag = Agent.from_text(src, arch=arch, **kw)
    for _ in range(cycles):
        ag.reasoning_cycle()
    return [t.split(" ", 3)[3] for t in arch.trace], ag


# -- parser -------------------------------------------------------------------------------------

def test_syntax_error_has_file_line_column():
    with pytest.raises(AslSyntaxError) as e:
        parse_program("b(1).\n+!g <- act(1) ; .\n+!h <- x(.\n", "prog.asl")
    assert str(e.value).startswith("prog.asl:3:")
    assert e.value.line == 3


def test_double_bang_initial_goal_rejected_like_jason():
    with pytest.raises(AslSyntaxError):
        parse_program("!!g.\n")


def test_parse_literal_rejects_what_jason_rejects():
    for tok in ["line(", "42", "Battery(low)", "[a,b]", "3.5"]:
        with pytest.raises(AslSyntaxError):
            parse_literal(tok)
    assert str(parse_literal("postPoint(post1,unknown)")) == "postPoint(post1,unknown)"
    assert str(parse_literal("~door(open)[a,b]")) == "~door(open)[a,b]"


@settings(max_examples=400, deadline=None)
@given(st.text(alphabet=st.sampled_from(list("abXY_(){}[]|&~!?@+-*/<>=.,;:\"' \n0123456789\\")), max_size=60))
def test_parser_raises_only_its_own_error(text):
    try:
        parse_program(text, "fuzz.asl")
    except AslSyntaxError as e:
        assert str(e).startswith("fuzz.asl:")


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=40))
def test_literal_parser_raises_only_its_own_error(text):
    try:
        parse_literal(text)
    except AslSyntaxError:
        pass


# -- plans, failure, goals ----------------------------------------------------------------------

def test_failure_plan_gets_error_annotation_and_execution_resumes():
    acts, _ = run("""!s.
        +!s <- !g(1); done.
        +!g(X) : X > 5 <- never.
        -!g(X)[error(E)] <- failed(X, E).""", 10)
    assert acts == ["failed(1,no_applicable)", "done"]


def test_no_failure_plan_drops_the_intention_with_warnings(caplog):
    with caplog.at_level(logging.WARNING, logger="jasonpy"):
        acts, ag = run("!s.\n+!s <- a; !g(1); b.\n", 10)
    assert acts == ["a"]
    assert "No fail event was generated for +!g(1)[source(self)]" in caplog.text
    assert "Found a goal for which there is no relevant plan: +!g(1)[source(self)]" in caplog.text
    assert ag.intentions() == []


def test_action_failure_feedback_later_triggers_failure_plan():
    class SlowArch(AgentArchitecture):
        def __init__(self):
            self.pending = []
            self.done = []

        def act(self, action):
            self.pending.append(action)
            self.done.append(str(action.term))

    arch = SlowArch()
    ag = Agent.from_text("!s.\n+!s <- move; after.\n-!s[error(E)] <- recover(E).\n", arch=arch)
    for _ in range(5):
        ag.reasoning_cycle()
    assert arch.done == ["move"]          # waits for feedback, nothing else runs
    ag.action_feedback(arch.pending.pop(), False, "blocked")
    for _ in range(3):
        ag.reasoning_cycle()
    assert arch.done == ["move", "recover(action_failed)"]


def test_succeed_goal_finishes_a_looping_goal_and_caller_continues():
    acts, _ = run("""!s. !stopper.
        +!s <- !loop; after_loop.
        +!loop <- tick; !loop.
        +!stopper <- w1; w2; w3; .succeed_goal(loop).""", 20)
    assert "after_loop" in acts
    assert acts.index("after_loop") > acts.index("w3")
    assert "tick" not in acts[acts.index("after_loop"):]


def test_fail_goal_runs_the_failure_plan():
    acts, _ = run("""!s. !stopper.
        +!s <- !loop; after_loop.
        +!loop <- tick; !loop.
        -!loop <- loop_failed.
        +!stopper <- w1; w2; .fail_goal(loop).""", 20)
    assert "loop_failed" in acts and "after_loop" in acts
    assert acts.index("loop_failed") < acts.index("after_loop")


def test_if_while_for():
    acts, _ = run("""!s.
        +!s <- if (3 > 5) { a } elif (2 > 1) { b } else { c };
               X = 0;
               while (X < 0) { never };
               for (.member(Y, [p, q, r])) { seen(Y) };
               .findall(Z, .member(Z, [1, 2]), L); total(L).""", 30)
    assert acts == ["b", "seen(p)", "seen(q)", "seen(r)", "total([1,2])"]


def test_rules_with_recursion_and_not():
    acts, _ = run("""edge(a,b). edge(b,c). edge(c,d).
        reach(X,Y) :- edge(X,Y).
        reach(X,Y) :- edge(X,Z) & reach(Z,Y).
        !s.
        +!s : reach(a,d) & not reach(d,a) <- .findall(T, reach(a,T), L); ok(L).""", 5)
    assert acts == ["ok([b,c,d])"]


def test_test_goal_binds_and_test_plan_used_when_no_belief():
    acts, _ = run("""v(3).
        !s.
        +!s <- ?v(X); got(X); ?w(Y); got(Y).
        +?w(7) <- in_plan.""", 10)
    assert acts == ["got(3)", "in_plan", "got(7)"]


def test_strong_negation_and_annotations():
    acts, _ = run("""~rain. b(1)[source(alice)].
        !s.
        +!s : ~rain & not rain & b(X)[source(S)] <- r(X, S).""", 5)
    assert acts == ["r(1,alice)"]


def test_new_focus_goal_runs_as_separate_intention():
    acts, ag = run("!s.\n+!s <- !!side; m1; m2.\n+!side <- s1; s2.\n", 10)
    assert acts[0] == "m1"
    assert sorted(acts) == ["m1", "m2", "s1", "s2"]


def test_atomic_intention_runs_before_others():
    acts, _ = run("""!a. !b.
        +!a <- a1; a2; a3.
        @at[atomic] +!b <- b1; b2; b3.""", 12)
    assert acts[:1] == ["a1"]
    b_pos = [acts.index(x) for x in ("b1", "b2", "b3")]
    assert b_pos == sorted(b_pos) and b_pos[2] - b_pos[0] == 2   # no interleaving while atomic


def test_tro_keeps_the_stack_flat_and_off_lets_it_grow():
    src = "!count(0).\n+!count(N) : N < 50 <- !count(N + 1).\n+!count(N) <- .wait(100000).\n"
    _, ag = run(src, 60)
    assert max(len(i) for i in ag.intentions()) <= 2
    _, ag = run(src, 60, tro=False)
    assert max(len(i) for i in ag.intentions()) > 40


def test_wait_with_timeout_uses_the_clock():
    now = [0.0]
    arch = ScriptedArchitecture([""] * 20)
    ag = Agent.from_text("!s.\n+!s <- .wait(500); woke.\n", arch=arch, clock=lambda: now[0])
    for _ in range(5):
        ag.reasoning_cycle()
    assert arch.trace == []
    now[0] = 0.6
    for _ in range(2):
        ag.reasoning_cycle()
    assert [t.split()[-1] for t in arch.trace] == ["woke"]


def test_wait_for_condition_with_timeout_fails_when_it_expires():
    now = [0.0]
    arch = ScriptedArchitecture([""] * 20)
    ag = Agent.from_text("!s.\n+!s <- .wait(ready, 200); go.\n-!s[error(E)] <- gave_up(E).\n",
                         arch=arch, clock=lambda: now[0])
    for _ in range(3):
        ag.reasoning_cycle()
    now[0] = 1.0
    for _ in range(3):
        ag.reasoning_cycle()
    assert [t.split()[-1] for t in arch.trace] == ["gave_up(wait_timeout)"]


def test_error_inside_internal_action_fails_only_that_intention():
    acts, _ = run("!a. !b.\n+!a <- .nth(9, [x], E); never.\n+!b <- b1; b2.\n", 10)
    assert acts == ["b1", "b2"]


# -- messages -----------------------------------------------------------------------------------

def test_incoming_ask_one_is_answered_with_in_reply_to():
    trace, _ = run("price(5).\n", 6, inbox={2: ["<m1,bob,askOne,0,price(X)>"]})
    assert trace == ["<mid1->m1,0,tell,bob,price(5)>"]


def test_incoming_ask_one_unknown_gets_untell():
    trace, _ = run("", 8, inbox={2: ["<m1,bob,askOne,0,price(X)>"]})
    assert trace == ["<mid1->m1,0,untell,bob,price(X)>"]


def test_tell_how_refused_unless_accepted(caplog):
    inbox = {1: ['<m1,bob,tellHow,0,"+!greet<-hello.">'], 3: ["<m2,bob,achieve,0,greet>"]}
    with caplog.at_level(logging.WARNING, logger="jasonpy"):
        acts, _ = run("", 10, inbox=inbox)
    assert acts == []
    assert "refused tellHow from bob" in caplog.text
    acts, _ = run("", 10, inbox=inbox, accept_plans=True)
    assert acts == ["hello"]


def test_malformed_message_dropped_with_warning_and_cycle_goes_on(caplog):
    inbox = ScriptedArchitecture.read_inbox("1 <m1,bob,tell>\n1 <m2,bob,tell,0,b(1)>\n")
    with caplog.at_level(logging.WARNING, logger="jasonpy"):
        acts, ag = run("+b(X)[source(S)] <- got(X, S).\n", 6, inbox=inbox)
    assert acts == ["got(1,bob)"]
    assert "malformed message" in caplog.text


def test_bad_percept_tokens_dropped_with_one_warning_each(caplog):
    lines = ["ok(1) line( 42 Battery(low)"] * 5
    with caplog.at_level(logging.WARNING, logger="jasonpy"):
        acts, ag = run("+ok(X) <- seen(X).\n", 5, percepts=lines)
    assert acts == ["seen(1)"]
    warnings = [r.getMessage() for r in caplog.records if "dropping percept" in r.getMessage()]
    assert len(warnings) == 3
    assert any(str(b) == "ok(1)[source(percept)]" for b in ag.beliefs())


def test_outgoing_send_goes_through_the_architecture():
    sent = []

    class Arch(AgentArchitecture):
        def send(self, m: Message):
            sent.append(str(m))

    ag = Agent.from_text("!s.\n+!s <- .send(bob, tell, hi(1)); .broadcast(achieve, go).\n",
                         name="r1", arch=Arch())
    for _ in range(4):
        ag.reasoning_cycle()
    assert sent == ["<mid1,r1,tell,bob,hi(1)>", "<mid2,r1,achieve,BROADCAST,go>"]


# -- customisation ------------------------------------------------------------------------------

def test_select_intention_override_changes_order():
    class LastFirst(Agent):
        def select_intention(self, intentions):
            return intentions.pop() if intentions else None

    arch = ScriptedArchitecture([""] * 12)
    ag = LastFirst.from_text("!a. !b.\n+!a <- a1; a2; a3.\n+!b <- b1; b2; b3.\n", arch=arch)
    for _ in range(12):
        ag.reasoning_cycle()
    acts = [t.split()[-1] for t in arch.trace]
    assert acts != ["a1", "b1", "a2", "b2", "a3", "b3"]
    assert sorted(acts) == ["a1", "a2", "a3", "b1", "b2", "b3"]


def test_select_option_override_sees_all_applicable_plans():
    class LastOption(Agent):
        def select_option(self, options):
            return options[-1]

    arch = ScriptedArchitecture([""] * 4)
    ag = LastOption.from_text("!g.\n+!g <- first.\n+!g <- second.\n", arch=arch)
    for _ in range(4):
        ag.reasoning_cycle()
    assert [t.split()[-1] for t in arch.trace] == ["second"]


def test_inspection_of_beliefs_events_intentions():
    ag = Agent.from_text("b(1).\n!g.\n+!g <- act.\n")
    assert [str(b) for b in ag.beliefs()] == ["b(1)[source(self)]"]
    assert [str(e.trigger) for e in ag.events()] == ["+b(1)[source(self)]", "+!g[source(self)]"]
    ag.reasoning_cycle()
    assert len(ag.intentions()) == 1


# -- terms --------------------------------------------------------------------------------------

def test_operator_nodes_compare_by_kind_and_keep_it_through_capply_and_renaming():
    from jasonpy.semantics.unifier import capply, rename_vars
    from jasonpy.syntax.terms import Arith, Log, Num, Rel, Var
    x, one = Var("X"), Num(1)
    assert Arith("+", x, one) == Arith("+", x, one)
    assert Arith("+", x, one) != Rel("+", x, one)
    assert Log("not", x) != Log("not", one)
    renamed = rename_vars(Rel("<", x, one), {})
    assert type(renamed) is Rel and renamed.a != x and renamed.b == one
    assert capply(Log("&", x, Var("Y")), {"X": one}) == Log("&", one, Var("Y"))
    assert capply(Arith("+", x, one), {"X": Num(2)}) == Num(3)
    plan = parse_program("+!g : not (X > 1 & Y) <- a(X - 1).\n").plans[0]
    assert str(plan) == "+!g : not (((X>1) & Y)) <- a((X-1))."


# -- namespaces (Jason's Unifier.bind, unifiesNamespace and Atom.compareTo) ---------------------

def _unifies(a, b):
    from jasonpy.semantics.unifier import unify
    from jasonpy.syntax.parser import parse_term
    u = {}
    return unify(parse_term(a), parse_term(b), u), u


def test_a_default_variable_never_takes_a_literal_of_another_namespace():
    assert not _unifies("X", "ns::b(1)")[0]
    assert not _unifies("f(X)", "f(ns::b)")[0]
    ok, u = _unifies("X", "b(1)")
    assert ok and str(u["X"]) == "b(1)"


def test_a_variable_namespace_binds_the_namespace_and_the_literal_without_it():
    ok, u = _unifies("N::X", "ns::b(1)")
    assert ok and (str(u["N"]), str(u["X"])) == ("ns", "b(1)")
    ok, u = _unifies("N::b(Y)", "b(2)")
    assert ok and (str(u["N"]), str(u["Y"])) == ("default", "2")
    assert not _unifies("ns::b", "other::b")[0]
    assert not _unifies("ns::b", "b")[0]
    assert _unifies("default::b", "b")[0]


def test_no_variable_takes_a_local_namespace():
    from jasonpy.semantics.unifier import unify
    from jasonpy.syntax.terms import Struct, Var
    local = Struct("b", (), (), False, Struct("#1priv"))
    assert not unify(Struct("b", (), (), False, Var("N")), local, {})
    assert unify(Struct("b", (), (), False, Struct("#1priv")), local, {})


def test_the_variable_namespace_is_applied_when_the_value_comes_out():
    from jasonpy.semantics.unifier import capply
    from jasonpy.syntax.parser import parse_term
    assert str(capply(parse_term("N::X"), {"N": parse_literal("ns"), "X": parse_literal("b(1)")})) == "ns::b(1)"
    assert str(capply(parse_term("N::X"), {"N": parse_literal("default"), "X": parse_literal("b(1)")})) == "b(1)"


def test_literals_sort_by_namespace_first():
    from jasonpy.syntax.parser import parse_term
    from jasonpy.syntax.terms import compare
    import functools
    terms = [parse_term(t) for t in ("b", "ns::a", "zz::a(1)", "aa::z", "ns::~a", "q(1)")]
    out = sorted(terms, key=functools.cmp_to_key(compare))
    # the order Jason's .sort gave (conformance/features/ns_beliefs)
    assert [str(t) for t in out] == ["aa::z", "b", "q(1)", "ns::a", "ns::~a", "zz::a(1)"]


def test_a_module_puts_its_literals_in_its_namespace_but_not_their_arguments():
    prog = parse_program("{ begin namespace(m) }\nb(c).\n+!g(X) <- act(d); Y = e.\n{ end }\nf.\n")
    assert [str(b) for b in prog.beliefs] == ["m::b(c)", "f"]
    plan = prog.plans[0]
    assert str(plan.trigger.lit) == "m::g(X)"
    assert [str(s.term) for s in plan.body] == ["m::act(d)", "(Y=e)"]


# -- the order of Jason's hash maps of namespaces and properties ----------------------------------

def test_a_concurrent_hash_map_reverses_the_head_of_a_bin_it_splits():
    from jasonpy.semantics.java_order import chm_order
    # hashes are the keys (spread leaves small ones alone): 0, 16, 32, 48 share bin 0 of 16
    keys = [0, 16, 32, 48] + [1, 2, 3, 4, 5, 6, 7, 8]
    assert chm_order(keys[:11], hash_of=lambda k: k) == [0, 16, 32, 48, 1, 2, 3, 4, 5, 6, 7]
    # the 12th key makes it 32 bins: the tail 48 goes up whole, 0 and 16 are pushed in front of
    # their halves one by one (ConcurrentHashMap.transfer), so 32 now comes before 0
    assert chm_order(keys, hash_of=lambda k: k) == [32, 0, 1, 2, 3, 4, 5, 6, 7, 8, 16, 48]


def test_a_hash_map_keeps_insertion_order_within_a_bin_and_resizes_past_three_quarters():
    from jasonpy.semantics.java_order import hashmap_order
    keys = [0, 16, 32, 48] + [1, 2, 3, 4, 5, 6, 7, 8]
    assert hashmap_order(keys, hash_of=lambda k: k) == [0, 16, 32, 48, 1, 2, 3, 4, 5, 6, 7, 8]  # 12: 16 bins
    assert hashmap_order(keys + [9], hash_of=lambda k: k) == [0, 32, 1, 2, 3, 4, 5, 6, 7, 8, 9, 16, 48]


def test_kqml_is_made_after_the_programs_namespaces():
    # Jason's loadInitialAS adds the program's beliefs (last first), then the kqml rules
    ag = Agent.from_text("a::b(1).\nc::d(2).\n")
    assert [str(ns) if ns is not None else None for ns in ag.bb.namespaces] == [None, "c", "a", "kqml"]
