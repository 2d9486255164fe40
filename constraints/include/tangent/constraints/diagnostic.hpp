#pragma once
// Errors from readers and validators: a value, never an exception across the library boundary.
// Every problem names the file, the 1-based line and column (0 = unknown) and the key path
// (e.g. "boxes[2].rotation"), so a user can jump to it; tests pin both.

#include <optional>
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

// Either a value or at least one diagnostic. Readers collect every problem they can find in one
// pass instead of stopping at the first, so `tangent validate` lists them all.
template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit on purpose
  Result(Diagnostics errors) : errors_(std::move(errors)) {}  // NOLINT

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  const T& value() const& { return *value_; }
  T& value() & { return *value_; }
  T&& value() && { return std::move(*value_); }
  const T& operator*() const { return *value_; }
  const T* operator->() const { return &*value_; }
  const Diagnostics& errors() const { return errors_; }
  // all diagnostics, one per line
  std::string message() const;

 private:
  std::optional<T> value_;
  Diagnostics errors_;
};

std::string joinDiagnostics(const Diagnostics& diagnostics);

template <class T>
std::string Result<T>::message() const {
  return joinDiagnostics(errors_);
}

}  // namespace tangent
