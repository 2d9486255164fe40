// The robot link's decoders (constraints/robot_link.hpp) on any datagram, for a 7-joint robot:
// whatever decodes as a request or a reply must encode back to the same bytes.
#include <cstdlib>
#include <cstring>
#include <vector>

#include "tangent/constraints/robot_link.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tangent::constraints;
  constexpr int kDof = 7;
  RobotRequest request;
  request.q.setZero(kDof);
  request.dq_policy.setZero(kDof);
  const char* why = nullptr;
  if (decodeRequest(data, size, kDof, &request, &why)) {
    std::vector<std::uint8_t> again(requestBytes(kDof));
    encodeRequest(request, again.data());
    if (std::memcmp(again.data(), data, size) != 0) std::abort();
  } else if (!why) {
    std::abort();  // a refusal always says why
  }
  RobotReply reply;
  reply.dq_safe.setZero(kDof);
  why = nullptr;
  if (decodeReply(data, size, kDof, &reply, &why)) {
    // reserved bytes and the rows past the count are not carried: compare what a reply says
    std::vector<std::uint8_t> again(replyBytes(kDof));
    encodeReply(reply, again.data());
    RobotReply back;
    back.dq_safe.setZero(kDof);
    if (!decodeReply(again.data(), again.size(), kDof, &back)) std::abort();
    auto bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
    bool same = back.sequence == reply.sequence && back.status == reply.status && back.stale_inputs == reply.stale_inputs &&
                back.k_max_row == reply.k_max_row && bits(back.k_max, reply.k_max) &&
                bits(back.perception_age_s, reply.perception_age_s) && bits(back.filter_time_s, reply.filter_time_s) &&
                back.touching.count == reply.touching.count &&
                std::memcmp(back.dq_safe.data(), reply.dq_safe.data(), sizeof(double) * kDof) == 0;
    for (int i = 0; same && i < reply.touching.count; ++i)
      same = back.touching.row[i] == reply.touching.row[i] && bits(back.touching.k[i], reply.touching.k[i]);
    if (!same) std::abort();
  } else if (!why) {
    std::abort();
  }
  return 0;
}
