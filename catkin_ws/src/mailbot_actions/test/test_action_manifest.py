"""actions.manifest (what `check_asl --lint` reads programs against) says exactly what the translator accepts."""
from pathlib import Path
from itertools import product

from jasonpy import manifest

from mailbot_actions.translation import Translator

MANIFEST = Path(__file__).resolve().parents[1] / "actions.manifest"


def _refused(action: str) -> bool:
    errors = []
    Translator(log=lambda level, msg: errors.append(msg) if level == "error" else None).on_action(action, 0.0)
    return bool(errors)


def _examples(spec):
    return list(spec) if isinstance(spec, tuple) else ["post4"]


def test_every_action_of_the_manifest_is_accepted():
    entries = manifest.load([MANIFEST]).entries("actions")
    assert sorted(e.indicator for e in entries) == ["drive/1", "setDestination/1", "station/1", "turn/1"]
    for e in entries:
        for args in product(*(_examples(spec) for spec in e.args)):
            action = f"{e.name}({','.join(args)})"
            assert not _refused(action), action


def test_values_and_actions_outside_the_manifest_are_refused():
    m = manifest.load([MANIFEST])
    for e in m.entries("actions"):
        for k, spec in enumerate(e.args):
            if isinstance(spec, tuple):
                assert e.refusal(k, "sideways") is not None
                assert _refused(f"{e.name}(sideways)")
    assert m.get("actions", "fly", 1) is None and _refused("fly(up)")
    assert m.get("actions", "drive", 2) is None and _refused("drive(forward,fast)")
