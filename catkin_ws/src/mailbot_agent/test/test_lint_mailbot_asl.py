"""`check_asl --lint` on the mailbot programs: they pass clean, and each kind of defect seeded into a copy
of asl/mailbot.asl is found, at its file:line:col, against the robot's real manifests."""
import subprocess
import sys
from pathlib import Path

import pytest

from jasonpy import manifest
from jasonpy.lint import lint

REPO = Path(__file__).resolve().parents[4]
SRC = REPO / "catkin_ws" / "src"
MANIFESTS = [SRC / "mailbot_actions" / "actions.manifest", SRC / "mailbot_perception" / "percepts.manifest",
             SRC / "mailbot_agent" / "messages.manifest"]
MAILBOT = REPO / "asl" / "mailbot.asl"
PROGRAMS = sorted((REPO / "asl").glob("*.asl"))


def _lint(path: Path, manifests=MANIFESTS):
    return lint(path, manifest.load(manifests))


def _seed(tmp_path: Path, old: str, new: str, count: int = 1) -> Path:
    text = MAILBOT.read_text()
    assert text.count(old) >= count, old
    out = tmp_path / "mailbot.asl"
    out.write_text(text.replace(old, new, count))
    return out


def _where(path: Path, snippet: str, offset: int = 0):
    """line, column of `snippet` (plus offset characters) in the seeded file."""
    text = path.read_text()
    pos = text.index(snippet) + offset
    return text.count("\n", 0, pos) + 1, pos - (text.rfind("\n", 0, pos) + 1) + 1


def _only(findings, kind):
    got = [f for f in findings if f.kind == kind]
    assert [f.kind for f in findings] == [kind] * len(got), findings
    return got


@pytest.mark.parametrize("program", PROGRAMS, ids=lambda p: p.name)
def test_the_mailbot_programs_pass_clean(program):
    assert _lint(program) == []


def test_goal_with_no_relevant_plan(tmp_path):
    path = _seed(tmp_path, "drive(forward);\n\t\t!followPath;", "drive(forward);\n\t\t!folowPath;")
    (f,) = _only(_lint(path), "no-plan")
    assert (f.line, f.column) == _where(path, "folowPath")
    assert f.message == "goal !folowPath has no relevant plan (no +!folowPath/0) (did you mean 'followPath'?)"
    assert f.is_error


def test_achieve_message_of_the_manifest_with_no_relevant_plan(tmp_path):
    extra = tmp_path / "web.manifest"
    extra.write_text("// the web page's messages\nachieve(deliverParcel(atom))[by(web_page)].\n")
    (f,) = _only(_lint(MAILBOT, MANIFESTS + [extra]), "no-plan")
    assert (f.file, f.line) == (str(extra), 2)
    assert "deliverParcel/1 (sent by web_page)" in f.message


def test_action_not_in_the_manifest_by_name_and_by_value(tmp_path):
    path = _seed(tmp_path, "turn(DIRECTION);", "rotate(DIRECTION);")
    (f,) = _only(_lint(path), "unknown-action")
    assert (f.line, f.column) == _where(path, "rotate(")
    assert "action rotate(DIRECTION) is not in the action manifest" in f.message
    path = _seed(tmp_path, "drive(spiral);", "drive(zigzag);")
    (f,) = _only(_lint(path), "unknown-action")
    assert (f.line, f.column) == _where(path, "zigzag")
    assert f.message == ("drive(zigzag): the body does not accept it: argument 1 of drive/1 is one of "
                         "forward, left, right, stop, spiral, backward (action_translator)")


def test_percept_value_that_no_node_produces(tmp_path):
    path = _seed(tmp_path, "line(center) &", "line(centre) &")
    (f,) = _only(_lint(path), "unknown-percept")
    assert (f.line, f.column) == _where(path, "line(centre)", len("line("))
    assert "argument 1 of line/1 is one of center, left, right, across, lost (sensor_node)" in f.message


def test_percept_arity_that_no_node_produces(tmp_path):
    path = _seed(tmp_path, "direction(LOCATION,arrived)", "direction(LOCATION,arrived,now)")
    (f,) = _only(_lint(path), "unknown-percept")
    assert (f.line, f.column) == _where(path, "direction(LOCATION,arrived,now)")
    assert "no node perceives direction/3 (the percept is direction/2)" in f.message


def test_belief_read_but_never_added(tmp_path):
    path = _seed(tmp_path, "haveMail\n\t<-\t.broadcast(tell, deliverMail(goingToReceiver",
                 "haveMial\n\t<-\t.broadcast(tell, deliverMail(goingToReceiver")
    (f,) = _only(_lint(path), "never-added")
    assert (f.line, f.column) == _where(path, "haveMial")
    assert f.message == ("belief haveMial/0 is read but never added: not by this program, not a percept, "
                         "not a message (did you mean 'haveMail'?)")


def test_goal_that_can_fail_without_a_failure_plan(tmp_path):
    default = "+!deliverMail(RECEIVER)\n\t<-\t.broadcast(tell, deliverMail(default,RECEIVER))."
    path = _seed(tmp_path, default, "")
    (f,) = _only(_lint(path), "no-failure-plan")
    assert (f.line, f.column) == _where(path, "+!deliverMail", 2)
    assert not f.is_error
    # a -!g plan for the goal that posts it catches the failure as it climbs the stack
    handled = path.read_text() + "\n-!collectAndDeliverMail(S,R) <- .broadcast(tell, mailUpdate(failed,S,R)).\n"
    path.write_text(handled)
    assert _lint(path) == []


def test_plan_that_an_earlier_one_always_preempts(tmp_path):
    early = "+!followPath\n\t<-\t.broadcast(tell, followPath(default));\n\t\t!followPath.\n\n"
    path = _seed(tmp_path, "// ---- Listing 5. Path following plans\n", "// ---- Listing 5.\n" + early)
    found = _only(_lint(path), "unreachable-plan")
    # every other +!followPath plan of the program comes after it
    assert len(found) == MAILBOT.read_text().count("\n+!followPath\n")
    assert found[0].message.startswith(f"this plan for +!followPath is never chosen: the plan at line "
                                       f"{_where(path, early)[0]}")


def test_singleton_variable(tmp_path):
    path = _seed(tmp_path, "   // lint: ignore singleton (named as in Listing 3: no mission at all)", "")
    found = _only(_lint(path), "singleton")
    assert [(f.line, f.column) for f in found] == [_where(path, "not mailMission(SENDER", 16),
                                                   _where(path, "not mailMission(SENDER,RECEIVER", 23)]
    assert found[0].message.startswith("variable SENDER is used only once in this plan")


def test_priorities_decide_which_plan_is_unreachable(tmp_path):
    prog = tmp_path / "p.asl"
    prog.write_text("@a[priority(1)] +!g : postPoint(_,_) <- drive(stop).\n"
                    "@b[priority(9)] +!g <- drive(forward).\n!g.\n")
    (f,) = _only(_lint(prog, MANIFESTS[:2]), "unreachable-plan")
    assert (f.line, f.column) == (1, 19)      # `b` is chosen first, whatever the file order
    assert "the plan at line 2" in f.message


def test_check_asl_lint_command_exits_1_on_errors_and_0_on_warnings(tmp_path):
    args = [arg for m in MANIFESTS for arg in ("--manifest", str(m))]
    bad = _seed(tmp_path, "drive(spiral);", "drive(zigzag);")
    res = subprocess.run([sys.executable, "-m", "jasonpy.check_asl", "--lint", str(bad)] + args,
                         capture_output=True, text=True, timeout=60)
    line, col = _where(bad, "zigzag")
    assert res.returncode == 1 and res.stdout == ""
    assert f"{bad}:{line}:{col}: unknown-action: drive(zigzag)" in res.stderr
    warn = _seed(tmp_path, "   // lint: ignore singleton (named as in Listing 3: no mission at all)", "")
    res = subprocess.run([sys.executable, "-m", "jasonpy.check_asl", "--lint", str(warn)] + args,
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    assert res.stderr.count(": singleton: ") == 2 and res.stdout.endswith("plans\n")


@pytest.mark.parametrize("text,where,what", [
    ("action(drive([forward])).\naction(turn(left, [right])).\n", "2:1",
     "turn: argument 1 is a list of values or one of atom, number, any, not 'left'"),
    ("action(drive([forward]))\n", "2:1", "expected '.'"),
    ("actions(drive([forward])).\n", "1:1", "an entry is action(...), percept(...), achieve(...) or tell(...)"),
    ("action(drive([forward])).\naction(drive([stop])).\n", "2:1", "drive/1 is given twice in 'actions'"),
    ("percept(line([Center]))[by(sensor_node)].\n", "1:1", "line: argument 1: 'Center' is neither an atom nor a number"),
    ("tell(dock(atom))[from(ui)].\n", "1:1", "unknown annotation 'from(ui)' (only by(WHO))"),
])
def test_a_malformed_manifest_is_refused_with_file_line_col(tmp_path, text, where, what):
    bad = tmp_path / "bad.manifest"
    bad.write_text(text)
    res = subprocess.run([sys.executable, "-m", "jasonpy.check_asl", "--lint", str(MAILBOT), "--manifest", str(bad)],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 1 and res.stdout == ""
    assert f"manifest error: {bad}:{where}: " in res.stderr and what in res.stderr, res.stderr
