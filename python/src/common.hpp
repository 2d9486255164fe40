#pragma once
// Shared by the binding files: errors as Python exceptions, and numpy arguments checked once at
// the boundary (dtype, shape, layout, finiteness) and then read in place.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>

#include "tangent/core/diagnostic.hpp"

namespace tangent::python {

namespace py = pybind11;

// Thrown by the bindings; becomes tangent.Error (a ValueError) whose message is the diagnostics,
// one per line ("FILE:LINE:COLUMN: key: what"), and whose .diagnostics lists them as
// (file, line, column, key, message) tuples.
struct Error {
  Diagnostics diagnostics;
};
[[noreturn]] void raise(const Diagnostics& diagnostics);
[[noreturn]] void raise(const std::string& message);

// The value of a Result, or tangent.Error with its diagnostics.
template <class T>
T take(Result<T> result) {
  if (!result) raise(result.errors());
  return std::move(result).value();
}

// A float64 vector argument read in place: a 1-D C-contiguous float64 numpy array (no copy), or a
// list/tuple of numbers (converted). Anything else raises with `name` in the message: TypeError for
// another dtype ("q: expected float64, got int64"), ValueError for a shape, a layout or (unless
// allow_nonfinite) a NaN/Inf. n < 0: any length.
class VectorArg {
 public:
  VectorArg(const py::handle& object, const char* name, Eigen::Index n, bool allow_nonfinite = false);
  Eigen::Map<const Eigen::VectorXd> map() const { return {data_, size_}; }
  Eigen::Index size() const { return size_; }

 private:
  py::array array_;  // keeps a converted list alive
  const double* data_ = nullptr;
  Eigen::Index size_ = 0;
};

// A float64 matrix argument read in place: a 2-D C-contiguous float64 array of rows x cols (< 0:
// any). The map is row-major.
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
class MatrixArg {
 public:
  MatrixArg(const py::handle& object, const char* name, Eigen::Index rows, Eigen::Index cols,
            bool allow_nonfinite = false);
  Eigen::Map<const RowMajorMatrix> map() const { return {data_, rows_, cols_}; }
  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return cols_; }

 private:
  py::array array_;
  const double* data_ = nullptr;
  Eigen::Index rows_ = 0, cols_ = 0;
};

// A writable output vector: `out` when given (1-D C-contiguous writable float64 of length n), else
// a new array.
py::array_t<double> outputVector(const py::object& out, const char* name, Eigen::Index n);

// 4x4 homogeneous transform <-> Isometry3d (the bottom row must be 0 0 0 1 and the rotation
// orthonormal within 1e-6)
Eigen::Isometry3d isometryArg(const py::handle& object, const char* name);
py::array_t<double> toArray(const Eigen::Isometry3d& T);
Eigen::Vector3d vector3Arg(const py::handle& object, const char* name);
Eigen::Matrix3d rotationArg(const py::handle& object, const char* name);

void bindRobot(py::module_& m);
void bindConstraintSet(py::module_& m);
void bindFilter(py::module_& m);
void bindPerception(py::module_& m);

}  // namespace tangent::python
