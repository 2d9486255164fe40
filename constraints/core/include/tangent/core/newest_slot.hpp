#pragma once
// A one-slot mailbox that keeps only the newest value: put() replaces a value nobody has taken
// yet (and counts it as skipped), take() waits for one. Live mode's frame sets go from the camera
// or ingest thread to the perception thread through it, so that perception always works on the
// newest frame set and never on a growing queue. Unlike TripleBuffer it blocks (a mutex and a
// condition variable): it is for the perception side, never the control loop.

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>

namespace tangent {

template <typename T>
class NewestSlot {
 public:
  void put(T&& value) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (value_) ++skipped_;
    value_ = std::move(value);
    ++put_;
    ready_.notify_one();
  }
  // after close(), take() returns what is left and then nullopt at once
  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    ready_.notify_all();
  }
  // the waiting value; nullopt once closed and empty, or when timeout_s passed without one
  std::optional<T> take(double timeout_s = 1e9) {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return value_.has_value() || closed_; });
    std::optional<T> out = std::move(value_);
    value_.reset();
    return out;
  }
  long skipped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return skipped_;
  }
  long put_count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return put_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::optional<T> value_;
  bool closed_ = false;
  long skipped_ = 0, put_ = 0;
};

}  // namespace tangent
