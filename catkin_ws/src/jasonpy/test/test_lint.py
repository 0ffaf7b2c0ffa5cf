"""jasonpy.lint, without manifests and with one: goals, failure plans, unreachable plans, singletons,
suppression comments, and what check_asl --lint says it could not check."""
from jasonpy.check_asl import main as check_asl
from jasonpy.lint import lint


def _lint(tmp_path, text):
    path = tmp_path / "prog.asl"
    path.write_text(text)
    return path, [(f.line, f.column, f.kind) for f in lint(path)]


def test_a_clean_program_has_no_finding(tmp_path):
    _, found = _lint(tmp_path, "!g(1).\n+!g(N) : N > 0 <- act(N).\n+!g(_) <- true.\n")
    assert found == []


def test_initial_goal_subgoal_and_test_goal_with_no_plan(tmp_path):
    _, found = _lint(tmp_path, "!start.\n+!g <- !h(1); ?b(X); act(X).\n")
    assert found == [(1, 2, "no-plan"), (2, 9, "no-plan")]   # ?b: no manifest, a percept may answer it


def test_a_relevant_plan_must_unify_not_only_share_the_functor(tmp_path):
    _, found = _lint(tmp_path, "!g(a).\n+!g(b) <- act.\n")
    assert (1, 2, "no-plan") in found


def test_goal_that_can_fail_is_covered_by_a_failure_plan_up_its_stack(tmp_path):
    text = "!top.\n+!top <- !sub.\n+!sub : ready <- act.\n"
    _, found = _lint(tmp_path, text)
    assert found == [(3, 3, "no-failure-plan")]     # top always has a plan; sub may have none
    _, found = _lint(tmp_path, text + "-!top <- recover.\n")
    assert found == []


def test_a_new_intention_does_not_inherit_its_posters_failure_plan(tmp_path):
    _, found = _lint(tmp_path, "!top.\n+!top <- !!sub.\n-!top <- recover.\n+!sub : ready <- act.\n")
    assert found == [(4, 3, "no-failure-plan")]


def test_unreachable_plan_behind_a_more_general_contextless_one(tmp_path):
    _, found = _lint(tmp_path, "+!g(X) <- act(X).\n+!g(a) : ok <- act(a).\n+!h(a) <- act.\n+!h(X) <- act(X).\n")
    assert found == [(2, 3, "unreachable-plan")]


def test_singletons_and_their_suppression(tmp_path):
    text = "+!g(X, _Y) : b(Z) & c(_) <- act(X).\n"
    _, found = _lint(tmp_path, text + "+!g(_, _).\n")
    assert found == [(1, 16, "singleton")]
    _, found = _lint(tmp_path, "// lint: ignore singleton (Z documents the belief)\n" + text + "+!g(_, _).\n")
    assert found == []
    _, found = _lint(tmp_path, text.rstrip("\n") + "  // lint: ignore no-failure-plan, singleton\n")
    assert found == []
    _, found = _lint(tmp_path, text.rstrip("\n") + "  // lint: ignore no-failure-plan\n")
    assert found == [(1, 16, "singleton")]


def test_check_asl_lint_without_manifests_says_what_it_did_not_check(tmp_path, capsys):
    path = tmp_path / "prog.asl"
    path.write_text("+!g <- !nowhere.\n")
    assert check_asl(["--lint", str(path)]) == 1
    out, err = capsys.readouterr()
    assert out == ""
    assert "lint: no actions or percepts in the manifests" in err
    assert f"{path}:1:9: no-plan: goal !nowhere has no relevant plan (no +!nowhere/0)" in err
    assert check_asl([str(path)]) == 0       # without --lint: the program loads, that is all


def test_actions_percepts_and_beliefs_against_a_manifest(tmp_path, capsys):
    manifest = tmp_path / "robot.manifest"
    manifest.write_text("// a body and its sensors\naction(move([ahead, back]))[by(base)].\n"
                        "percept(light([on, off]))[by(eye)].\n")
    path = tmp_path / "prog.asl"
    text = "!g.\n+!g : light(of) & seen <- move(sideways); jump.\n+!g <- true.\n"
    path.write_text(text)
    assert check_asl(["--lint", str(path), "--manifest", str(manifest)]) == 1
    err = capsys.readouterr().err.splitlines()

    def at(snippet):
        line2 = text.split("\n")[1]
        return f"{path}:2:{line2.index(snippet) + 1}"
    assert err == [
        f"{at('of)')}: unknown-percept: light(of): no node perceives it: argument 1 of light/1 is one of on, off (eye)",
        f"{at('seen')}: never-added: belief seen/0 is read but never added: not by this program, not a percept, "
        f"not a message",
        f"{at('sideways')}: unknown-action: move(sideways): the body does not accept it: argument 1 of move/1 is "
        f"one of ahead, back (base)",
        f"{at('jump')}: unknown-action: action jump is not in the action manifest (accepted: move/1)"]


def test_a_finding_in_an_included_file_names_that_file_and_line_and_its_suppressions_count(tmp_path):
    (tmp_path / "lib.asl").write_text("// a library\n+!g(X) <- act(Y).\n"
                                      "// lint: ignore singleton (kept as written)\n+!h(Z) <- act.\n")
    main = tmp_path / "main.asl"
    main.write_text('!g(1).\n!h(2).\n{ include("lib.asl") }\n+!k(W) <- act.\n')
    found = sorted((f.file, f.line, f.column, f.kind) for f in lint(main))
    lib = str(tmp_path / "lib.asl")
    assert found == sorted([(lib, 2, 5, "singleton"), (lib, 2, 15, "singleton"), (str(main), 4, 5, "singleton")])


def test_namespaced_goals_are_named_with_their_namespace(tmp_path):
    # written (m::g) or implied by a namespace block (a module's !nothere is m::nothere)
    path = tmp_path / "prog.asl"
    path.write_text("!m::start.\n+!go <- !m::nosuch.\n{ begin namespace(m) }\n+!run <- !nothere.\n{ end }\n")
    found = [(f.line, f.column, f.kind, f.message) for f in lint(path)]
    assert found == [
        (1, 5, "no-plan", "initial goal !m::start has no relevant plan (+!m::start/0)"),
        (2, 13, "no-plan", "goal !m::nosuch has no relevant plan (no +!m::nosuch/0)"),
        (4, 11, "no-plan", "goal !m::nothere has no relevant plan (no +!m::nothere/0)")]


def test_a_goal_with_plans_only_in_another_namespace_is_pointed_there(tmp_path):
    [f] = lint(_write(tmp_path, "+!go <- !g.\n+!m::g <- act.\n"))
    assert (f.kind, f.message) == ("no-plan", "goal !g has no relevant plan (no +!g/0) (did you mean 'm::g'?)")
    # the namespace is not what makes two names close: m::nosuch is not "near" m::h
    [f] = lint(_write(tmp_path, "+!go <- !m::nosuch.\n+!m::h <- act.\n"))
    assert f.message == "goal !m::nosuch has no relevant plan (no +!m::nosuch/0)"


def test_failure_plans_are_looked_for_in_the_goals_namespace(tmp_path):
    # +!h(X) (default, no context) does not make m::h(X) safe, nor does -!h cover m::h
    text = "!go.\n+!go <- !m::h(1).\n-!go <- recover.\n+!m::h(X) : X > 0 <- act(X).\n+!h(X) <- act(X).\n"
    found = [(f.line, f.kind, f.message) for f in lint(_write(tmp_path, text))]
    assert found == []  # covered through its poster's -!go
    text = "+!go <- !m::h(1).\n+!m::h(X) : X > 0 <- act(X).\n+!h(X) <- act(X).\n-!h(_) <- recover.\n"
    found = [(f.line, f.column, f.kind, f.message) for f in lint(_write(tmp_path, text))]
    assert found == [(2, 6, "no-failure-plan", "goal !m::h/1 can fail (every plan for it has a context or a "
                      "specific trigger) and no -!m::h/1 plan handles it, nor one for a goal that posts it: "
                      "Jason drops the intention")]


def test_an_action_in_a_namespace_is_not_the_manifests_action(tmp_path, capsys):
    # Jason hands a module's action to the environment with its namespace: `m::move(ahead)`
    manifest = tmp_path / "robot.manifest"
    manifest.write_text("action(move([ahead, back]))[by(base)].\n")
    path = _write(tmp_path, "!go.\n+!go <- m::move(ahead).\n+!go <- move(ahead).\n")
    assert check_asl(["--lint", str(path), "--manifest", str(manifest)]) == 1
    assert capsys.readouterr().err.splitlines()[1:] == [
        f"{path}:2:12: unknown-action: action m::move(ahead) is not in the action manifest (did you mean 'move'?)",
        f"{path}:3:3: unreachable-plan: this plan for +!go is never chosen: the plan at line 2 (+!go) has no "
        f"context and is chosen first"]


def _write(tmp_path, text):
    path = tmp_path / "prog.asl"
    path.write_text(text)
    return path
