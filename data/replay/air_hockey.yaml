# The air hockey example: the rows come from data/filters/air_hockey_iiwa14.yaml; the scene has
# no obstacles of its own.
format: tangent/constraints
version: 1
frame: base
margin: 0.0
