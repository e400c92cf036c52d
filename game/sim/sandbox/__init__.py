"""The sandbox's simulation (no pygame): bodies to play with and strands on them.

- :mod:`.keyframes`: looping or one-shot keyframed motions for kinematic bodies;
- :mod:`.bodies`: the body kinds (head, box, pendulum, track) as frozen specs,
  and their pymunk bodies, shapes and joints;
- :mod:`.strand`: a stroke on or near a body's outline becomes a strand (fit,
  clamp at the stroke's starting tangent, stable rest rod);
- :mod:`.strand_bank`: every strand's dynamics, batched by number of arcs, with
  clamps read from their bodies in bulk, two-way reactions and sleeping;
- :mod:`.drag`: the mouse pivot that drags and throws bodies;
- :mod:`.sandbox`: the running scene, stepped by per-tick input;
- :mod:`.scene_file`: the versioned JSON scene format, saved atomically;
- :mod:`.hairdo`: synthetic hair strokes around a head (demo, tests, benchmark).
"""
