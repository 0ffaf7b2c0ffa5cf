"""Plan priorities (`@label[priority(N)]`): option, event and intention selection; Jason's order without them."""
from jasonpy import Agent, ScriptedArchitecture
from jasonpy.semantics.priorities import label_priority


def _run(program: str, percepts, inbox=None):
    arch = ScriptedArchitecture(list(percepts), inbox or {})
    agent = Agent.from_text(program, arch=arch)
    for _ in percepts:
        agent.reasoning_cycle()
    return [line.split(" ", 3)[3] for line in arch.trace if line.split(" ")[2] == "action"]


def test_label_priority_is_read_from_the_label_annotation():
    agent = Agent.from_text("@a[priority(7)] +!g <- x. @b[atomic] +!g <- y. +!g <- z.")
    assert [label_priority(p) for p in agent.pl if p.source == "self"] == [7.0, None, None]


def test_option_of_highest_priority_is_chosen_whatever_the_file_order():
    program = "@low[priority(1)] +!g <- action(low).\n@high[priority(5)] +!g <- action(high).\n!g."
    assert _run(program, [""] * 3) == ["action(high)"]


def test_equal_priorities_keep_file_order_and_inapplicable_plans_are_skipped():
    program = ("@a[priority(5)] +!g : nope <- action(a).\n@b[priority(3)] +!g <- action(b).\n"
               "@c[priority(3)] +!g <- action(c).\n!g.")
    assert _run(program, [""] * 3) == ["action(b)"]


def test_without_priorities_the_first_applicable_plan_in_file_order_is_chosen():
    assert _run("+!g <- action(first).\n+!g <- action(second).\n!g.", [""] * 3) == ["action(first)"]


def test_event_whose_best_plan_is_highest_is_handled_first():
    # both percepts arrive in one cycle; Jason takes +a first (queue order), priorities take +b first
    plans = "@pa[priority({a})] +a <- act(a).\n@pb[priority({b})] +b <- act(b).\n"
    assert _run(plans.format(a=1, b=9), ["a b", "a b", "a b", "a b"]) == ["act(b)", "act(a)"]
    assert _run(plans.format(a=9, b=1), ["a b", "a b", "a b", "a b"]) == ["act(a)", "act(b)"]


INTENTIONS = ("{s}+!slow <- !!fast; act(s1); act(s2); act(s3).\n"
              "{f}+!fast <- act(f1); act(f2); act(f3).\n!slow.")


def test_intention_whose_top_plan_is_highest_runs_first():
    # !!fast starts a second intention behind slow's: queue order would run slow's next step
    program = INTENTIONS.format(s="@slow[priority(1)] ", f="@fast[priority(2)] ")
    assert _run(program, [""] * 10) == ["act(f1)", "act(f2)", "act(f3)", "act(s1)", "act(s2)", "act(s3)"]


def test_without_priorities_intentions_take_turns():
    program = INTENTIONS.format(s="", f="")
    assert _run(program, [""] * 10) == ["act(s1)", "act(f1)", "act(s2)", "act(f2)", "act(s3)", "act(f3)"]


def test_irrelevant_external_events_do_not_wait_behind_relevant_ones():
    # `noise` has no plan: dropped at no cost, it must not delay `+b`'s plan by a cycle
    program = "@pb[priority(1)] +b <- act(b).\n"
    assert _run(program, ["noise b"]) == ["act(b)"]


def test_a_plan_told_later_with_a_priority_turns_priorities_on():
    agent = Agent.from_text("+!g <- act(first).\n+!g <- act(second).")
    assert not agent.priorities.active
    from jasonpy import parse_plan
    agent.pl.add(parse_plan("@late[priority(3)] +!g <- act(late)."))
    assert agent.priorities.active
    assert agent.priorities.ordered(agent.pl.candidates(agent.pl.plans[0].trigger))[0].label.functor == "late"
