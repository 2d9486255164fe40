#pragma once
// The robot side of live mode (constraints/README.md#the-robot-link): a robot process sends its
// joint state and the policy's joint velocity in one UDP datagram, the filter answers with the
// safe velocity and the step's status in one datagram. Fixed-size little-endian messages, POSIX
// sockets only: a control process links this with tangent::constraints and nothing else. Encoding,
// decoding and a client call allocate nothing after construction.

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tangent/constraints/atacom_filter.hpp"
#include "tangent/core/diagnostic.hpp"

namespace tangent::constraints {

inline constexpr char kRobotRequestMagic[4] = {'T', 'G', 'Q', '1'};
inline constexpr char kRobotReplyMagic[4] = {'T', 'G', 'A', '1'};
inline constexpr int kRobotLinkMaxDof = 32;

// robot → filter: q (rad) measured at state_time_s, the policy's joint velocity (rad/s) issued at
// action_time_s, both on the filter's clock
struct RobotRequest {
  std::uint64_t sequence = 0;
  double state_time_s = 0;
  double action_time_s = 0;
  Eigen::VectorXd q, dq_policy;
};

// filter → robot: the step for the request with the same sequence
struct RobotReply {
  std::uint64_t sequence = 0;
  FilterStatus status = FilterStatus::kInvalid;
  int stale_inputs = 0;
  double k_max = 0;
  int k_max_row = -1;
  double perception_age_s = 0;
  double filter_time_s = 0;  // now_s of the step
  Eigen::VectorXd dq_safe;   // rad/s
  TouchingRows touching;
};

std::size_t requestBytes(int dof);  // 32 + 16 dof
std::size_t replyBytes(int dof);    // 48 + 8 dof + 16 * TouchingRows::kCapacity + 4

// Into `out` (requestBytes / replyBytes long, sized by the caller). Nothing is checked here.
void encodeRequest(const RobotRequest& request, std::uint8_t* out);
void encodeReply(const RobotReply& reply, std::uint8_t* out);
// From a datagram: false (and *why set, when given) unless it is exactly one well-formed message
// for `dof` joints. Non-finite numbers are not refused here: the filter answers them with
// `invalid`, so that the robot learns why it got zero. `out`'s vectors must have dof entries.
bool decodeRequest(const std::uint8_t* data, std::size_t size, int dof, RobotRequest* out, const char** why = nullptr);
bool decodeReply(const std::uint8_t* data, std::size_t size, int dof, RobotReply* out, const char** why = nullptr);

// The filter's side: a bound UDP socket that answers requests with `step`.
class RobotLinkServer {
 public:
  // "udp://HOST:PORT" (PORT 0: any free port, see port())
  static Result<RobotLinkServer> bind(const std::string& address, int dof);
  RobotLinkServer(RobotLinkServer&& other) noexcept;
  RobotLinkServer& operator=(RobotLinkServer&&) = delete;
  ~RobotLinkServer();
  int port() const { return port_; }

  // Waits up to timeout_s for one request and answers it with reply = step(request). Returns
  // false on timeout. A datagram that is not a request for this dof is counted and not answered.
  template <typename Step>
  bool serveOne(double timeout_s, Step&& step) {
    if (!receive(timeout_s)) return false;
    step(request_, reply_);
    reply_.sequence = request_.sequence;
    answer();
    return true;
  }
  long served() const { return served_; }
  long malformed() const { return malformed_; }

 private:
  RobotLinkServer() = default;
  bool receive(double timeout_s);
  void answer();
  int fd_ = -1, port_ = 0, dof_ = 0;
  std::vector<std::uint8_t> in_, out_;
  RobotRequest request_;
  RobotReply reply_;
  unsigned char peer_[128] = {};  // sockaddr_storage of the last sender
  unsigned peer_len_ = 0;
  long served_ = 0, malformed_ = 0;
};

// The robot's side: one request, one reply, with a timeout (the robot must then act on its own:
// stop). Replies to older requests (a late datagram) are skipped.
class RobotLinkClient {
 public:
  static Result<RobotLinkClient> connect(const std::string& address, int dof);
  RobotLinkClient(RobotLinkClient&& other) noexcept;
  RobotLinkClient& operator=(RobotLinkClient&&) = delete;
  ~RobotLinkClient();
  // false on timeout, a socket error or a malformed reply (the robot must then stop on its own);
  // reply->dq_safe must have dof entries
  bool call(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq_policy,
            double state_time_s, double action_time_s, double timeout_s, RobotReply* reply);

 private:
  RobotLinkClient() = default;
  int fd_ = -1, dof_ = 0;
  std::uint64_t sequence_ = 0;
  RobotRequest request_;
  std::vector<std::uint8_t> out_, in_;
};

}  // namespace tangent::constraints
