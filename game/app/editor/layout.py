"""Screen layout and labels of the editor, shared by the scene (hit tests) and its drawing."""

from __future__ import annotations

#: heights of the title bar and status line, widths of the tool bar and property panel (screen px)
TOP, BOTTOM, LEFT, RIGHT = 44, 34, 150, 310
#: height of one property row, and the least it closes up to in a short window (screen px)
ROW, MIN_ROW = 25, 17
#: room kept under the property rows for the checks' heading and first lines (screen px)
CHECKS_ROOM = 70
#: half size of a square handle (screen px)
HANDLE = 6

TOOL_LABELS = {"select": ("Select", "V"), "box": ("Box", "B"), "polygon": ("Polygon", "P"),
               "anchor": ("Anchor", "A"), "character": ("Climber", "C"), "goal": ("Goal", "O")}
TOOL_HINTS = {
    "select": "click to select, Shift+click to add, drag to move; drag empty space to select a box",
    "box": "drag a rectangle for a box (a click drops a default box)",
    "polygon": "click corners; Enter, a right click or the first corner closes the shape",
    "anchor": "click to place an anchor; select it and drag its handle to clamp the rope's angle",
    "character": "click where the climber starts (stand it on a block)",
    "goal": "drag the goal zone (a click centres a default zone)",
}
KEY_HELP = (
    ("Ctrl+Z/Y", "undo / redo"), ("Ctrl+S", "save"), ("Ctrl+D", "duplicate"), ("Ctrl+Sh+S", "save as"), ("Del", "delete"),
    ("G", "grid"), ("T", "test-play"), ("Q / E", "rotate 15"), ("[ / ]", "scale"), ("F", "free clamp"),
    ("Arrows", "nudge"), ("Wheel", "zoom"), ("Mid drag", "pan"), ("Home", "fit view"),
)
