format: tangent/board
version: 1
# two problems: both are reported, one line each
type: hexagons
squares: [9, 7]
square_size: nan
