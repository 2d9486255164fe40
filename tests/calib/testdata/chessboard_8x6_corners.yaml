format: tangent/board
version: 1
type: chessboard
squares: [9, 7]   # 8 x 6 inner corners: the same board when turned by 180 degrees
square_size: 0.03
