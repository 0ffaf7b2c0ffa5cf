"""Hypothesis fuzzing of what reaches an agent from outside: percept lines and KQML message strings.

No crash (only the reader's own error), and no valid token lost: every well-formed literal of a
line full of garbage becomes a belief, and every well-formed message arrives with its content.
"""
import logging

from hypothesis import given, settings, strategies as st

from jasonpy import Agent, MessageError, ScriptedArchitecture, parse_literal, parse_message
from jasonpy.syntax.lexer import AslSyntaxError

Agent.from_text("")  # an agent raises the recursion limit once; not inside a Hypothesis example

_atoms = st.from_regex(r"[a-z][a-zA-Z0-9_]{0,6}", fullmatch=True).filter(
    lambda a: a not in {"not", "div", "mod", "true", "false", "if", "elif", "else", "for", "while",
                        "begin", "end", "and", "or", "include"})
_numbers = st.integers(-999, 999).map(str) | st.floats(0, 1e4, allow_nan=False).map(lambda f: f"{f:.3f}")
# no spaces: percept lines are split on them, messages lose them (as the Java harness and savi do)
_strings = st.from_regex(r'"[a-z]{0,5}"', fullmatch=True)


def _literals():
    arg = st.recursive(_atoms | _numbers.filter(lambda n: not n.startswith("-")) | _strings,
                       lambda inner: st.builds(lambda f, xs: f"{f}({','.join(xs)})", _atoms,
                                               st.lists(inner, min_size=1, max_size=3)),
                       max_leaves=6)
    annots = st.lists(_atoms, max_size=2).map(lambda xs: f"[{','.join(xs)}]" if xs else "")
    return st.builds(lambda neg, f, xs, an: ("~" if neg else "") + f + (f"({','.join(xs)})" if xs else "") + an,
                     st.booleans(), _atoms, st.lists(arg, max_size=3), annots)


# garbage that is never one literal: unbalanced brackets, variables, numbers, operators (`p(X)`, not
# ground, is one: Jason perceives it)
_garbage = st.sampled_from(["line(", "42", "Battery(low)", ")", "[a", "a]", "X", "_", "1.5.3",
                            "q(1)[", "\"open", "+b", "!g", "a+b", "p(1,)", "::", "ns::", "^", "{x}",
                            "p[|]", "p[a|b]"])


@settings(max_examples=60, deadline=None)
# one literal per functor and arguments: the same one twice with other annotations is a merge, not a loss
@given(st.lists(_literals(), min_size=1, max_size=5, unique_by=lambda t: t.split("[")[0]),
       st.lists(_garbage, max_size=5), st.randoms())
def test_a_percept_line_keeps_every_valid_literal_and_drops_the_rest(valid, garbage, rnd):
    tokens = valid + garbage
    rnd.shuffle(tokens)
    arch = ScriptedArchitecture([" ".join(tokens)], {})
    ag = Agent.from_text("", arch=arch)
    logging.getLogger("jasonpy").disabled = True
    try:
        ag.reasoning_cycle()
    finally:
        logging.getLogger("jasonpy").disabled = False
    believed = {str(b) for b in ag.beliefs()}
    for tok in valid:
        lit = parse_literal(tok)
        assert str(lit.add_annots([parse_literal("source(percept)")])) in believed
    assert len(believed) == len({str(parse_literal(t)) for t in valid})


@settings(max_examples=150, deadline=None)
@given(st.text(alphabet=st.sampled_from(list("<>-,abX01(){}[]|\"' ~:^")), max_size=50))
def test_a_message_string_either_reads_or_raises_message_error(text):
    try:
        m = parse_message(text)
    except MessageError as e:
        assert str(e)
    else:
        assert m.sender and m.ilf


@settings(max_examples=60, deadline=None)
@given(_atoms, _atoms, st.sampled_from(["tell", "untell", "achieve", "askOne"]), _literals())
def test_a_well_formed_message_keeps_its_content(mid, sender, ilf, content):
    m = parse_message(f"<{mid},{sender},{ilf},0,{content}>")
    assert (m.mid, m.sender, m.ilf, m.receiver) == (mid, sender, ilf, "0")
    assert str(m.content) == str(parse_literal(content))


@settings(max_examples=150, deadline=None)
@given(st.text(alphabet=st.sampled_from(list("ab^X_(){}[]|!?+-<>=.,:;\" \n1")), max_size=60))
def test_the_program_parser_with_meta_events_and_tails_raises_only_its_own_error(text):
    from jasonpy import parse_program
    try:
        parse_program(text, "fuzz.asl")
    except AslSyntaxError as e:
        assert str(e).startswith("fuzz.asl:")
