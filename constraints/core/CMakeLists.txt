# tangent::core — what every library shares and nothing robot-, camera- or filter-specific:
# errors as data (Diagnostic, Result<T> with file:line:column:key), the YAML reader and writer
# with the format/version header check, atomic file writes, and the worker pool. It lives in
# constraints/ because constraints is the root of the dependency graph; calib links only this
# target, never tangent::constraints.
tangent_add_library(core
  SOURCES src/diagnostic.cpp src/yaml_reader.cpp src/yaml_writer.cpp src/parallel_for.cpp
  PUBLIC Eigen3::Eigen yaml-cpp Threads::Threads)
