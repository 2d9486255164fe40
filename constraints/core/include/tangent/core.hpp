#pragma once
// tangent::core, what every Tangent library shares: errors as data (Diagnostic, Result<T>) and the
// worker pool. The YAML reader/writer (tangent/core/yaml_reader.hpp, yaml_writer.hpp) is for
// implementing readers and is left out here, so this header does not pull in yaml-cpp.
#include "tangent/core/diagnostic.hpp"
#include "tangent/core/parallel_for.hpp"
