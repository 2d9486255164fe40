#pragma once
// Errors from readers and validators: a value, never an exception across the library boundary.
// Every problem names the file, the 1-based line and column (0 = unknown) and the key path
// (e.g. "boxes[2].rotation"), so a user can jump to it; tests pin both.

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tangent {

struct Diagnostic {
  std::string file;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based; 0 when unknown
  std::string key;  // dotted key path, empty for the whole document
  std::string message;

  // "FILE:LINE:COLUMN: key.path: what is wrong"
  std::string str() const;
};

using Diagnostics = std::vector<Diagnostic>;

std::string joinDiagnostics(const Diagnostics& diagnostics);

// Thrown by Result<T>::value() (and * and ->) on a Result that holds errors: reading a value
// that is not there is a programming error, but never undefined behaviour. what() lists the
// diagnostics.
class BadResultAccess : public std::logic_error {
 public:
  explicit BadResultAccess(const Diagnostics& errors)
      : std::logic_error("tangent::Result has no value: " + joinDiagnostics(errors)) {}
};

// Either a value or at least one diagnostic. Readers collect every problem they can find in one
// pass instead of stopping at the first, so `tangent validate` lists them all.
template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit on purpose
  Result(Diagnostics errors) : errors_(std::move(errors)) {  // NOLINT
    if (errors_.empty()) errors_.push_back({"", 0, 0, "", "error without a diagnostic"});
  }
  Result(Diagnostic error) : errors_{std::move(error)} {}  // NOLINT

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  // the value; throws BadResultAccess when there is none
  const T& value() const& { return checked(), *value_; }
  T& value() & { return checked(), *value_; }
  T&& value() && { return checked(), std::move(*value_); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }
  // empty when ok()
  const Diagnostics& errors() const { return errors_; }
  // the first diagnostic; only valid when !ok()
  const Diagnostic& error() const { return errors_.front(); }
  // all diagnostics, one per line
  std::string message() const;

 private:
  void checked() const {
    if (!value_) throw BadResultAccess(errors_);
  }
  std::optional<T> value_;
  Diagnostics errors_;
};

template <class T>
std::string Result<T>::message() const {
  return joinDiagnostics(errors_);
}

}  // namespace tangent
