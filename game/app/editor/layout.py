"""Screen layout and labels of the editor, shared by the scene (hit tests) and its drawing."""

from __future__ import annotations

#: heights of the title bar and status line, widths of the tool bar and property panel (screen px)
TOP, BOTTOM, LEFT, RIGHT = 44, 34, 150, 310
#: height of one property row (screen px)
ROW = 25
#: half size of a square handle (screen px)
HANDLE = 6

TOOL_LABELS = {"select": ("Select", "V"), "box": ("Box", "B"), "polygon": ("Polygon", "P"),
               "anchor": ("Anchor", "A"), "character": ("Climber", "C"), "goal": ("Goal", "O")}
KEY_HELP = (
    ("Ctrl+Z/Y", "undo / redo"), ("Ctrl+S", "save"), ("Ctrl+Sh+S", "save as"), ("Del", "delete"),
    ("G", "grid"), ("T", "test-play"), ("Q / E", "rotate 15"), ("[ / ]", "scale"), ("F", "free clamp"),
    ("Arrows", "nudge"), ("Wheel", "zoom"), ("Mid drag", "pan"), ("Home", "fit view"),
)
