"""The wire format: ground literals read by the interpreter's parser as Jason's parseLiteral reads them.

Where Jason's as2j grammar decides (numbers, `-x`, strings, quoted atoms), the expected value is
what Jason 3.3.2's parser gives (jason-lang/jason, AS2JavaParser.jj: NUMBER, STRING, ATOM tokens;
arithm_expr_simple; ASSyntax.parseLiteral).
"""
import pytest
from hypothesis import given, settings, strategies as st

from jasonpy import Agent, AslSyntaxError, ScriptedArchitecture
from jasonpy import parse_literal as jason_parse_literal
from jasonpy import wire
from jasonpy.syntax.terms import Num, Str, Struct, make_list


# -- numbers, as Jason's NUMBER token -----------------------------------------------------------

@pytest.mark.parametrize("text, value, printed", [
    ("f(1.5e3)", 1500.0, "f(1500)"),
    ("f(1.5E+3)", 1500.0, "f(1500)"),
    ("f(1e-3)", 0.001, "f(0.001)"),
    ("f(.5)", 0.5, "f(0.5)"),
    ("f(-1)", -1.0, "f(-1)"),
    ("f(- 2.5)", -2.5, "f(-2.5)"),
    ("f(3)", 3.0, "f(3)"),
    ("f(0.1)", 0.1, "f(0.1)"),
    ("f(12345678.5)", 12345678.5, "f(1.23456785E7)"),
])
def test_numbers_read_and_print_as_jason(text, value, printed):
    lit = wire.parse_literal(text)
    assert lit.args == (Num(value),)
    assert str(lit) == printed
    assert wire.parse_literal(printed) == lit


@pytest.mark.parametrize("text", ["f(5.)", "f(1.e3)", "f(0x10)", "f(1_000)", "f(²)"])
def test_what_is_not_a_jason_number_is_refused(text):
    with pytest.raises(wire.WireError, match="does not parse"):
        wire.parse_literal(text)


def test_minus_before_a_name_is_refused_as_jason_does():
    # Jason: "The argument 'x' of operator '-' is not numeric or variable"
    with pytest.raises(wire.WireError, match="'x' of operator '-' is not numeric"):
        wire.parse_literal("f(-x)")
    with pytest.raises(wire.WireError, match="expected a literal but found '-'"):
        wire.parse_literal("-x")
    with pytest.raises(wire.WireError, match="expected a literal"):
        wire.parse_literal("-1")


def test_programs_read_numbers_and_minus_as_the_wire_does():
    arch = ScriptedArchitecture([""] * 3)
    ag = Agent.from_text('!g.\n+!g <- act(.5 * 2, -(3), 1.5e3, "a\\tb").\n', arch=arch)
    for _ in range(3):
        ag.reasoning_cycle()
    assert arch.trace == ['cycle 1 action act(1,-3,1500,"a\\tb")']
    with pytest.raises(AslSyntaxError, match="prog.asl:2:.*'x' of operator '-' is not numeric"):
        Agent.from_text("!g.\n+!g <- act(-x).\n", file="prog.asl")


# -- what is not ground -------------------------------------------------------------------------

@pytest.mark.parametrize("text, what", [
    ("drive(X)", "the variable X"),
    ("drive(_)", "an anonymous variable '_'"),
    ("p(a)[source(S)]", "the variable S"),
    ("p([a, b, T])", "the variable T"),
    ("p(f(g(Deep)))", "the variable Deep"),
    ("p(2-1)", "the expression (2-1)"),
    ("p(X > 1)", "the formula (X>1)"),
    ("p(.length([a]))", "the internal action .length"),
    ("p({+!g <- a})", "the plan term"),
])
def test_non_ground_literals_are_refused_naming_what_is_wrong(text, what):
    jason_parse_literal(text)   # Jason reads every one of them: it is the ground check that refuses
    with pytest.raises(wire.WireError, match="is not a ground literal") as e:
        wire.parse_literal(text)
    assert what in str(e.value)


@pytest.mark.parametrize("text, what", [
    ("X", "the variable X"),
    ("Battery(low)", "'Battery' is not a literal: it reads as the variable Battery"),
    ("42", "found '42'"),
    (".stop", "internal action .stop"),
    ("drive(forward", "expected ')'"),
    ("drive(forward) extra", "unexpected 'extra' after the literal"),
    ("(forward)", "expected a literal"),
    ("", "found the end"),
    ('say("oops)', "unterminated string"),
    ('say("a\\qb")', "bad escape"),
    ("drive(forward)", None),
])
def test_malformed_literals_are_refused_with_the_reason(text, what):
    if what is None:
        assert wire.parse_literal(text) == Struct("drive", (Struct("forward"),))
        return
    with pytest.raises(wire.WireError) as e:
        wire.parse_literal(text)
    assert what in str(e.value) and repr(text) in str(e.value)


# -- spaces, strings, annotations, quoted atoms ---------------------------------------------------

def test_spaces_inside_arguments_do_not_split_a_perception_line():
    lits = wire.parse_line("line(center)  postPoint(post3, post2)\tbattery(ok)")
    assert [str(x) for x in lits] == ["line(center)", "postPoint(post3,post2)", "battery(ok)"]
    assert wire.atom_arg(lits[1], 1) == "post2"


def test_strings_with_commas_parentheses_and_spaces_stay_one_argument():
    lits = wire.parse_line('say("a, b (c) d") line(left)')
    assert lits[0].args == (Str("a, b (c) d"),)
    assert str(lits[0]) == 'say("a, b (c) d")'
    assert len(lits) == 2


def test_string_escapes_are_read_as_jason_reads_them():
    # Jason's string() unescapes only \n and \" and keeps any other escape as written
    assert wire.parse_literal('s("a\\"b")').args == (Str('a"b'),)
    assert wire.parse_literal('s("a\\nb")').args == (Str("a\nb"),)
    assert wire.parse_literal('s("a\\tb")').args == (Str("a\\tb"),)


def test_annotations_and_strong_negation_are_kept():
    lit = wire.parse_literal("~door(open)[seen(cam), at(3)]")
    assert lit.neg and lit.annots == (Struct("at", (Num(3),)), Struct("seen", (Struct("cam"),)))
    assert str(lit) == "~door(open)[at(3),seen(cam)]"


def test_a_quoted_atom_keeps_its_quotes_as_in_jason():
    # 'Lab' is neither the atom lab nor the variable Lab; it prints with its quotes and reads back
    lit = wire.parse_literal("at('Lab 2')")
    assert lit.args == (Struct("'Lab 2'"),)
    assert wire.parse_literal(str(lit)) == lit


def test_literals_must_be_separated_by_whitespace():
    with pytest.raises(wire.WireError, match="separated by whitespace"):
        wire.parse_line("line(center)battery(ok)")
    assert wire.parse_line("   ") == ()
    assert wire.parse_line("") == ()


def test_a_bad_literal_anywhere_in_a_line_refuses_the_line():
    with pytest.raises(wire.WireError, match="the variable X"):
        wire.parse_line("line(center) direction(X,left)")


# -- names --------------------------------------------------------------------------------------

def test_atom_arg_takes_atoms_and_strings_and_refuses_the_rest():
    lit = wire.parse_literal('f(post4, "post5", at(x), 3)')
    assert wire.atom_arg(lit, 0) == "post4" and wire.atom_arg(lit, 1) == "post5"
    with pytest.raises(wire.WireError, match="argument 3 must be an atom, not 'at\\(x\\)'"):
        wire.atom_arg(lit, 2)
    with pytest.raises(wire.WireError, match="argument 4 must be an atom, not the number 3"):
        wire.atom_arg(lit, 3)
    with pytest.raises(wire.WireError, match="needs at least 6"):
        wire.atom_arg(lit, 5)


@pytest.mark.parametrize("text, name", [("post4", "post4"), (' "post4" ', "post4")])
def test_parse_atom_reads_a_name(text, name):
    assert wire.parse_atom(text) == name


@pytest.mark.parametrize("text, what", [("Post4", "the variable Post4"), ("post 4", "unexpected '4'"),
                                         ("f(a)", "'f(a)'"), ("3", "the number 3"), ("", "")])
def test_parse_atom_refuses_what_is_not_a_name(text, what):
    with pytest.raises(wire.WireError) as e:
        wire.parse_atom(text)
    assert what in str(e.value)


@pytest.mark.parametrize("name, ok", [("post1", True), ("dockA_2", True), ("Lab", False), ("_x", False),
                                      ("post 1", False), ("1post", False), ("", False), ("not", False),
                                      ("caf\u00e9", False), ("a.b", False)])
def test_is_atom_name_is_what_reads_back_as_that_atom(name, ok):
    assert wire.is_atom_name(name) is ok
    if ok:
        assert wire.parse_literal(f"p({name})").args == (Struct(name),)


# -- writing ------------------------------------------------------------------------------------

def test_builders_write_what_the_interpreter_reads_back():
    lit = wire.literal("report", "post3", 2, -0.5, 1500.0, wire.string("a, b (c)"), make_list([Num(1)]))
    text = str(lit)
    assert text == 'report(post3,2,-0.5,1500,"a, b (c)",[1])'
    assert wire.parse_literal(text) == lit
    assert wire.line([wire.literal("line", "left"), "battery(ok)"]) == "line(left) battery(ok)"


@pytest.mark.parametrize("make, what", [
    (lambda: wire.atom("Lab"), "variable"),
    (lambda: wire.atom("post 1"), "a space would split it in two"),
    (lambda: wire.literal("postPoint", "post1", "Lab"), "'Lab' is not an AgentSpeak atom"),
    (lambda: wire.literal("Drive", "forward"), "'Drive' is not an AgentSpeak atom"),
    (lambda: wire.number(float("nan")), "reads back as a variable"),
    (lambda: wire.number(float("inf")), "reads back as a variable"),
    (lambda: wire.number(True), "not a number"),
    (lambda: wire.string('say "hi"'), "would not read back"),
    (lambda: wire.string("a\\b"), "would not read back"),
    (lambda: wire.literal("f", wire.Struct("g", (jason_parse_literal("h(X)"),))), "the variable X"),
])
def test_builders_refuse_what_would_not_read_back(make, what):
    with pytest.raises(wire.WireError, match=what):
        make()


_names = st.from_regex(r"[a-z][A-Za-z0-9_]{0,6}", fullmatch=True).filter(wire.is_atom_name)
_numbers = st.one_of(st.integers(-10 ** 6, 10 ** 6), st.floats(allow_nan=False, allow_infinity=False, width=64))
_strings = st.text(alphabet=st.characters(blacklist_characters='"\\\n\r', blacklist_categories=("Cs",)), max_size=8)
_args = st.recursive(st.one_of(_names, _numbers, _strings.map(wire.string)),
                     lambda inner: st.builds(lambda f, xs: wire.literal(f, *xs), _names, st.lists(inner, max_size=3)),
                     max_leaves=8)


@settings(max_examples=300, deadline=None)
@given(_names, st.lists(_args, max_size=4))
def test_any_literal_the_builders_make_reads_back_identically(functor, args):
    lit = wire.literal(functor, *args)
    assert wire.parse_literal(str(lit)) == lit
    assert wire.parse_line(wire.line([lit, lit])) == (lit, lit)


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=40))
def test_the_reader_raises_only_wire_errors(text):
    try:
        wire.parse_line(text)
    except wire.WireError:
        pass


# -- the plain-line reader: the parser's terms, only faster ----------------------------------------

def _same_terms(a, b) -> bool:
    """Equal, of the same types all the way down, printing the same (Num(-0.0) == Num(0.0) would pass ==)."""
    if type(a) is not type(b) or repr(a) != repr(b):
        return False
    if type(a) is Struct:
        return (a.functor == b.functor and a.neg == b.neg and a.ns == b.ns and len(a.args) == len(b.args)
                and all(_same_terms(x, y) for x, y in zip(a.args + a.annots, b.args + b.annots)))
    if type(a) is Num:
        return a.val == b.val and str(a.val) == str(b.val)
    return a == b


def _both_readers(text):
    """(plain reader's answer or None, parser's literals or the WireError's text)."""
    try:
        parsed = wire._parsed_line(text)
    except wire.WireError as err:
        parsed = str(err)
    return wire._plain_line(text), parsed


@pytest.mark.parametrize("text", [
    "go(12)", "postPoint(post3, post2)  line(center)\tbattery(0.85)", "a", "  a  b  ", "",
    "f(-1)", "f(-0)", "f(007)", "f(1.5e3)", "f(1E-3)", "f( a ,b )", "x_1(aB_9c, z)", "f(123456789012345678901234567890)",
])
def test_plain_lines_are_read_without_the_parser_into_the_same_terms(text):
    plain, parsed = _both_readers(text)
    assert plain is not None, "a plain line should not need the parser"
    assert len(plain) == len(parsed) and all(_same_terms(a, b) for a, b in zip(plain, parsed))
    assert wire.parse_line(text) == plain


@pytest.mark.parametrize("text", [
    'say("a")', "f([1])", "f(a)[source(x)]", "~f(a)", "f(1+2)", "f(- 2)", "f(.5)", "f(5.)", "f(X)", "f(_)",
    "not(a)", "f(true)", "true", "f (a)", "a(1)b(2)", "math.pi", "f(a.b)", "m::f(a)", "f(a) // c", "f(1e)",
    "f(a,)", "f()", "x(Ab, z)", "f(a\u00a0)", "\u00a0a", ".f(a)",
])
def test_lines_that_are_not_plain_go_to_the_parser(text):
    plain, parsed = _both_readers(text)
    assert plain is None
    try:
        got = wire.parse_line(text)
    except wire.WireError as err:
        assert str(err) == parsed
    else:
        assert not isinstance(parsed, str) and len(got) == len(parsed)
        assert all(_same_terms(a, b) for a, b in zip(got, parsed))


_pieces = st.sampled_from(["go", "a", "b1", "true", "not", "X", "_", "f.g", "0", "12", "-3", "1.5", ".5", "1e3",
                           "2E-2", "-", "(", ")", ",", " ", "  ", "\t", "\n", "[", "]", '"s"', "~", "::", "+", "."])


@settings(max_examples=2000, deadline=None)
@given(st.lists(_pieces, max_size=12).map("".join))
def test_the_plain_reader_agrees_with_the_parser_on_any_line(text):
    plain, parsed = _both_readers(text)
    if plain is not None:
        assert not isinstance(parsed, str), f"{text!r}: the parser refuses it ({parsed})"
        assert len(plain) == len(parsed) and all(_same_terms(a, b) for a, b in zip(plain, parsed)), text


@pytest.mark.parametrize("text", ["drive(forward)", " turn(left) ", "setDestination(post4)", "f(-1.5e3, a)", "a"])
def test_a_plain_literal_reads_as_the_parser_reads_it(text):
    [parsed] = wire._parsed_line(text)
    assert _same_terms(wire.parse_literal(text), parsed)


@pytest.mark.parametrize("text, what", [("", "expected a literal"), ("a b", "unexpected 'b' after the literal"),
                                        ("f(X)", "variable X")])
def test_parse_literal_still_refuses_what_is_not_one_literal(text, what):
    with pytest.raises(wire.WireError, match=what):
        wire.parse_literal(text)
