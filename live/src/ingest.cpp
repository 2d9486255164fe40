#include "tangent/live/ingest.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/LU>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

namespace tangent::live {
namespace {

Diagnostics error(const std::string& message) { return Diagnostics{{"", 0, 0, "", message}}; }

// little-endian reads with the offset kept for messages
class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::size_t at() const { return at_; }
  std::size_t left() const { return size_ - at_; }
  bool bytes(std::size_t n, const std::uint8_t** out) {
    if (n > left()) return false;
    *out = data_ + at_;
    at_ += n;
    return true;
  }
  template <typename T>
  bool read(T* out) {
    const std::uint8_t* p = nullptr;
    if (!bytes(sizeof(T), &p)) return false;
    std::memcpy(out, p, sizeof(T));  // x86-64 and aarch64 are little-endian, as the message is
    return true;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_, at_ = 0;
};

template <typename T>
void put(std::vector<std::uint8_t>* out, T value) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
  out->insert(out->end(), p, p + sizeof(T));
}

std::string at(std::size_t offset) { return " at byte " + std::to_string(offset); }

}  // namespace

Result<std::uint32_t> decodeHeader(const std::uint8_t* header, std::size_t max_payload_bytes) {
  if (std::memcmp(header, kIngestMagic, 4) != 0) return error("not an ingest message: the magic is not TGI1");
  std::uint32_t length = 0;
  std::memcpy(&length, header + 4, 4);
  if (length > max_payload_bytes)
    return error("payload of " + std::to_string(length) + " bytes is over the limit of " + std::to_string(max_payload_bytes));
  return length;
}

Result<FrameSet> decodeFrameSet(const std::uint8_t* payload, std::size_t size, const perception::SceneDescription& scene) {
  Reader r(payload, size);
  FrameSet set;
  std::uint64_t sequence = 0;
  std::uint32_t count = 0;
  if (!r.read(&sequence) || !r.read(&count)) return error("payload of " + std::to_string(size) + " bytes is too short for its sequence and camera count");
  if (count < 1 || count > static_cast<std::uint32_t>(kIngestMaxCameras))
    return error("camera count " + std::to_string(count) + at(8) + " is not in 1.." + std::to_string(kIngestMaxCameras));
  set.sequence = static_cast<long long>(sequence & 0x7fffffffffffffffull);
  for (std::uint32_t c = 0; c < count; ++c) {
    const std::size_t start = r.at();
    const std::string who = "camera block " + std::to_string(c) + at(start);
    std::uint32_t index = 0, width = 0, height = 0;
    std::uint8_t depth_type = 0, mask_type = 0, flags = 0, reserved = 0;
    double stamp = 0, scale = 0;
    if (!r.read(&index) || !r.read(&stamp) || !r.read(&width) || !r.read(&height) || !r.read(&depth_type) ||
        !r.read(&mask_type) || !r.read(&flags) || !r.read(&reserved) || !r.read(&scale))
      return error(who + ": the payload ends inside its fixed fields");
    if (index >= scene.cameras.size())
      return error(who + ": camera index " + std::to_string(index) + " is not one of the scene's " +
                   std::to_string(scene.cameras.size()) + " cameras");
    const auto& camera = scene.cameras[index];
    if (!std::isfinite(stamp)) return error(who + ": capture time is not finite");
    if (static_cast<int>(width) != camera.model.width || static_cast<int>(height) != camera.model.height)
      return error(who + ": image " + std::to_string(width) + "x" + std::to_string(height) + " is not camera " +
                   camera.model.name + "'s " + std::to_string(camera.model.width) + "x" + std::to_string(camera.model.height));
    if (depth_type != 1 && depth_type != 2) return error(who + ": depth type " + std::to_string(depth_type) + " is not 1 (uint16) or 2 (float32)");
    if (mask_type != 1 && mask_type != 2) return error(who + ": mask type " + std::to_string(mask_type) + " is not 1 (uint8) or 2 (uint16)");
    if (flags & ~3u) return error(who + ": unknown flag bits " + std::to_string(flags & ~3u));
    if (reserved != 0) return error(who + ": reserved byte is " + std::to_string(reserved) + ", not 0");
    if (!std::isfinite(scale) || scale < 0) return error(who + ": depth scale is not finite and >= 0");
    if (scale == 0) scale = camera.depth_scale_m;
    CameraFrame frame;
    frame.stamp_s = stamp;
    if (flags & 1u) {
      Eigen::Matrix4d T;
      for (int i = 0; i < 16; ++i)
        if (!r.read(&T(i / 4, i % 4))) return error(who + ": the payload ends inside its pose");
      const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
      if (!T.allFinite() || (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9 ||
          (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || !(R.determinant() > 0))
        return error(who + ": T_base_camera is not a rigid transform");
      Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
      iso.matrix() = T;
      frame.T_base_camera = iso;
    }
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    const std::uint8_t* depth = nullptr;
    const std::uint8_t* mask = nullptr;
    const std::uint8_t* rgb = nullptr;
    if (!r.bytes(pixels * (depth_type == 1 ? 2 : 4), &depth)) return error(who + ": the payload ends inside its depth image");
    if (!r.bytes(pixels * (mask_type == 1 ? 1 : 2), &mask)) return error(who + ": the payload ends inside its mask");
    if ((flags & 2u) && !r.bytes(pixels * 3, &rgb)) return error(who + ": the payload ends inside its colour image");
    perception::View& view = frame.view;
    view.camera_index = index;
    view.frame = "live";
    view.depth.width = view.mask.width = static_cast<int>(width);
    view.depth.height = view.mask.height = static_cast<int>(height);
    view.depth.depth_m.resize(pixels);
    view.mask.ids.resize(pixels);
    for (std::size_t i = 0; i < pixels; ++i) {
      float z = 0;
      if (depth_type == 1) {
        std::uint16_t v = 0;
        std::memcpy(&v, depth + 2 * i, 2);
        z = static_cast<float>(v * scale);
      } else {
        std::memcpy(&z, depth + 4 * i, 4);
      }
      // REP 118: NaN is no measurement; so are -inf..0, +inf and a uint16 x scale beyond float
      if (!(std::isfinite(z) && z > 0)) z = 0;
      view.depth.depth_m[i] = z;
      if (mask_type == 1) {
        view.mask.ids[i] = mask[i];
      } else {
        std::uint16_t v = 0;
        std::memcpy(&v, mask + 2 * i, 2);
        view.mask.ids[i] = v;
      }
    }
    if (rgb) view.rgb = perception::RgbImage{static_cast<int>(width), static_cast<int>(height), std::vector<std::uint8_t>(rgb, rgb + pixels * 3)};
    set.cameras.push_back(std::move(frame));
  }
  if (r.left() != 0) return error(std::to_string(r.left()) + " bytes after the last camera block" + at(r.at()));
  return set;
}

std::vector<std::uint8_t> encodeFrameSet(const FrameSet& frames, double uint16_depth_scale_m) {
  std::vector<std::uint8_t> out(kIngestMagic, kIngestMagic + 4);
  put<std::uint32_t>(&out, 0);  // the length, filled in below
  put<std::uint64_t>(&out, static_cast<std::uint64_t>(frames.sequence));
  put<std::uint32_t>(&out, static_cast<std::uint32_t>(frames.cameras.size()));
  for (const auto& c : frames.cameras) {
    const auto& v = c.view;
    const bool wide_ids = std::any_of(v.mask.ids.begin(), v.mask.ids.end(), [](std::uint32_t id) { return id > 255; });
    put<std::uint32_t>(&out, static_cast<std::uint32_t>(v.camera_index));
    put<double>(&out, c.stamp_s);
    put<std::uint32_t>(&out, static_cast<std::uint32_t>(v.depth.width));
    put<std::uint32_t>(&out, static_cast<std::uint32_t>(v.depth.height));
    out.push_back(uint16_depth_scale_m > 0 ? 1 : 2);
    out.push_back(wide_ids ? 2 : 1);
    out.push_back(static_cast<std::uint8_t>((c.T_base_camera ? 1 : 0) | (v.rgb ? 2 : 0)));
    out.push_back(0);
    put<double>(&out, uint16_depth_scale_m > 0 ? uint16_depth_scale_m : 0.0);
    if (c.T_base_camera)
      for (int i = 0; i < 16; ++i) put<double>(&out, c.T_base_camera->matrix()(i / 4, i % 4));
    for (float z : v.depth.depth_m) {
      if (uint16_depth_scale_m > 0) {
        const double units = std::round(z / uint16_depth_scale_m);
        put<std::uint16_t>(&out, static_cast<std::uint16_t>(std::clamp(units, 0.0, 65535.0)));
      } else {
        put<float>(&out, z);
      }
    }
    for (std::uint32_t id : v.mask.ids) {
      if (wide_ids) put<std::uint16_t>(&out, static_cast<std::uint16_t>(std::min<std::uint32_t>(id, 65535)));
      else out.push_back(static_cast<std::uint8_t>(id));
    }
    if (v.rgb) out.insert(out.end(), v.rgb->rgb.begin(), v.rgb->rgb.end());
  }
  const auto length = static_cast<std::uint32_t>(out.size() - kIngestHeaderBytes);
  std::memcpy(out.data() + 4, &length, 4);
  return out;
}

// ---- the server

Result<IngestServer> IngestServer::listen(const std::string& address, std::size_t max_payload_bytes) {
  IngestServer s;
  s.address_ = address;
  s.max_payload_ = max_payload_bytes;
  auto system = [&](const std::string& what) { return error(address + ": " + what + ": " + std::strerror(errno)); };
  if (address.rfind("unix://", 0) == 0) {
    const std::string path = address.substr(7);
    sockaddr_un addr{};
    if (path.empty() || path.size() >= sizeof(addr.sun_path)) return error(address + ": a Unix socket path of 1.." + std::to_string(sizeof(addr.sun_path) - 1) + " characters");
    s.fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (s.fd_ < 0) return system("socket");
    addr.sun_family = AF_UNIX;
    std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
    ::unlink(path.c_str());
    if (::bind(s.fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return system("bind");
    s.unix_path_ = path;
  } else if (address.rfind("tcp://", 0) == 0) {
    const std::string rest = address.substr(6);
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos) return error(address + ": expected tcp://HOST:PORT");
    const std::string host = rest.substr(0, colon), port = rest.substr(colon + 1);
    addrinfo hints{}, *found = nullptr;
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_PASSIVE;
    if (const int rc = ::getaddrinfo(host.empty() ? nullptr : host.c_str(), port.c_str(), &hints, &found); rc != 0)
      return error(address + ": " + ::gai_strerror(rc));
    s.fd_ = ::socket(found->ai_family, found->ai_socktype | SOCK_CLOEXEC, found->ai_protocol);
    if (s.fd_ < 0) {
      ::freeaddrinfo(found);
      return system("socket");
    }
    const int one = 1;
    ::setsockopt(s.fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    const int bound = ::bind(s.fd_, found->ai_addr, found->ai_addrlen);
    ::freeaddrinfo(found);
    if (bound != 0) return system("bind");
    sockaddr_in actual{};
    socklen_t length = sizeof actual;
    ::getsockname(s.fd_, reinterpret_cast<sockaddr*>(&actual), &length);
    s.port_ = ntohs(actual.sin_port);
  } else {
    return error(address + ": the address must start with tcp:// or unix://");
  }
  if (::listen(s.fd_, 1) != 0) return system("listen");
  return s;
}

IngestServer::IngestServer(IngestServer&& other) noexcept
    : fd_(other.fd_), port_(other.port_), address_(std::move(other.address_)), unix_path_(std::move(other.unix_path_)),
      max_payload_(other.max_payload_), stop_(other.stop_.load()) {
  const IngestStats s = other.stats();
  counts_.connections = s.connections;
  counts_.messages = s.messages;
  counts_.refused = s.refused;
  counts_.cut_off = s.cut_off;
  counts_.closed_for_bad_header = s.closed_for_bad_header;
  counts_.bytes = s.bytes;
  other.fd_ = -1;
  other.unix_path_.clear();
}

IngestStats IngestServer::stats() const {
  IngestStats s;
  s.connections = counts_.connections.load(std::memory_order_relaxed);
  s.messages = counts_.messages.load(std::memory_order_relaxed);
  s.refused = counts_.refused.load(std::memory_order_relaxed);
  s.cut_off = counts_.cut_off.load(std::memory_order_relaxed);
  s.closed_for_bad_header = counts_.closed_for_bad_header.load(std::memory_order_relaxed);
  s.bytes = counts_.bytes.load(std::memory_order_relaxed);
  return s;
}

IngestServer::~IngestServer() {
  if (fd_ >= 0) ::close(fd_);
  if (!unix_path_.empty()) ::unlink(unix_path_.c_str());
}

void IngestServer::run(const perception::SceneDescription& scene, const std::function<void(FrameSet&&)>& sink,
                       const std::function<void(const std::string&)>& log) {
  constexpr int kPollMs = 50;  // how soon stop() is noticed
  std::vector<std::uint8_t> payload;
  while (!stop_.load()) {
    pollfd listening{fd_, POLLIN, 0};
    if (::poll(&listening, 1, kPollMs) <= 0) continue;
    const int client = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (client < 0) continue;
    ++counts_.connections;
    std::uint8_t header[kIngestHeaderBytes];
    std::size_t have = 0, need = kIngestHeaderBytes;
    bool in_payload = false;
    while (!stop_.load()) {
      pollfd p{client, POLLIN, 0};
      if (::poll(&p, 1, kPollMs) <= 0) continue;
      std::uint8_t* into = in_payload ? payload.data() : header;
      const ssize_t got = ::recv(client, into + have, need - have, 0);
      if (got <= 0) {
        if (got < 0 && (errno == EINTR || errno == EAGAIN)) continue;
        if (have > 0 || in_payload) {
          ++counts_.cut_off;
          log("ingest: the sender disconnected in the middle of a message (" + std::to_string(have) + " of " +
              std::to_string(need) + (in_payload ? " payload" : " header") + " bytes); dropped");
        }
        break;
      }
      counts_.bytes += got;
      have += static_cast<std::size_t>(got);
      if (have < need) continue;
      if (!in_payload) {
        auto length = decodeHeader(header, max_payload_);
        if (!length) {
          ++counts_.closed_for_bad_header;
          log("ingest: " + length.message() + "; closing the connection");
          break;
        }
        payload.resize(*length);
        in_payload = true;
        have = 0;
        need = *length;
        if (need > 0) continue;
      }
      auto decoded = decodeFrameSet(payload.data(), payload.size(), scene);
      if (decoded) {
        ++counts_.messages;
        sink(std::move(decoded).value());
      } else {
        ++counts_.refused;
        log("ingest: message refused: " + decoded.message());
      }
      in_payload = false;
      have = 0;
      need = kIngestHeaderBytes;
    }
    ::close(client);
  }
}

}  // namespace tangent::live
