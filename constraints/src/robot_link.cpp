#include "tangent/constraints/robot_link.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace tangent::constraints {
namespace {

template <typename T>
void put(std::uint8_t*& p, T v) {
  std::memcpy(p, &v, sizeof(T));  // the message is little-endian, as x86-64 and aarch64 are
  p += sizeof(T);
}
template <typename T>
T get(const std::uint8_t*& p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  p += sizeof(T);
  return v;
}

Diagnostics error(const std::string& message) { return Diagnostics{{"", 0, 0, "", message}}; }

// "udp://HOST:PORT" → an IPv4 address; empty string on success, else why not
std::string resolve(const std::string& address, bool passive, sockaddr_storage* out, socklen_t* length) {
  if (address.rfind("udp://", 0) != 0) return "the address must start with udp://";
  const std::string rest = address.substr(6);
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos) return "expected udp://HOST:PORT";
  const std::string host = rest.substr(0, colon), port = rest.substr(colon + 1);
  addrinfo hints{}, *found = nullptr;
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_flags = passive ? AI_PASSIVE : 0;
  if (const int rc = ::getaddrinfo(host.empty() ? nullptr : host.c_str(), port.c_str(), &hints, &found); rc != 0)
    return ::gai_strerror(rc);
  std::memcpy(out, found->ai_addr, found->ai_addrlen);
  *length = found->ai_addrlen;
  ::freeaddrinfo(found);
  return "";
}

bool waitReadable(int fd, double timeout_s) {
  pollfd p{fd, POLLIN, 0};
  const int ms = timeout_s <= 0 ? 0 : static_cast<int>(std::ceil(timeout_s * 1e3));
  return ::poll(&p, 1, ms) > 0 && (p.revents & POLLIN);
}

}  // namespace

std::size_t requestBytes(int dof) { return 32 + 16 * static_cast<std::size_t>(dof); }
std::size_t replyBytes(int dof) { return 48 + 8 * static_cast<std::size_t>(dof) + 16 * TouchingRows::kCapacity + 4; }

void encodeRequest(const RobotRequest& r, std::uint8_t* out) {
  std::uint8_t* p = out;
  std::memcpy(p, kRobotRequestMagic, 4);
  p += 4;
  put<std::uint32_t>(p, static_cast<std::uint32_t>(r.q.size()));
  put<std::uint64_t>(p, r.sequence);
  put<double>(p, r.state_time_s);
  put<double>(p, r.action_time_s);
  for (Eigen::Index j = 0; j < r.q.size(); ++j) put<double>(p, r.q[j]);
  for (Eigen::Index j = 0; j < r.dq_policy.size(); ++j) put<double>(p, r.dq_policy[j]);
}

void encodeReply(const RobotReply& r, std::uint8_t* out) {
  std::uint8_t* p = out;
  std::memcpy(p, kRobotReplyMagic, 4);
  p += 4;
  put<std::uint32_t>(p, static_cast<std::uint32_t>(r.dq_safe.size()));
  put<std::uint64_t>(p, r.sequence);
  put<std::uint8_t>(p, static_cast<std::uint8_t>(r.status));
  put<std::uint8_t>(p, static_cast<std::uint8_t>(r.stale_inputs));
  put<std::uint8_t>(p, static_cast<std::uint8_t>(r.touching.count));
  put<std::uint8_t>(p, 0);
  put<std::int32_t>(p, r.k_max_row);
  put<double>(p, r.k_max);
  put<double>(p, r.perception_age_s);
  put<double>(p, r.filter_time_s);
  for (Eigen::Index j = 0; j < r.dq_safe.size(); ++j) put<double>(p, r.dq_safe[j]);
  for (int i = 0; i < TouchingRows::kCapacity; ++i) {
    put<std::int32_t>(p, i < r.touching.count ? r.touching.row[i] : -1);
    put<std::int32_t>(p, 0);
    put<double>(p, i < r.touching.count ? r.touching.k[i] : 0.0);
  }
  put<std::int32_t>(p, 0);  // reserved
}

bool decodeRequest(const std::uint8_t* data, std::size_t size, int dof, RobotRequest* out, const char** why) {
  auto fail = [&](const char* reason) {
    if (why) *why = reason;
    return false;
  };
  if (size != requestBytes(dof)) return fail("wrong size for a request of this robot");
  if (std::memcmp(data, kRobotRequestMagic, 4) != 0) return fail("not a request: the magic is not TGQ1");
  const std::uint8_t* p = data + 4;
  if (get<std::uint32_t>(p) != static_cast<std::uint32_t>(dof)) return fail("joint count is not the robot's");
  out->sequence = get<std::uint64_t>(p);
  out->state_time_s = get<double>(p);
  out->action_time_s = get<double>(p);
  for (int j = 0; j < dof; ++j) out->q[j] = get<double>(p);
  for (int j = 0; j < dof; ++j) out->dq_policy[j] = get<double>(p);
  return true;
}

bool decodeReply(const std::uint8_t* data, std::size_t size, int dof, RobotReply* out, const char** why) {
  auto fail = [&](const char* reason) {
    if (why) *why = reason;
    return false;
  };
  if (size != replyBytes(dof)) return fail("wrong size for a reply of this robot");
  if (std::memcmp(data, kRobotReplyMagic, 4) != 0) return fail("not a reply: the magic is not TGA1");
  const std::uint8_t* p = data + 4;
  if (get<std::uint32_t>(p) != static_cast<std::uint32_t>(dof)) return fail("joint count is not the robot's");
  out->sequence = get<std::uint64_t>(p);
  const auto status = get<std::uint8_t>(p);
  if (status > static_cast<std::uint8_t>(FilterStatus::kStale)) return fail("unknown status");
  out->status = static_cast<FilterStatus>(status);
  out->stale_inputs = get<std::uint8_t>(p);
  const int count = get<std::uint8_t>(p);
  if (count > TouchingRows::kCapacity) return fail("more touching rows than a reply holds");
  out->touching.count = count;
  p += 1;
  out->k_max_row = get<std::int32_t>(p);
  out->k_max = get<double>(p);
  out->perception_age_s = get<double>(p);
  out->filter_time_s = get<double>(p);
  for (int j = 0; j < dof; ++j) out->dq_safe[j] = get<double>(p);
  for (int i = 0; i < TouchingRows::kCapacity; ++i) {
    out->touching.row[i] = get<std::int32_t>(p);
    p += 4;
    out->touching.k[i] = get<double>(p);
  }
  return true;
}

// ---- server

Result<RobotLinkServer> RobotLinkServer::bind(const std::string& address, int dof) {
  if (dof < 1 || dof > kRobotLinkMaxDof) return error(address + ": a robot link needs 1.." + std::to_string(kRobotLinkMaxDof) + " joints");
  sockaddr_storage addr{};
  socklen_t length = 0;
  if (const std::string why = resolve(address, true, &addr, &length); !why.empty()) return error(address + ": " + why);
  RobotLinkServer s;
  s.dof_ = dof;
  s.fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (s.fd_ < 0) return error(address + ": socket: " + std::strerror(errno));
  if (::bind(s.fd_, reinterpret_cast<sockaddr*>(&addr), length) != 0) return error(address + ": bind: " + std::strerror(errno));
  sockaddr_in actual{};
  socklen_t actual_length = sizeof actual;
  ::getsockname(s.fd_, reinterpret_cast<sockaddr*>(&actual), &actual_length);
  s.port_ = ntohs(actual.sin_port);
  s.in_.resize(requestBytes(kRobotLinkMaxDof) + 64);  // room to see that a datagram is too long
  s.out_.resize(replyBytes(dof));
  s.request_.q.setZero(dof);
  s.request_.dq_policy.setZero(dof);
  s.reply_.dq_safe.setZero(dof);
  return s;
}

RobotLinkServer::RobotLinkServer(RobotLinkServer&& o) noexcept
    : fd_(o.fd_), port_(o.port_), dof_(o.dof_), in_(std::move(o.in_)), out_(std::move(o.out_)), request_(std::move(o.request_)),
      reply_(std::move(o.reply_)), peer_len_(o.peer_len_), served_(o.served_), malformed_(o.malformed_) {
  std::memcpy(peer_, o.peer_, sizeof peer_);
  o.fd_ = -1;
}

RobotLinkServer::~RobotLinkServer() {
  if (fd_ >= 0) ::close(fd_);
}

bool RobotLinkServer::receive(double timeout_s) {
  for (;;) {
    if (!waitReadable(fd_, timeout_s)) return false;
    socklen_t length = sizeof peer_;
    const ssize_t got = ::recvfrom(fd_, in_.data(), in_.size(), 0, reinterpret_cast<sockaddr*>(peer_), &length);
    if (got < 0) return false;
    peer_len_ = length;
    if (decodeRequest(in_.data(), static_cast<std::size_t>(got), dof_, &request_)) return true;
    ++malformed_;  // not answered: a sender of junk learns nothing, a real client times out and stops
    timeout_s = 0;  // only what is already waiting
  }
}

void RobotLinkServer::answer() {
  encodeReply(reply_, out_.data());
  ::sendto(fd_, out_.data(), out_.size(), 0, reinterpret_cast<sockaddr*>(peer_), peer_len_);
  ++served_;
}

// ---- client

Result<RobotLinkClient> RobotLinkClient::connect(const std::string& address, int dof) {
  if (dof < 1 || dof > kRobotLinkMaxDof) return error(address + ": a robot link needs 1.." + std::to_string(kRobotLinkMaxDof) + " joints");
  sockaddr_storage addr{};
  socklen_t length = 0;
  if (const std::string why = resolve(address, false, &addr, &length); !why.empty()) return error(address + ": " + why);
  RobotLinkClient c;
  c.dof_ = dof;
  c.fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (c.fd_ < 0) return error(address + ": socket: " + std::strerror(errno));
  if (::connect(c.fd_, reinterpret_cast<sockaddr*>(&addr), length) != 0) return error(address + ": connect: " + std::strerror(errno));
  c.request_.q.setZero(dof);
  c.request_.dq_policy.setZero(dof);
  c.out_.resize(requestBytes(dof));
  c.in_.resize(replyBytes(dof) + 64);
  return c;
}

RobotLinkClient::RobotLinkClient(RobotLinkClient&& o) noexcept
    : fd_(o.fd_), dof_(o.dof_), sequence_(o.sequence_), request_(std::move(o.request_)), out_(std::move(o.out_)), in_(std::move(o.in_)) {
  o.fd_ = -1;
}

RobotLinkClient::~RobotLinkClient() {
  if (fd_ >= 0) ::close(fd_);
}

bool RobotLinkClient::call(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq_policy,
                           double state_time_s, double action_time_s, double timeout_s, RobotReply* reply) {
  if (q.size() != dof_ || dq_policy.size() != dof_ || reply->dq_safe.size() != dof_) return false;
  request_.sequence = ++sequence_;
  request_.state_time_s = state_time_s;
  request_.action_time_s = action_time_s;
  request_.q = q;
  request_.dq_policy = dq_policy;
  encodeRequest(request_, out_.data());
  if (::send(fd_, out_.data(), out_.size(), 0) != static_cast<ssize_t>(out_.size())) return false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (!waitReadable(fd_, left)) return false;
    const ssize_t got = ::recv(fd_, in_.data(), in_.size(), 0);
    if (got < 0) return false;
    std::uint64_t sequence = 0;
    if (static_cast<std::size_t>(got) >= 16) std::memcpy(&sequence, in_.data() + 8, 8);
    if (sequence != request_.sequence) continue;  // a late reply to an older request
    return decodeReply(in_.data(), static_cast<std::size_t>(got), dof_, reply);
  }
}

}  // namespace tangent::constraints
