"""The parser's shortcut for plain `f(a,b)` literals builds exactly what the full grammar builds."""
from hypothesis import given, settings, strategies as st

from jasonpy.syntax.parser import KEYWORDS, Parser, _plain_literal, parse_literal
from jasonpy.syntax.terms import Struct

# names that look plain, the grammar's own words among them, and near misses the shortcut must refuse
NAMES = st.one_of(st.from_regex(r"[a-z][A-Za-z0-9_]{0,6}", fullmatch=True), st.sampled_from(sorted(KEYWORDS | {"and", "or", "include", "namespace"})),
                  st.sampled_from(["X", "_", "_a", "1", "1.5", "a b", "'a'", "\"s\"", "ñ", "-a", "~a", "a[x]"]))


def full_parse(text):
    p = Parser(text)
    lit = p.literal()
    return lit if p.peek().kind == "eof" else None


@settings(max_examples=600, deadline=None)
@given(NAMES, st.lists(NAMES, max_size=4), st.booleans())
def test_shortcut_equals_the_grammar(functor, args, parens):
    text = f"{functor}({','.join(args)})" if parens or args else functor
    plain = _plain_literal(text)
    if plain is None:
        return
    full = full_parse(text)
    assert type(full) is Struct
    assert (plain, repr(plain), plain.annots, plain.neg) == (full, repr(full), full.annots, full.neg)
    assert [type(a) for a in plain.args] == [type(a) for a in full.args]
    assert [(a.args, a.annots) for a in plain.args] == [(a.args, a.annots) for a in full.args]


def test_what_the_shortcut_leaves_to_the_grammar():
    for text in ["p(X)", "p(1)", "p(a)[source(b)]", "~p(a)", "p(a, b)", "p(\"s\")", "not(a)", "p(true)",
                 "p(a,div)", "p()", "p(a,)", "P(a)"]:
        assert _plain_literal(text) is None, text


def test_shortcut_is_taken_for_perceptions():
    assert _plain_literal("postPoint(post3,post2)") == parse_literal("postPoint(post3, post2)")
    assert str(parse_literal("battery(ok)")) == "battery(ok)"
