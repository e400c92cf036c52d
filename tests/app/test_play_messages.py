"""The "rope made" message goes at let-go and never shows on the result screens."""

import pytest

from game.app.scenes.play import PlayScene
from game.sim.rules import Event


@pytest.mark.parametrize("ending", ["let_go", "won", "lost"])
def test_rope_made_is_cleared(make_app, ending):
    app = make_app(False)
    scene = app.push(PlayScene(app, 0))
    scene.on_event(Event("rope_made", scene.world.tick, "8 arcs, held"))
    assert scene.message is not None and scene.message[0].startswith("rope made")
    scene.on_event(Event(ending, scene.world.tick, "fell off"))
    assert scene.message is None


def test_a_straight_rope_reads_sensibly():
    import types

    from game.app.scenes.play import rope_line

    straight = types.SimpleNamespace(anchor=0, stiffness=float("inf"), held=True)
    assert rope_line(straight) == "rope 1: any stiffness is stable  held"
    bent = types.SimpleNamespace(anchor=1, stiffness=7.5, held=False)
    assert rope_line(bent) == "rope 2: EI = 7.50 x threshold"
