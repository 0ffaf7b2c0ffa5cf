"""parse_message reads a ground content once and shares it; a content with variables gets its own."""
from jasonpy import parse_message
from jasonpy.syntax.parser import parse_term


def test_the_same_ground_content_twice_is_one_term_equal_to_the_parsers():
    a = parse_message("<mid1,0,tell,BROADCAST,followPath(correct,left)>")
    b = parse_message("<mid2,0,tell,BROADCAST,followPath(correct,left)>")
    assert a.content is b.content                       # read once
    assert a.content == parse_term("followPath(correct,left)")
    assert (a.mid, b.mid) == ("mid1", "mid2")


def test_a_content_with_variables_is_parsed_afresh_each_time():
    a = parse_message("<mid1,user,askOne,0,battery(X)>")
    b = parse_message("<mid2,user,askOne,0,battery(X)>")
    assert a.content is not b.content
    assert a.content.args[0] is not b.content.args[0]   # each message its own variable
    c = parse_message("<mid3,user,tell,0,at(_,post1)>")
    d = parse_message("<mid4,user,tell,0,at(_,post1)>")
    assert c.content is not d.content
