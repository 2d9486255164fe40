// The extension module tangent._tangent; tangent/__init__.py re-exports it.
#include <cmath>
#include <cstring>

#include "common.hpp"

namespace tangent::python {

namespace {
py::object& errorType() {
  static py::object type;  // set once at import; the interpreter owns the class
  return type;
}

std::string dtypeName(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

// numpy's own equivalence test (a C call: the step's checks stay cheap); a byte-swapped float64 fails it
bool isFloat64(const py::array& a) { return py::array_t<double>::check_(a); }

// a list or tuple of numbers as a new float64 array; other objects are refused by the caller
py::array fromSequence(const py::handle& object, const char* name) {
  try {
    return py::array_t<double>(py::module_::import("numpy").attr("asarray")(object, "float64"));
  } catch (const py::error_already_set&) {
    throw py::type_error(std::string(name) + ": expected a float64 array or a list of numbers");
  }
}

py::array asArray(const py::handle& object, const char* name) {
  if (py::isinstance<py::array>(object)) return py::reinterpret_borrow<py::array>(object);
  if (py::isinstance<py::list>(object) || py::isinstance<py::tuple>(object)) return fromSequence(object, name);
  throw py::type_error(std::string(name) + ": expected a numpy float64 array, got " +
                       py::str(py::type::handle_of(object).attr("__name__")).cast<std::string>());
}

void checkDtype(const py::array& a, const char* name) {
  if (!isFloat64(a))
    throw py::type_error(std::string(name) + ": expected float64, got " + dtypeName(a) + " (use .astype(numpy.float64))");
}

void checkFinite(const double* data, py::ssize_t count, const char* name) {
  for (py::ssize_t i = 0; i < count; ++i)
    if (!std::isfinite(data[i]))
      throw py::value_error(std::string(name) + ": entry " + std::to_string(i) + " is " +
                            (std::isnan(data[i]) ? "NaN" : "infinite"));
}
}  // namespace

void raise(const Diagnostics& diagnostics) { throw Error{diagnostics}; }
void raise(const std::string& message) { throw Error{Diagnostics{{"", 0, 0, "", message}}}; }

VectorArg::VectorArg(const py::handle& object, const char* name, Eigen::Index n, bool allow_nonfinite)
    : array_(asArray(object, name)) {
  checkDtype(array_, name);
  if (array_.ndim() != 1)
    throw py::value_error(std::string(name) + ": expected a 1-D array, got " + std::to_string(array_.ndim()) + " dimensions");
  size_ = static_cast<Eigen::Index>(array_.shape(0));
  if (n >= 0 && size_ != n)
    throw py::value_error(std::string(name) + ": expected " + std::to_string(n) + " entries, got " + std::to_string(size_));
  if (size_ > 1 && array_.strides(0) != static_cast<py::ssize_t>(sizeof(double)))
    throw py::value_error(std::string(name) + ": array is not contiguous (use numpy.ascontiguousarray)");
  data_ = static_cast<const double*>(array_.data());
  if (!allow_nonfinite) checkFinite(data_, size_, name);
}

MatrixArg::MatrixArg(const py::handle& object, const char* name, Eigen::Index rows, Eigen::Index cols,
                     bool allow_nonfinite)
    : array_(asArray(object, name)) {
  checkDtype(array_, name);
  if (array_.ndim() != 2)
    throw py::value_error(std::string(name) + ": expected a 2-D array, got " + std::to_string(array_.ndim()) + " dimensions");
  rows_ = static_cast<Eigen::Index>(array_.shape(0));
  cols_ = static_cast<Eigen::Index>(array_.shape(1));
  if ((rows >= 0 && rows_ != rows) || (cols >= 0 && cols_ != cols))
    throw py::value_error(std::string(name) + ": expected shape (" + (rows >= 0 ? std::to_string(rows) : "N") + ", " +
                          (cols >= 0 ? std::to_string(cols) : "N") + "), got (" + std::to_string(rows_) + ", " +
                          std::to_string(cols_) + ")");
  if (!(array_.flags() & py::array::c_style))
    throw py::value_error(std::string(name) + ": array is not C-contiguous (use numpy.ascontiguousarray)");
  data_ = static_cast<const double*>(array_.data());
  if (!allow_nonfinite) checkFinite(data_, rows_ * cols_, name);
}

py::array_t<double> outputVector(const py::object& out, const char* name, Eigen::Index n) {
  if (out.is_none()) return py::array_t<double>(static_cast<py::ssize_t>(n));
  if (!py::isinstance<py::array>(out)) throw py::type_error(std::string(name) + ": expected a numpy float64 array");
  auto a = py::reinterpret_borrow<py::array>(out);
  checkDtype(a, name);
  if (a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(std::string(name) + ": expected a 1-D array of " + std::to_string(n) + " entries");
  if (n > 1 && a.strides(0) != static_cast<py::ssize_t>(sizeof(double)))
    throw py::value_error(std::string(name) + ": array is not contiguous");
  if (!a.writeable()) throw py::value_error(std::string(name) + ": array is read-only");
  return py::reinterpret_borrow<py::array_t<double>>(out);
}

Eigen::Isometry3d isometryArg(const py::handle& object, const char* name) {
  MatrixArg T(object, name, 4, 4);
  const auto M = T.map();
  if (std::abs(M(3, 0)) > 1e-9 || std::abs(M(3, 1)) > 1e-9 || std::abs(M(3, 2)) > 1e-9 || std::abs(M(3, 3) - 1) > 1e-9)
    throw py::value_error(std::string(name) + ": the bottom row of a transform must be 0 0 0 1");
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = M.topLeftCorner<3, 3>();
  out.translation() = M.topRightCorner<3, 1>();
  const double off = (out.linear().transpose() * out.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > 1e-6 || out.linear().determinant() < 0)
    throw py::value_error(std::string(name) + ": the rotation is not orthonormal with determinant +1");
  return out;
}

py::array_t<double> toArray(const Eigen::Isometry3d& T) {
  py::array_t<double> out({4, 4});
  Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(out.mutable_data()) = T.matrix();
  return out;
}

Eigen::Vector3d vector3Arg(const py::handle& object, const char* name) { return VectorArg(object, name, 3).map(); }

Eigen::Matrix3d rotationArg(const py::handle& object, const char* name) {
  MatrixArg R(object, name, 3, 3);
  Eigen::Matrix3d out = R.map();
  const double off = (out.transpose() * out - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > 1e-6 || out.determinant() < 0)
    throw py::value_error(std::string(name) + ": not a rotation (orthonormal, determinant +1)");
  return out;
}

}  // namespace tangent::python

PYBIND11_MODULE(_tangent, m) {
  using namespace tangent::python;
  m.doc() = "Tangent: an ATACOM safety filter for robot policies, its robot models and constraint sets, and "
            "the scene pipeline that turns camera views into constraints.";
  m.attr("__version__") = TANGENT_VERSION;

  errorType() = py::reinterpret_borrow<py::object>(
      PyErr_NewExceptionWithDoc("tangent.Error",
                                "A file or value Tangent refused. str() lists every problem, one per line "
                                "('FILE:LINE:COLUMN: key: what is wrong'); .diagnostics holds them as "
                                "(file, line, column, key, message) tuples.",
                                PyExc_ValueError, nullptr));
  m.attr("Error") = errorType();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      py::list diagnostics;
      for (const auto& d : e.diagnostics) diagnostics.append(py::make_tuple(d.file, d.line, d.column, d.key, d.message));
      py::object error = errorType()(py::str(tangent::joinDiagnostics(e.diagnostics)));
      error.attr("diagnostics") = diagnostics;
      PyErr_SetObject(errorType().ptr(), error.ptr());
    }
  });

  bindRobot(m);
  bindConstraintSet(m);
  bindFilter(m);
  bindPerception(m);
}
