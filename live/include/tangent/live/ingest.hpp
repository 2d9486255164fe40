#pragma once
// The ingest socket (live/README.md#the-ingest-message): an external process pushes frame sets
// over a TCP or Unix stream socket as length-prefixed messages; the server decodes each into a
// FrameSet for the scene's cameras and hands it on. POSIX sockets, no other dependency.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"
#include "tangent/live/live_perception.hpp"
#include "tangent/perception/scene_description.hpp"

namespace tangent::live {

inline constexpr char kIngestMagic[4] = {'T', 'G', 'I', '1'};
inline constexpr std::size_t kIngestHeaderBytes = 8;
inline constexpr int kIngestMaxCameras = 64;

// The payload length of a message header (8 bytes), or the reason it is refused: a wrong magic,
// or a length above max_payload_bytes.
Result<std::uint32_t> decodeHeader(const std::uint8_t* header, std::size_t max_payload_bytes);

// One payload → a FrameSet whose views carry the scene's camera indices, depth in metres (0 for no
// measurement: 0, NaN, negative, infinite) and instance ids. Every rule of the message table is
// checked; the error is one line naming the rule and the byte offset ("camera 1 at byte 12:
// width 640 is not the scene camera's 424").
Result<FrameSet> decodeFrameSet(const std::uint8_t* payload, std::size_t size, const perception::SceneDescription& scene);

// The message for a frame set (header included): depth as float32 metres or, with
// uint16_depth_scale_m > 0, as uint16 units of that size; masks as uint16 when any id exceeds 255.
// For tests, seeds and C++ senders.
std::vector<std::uint8_t> encodeFrameSet(const FrameSet& frames, double uint16_depth_scale_m = 0);

struct IngestStats {
  long connections = 0;
  long messages = 0;               // decoded and handed on
  long refused = 0;                // decoded to an error (the connection stays open)
  long cut_off = 0;                // the sender disconnected in the middle of a message
  long closed_for_bad_header = 0;  // wrong magic or oversized: the framing cannot be trusted
  long bytes = 0;
};

class IngestServer {
 public:
  // Listens on "tcp://HOST:PORT" (PORT 0: any free port, see port()) or "unix:///PATH" (an old
  // socket file at PATH is replaced). Errors name the address and the system's reason.
  static Result<IngestServer> listen(const std::string& address, std::size_t max_payload_bytes = 256u << 20);
  IngestServer(IngestServer&& other) noexcept;
  IngestServer& operator=(IngestServer&&) = delete;
  IngestServer(const IngestServer&) = delete;
  ~IngestServer();

  int port() const { return port_; }  // tcp: the bound port
  const std::string& address() const { return address_; }

  // Serves one sender at a time until stop() is called: every decoded frame set goes to `sink`
  // and every refused message or dropped connection to `log` (one line). Returns when stopped.
  void run(const perception::SceneDescription& scene, const std::function<void(FrameSet&&)>& sink,
           const std::function<void(const std::string&)>& log);
  void stop() { stop_.store(true); }
  // the counts so far; from any thread, while run() runs too (each count is read atomically)
  IngestStats stats() const;

 private:
  IngestServer() = default;
  int fd_ = -1;
  int port_ = 0;
  std::string address_, unix_path_;
  std::size_t max_payload_ = 0;
  std::atomic<bool> stop_{false};
  // IngestStats, counted by run() and read by stats() from other threads
  struct Counters {
    std::atomic<long> connections{0}, messages{0}, refused{0}, cut_off{0}, closed_for_bad_header{0}, bytes{0};
  };
  Counters counts_;
};

}  // namespace tangent::live
