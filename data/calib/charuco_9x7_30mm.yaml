format: tangent/board
version: 1
type: charuco
squares: [9, 7]   # columns (x), rows (y)
square_size: 0.03   # m, edge of one chessboard square
marker_size: 0.022   # m, edge of one ArUco marker
dictionary: DICT_5X5_100
# inner corners: 8 x 6; board frame: origin at the outer top-left square corner, x right, y down
# `tangent calib board --type charuco --squares 9x7 --square-size 0.03 --marker-size 0.022 -o board.png`
# draws it (1100 x 900 px at 100 px per square; print at 84.67 dpi for true scale, A4 landscape)
