# tangent::live — live mode's perception side: box tracking into constraint snapshots
# (tracker.cpp, constraints only) and one frame set through the scene pipeline and the tracker
# (live_perception.cpp). The filter side of live mode (snapshots, live box rows, stale
# perception) is in tangent::constraints, which a control process links without this library,
# OpenCV or PCL.
tangent_add_library(live
  SOURCES src/tracker.cpp src/live_perception.cpp src/ingest.cpp
  PUBLIC tangent_constraints tangent_perception)
