"""The command-line tools on broken and borderline programs: check_asl's errors and warnings with
file:line:column, namespaced programs and the namespace errors Jason rejects, the typeset `and`, and
asl_debug --accept-plans."""
import subprocess
import sys

import pytest

from jasonpy import Agent, AslSyntaxError, ScriptedArchitecture, parse_literal
from jasonpy.check_asl import main as check_asl
from jasonpy.stdlib import REGISTRY


def _check(tmp_path, capsys, text, name="prog.asl"):
    path = tmp_path / name
    path.write_text(text)
    code = check_asl([str(path)])
    out, err = capsys.readouterr()
    return path, code, out, err


# -- unknown internal actions -------------------------------------------------------------------

def test_unknown_internal_action_is_warned_with_file_line_column(tmp_path, capsys):
    path, code, out, err = _check(tmp_path, capsys, "!g.\n+!g <- .print(hi);\n   .nosuch(1).\n")
    assert code == 0
    assert err.splitlines() == [
        f"{path}:3:4: warning: unknown internal action '.nosuch': not in jasonpy's standard library"]
    assert out.startswith(f"{path}: ")


def test_unknown_internal_action_in_a_context_gets_a_suggestion(tmp_path, capsys):
    path, code, _, err = _check(tmp_path, capsys, "+!g(L) : .membr(x, L) <- .lenght(L, N).\n")
    assert code == 0
    assert f"{path}:1:10: warning: unknown internal action '.membr' (did you mean '.member'?)" in err
    assert f"{path}:1:26: warning: unknown internal action '.lenght' (did you mean '.length'?)" in err


def test_unknown_internal_action_in_an_included_file_names_that_file(tmp_path, capsys):
    (tmp_path / "part.asl").write_text("// helper plans\n+!h <- .nosuch.\n")
    path, code, _, err = _check(tmp_path, capsys, '{ include("part.asl") }\n+!g <- !h.\n')
    assert code == 0
    assert err.splitlines() == [f"{tmp_path / 'part.asl'}:2:8: warning: unknown internal action "
                                f"'.nosuch': not in jasonpy's standard library"]


def test_known_actions_and_arithmetic_functions_give_no_warning(tmp_path, capsys):
    _, code, _, err = _check(tmp_path, capsys,
                             "+!g(L) : .length(L) > 1 & N = .length(L) <- .findall(X, .member(X, L), R);"
                             " .print(R, math.abs(N)); .broadcast(tell, n(N)).\n")
    assert code == 0
    assert err == ""


def test_the_placeholder_action_is_gone():
    # it was no Jason action: a program calling it must be told so
    assert ".fail_goal_placeholder" not in REGISTRY
    assert ".fail" in REGISTRY


# -- namespaces ---------------------------------------------------------------------------------

@pytest.mark.parametrize("text", [
    "b(1).\n+!g : ns::b(X) <- act(X).\n",
    "+!g <- +kqml::note(1).\n",
    "!g.\n+!g <- .print(x);\n  NS::b.\n",
    "fact :- lib::other.\n",
    "b.\n{ begin namespace(lib, local) }\n+!g <- ::a.\n{ end }\n",
])
def test_namespaced_programs_load(tmp_path, capsys, text):
    path, code, out, err = _check(tmp_path, capsys, text)
    assert (code, err) == (0, "")
    assert out.startswith(f"{path}: ")


# each refused by Jason 3.3.2's parser too (through the oracle); jasonpy says where
@pytest.mark.parametrize("text, line, column, message", [
    ("b.\n~ns::b(1).\n", 2, 4, "expected '.' but found '::'"),          # ~ goes after the namespace
    ("a::b::c(1).\n", 1, 5, "expected '.' but found '::'"),
    ("+!g <-\n  X[a]::b(1).\n", 2, 3, "a namespace cannot have annotations"),
    ("{ begin namespace(ns) }\nb(1).\n", 3, 1, "'{ end }' expected: a '{ begin namespace(...) }' is not closed"),
    ("b.\n{ end }\n", 2, 3, "'{ end }' without a '{ begin ... }' before it"),
])
def test_namespace_errors_jason_rejects_say_file_line_column(tmp_path, capsys, text, line, column, message):
    path, code, out, err = _check(tmp_path, capsys, text)
    assert code == 1
    assert out == ""
    assert err == f"agent program error: {path}:{line}:{column}: {message}\n"


def test_a_bad_namespace_directive_is_warned_and_the_program_loads(tmp_path, caplog):
    # Jason logs it (SEVERE) and leaves the namespace as it was: the beliefs stay in the default one
    prog = tmp_path / "agent.asl"
    prog.write_text("{ begin namespace(ns, private) }\nb(1).\n{ end }\n!g.\n+!g : b(X) <- act(X).\n")
    arch = ScriptedArchitecture([""] * 3)
    with caplog.at_level("WARNING", logger="jasonpy"):
        ag = Agent.from_file(prog, arch=arch)
    assert f"{prog}:1:9: the second parameter of the directive namespace should be either local or global" \
        in caplog.text
    for _ in range(3):
        ag.reasoning_cycle()
    assert arch.trace == ["cycle 1 action act(1)"]


def test_namespaced_literals_on_the_wire_keep_their_namespace():
    lit = parse_literal("ns::battery(low)")
    assert str(lit) == "ns::battery(low)"
    assert lit != parse_literal("battery(low)")


def test_goal_pattern_blocks_are_still_refused(tmp_path, capsys):
    path, code, _, err = _check(tmp_path, capsys, "b.\n{ begin dg(g) }\n+!g <- a.\n{ end }\n")
    assert code == 1
    assert f"{path}:2:3: directive 'begin' is not supported: jasonpy has no directive blocks (goal patterns)" in err


def test_default_namespace_is_the_one_there_is(tmp_path, capsys):
    _, code, _, err = _check(tmp_path, capsys, "b(1).\n+!g : default::b(X) <- act(X).\n")
    assert code == 0 and err == ""
    arch = ScriptedArchitecture([""] * 4)
    ag = Agent.from_text("b(1).\n!g.\n+!g : default::b(X) <- default::act(X).\n", arch=arch)
    for _ in range(4):
        ag.reasoning_cycle()
    assert arch.trace == ["cycle 1 action act(1)"]


# -- the paper's typeset connectives ------------------------------------------------------------

@pytest.mark.parametrize("text, line, column, word, sym, expected", [
    ("+!goTo(L) : direction(L, D) and not (D = unknown)\n   <- drive(D).\n", 1, 29, "and", "&", "."),
    ("+!g <- if (a and b) { x }.\n", 1, 14, "and", "&", ")"),
    ("ok :- a\n  or b.\n", 2, 3, "or", "|", "."),
])
def test_typeset_connective_suggests_the_symbol(tmp_path, capsys, text, line, column, word, sym,
                                                expected):
    path, code, _, err = _check(tmp_path, capsys, text)
    assert code == 1
    assert err == (f"agent program error: {path}:{line}:{column}: expected '{expected}' but found "
                   f"'{word}' (AgentSpeak writes the connective '{word}' as '{sym}')\n")


def test_other_syntax_errors_get_no_hint_and_the_atom_and_is_still_an_atom(tmp_path, capsys):
    path, code, _, err = _check(tmp_path, capsys, "+!g <- x(1 2).\n")
    assert code == 1
    assert "connective" not in err
    _, code, _, err = _check(tmp_path, capsys, "+!g <- say(and).\n", "ok.asl")
    assert code == 0 and err == ""


# -- asl_debug --accept-plans -------------------------------------------------------------------

def _asl_debug(tmp_path, *flags):
    prog = tmp_path / "empty.asl"
    prog.write_text("// no plans of its own: it can only act on what it is told\n")
    percepts = tmp_path / "p.percepts"
    percepts.write_text("\n" * 8)
    inbox = tmp_path / "p.inbox"
    inbox.write_text('1 <m1,bob,tellHow,0,"+!greet<-hello.">\n3 <m2,bob,achieve,0,greet>\n')
    return subprocess.run([sys.executable, "-m", "jasonpy.asl_debug", str(prog), str(percepts),
                           "--inbox", str(inbox), *flags],
                          capture_output=True, text=True, timeout=60)


def test_asl_debug_accepts_told_plans_only_with_the_flag(tmp_path):
    refused = _asl_debug(tmp_path)
    assert refused.returncode == 0, refused.stderr
    assert refused.stdout == ""
    assert "refused tellHow from bob" in refused.stderr
    accepted = _asl_debug(tmp_path, "--accept-plans")
    assert accepted.returncode == 0, accepted.stderr
    assert accepted.stdout.splitlines() == ["cycle 3 action hello"]
    assert "refused" not in accepted.stderr
