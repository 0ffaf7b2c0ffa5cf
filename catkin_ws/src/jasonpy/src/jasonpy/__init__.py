"""A pure-Python AgentSpeak reasoner that does what Jason 3.3.2 does (see the package README below).

Public API (everything a ROS node or a test needs):

    from jasonpy import Agent, AgentArchitecture, Message, AslSyntaxError

    class MyArch(AgentArchitecture):
        def perceive(self):            # list of literal strings ("battery(ok)") or parsed literals;
            return [...]                # None means "no belief update this cycle"
        def act(self, action):          # action.term is the Struct to execute (str(action.term));
            ...                         # report later: self.agent.action_feedback(action, ok)
        def check_mail(self):           # list of Message or "<mid,sender,ilf,receiver,content>"
            return [...]
        def send(self, message):        # Message: .ilf .sender .receiver .content .mid; str() is
            ...                         # Jason's <mid,sender,ilf,receiver,content>
        # broadcast(message) sets receiver BROADCAST and calls send(); print_line(text) for .print

    agent = Agent.from_file("robot.asl", name="0", arch=MyArch(), accept_plans=False, tro=True)
    agent = Agent.from_text(source_text, name="0", arch=MyArch())
    agent.reasoning_cycle()           # one Jason cycle: sense, deliberate, act
    agent.beliefs(), agent.events(), agent.intentions(), agent.cycle, agent.bb, agent.pl, agent.C

Customisation as in Jason: subclass Agent and override select_event(events deque),
select_option(list of Option), select_intention(intentions deque), select_message, soc_acc or
buf(percepts). Syntax errors raise AslSyntaxError ("file:line:column: message"). Internal actions
live in `stdlib` (REGISTRY, `internal_action(name)` decorator to add more).
"""
from .architecture import AgentArchitecture, ScriptedArchitecture
from .semantics.circumstance import ActionExec, Event, Intention, IntendedMeans, Option
from .semantics.message import Message, MessageError, parse_message
from .semantics.reasoning_cycle import Agent, IAError
from .syntax.lexer import AslSyntaxError
from .syntax.parser import parse_literal, parse_plan, parse_program, parse_term
from .syntax.terms import Struct, Var, Num, Str

__all__ = ["Agent", "AgentArchitecture", "ScriptedArchitecture", "ActionExec", "Event", "Intention",
           "IntendedMeans", "Option", "Message", "MessageError", "parse_message", "IAError",
           "AslSyntaxError", "parse_literal", "parse_plan", "parse_program", "parse_term",
           "Struct", "Var", "Num", "Str"]
