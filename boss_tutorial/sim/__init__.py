"""Small closed-loop worlds that run the planners for demos and experiments.

:mod:`.unknown_terrain`: a robot crossing terrain it discovers with a short-range sensor,
replanning with D* Lite, AD* or A* from scratch (Koenig & Likhachev's experiment).
"""
