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
#include "tangent/core/triple_buffer.hpp"
#include "tangent/core/yaml_writer.hpp"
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
  double rate_hz = 1000, latency_s = 0.03, sync_tolerance_s = 0.02;
  bool realtime = false, no_tracking = false;
  int max_objects = 16, threads = 0;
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

int runLive(const LiveCmdOptions& o, std::ostream& out, std::ostream& err) {
  auto fail = [&](const std::string& why) {
    err << "tangent: error: " << why << '\n';
    return 1;
  };
  auto scene = perception::readSceneDescription(o.replay);
  if (!scene) return fail(scene.errors().front().str());
  if (scene->stamps_s.empty())
    return fail(o.replay + ": the scene has no timestamps (scene.yaml `timestamps:`); live replay needs capture times");
  // every view up front, so that replay speed is perception's, not the disk's
  Progress loading(static_cast<int>(scene->frames.size() * scene->cameras.size()));
  auto views = perception::loadViews(*scene, [&](std::size_t done, std::size_t, const std::string& what) {
    loading.step(static_cast<int>(done), what);
  });
  if (!views) return fail(views.errors().front().str());
  std::map<std::string, std::size_t> frame_index;
  for (std::size_t f = 0; f < scene->frames.size(); ++f) frame_index[scene->frames[f]] = f;
  std::vector<std::vector<perception::View>> by_frame(scene->frames.size());
  for (auto& v : *views) by_frame[frame_index.at(v.frame)].push_back(std::move(v));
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
  live_options.pipeline.source_scene = o.replay;
  live_options.sync_tolerance_s = o.sync_tolerance_s;
  live_options.tracker.capacity = o.max_objects;
  live_options.tracker.estimate_velocity = !o.no_tracking;
  live_options.tracker.object_speed_max_mps = object_speed;
  auto created = live::LivePerception::create(*scene, live_options);
  if (!created) return fail(created.errors().front().str());
  live::LivePerception perception = std::move(created).value();

  // frame set 0 first: its table plane and workspace are the filter's fixed rows
  ConstraintSnapshot first(o.max_objects);
  std::vector<double> perception_ms;
  const live::FrameOutcome outcome0 = perception.process(frameSet(0), &first);
  if (outcome0.kind != live::FrameOutcome::Kind::kPublished)
    return fail(o.replay + ": frame " + scene->frames[0] + ": " + toString(outcome0.kind) + " " + outcome0.error);
  perception_ms.push_back(outcome0.total_ms);
  ConstraintSet fixed = perception.staticConstraints() ? *perception.staticConstraints() : ConstraintSet{};
  auto setup = setupFilter(o.robot, o.config, fixed, o.rate_hz, o.max_objects);
  if (!setup) {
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
  auto input = loadPolicyInput(policy, filter, model);
  if (!input) return fail(input.errors().front().str());
  const Eigen::VectorXd* q0 = &input->first;
  ActionFeed* feed = &input->second;
  const auto truth = TruthBoxes::load(o.replay, *scene);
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
  const double t0 = captureTime(0);
  // the actions are on the recording's clock (timestamps.csv), as the snapshots' capture times are
  const double t_end = std::max(captureTime(scene->frames.size() - 1) + 0.1, feed->end());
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
  long skipped = 0, published = 1, swaps = 0;
  double worst_clearance = INFINITY, worst_age = 0;
  Eigen::VectorXd q = *q0, dq(n);
  auto writeRow = [&](double t, const RunnerStep& r, long long sequence) {
    const Eigen::VectorXd& a = feed->jointAction();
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
      const double c = truth->clearance(placed, t);
      worst_clearance = std::min(worst_clearance, c);
      csv << ',' << c;
    }
    csv << '\n';
  };

  TripleBuffer<ConstraintSnapshot> buffer{ConstraintSnapshot(o.max_objects)};
  if (!o.realtime) {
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
    // wall clock: a camera thread releases the frame sets at their recorded times into a one-slot
    // mailbox, the perception thread takes the newest, the control loop below reads snapshots
    // through the triple buffer and never waits for either
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    auto now_s = [&] { return t0 + std::chrono::duration<double>(Clock::now() - start).count(); };
    std::mutex mutex;
    std::condition_variable ready;
    std::optional<live::FrameSet> mailbox;
    bool done = false;
    std::atomic<long> skipped_rt{0}, published_rt{1};
    std::mutex outcome_mutex;
    buffer.writeSlot() = first;
    std::thread camera([&] {
      for (std::size_t f = 1; f < scene->frames.size(); ++f) {
        std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>(captureTime(f) - t0)));
        std::lock_guard<std::mutex> lock(mutex);
        if (mailbox) ++skipped_rt;
        mailbox = frameSet(f);
        ready.notify_one();
      }
      std::lock_guard<std::mutex> lock(mutex);
      done = true;
      ready.notify_one();
    });
    std::thread perceive([&] {
      // the first set was processed before the clock started: it is published after its latency
      std::this_thread::sleep_for(std::chrono::duration<double>(o.latency_s));
      buffer.publish();
      ConstraintSnapshot next = first;
      for (;;) {
        std::optional<live::FrameSet> set;
        {
          std::unique_lock<std::mutex> lock(mutex);
          ready.wait(lock, [&] { return mailbox.has_value() || done; });
          if (!mailbox) return;
          set = std::move(mailbox);
          mailbox.reset();
        }
        const live::FrameOutcome r = perception.process(std::move(*set), &next);
        {
          std::lock_guard<std::mutex> lock(outcome_mutex);
          ++outcomes[toString(r.kind)];
          perception_ms.push_back(r.total_ms);
        }
        if (r.kind == live::FrameOutcome::Kind::kPublished) {
          buffer.writeSlot() = next;
          buffer.publish();
          ++published_rt;
        }
      }
    });
    long long sequence = -1;
    step_us.reserve(static_cast<std::size_t>(steps_total));
    for (long k = 0; k < steps_total; ++k) {
      const double t = t0 + static_cast<double>(k) * dt;
      const auto tick = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t - t0));
      std::this_thread::sleep_until(tick);
      const auto woke = Clock::now();
      if (woke - tick > std::chrono::duration<double>(dt)) ++late_ticks;  // a whole period behind
      if (buffer.fresh()) {
        const ConstraintSnapshot& s = buffer.latest();
        filter.setSnapshot(s);
        sequence = s.sequence;
        ++swaps;
      }
      const double now = now_s();
      const RunnerStep r = feed->step(q, now, dq);
      step_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - woke).count());
      writeRow(t, r, sequence);
      q += dt * dq;
    }
    camera.join();
    perceive.join();
    skipped = skipped_rt;
    published = published_rt;
  }
  if (auto e = detail::writeTextFileAtomic(o.output, csv.str()); !e.empty()) return fail(e.front().str());
  char line[160];
  out << "live replay of " << o.replay << " (" << scene->frames.size() << " frame sets, " << scene->cameras.size()
      << " cameras) " << (o.realtime ? "on the wall clock" : "on a virtual clock") << ", filter at " << 1 / dt << " Hz\n";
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
  out << "steps: " << steps_total << "\nstatus:";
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
  live->add_option("--replay", o->replay, "a recorded scene folder with timestamps.csv (tangent render makes moving ones)")
      ->required();
  live->add_option("--robot", o->robot, "robot config with a sphere cover")->required();
  live->add_option("--config", o->config, "filter config (tangent/filter YAML; its perception: limits); default: built-in");
  live->add_option("--q0", o->q0, "initial joint positions \"q1,...,qn\"")->required();
  live->add_option("--actions", o->actions, "CSV: t,a_0..a_{n-1} (rad/s) or t,vx,vy (m/s); t on the recording's clock")
      ->required();
  live->add_option("--rate", o->rate_hz, "control rate (Hz), default 1000")->check(finiteRange(1.0, 20000.0));
  live->add_option("--latency", o->latency_s, "virtual clock: perception time per frame set (s), default 0.03")
      ->check(finiteRange(0.0, 10.0));
  live->add_option("--sync-tolerance", o->sync_tolerance_s, "cameras later than the newest by more are dropped (s)")
      ->check(finiteRange(0.0, 10.0));
  live->add_flag("--realtime", o->realtime, "run camera, perception and control on threads against the wall clock");
  live->add_option("--max-objects", o->max_objects, "live box slots (default 16)")->check(CLI::Range(1, 1024));
  live->add_flag("--no-tracking", o->no_tracking, "boxes without velocities (no drift, no anticipation): for comparison");
  live->add_option("--threads", o->threads, "perception worker threads (0: one per core)")->check(CLI::Range(0, 256));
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
