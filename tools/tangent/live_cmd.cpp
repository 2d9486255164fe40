// `tangent live --replay SCENE`: live mode on a recorded sequence (live/README.md#tangent-live).
// The scene's frame sets go through live perception (pipeline + tracker) into constraint
// snapshots, and the filter runs at the control rate over an actions CSV, taking the newest
// snapshot at every step. By default on a virtual clock: perception takes --latency per frame set
// and skips the sets that arrive while it is busy, so a run is reproducible; --realtime runs the
// camera, perception and control on three threads against the wall clock.
#include <CLI/CLI.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "cli_common.hpp"
#include "filter_cmd.hpp"
#include "tangent/constraints/filter_config.hpp"
#include "tangent/constraints/robot_link.hpp"
#include "tangent/core/newest_slot.hpp"
#include "tangent/core/triple_buffer.hpp"
#include "tangent/core/yaml_writer.hpp"
#include "tangent/live/ingest.hpp"
#include "tangent/live/live_perception.hpp"
#include "tangent/perception/images.hpp"
#include "tangent/perception/pipeline.hpp"
#include "tangent/render/render.hpp"

namespace tangent::tools {
namespace {

namespace fs = std::filesystem;
using namespace tangent::constraints;

struct LiveCmdOptions {
  std::string replay, robot, config, actions, q0, output;
  std::string ingest, scene;  // --ingest ADDRESS with --scene (cameras and objects)
  std::string serve;          // --serve udp://HOST:PORT: the robot link instead of --actions
  double duration_s = 0, wait_s = 30, max_message_mb = 256;
  double rate_hz = 1000, latency_s = 0.03, sync_tolerance_s = 0.02;
  bool realtime = false, no_tracking = false;
  int max_objects = 16, threads = 0, object_stride = 2;
  ReplayOptions policy;  // chunk, execute, policy rate, interpolation
};

// The true obstacle boxes of a rendered moving scene at any time: each frame's true box moved on
// with its velocities (exact for constant-velocity motion).
class TruthBoxes {
 public:
  static std::optional<TruthBoxes> load(const std::string& folder, const perception::SceneDescription& scene) {
    const std::string path = (fs::path(folder) / "ground_truth.yaml").string();
    if (!fs::exists(path)) return std::nullopt;
    auto truth = render::readGroundTruth(path);
    if (!truth) return std::nullopt;
    TruthBoxes boxes;
    boxes.truth_ = std::move(truth).value();
    for (const auto& o : boxes.truth_.objects) {
      const auto* declared = scene.findObject(o.id);
      if (!declared || declared->role == perception::ObjectRole::kObstacle) boxes.obstacles_.push_back(o.id);
    }
    return boxes;
  }
  // the smallest signed distance from a robot sphere to a true obstacle box, minus its radius
  double clearance(const std::vector<std::pair<Eigen::Vector3d, double>>& spheres, double t_s) const {
    double best = INFINITY;
    for (long long id : obstacles_) {
      Eigen::Vector3d c;
      Eigen::Matrix3d R;
      Eigen::Vector3d size;
      boxAt(id, t_s, &c, &R, &size);
      for (const auto& [x, r] : spheres) best = std::min(best, boxSignedDistance(x, c, R, size, nullptr) - r);
    }
    return best;
  }

 private:
  void boxAt(long long id, double t_s, Eigen::Vector3d* c, Eigen::Matrix3d* R, Eigen::Vector3d* size) const {
    const render::TruthFrame* frame = nullptr;
    for (const auto& f : truth_.frames)
      if (f.t_s <= t_s || !frame) frame = &f;
    if (frame) {
      if (const auto* o = frame->findObject(id)) {
        const double dt = t_s - frame->t_s;
        const Eigen::Vector3d origin = o->state.T_base_object.translation();
        const Eigen::Vector3d& w = o->state.angular_velocity_radps;
        *c = o->box.center_m + dt * (o->state.velocity_mps + w.cross(o->box.center_m - origin));
        *R = w.norm() > 0 ? Eigen::AngleAxisd(w.norm() * dt, w.normalized()).toRotationMatrix() * o->box.R_base_box
                          : o->box.R_base_box;
        *size = o->box.size_m;
        return;
      }
    }
    const render::TrueBox box = truth_.findObject(id)->trueBox();  // a static scene
    *c = box.center_m;
    *R = box.R_base_box;
    *size = box.size_m;
  }
  render::GroundTruth truth_;
  std::vector<long long> obstacles_;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double unixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

int runLive(const LiveCmdOptions& o, std::ostream& out, std::ostream& err) {
  auto fail = [&](const std::string& why) {
    err << "tangent: error: " << why << '\n';
    return 1;
  };
  const bool ingest = !o.ingest.empty();
  if (ingest == !o.replay.empty()) return fail("give either --replay SCENE or --ingest ADDRESS (with --scene)");
  if (ingest && o.scene.empty()) return fail("--ingest needs --scene: the scene.yaml of the cameras and objects");
  const bool serve = !o.serve.empty();
  if (serve && !ingest && !o.realtime) return fail("--serve runs on the wall clock: give --realtime (or --ingest)");
  if (!serve && (o.actions.empty() || o.q0.empty())) return fail("give --actions and --q0 (or --serve for a robot process)");
  const std::string scene_path = ingest ? o.scene : o.replay;
  auto scene = perception::readSceneDescription(scene_path);
  if (!scene) return fail(scene.errors().front().str());
  if (!ingest && scene->stamps_s.empty())
    return fail(o.replay + ": the scene has no timestamps (scene.yaml `timestamps:`); live replay needs capture times");
  std::vector<std::vector<perception::View>> by_frame;
  if (!ingest) {
    // every view up front, so that replay speed is perception's, not the disk's
    Progress loading(static_cast<int>(scene->frames.size() * scene->cameras.size()));
    auto views = perception::loadViews(*scene, [&](std::size_t done, std::size_t total, const std::string& what) {
      if (done < total) loading.step(static_cast<int>(done), what);
    });
    if (!views) return fail(views.errors().front().str());
    std::map<std::string, std::size_t> frame_index;
    for (std::size_t f = 0; f < scene->frames.size(); ++f) frame_index[scene->frames[f]] = f;
    by_frame.resize(scene->frames.size());
    for (auto& v : *views) by_frame[frame_index.at(v.frame)].push_back(std::move(v));
  }
  auto frameSet = [&](std::size_t f) {
    live::FrameSet set;
    set.sequence = static_cast<long long>(f);
    for (const auto& v : by_frame[f]) set.cameras.push_back({v, scene->stamps_s[f][v.camera_index], std::nullopt});
    return set;
  };
  auto captureTime = [&](std::size_t f) { return *std::min_element(scene->stamps_s[f].begin(), scene->stamps_s[f].end()); };

  // the object speed bound is the filter config's: the tracker grows occluded objects by it too
  FilterConfig defaults;
  double object_speed = defaults.object_speed_max_mps;
  if (!o.config.empty()) {
    auto file = readFilterFile(o.config);
    if (!file) return fail(file.errors().front().str());
    object_speed = file->filter.object_speed_max_mps;
  }
  live::LiveOptions live_options;
  live_options.pipeline.threads = o.threads;
  live_options.pipeline.object_stride_px = o.object_stride;
  live_options.pipeline.source_scene = scene_path;
  live_options.sync_tolerance_s = o.sync_tolerance_s;
  live_options.tracker.capacity = o.max_objects;
  live_options.tracker.estimate_velocity = !o.no_tracking;
  live_options.tracker.object_speed_max_mps = object_speed;
  auto created = live::LivePerception::create(*scene, live_options);
  if (!created) return fail(created.errors().front().str());
  live::LivePerception perception = std::move(created).value();

  // The first frame set: its table plane and workspace are the filter's fixed rows. For --ingest it
  // is the first that comes over the socket and gives a snapshot; its capture time (Unix time, as
  // the senders stamp) becomes time 0 of the run, so that every time below is on one clock.
  ConstraintSnapshot first(o.max_objects);
  std::vector<double> perception_ms;
  NewestSlot<live::FrameSet> mailbox;  // the newest frame set waiting for perception: never a queue
  std::optional<live::IngestServer> server;
  std::thread source;
  double base_s = 0;  // ingest: the first capture's Unix time
  auto stopSource = [&] {
    if (server) server->stop();
    if (source.joinable()) source.join();
    mailbox.close();
  };
  if (ingest) {
    auto listening = live::IngestServer::listen(o.ingest, static_cast<std::size_t>(o.max_message_mb * (1 << 20)));
    if (!listening) return fail(listening.message());
    server.emplace(std::move(listening).value());
    err << "tangent live: listening on " << o.ingest;
    if (server->port()) err << " (port " << server->port() << ")";
    err << std::endl;
    source = std::thread([&] {
      server->run(
          *scene, [&](live::FrameSet&& set) { mailbox.put(std::move(set)); },
          [&](const std::string& line) { std::cerr << "tangent live: " << line << std::endl; });
    });
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.wait_s);
    for (;;) {
      const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
      std::optional<live::FrameSet> set = left > 0 ? mailbox.take(left) : std::nullopt;
      if (!set) {
        stopSource();
        char why[160];
        std::snprintf(why, sizeof why, ": no usable frame set within %g s (--wait)", o.wait_s);
        return fail(o.ingest + why);
      }
      const live::FrameOutcome r = perception.process(std::move(*set), &first);
      perception_ms.push_back(r.total_ms);
      if (r.kind == live::FrameOutcome::Kind::kPublished) break;
      err << "tangent live: first frame set: " << toString(r.kind) << " " << r.error << '\n';
    }
    if (!serve) {  // time 0 of the run; with --serve everything stays on Unix time, the robot's clock
      base_s = first.capture_time_s;
      first.capture_time_s = 0;
    }
  } else {
    const live::FrameOutcome outcome0 = perception.process(frameSet(0), &first);
    if (outcome0.kind != live::FrameOutcome::Kind::kPublished)
      return fail(o.replay + ": frame " + scene->frames[0] + ": " + toString(outcome0.kind) + " " + outcome0.error);
    perception_ms.push_back(outcome0.total_ms);
  }
  ConstraintSet fixed = perception.staticConstraints() ? *perception.staticConstraints() : ConstraintSet{};
  auto setup = setupFilter(o.robot, o.config, fixed, o.rate_hz, o.max_objects);
  if (!setup) {
    stopSource();
    std::string lines;
    for (const auto& e : setup.errors()) lines += (lines.empty() ? "" : "\ntangent: error: ") + e.str();
    return fail(lines);
  }
  const RobotModel& model = setup->robot.model;
  AtacomFilter& filter = *setup->filter;
  const int n = model.dof();
  ReplayOptions policy = o.policy;
  policy.q0 = o.q0;
  policy.actions = o.actions;
  std::optional<std::pair<Eigen::VectorXd, ActionFeed>> input;
  if (!serve) {
    auto loaded = loadPolicyInput(policy, filter, model);
    if (!loaded) {
      stopSource();
      return fail(loaded.errors().front().str());
    }
    input.emplace(std::move(loaded).value());
  }
  std::optional<RobotLinkServer> robot_link;
  if (serve) {
    auto bound = RobotLinkServer::bind(o.serve, n);
    if (!bound) {
      stopSource();
      return fail(bound.message());
    }
    robot_link.emplace(std::move(bound).value());
    err << "tangent live: serving the robot link on " << o.serve << " (port " << robot_link->port() << ")" << std::endl;
  }
  const Eigen::VectorXd q0 = input ? input->first : Eigen::VectorXd::Zero(n);
  ActionFeed* feed = input ? &input->second : nullptr;
  const auto truth = TruthBoxes::load(scene_path, *scene);
  // ingest: time 0 is the first capture; the ground truth's clock is the recording's
  // (recording time = control time + truth_offset; set again below for --serve, on Unix time)
  double truth_offset = ingest && !scene->stamps_s.empty() ? captureTime(0) : 0.0;
  if (serve && ingest) truth_offset = (scene->stamps_s.empty() ? 0.0 : captureTime(0)) - first.capture_time_s;
  // the robot's scene spheres, for the true clearance
  Kinematics kin(model);
  std::vector<std::tuple<int, Eigen::Vector3d, double>> spheres;
  for (const auto& info : filter.rowSet().info()) {
    if (info.slot != 0) continue;  // live slot 0 has one row per scene sphere
    const auto* link = setup->robot.spheres->find(model.links()[static_cast<std::size_t>(info.link)].name);
    const auto& s = link->spheres[static_cast<std::size_t>(info.sphere)];
    spheres.emplace_back(info.link, s.center_link_m, s.radius_m);
  }
  std::vector<std::pair<Eigen::Vector3d, double>> placed(spheres.size());

  // the timeline: control steps from the first capture; frame sets arrive at their capture times
  const double dt = filter.config().dt_s;
  // replay: the actions are on the recording's clock (timestamps.csv), as the capture times are;
  // ingest: on the run's clock, 0 at the first capture
  const double t0 = ingest ? 0.0 : captureTime(0);
  const double feed_end = feed ? feed->end() : 0.0;
  const double t_end = ingest ? (o.duration_s > 0 ? o.duration_s : feed_end + 0.1)
                              : std::max(captureTime(scene->frames.size() - 1) + 0.1, feed_end);
  const auto steps_total = static_cast<long>(std::ceil((t_end - t0) / dt));

  std::ostringstream csv;
  csv.precision(9);
  csv << "t";
  for (const char* p : {"q_", "a_", "dq_"})
    for (int j = 0; j < n; ++j) csv << ',' << p << j;
  csv << ",k_max,status,scale,saturation_scale,guard_scale,touching,bq_sigma_max,touching_sigma_min,"
         "perception_age_s,perception_inflation_m,snapshot";
  if (truth) csv << ",true_clearance_m";
  csv << '\n';

  std::map<std::string, long> counts, outcomes;
  std::vector<double> step_us;  // wall clock only: snapshot hand-off + filter step, per tick
  long late_ticks = 0;
  long skipped = 0, published = 1, swaps = 0, steps_run = steps_total;
  double worst_clearance = INFINITY, worst_age = 0;
  Eigen::VectorXd q = q0, dq(n), a_served(n);
  auto writeRow = [&](double t, const RunnerStep& r, long long sequence) {
    const Eigen::VectorXd& a = feed ? feed->jointAction() : a_served;
    ++counts[toString(r.filter.status)];
    csv << t;
    for (int j = 0; j < n; ++j) csv << ',' << q[j];
    for (int j = 0; j < n; ++j) csv << ',' << a[j];
    for (int j = 0; j < n; ++j) csv << ',' << dq[j];
    const auto& f = r.filter;
    csv << ',' << f.k_max << ',' << toString(f.status) << ',' << f.scale << ',' << f.saturation_scale << ','
        << f.guard_scale << ',' << f.touching << ',' << f.bq_sigma_max << ',' << f.touching_sigma_min << ','
        << f.perception_age_s << ',' << f.perception_inflation_m << ',' << sequence;
    if (std::isfinite(f.perception_age_s)) worst_age = std::max(worst_age, f.perception_age_s);
    if (truth) {
      kin.update(q);
      for (std::size_t s = 0; s < spheres.size(); ++s)
        placed[s] = {kin.pointInBase(std::get<0>(spheres[s]), std::get<1>(spheres[s])), std::get<2>(spheres[s])};
      const double c = truth->clearance(placed, t + truth_offset);
      worst_clearance = std::min(worst_clearance, c);
      csv << ',' << c;
    }
    csv << '\n';
  };

  TripleBuffer<ConstraintSnapshot> buffer{ConstraintSnapshot(o.max_objects)};
  if (!o.realtime && !ingest) {
    // virtual clock: frame set f arrives at its capture time; perception, when free, takes the
    // newest waiting set and publishes its snapshot --latency later
    std::optional<ConstraintSnapshot> in_flight = first;
    double in_flight_at = t0 + o.latency_s, busy_until = in_flight_at;
    std::size_t next_frame = 1;
    long waiting = -1;  // the newest frame set waiting for perception, -1 none
    for (long k = 0; k < steps_total; ++k) {
      const double t = t0 + static_cast<double>(k) * dt;
      for (; next_frame < scene->frames.size() && captureTime(next_frame) <= t + 1e-12; ++next_frame) {
        if (waiting >= 0) ++skipped;  // never a queue: only the newest set waits
        waiting = static_cast<long>(next_frame);
      }
      if (in_flight && in_flight_at <= t + 1e-12) {
        buffer.writeSlot() = *in_flight;
        buffer.publish();
        in_flight.reset();
      }
      if (!in_flight && waiting >= 0 && busy_until <= t + 1e-12) {
        ConstraintSnapshot next = buffer.latest();
        const live::FrameOutcome r = perception.process(frameSet(static_cast<std::size_t>(waiting)), &next);
        ++outcomes[toString(r.kind)];
        perception_ms.push_back(r.total_ms);
        if (r.kind == live::FrameOutcome::Kind::kPublished) {
          in_flight = std::move(next);
          in_flight_at = t + o.latency_s;
          ++published;
        }
        busy_until = t + o.latency_s;
        waiting = -1;
      }
      if (buffer.fresh()) {
        filter.setSnapshot(buffer.latest());
        ++swaps;
      }
      const RunnerStep r = feed->step(q, t, dq);
      writeRow(t, r, filter.hasSnapshot() ? buffer.latest().sequence : -1);
      q += dt * dq;

    }
  } else {
    // wall clock: a source thread (the recorded sets at their times, or the ingest server) puts
    // frame sets into the one-slot mailbox, the perception thread takes the newest, and the control
    // loop below reads snapshots through the triple buffer and never waits for either
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    // the control clock: replay, the recording's from its first capture; ingest, Unix time - base
    // with --serve the robot's clock, Unix time: a replay's capture times are moved onto it
    const double start_s = serve ? unixNow() : ingest ? unixNow() - base_s : t0;
    if (serve && !ingest) {
      base_s = t0 - start_s;
      truth_offset = t0 - start_s;
      first.capture_time_s -= base_s;
    }
    auto now_s = [&] { return start_s + std::chrono::duration<double>(Clock::now() - start).count(); };
    std::atomic<long> published_rt{1};
    std::mutex outcome_mutex;
    buffer.writeSlot() = first;
    if (!ingest) {
      source = std::thread([&] {
        for (std::size_t f = 1; f < scene->frames.size(); ++f) {
          std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(
                                                    std::chrono::duration<double>(captureTime(f) - t0)));
          mailbox.put(frameSet(f));
        }
        mailbox.close();
      });
    }
    std::thread perceive([&] {
      // replay: the first set was processed before the clock started; it is published after its
      // latency. ingest: it was processed as it came, so it is published at once
      if (!ingest) std::this_thread::sleep_for(std::chrono::duration<double>(o.latency_s));
      buffer.publish();
      ConstraintSnapshot next = first;
      for (;;) {
        std::optional<live::FrameSet> set = mailbox.take();
        if (!set) return;
        const live::FrameOutcome r = perception.process(std::move(*set), &next);
        {
          std::lock_guard<std::mutex> lock(outcome_mutex);
          ++outcomes[toString(r.kind)];
          perception_ms.push_back(r.total_ms);
        }
        if (r.kind == live::FrameOutcome::Kind::kPublished) {
          ConstraintSnapshot& slot = buffer.writeSlot();
          slot = next;
          slot.capture_time_s -= base_s;  // onto the run's clock
          buffer.publish();
          ++published_rt;
        }
      }
    });
    long long sequence = -1;
    // the control thread's only contact with perception: swap in the newest snapshot, if any
    auto takeNewest = [&] {
      if (!buffer.fresh()) return;
      const ConstraintSnapshot& s = buffer.latest();
      filter.setSnapshot(s);
      sequence = s.sequence;
      ++swaps;
    };
    if (serve) {
      // one filter step per robot request; the run ends after --duration, or 1 s after the robot's
      // last request (--wait for its first)
      const auto begun = Clock::now();
      auto last_request = Clock::now();
      bool any = false;
      for (;;) {
        const auto now_c = Clock::now();
        if (o.duration_s > 0 && now_c - begun > std::chrono::duration<double>(o.duration_s)) break;
        if (o.duration_s <= 0 && now_c - last_request > std::chrono::duration<double>(any ? 1.0 : o.wait_s)) break;
        robot_link->serveOne(0.05, [&](const RobotRequest& request, RobotReply& reply) {
          const auto woke = Clock::now();
          takeNewest();
          const double now = now_s();
          RunnerStep r;
          r.filter = filter.step(request.q, request.dq_policy, StepTimes{now, request.action_time_s, request.state_time_s},
                                 reply.dq_safe);
          reply.status = r.filter.status;
          reply.stale_inputs = r.filter.stale_inputs;
          reply.k_max = r.filter.k_max;
          reply.k_max_row = r.filter.k_max_row;
          reply.perception_age_s = r.filter.perception_age_s;
          reply.filter_time_s = now;
          reply.touching = r.filter.touching_rows;
          step_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - woke).count());
          q = request.q;
          a_served = request.dq_policy;
          dq = reply.dq_safe;
          writeRow(now, r, sequence);
          last_request = Clock::now();
          any = true;
        });
      }
      steps_run = robot_link->served();
    }
    const double first_tick = now_s();
    // ingest: --duration from the first tick (the first set may have come a while ago)
    const double last_tick = ingest && o.duration_s > 0 ? first_tick + o.duration_s : t_end;
    const auto steps = serve ? 0L : static_cast<long>(std::ceil((last_tick - first_tick) / dt));
    step_us.reserve(static_cast<std::size_t>(std::max(0L, steps)));
    for (long k = 0; k < steps; ++k) {
      const double t = first_tick + static_cast<double>(k) * dt;
      const auto tick = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t - start_s));
      std::this_thread::sleep_until(tick);
      const auto woke = Clock::now();
      if (woke - tick > std::chrono::duration<double>(dt)) ++late_ticks;  // a whole period behind
      takeNewest();
      const double now = now_s();
      const RunnerStep r = feed->step(q, now, dq);
      step_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - woke).count());
      writeRow(t, r, sequence);
      q += dt * dq;
    }
    if (!serve) steps_run = steps;
    stopSource();
    perceive.join();
    skipped = mailbox.skipped();
    published = published_rt;
  }
  if (auto e = detail::writeTextFileAtomic(o.output, csv.str()); !e.empty()) return fail(e.front().str());
  char line[200];
  if (ingest) {
    const live::IngestStats st = server->stats();
    out << "live from " << o.ingest << " (" << scene->cameras.size() << " cameras) on the wall clock, filter at " << 1 / dt
        << " Hz\n";
    std::snprintf(line, sizeof line, "ingest: %ld connections, %ld frame sets, %ld refused, %ld cut off, %ld closed for a bad header, %.1f MB\n",
                  st.connections, st.messages, st.refused, st.cut_off, st.closed_for_bad_header, static_cast<double>(st.bytes) / 1e6);
    out << line;
  } else {
    out << "live replay of " << o.replay << " (" << scene->frames.size() << " frame sets, " << scene->cameras.size()
        << " cameras) " << (o.realtime ? "on the wall clock" : "on a virtual clock") << ", filter at " << 1 / dt << " Hz\n";
  }
  std::snprintf(line, sizeof line, "perception: %ld snapshots published, %ld frame sets skipped while busy; %.1f ms median, %.1f ms max per set\n",
                published, skipped, median(perception_ms), *std::max_element(perception_ms.begin(), perception_ms.end()));
  out << line;
  for (const auto& [kind, count] : outcomes)
    if (kind != "published") out << "  " << kind << ": " << count << '\n';
  std::snprintf(line, sizeof line, "snapshot age: worst %.3f s (trust %.3f s, brake %.3f s); %ld swaps\n", worst_age,
                filter.config().perception_trust_s, filter.config().perception_brake_s, swaps);
  out << line;
  if (!step_us.empty()) {
    std::vector<double> sorted = step_us;
    std::sort(sorted.begin(), sorted.end());
    std::snprintf(line, sizeof line, "control: hand-off + step %.0f us median, %.0f us p99, %.0f us max; %ld ticks a period late\n",
                  sorted[sorted.size() / 2], sorted[sorted.size() * 99 / 100], sorted.back(), late_ticks);
    out << line;
  }
  if (robot_link) {
    std::snprintf(line, sizeof line, "robot link: %ld requests answered, %ld malformed datagrams ignored\n", robot_link->served(),
                  robot_link->malformed());
    out << line;
  }
  out << "steps: " << steps_run << "\nstatus:";
  for (const auto& [s, c] : counts) out << ' ' << s << '=' << c;
  out << '\n';
  if (truth) {
    std::snprintf(line, sizeof line, "true clearance (ground_truth.yaml): worst %.4f m%s\n", worst_clearance,
                  worst_clearance < 0 ? " (VIOLATED)" : "");
    out << line;
  }
  out << "wrote " << o.output << '\n';
  return 0;
}

void addLiveCommand(CLI::App& app) {
  auto* live = app.add_subcommand("live", "Live mode: frame sets -> perception -> constraint snapshots -> the filter at control rate");
  auto o = std::make_shared<LiveCmdOptions>();
  live->add_option("--replay", o->replay, "a recorded scene folder with timestamps.csv (tangent render makes moving ones)");
  live->add_option("--ingest", o->ingest,
                   "receive frame sets on tcp://HOST:PORT or unix:///PATH (live/README.md#the-ingest-message; "
                   "tools/python/tangent_send.py sends a recorded scene)");
  live->add_option("--scene", o->scene, "with --ingest: the scene.yaml (or folder) of the cameras and objects");
  live->add_option("--duration", o->duration_s, "with --ingest or --serve: seconds to run the filter (default: the actions' span; --serve: until the robot is silent for 1 s)")
      ->check(finiteRange(0.0, 1e6));
  live->add_option("--wait", o->wait_s, "with --ingest: seconds to wait for the first usable frame set (default 30)")
      ->check(finiteRange(0.0, 1e6));
  live->add_option("--max-message", o->max_message_mb, "with --ingest: largest message in MiB (default 256)")
      ->check(finiteRange(0.001, 4095.0));
  live->add_option("--robot", o->robot, "robot config with a sphere cover")->required();
  live->add_option("--config", o->config, "filter config (tangent/filter YAML; its perception: limits); default: built-in");
  live->add_option("--q0", o->q0, "initial joint positions \"q1,...,qn\" (not with --serve)");
  live->add_option("--actions", o->actions, "CSV: t,a_0..a_{n-1} (rad/s) or t,vx,vy (m/s); t on the recording's clock (not with --serve)");
  live->add_option("--serve", o->serve,
                   "answer a robot process over the robot link instead (udp://HOST:PORT; constraints/README.md#the-robot-link; "
                   "tools/python/tangent_robot.py is a client)");
  live->add_option("--rate", o->rate_hz, "control rate (Hz), default 1000")->check(finiteRange(1.0, 20000.0));
  live->add_option("--latency", o->latency_s, "virtual clock: perception time per frame set (s), default 0.03")
      ->check(finiteRange(0.0, 10.0));
  live->add_option("--sync-tolerance", o->sync_tolerance_s, "cameras later than the newest by more are dropped (s)")
      ->check(finiteRange(0.0, 10.0));
  live->add_flag("--realtime", o->realtime, "run camera, perception and control on threads against the wall clock");
  live->add_option("--max-objects", o->max_objects, "live box slots (default 16)")->check(CLI::Range(1, 1024));
  live->add_flag("--no-tracking", o->no_tracking, "boxes without velocities (no drift, no anticipation): for comparison");
  live->add_option("--threads", o->threads, "perception worker threads (0: one per core)")->check(CLI::Range(0, 256));
  live->add_option("--object-stride", o->object_stride,
                   "lift every n-th object pixel in u and v (default 2; tangent scene uses 1)")->check(CLI::Range(1, 8));
  live->add_option("--policy-rate", o->policy.policy_rate_hz, "space the CSV rows at this rate instead of their t")
      ->check(finiteRange(0.1, 20000.0));
  live->add_option("--chunk", o->policy.chunk, "actions per policy chunk")->check(CLI::Range(1, 1000));
  live->add_option("--execute", o->policy.execute, "actions of each chunk executed before the next")->check(CLI::Range(1, 1000));
  live->add_option("--interpolate", o->policy.interpolate, "between policy actions: zoh (default) or linear")
      ->check(CLI::IsMember({"zoh", "linear"}));
  live->add_option("-o,--output", o->output, "output CSV (the filter replay columns, snapshot age, true clearance)")->required();
  live->callback([o] {
    const int rc = runLive(*o, std::cout, std::cerr);
    if (rc) throw CLI::RuntimeError(rc);
  });
}

[[maybe_unused]] const bool registered = registerCommand("live", addLiveCommand);

}  // namespace
}  // namespace tangent::tools
