"""KQML-style messages in Jason's `<mid,sender,ilf,receiver,content>` form."""
from __future__ import annotations

import functools
import re
from dataclasses import dataclass
from typing import Optional

from ..syntax.lexer import AslSyntaxError
from ..syntax.parser import parse_term
from ..syntax.terms import Struct, Term, list_items, make_list, term_str

PERFORMATIVES = ("tell", "untell", "achieve", "unachieve", "askOne", "askAll", "tellHow",
                 "untellHow", "askHow", "signal")


class MessageError(ValueError):
    pass


@dataclass
class Message:
    ilf: str
    sender: str
    receiver: Optional[str]
    content: Term
    mid: str = ""
    in_reply_to: Optional[str] = None

    def __str__(self) -> str:
        irt = "" if self.in_reply_to is None else "->" + self.in_reply_to
        return f"<{self.mid}{irt},{self.sender},{self.ilf},{self.receiver},{term_str(self.content)}>"

    @property
    def is_ask(self) -> bool:
        return self.ilf.startswith("ask")


# where a variable may start (`X`, `_`): such content is parsed afresh, its variables its own
_VARIABLE = re.compile(r"(?<!\w)[A-Z_]")


@functools.lru_cache(maxsize=4096)
def _content(text: str) -> Term:
    # a robot says the same few contents over and over (followPath(center), goTo(forward,post4)), each
    # read back by the outbox's listeners; terms are immutable, so one parse of a ground one serves all
    return parse_term(text)


def parse_message(text: str) -> Message:
    """Message.parseMsg, after removing every space (as savi's MessageManager does)."""
    msg = text.replace(" ", "").strip()
    if not msg.startswith("<"):
        raise MessageError(f"message must start with '<': {text!r}")
    try:
        one = msg.index(",")
        arrow = msg.find("->")
        irt = None
        if 0 < arrow < one:
            mid, irt = msg[1:arrow], msg[arrow + 2:one]
        else:
            mid = msg[1:one]
        two = msg.index(",", one + 1)
        sender = msg[one + 1:two]
        one = msg.index(",", two + 1)
        ilf = msg[two + 1:one]
        two = msg.index(",", one + 1)
        receiver = msg[one + 1:two]
        end = msg.index(">", two + 1)
        content_text = msg[two + 1:end]
    except ValueError:
        raise MessageError(f"malformed message {text!r}: expected <mid,sender,ilf,receiver,content>")
    if not sender or not ilf:
        raise MessageError(f"malformed message {text!r}: empty sender or performative")
    try:
        content = parse_term(content_text) if _VARIABLE.search(content_text) else _content(content_text)
    except AslSyntaxError as e:
        raise MessageError(f"malformed message content {content_text!r}: {e.message}")
    return Message(ilf, sender, receiver, content, mid, irt)


def nested_source(t: Term, sender: Term) -> Term:
    """Jason's add_nested_source: the sender becomes the source, annotated with the sources the
    content already named (`b[source(carol)]` from bob is `b[source(bob)[source(carol)]]`)."""
    if type(t) is Struct:
        old = tuple(a for a in t.annots if type(a) is Struct and a.functor == "source")
        rest = tuple(a for a in t.annots if not (type(a) is Struct and a.functor == "source"))
        return t.with_annots(rest).add_annots((Struct("source", (sender,), old),))
    items = list_items(t)
    if items is not None:
        return make_list([nested_source(x, sender) for x in items])
    return t
