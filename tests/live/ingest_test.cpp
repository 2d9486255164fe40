// ingest.hpp: the message round trip (every field, both depth and mask types), each rule of the
// message table refused with its offset, and the server on TCP and Unix sockets: good messages
// handed on, a refused one leaving the connection open, a sender cut off mid-message, a bad header
// closing the connection, and the next sender served.
#include "tangent/live/ingest.hpp"

#include <gtest/gtest.h>

#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <functional>
#include <mutex>
#include <thread>

#include "tangent/perception/images.hpp"

namespace tangent::live {
namespace {

const std::string kScene = std::string(TANGENT_SOURCE_DIR) + "/data/scenes/moving_box";

struct Fixture {
  perception::SceneDescription scene = perception::readSceneDescription(kScene).value();
  std::vector<perception::View> views = perception::loadViews(scene).value();
  // frame 0 of both cameras, the first with a pose, the second with colour
  FrameSet set() const {
    FrameSet f;
    f.sequence = 41;
    for (const auto& v : views) {
      if (v.frame != scene.frames[0]) continue;
      CameraFrame c{v, 3.25 + 0.001 * static_cast<double>(v.camera_index), std::nullopt};
      if (v.camera_index == 0) c.T_base_camera = scene.cameras[0].model.T_base_camera;
      if (v.camera_index != 1) c.view.rgb.reset();
      f.cameras.push_back(std::move(c));
    }
    return f;
  }
};

Result<FrameSet> decode(const std::vector<std::uint8_t>& message, const perception::SceneDescription& scene) {
  return decodeFrameSet(message.data() + kIngestHeaderBytes, message.size() - kIngestHeaderBytes, scene);
}

TEST(Ingest, EveryFieldSurvivesTheRoundTrip) {
  Fixture s;
  const FrameSet sent = s.set();
  ASSERT_EQ(sent.cameras.size(), 2u);
  ASSERT_TRUE(sent.cameras[1].view.rgb.has_value());
  const auto message = encodeFrameSet(sent);
  ASSERT_EQ(std::memcmp(message.data(), "TGI1", 4), 0);
  auto length = decodeHeader(message.data(), 1u << 30);
  ASSERT_TRUE(length.ok());
  EXPECT_EQ(*length, message.size() - 8);
  auto got = decode(message, s.scene);
  ASSERT_TRUE(got.ok()) << got.message();
  EXPECT_EQ(got->sequence, 41);
  ASSERT_EQ(got->cameras.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    const auto &a = sent.cameras[c], &b = got->cameras[c];
    EXPECT_EQ(b.view.camera_index, a.view.camera_index);
    EXPECT_EQ(b.stamp_s, a.stamp_s);
    EXPECT_EQ(b.view.depth.depth_m, a.view.depth.depth_m) << "float32 metres are exact";
    EXPECT_EQ(b.view.mask.ids, a.view.mask.ids);
    EXPECT_EQ(b.T_base_camera.has_value(), a.T_base_camera.has_value());
    if (a.T_base_camera) {
      EXPECT_EQ(b.T_base_camera->matrix(), a.T_base_camera->matrix());
    }
    EXPECT_EQ(b.view.rgb.has_value(), a.view.rgb.has_value());
    if (a.view.rgb) {
      EXPECT_EQ(b.view.rgb->rgb, a.view.rgb->rgb);
    }
  }
  // uint16 depth in millimetres and 16-bit ids
  FrameSet wide = sent;
  wide.cameras[0].view.mask.ids[7] = 300;
  auto got16 = decode(encodeFrameSet(wide, 0.001), s.scene);
  ASSERT_TRUE(got16.ok()) << got16.message();
  EXPECT_EQ(got16->cameras[0].view.mask.ids[7], 300u);
  double worst = 0;
  for (std::size_t i = 0; i < sent.cameras[0].view.depth.depth_m.size(); ++i)
    worst = std::max(worst, std::abs(double(got16->cameras[0].view.depth.depth_m[i]) - sent.cameras[0].view.depth.depth_m[i]));
  EXPECT_LE(worst, 0.0005 + 1e-6) << "rounded to the millimetre";
}

TEST(Ingest, InvalidDepthBecomesNoMeasurement) {
  Fixture s;
  FrameSet f = s.set();
  auto& depth = f.cameras[0].view.depth.depth_m;
  depth[0] = std::numeric_limits<float>::quiet_NaN();
  depth[1] = -0.5f;
  depth[2] = std::numeric_limits<float>::infinity();
  depth[3] = 0.75f;
  auto got = decode(encodeFrameSet(f), s.scene);
  ASSERT_TRUE(got.ok()) << got.message();
  const auto& d = got->cameras[0].view.depth.depth_m;
  EXPECT_EQ(d[0], 0.0f);
  EXPECT_EQ(d[1], 0.0f);
  EXPECT_EQ(d[2], 0.0f);
  EXPECT_EQ(d[3], 0.75f);
  // uint16 units times a scale beyond float's range are no measurement either (found by fuzz_ingest)
  auto message = encodeFrameSet(f, 0.001);
  const double huge = 1e300;
  std::memcpy(message.data() + 8 + 12 + 24, &huge, 8);  // camera block 0's depth scale
  auto wide = decode(message, s.scene);
  ASSERT_TRUE(wide.ok()) << wide.message();
  EXPECT_EQ(wide->cameras[0].view.depth.depth_m[3], 0.0f) << "750 units x 1e300 m";
}

// byte offsets of camera block 0 in a payload (after the 12 bytes of sequence and count)
constexpr std::size_t kBlock = 12, kIndex = kBlock, kStamp = kBlock + 4, kWidth = kBlock + 12, kDepthType = kBlock + 20,
                      kMaskType = kBlock + 21, kFlags = kBlock + 22, kReserved = kBlock + 23, kScale = kBlock + 24,
                      kPose = kBlock + 32;

TEST(Ingest, EveryRuleIsRefusedWithItsOffset) {
  Fixture s;
  const auto good = encodeFrameSet(s.set());
  struct Case {
    const char* what;
    std::function<void(std::vector<std::uint8_t>&)> spoil;  // on the payload
    std::string expected;
  };
  auto set32 = [](std::vector<std::uint8_t>& p, std::size_t at, std::uint32_t v) { std::memcpy(p.data() + at, &v, 4); };
  auto setf64 = [](std::vector<std::uint8_t>& p, std::size_t at, double v) { std::memcpy(p.data() + at, &v, 8); };
  const std::vector<Case> cases = {
      {"no cameras", [&](auto& p) { set32(p, 8, 0); }, "camera count 0 at byte 8 is not in 1..64"},
      {"too many cameras", [&](auto& p) { set32(p, 8, 65); }, "camera count 65 at byte 8 is not in 1..64"},
      {"unknown camera", [&](auto& p) { set32(p, kIndex, 2); }, "camera block 0 at byte 12: camera index 2 is not one of the scene's 2 cameras"},
      {"stamp NaN", [&](auto& p) { setf64(p, kStamp, std::nan("")); }, "camera block 0 at byte 12: capture time is not finite"},
      {"wrong width", [&](auto& p) { set32(p, kWidth, 640); }, "camera block 0 at byte 12: image 640x240 is not camera left's 424x240"},
      {"depth type", [&](auto& p) { p[kDepthType] = 3; }, "depth type 3 is not 1 (uint16) or 2 (float32)"},
      {"mask type", [&](auto& p) { p[kMaskType] = 0; }, "mask type 0 is not 1 (uint8) or 2 (uint16)"},
      {"flags", [&](auto& p) { p[kFlags] |= 4; }, "unknown flag bits 4"},
      {"reserved", [&](auto& p) { p[kReserved] = 1; }, "reserved byte is 1, not 0"},
      {"scale", [&](auto& p) { setf64(p, kScale, -0.001); }, "depth scale is not finite and >= 0"},
      {"pose not rigid", [&](auto& p) { setf64(p, kPose, 2.0); }, "T_base_camera is not a rigid transform"},
      {"pose bottom row", [&](auto& p) { setf64(p, kPose + 8 * 12, 0.5); }, "T_base_camera is not a rigid transform"},
      {"cut in the depth", [&](auto& p) { p.resize(kPose + 128 + 1000); }, "camera block 0 at byte 12: the payload ends inside its depth image"},
      {"cut in block 1", [&](auto& p) { p.resize(p.size() - 10); }, "the payload ends inside its colour image"},
      {"trailing bytes", [&](auto& p) { p.push_back(0); }, "1 bytes after the last camera block at byte"},
      {"too short", [&](auto& p) { p.resize(10); }, "payload of 10 bytes is too short for its sequence and camera count"},
  };
  for (const auto& c : cases) {
    std::vector<std::uint8_t> payload(good.begin() + 8, good.end());
    c.spoil(payload);
    const auto got = decodeFrameSet(payload.data(), payload.size(), s.scene);
    ASSERT_FALSE(got.ok()) << c.what;
    EXPECT_NE(got.message().find(c.expected), std::string::npos) << c.what << ": " << got.message();
  }
  std::vector<std::uint8_t> header(good.begin(), good.begin() + 8);
  EXPECT_FALSE(decodeHeader(header.data(), good.size() - 9).ok()) << "one byte over the limit";
  EXPECT_TRUE(decodeHeader(header.data(), good.size() - 8).ok());
  header[3] = '2';
  EXPECT_NE(decodeHeader(header.data(), 1u << 30).message().find("the magic is not TGI1"), std::string::npos);
}

// a blocking client for the server tests
int connectTo(const std::string& address, int port) {
  if (address.rfind("unix://", 0) == 0) {
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, address.substr(7).c_str(), sizeof addr.sun_path - 1);
    return ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 ? fd : -1;
  }
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 ? fd : -1;
}

void sendAll(int fd, const std::uint8_t* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
    ASSERT_GT(n, 0);
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

template <typename Pred>
bool waitFor(Pred pred) {
  for (int i = 0; i < 400 && !pred(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return pred();
}

void serveAndCheck(const std::string& address) {
  Fixture s;
  auto server = IngestServer::listen(address);
  ASSERT_TRUE(server.ok()) << server.message();
  std::atomic<long> received{0};
  std::atomic<long long> last_sequence{-1};
  std::vector<std::string> lines;
  std::mutex lines_mutex;
  std::thread thread([&] {
    server->run(
        s.scene,
        [&](FrameSet&& f) {
          last_sequence = f.sequence;
          ++received;
        },
        [&](const std::string& line) {
          std::lock_guard<std::mutex> lock(lines_mutex);
          lines.push_back(line);
        });
  });
  const auto good = encodeFrameSet(s.set());
  auto refused = good;
  refused[8 + kReserved] = 9;
  // one sender: two good messages, a refused one (the connection stays open), a good one, then cut off
  int fd = connectTo(address, server->port());
  ASSERT_GE(fd, 0);
  sendAll(fd, good.data(), good.size());
  sendAll(fd, good.data(), good.size());
  sendAll(fd, refused.data(), refused.size());
  sendAll(fd, good.data(), good.size());
  sendAll(fd, good.data(), good.size() / 2);
  ::close(fd);
  EXPECT_TRUE(waitFor([&] { return server->stats().cut_off == 1; }));
  EXPECT_EQ(received.load(), 3);
  // the next sender: a bad header closes its connection
  fd = connectTo(address, server->port());
  ASSERT_GE(fd, 0);
  const std::uint8_t junk[8] = {'G', 'E', 'T', ' ', '/', ' ', 'H', 'T'};
  sendAll(fd, junk, sizeof junk);
  EXPECT_TRUE(waitFor([&] { return server->stats().closed_for_bad_header == 1; }));
  ::close(fd);
  // and the one after that is served
  fd = connectTo(address, server->port());
  ASSERT_GE(fd, 0);
  FrameSet later = s.set();
  later.sequence = 99;
  const auto message = encodeFrameSet(later);
  sendAll(fd, message.data(), message.size());
  EXPECT_TRUE(waitFor([&] { return received.load() == 4; }));
  EXPECT_EQ(last_sequence.load(), 99);
  ::close(fd);
  server->stop();
  thread.join();
  const IngestStats st = server->stats();
  EXPECT_EQ(st.connections, 3);
  EXPECT_EQ(st.messages, 4);
  EXPECT_EQ(st.refused, 1);
  EXPECT_EQ(st.cut_off, 1);
  EXPECT_EQ(st.closed_for_bad_header, 1);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_NE(lines[0].find("message refused: camera block 0 at byte 12: reserved byte is 9"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("disconnected in the middle of a message"), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].find("the magic is not TGI1; closing the connection"), std::string::npos) << lines[2];
}

TEST(IngestServer, ServesTcpSendersOneAfterAnother) { serveAndCheck("tcp://127.0.0.1:0"); }

TEST(IngestServer, ServesAUnixSocket) {
  serveAndCheck("unix:///tmp/tangent_ingest_test_" + std::to_string(::getpid()) + ".sock");
}

TEST(IngestServer, BadAddressesSaySo) {
  EXPECT_NE(IngestServer::listen("udp://1.2.3.4:5").message().find("must start with tcp:// or unix://"), std::string::npos);
  EXPECT_NE(IngestServer::listen("tcp://127.0.0.1").message().find("expected tcp://HOST:PORT"), std::string::npos);
  EXPECT_FALSE(IngestServer::listen("tcp://256.1.1.1:5000").ok());
}

}  // namespace
}  // namespace tangent::live
