#pragma once
// The one worker pool of the project: the scene pipeline's views and the sphere fitter's links.

#include <cstddef>
#include <functional>

namespace tangent {

// task(i) for every i in [0, count), on up to `threads` threads (0: one per core), the calling
// thread included. Tasks write only their own outputs, so the result does not depend on the
// thread count or on which thread ran what. The first exception a task throws is rethrown here,
// after every thread has finished, and no new task starts after it; a thread that cannot be
// started leaves its share to the others.
void parallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& task);

}  // namespace tangent
