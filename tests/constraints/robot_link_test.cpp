// robot_link.hpp: both messages round-trip every field, malformed datagrams are refused, and over
// UDP loopback a client gets exactly the step an in-process filter computes for the same inputs
// (NaN and stale inputs included); junk is not answered. The round trip is printed (p50 / p99),
// not asserted: this is a shared machine.
#include "tangent/constraints/robot_link.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "../common/scenarios.hpp"

namespace tangent::constraints {
namespace {

using namespace tangent::testing;

TEST(RobotLink, BothMessagesRoundTripEveryField) {
  RobotRequest a;
  a.sequence = 0x1234567890ull;
  a.state_time_s = 1.7e9 + 0.25;
  a.action_time_s = 1.7e9 + 0.125;
  a.q = Eigen::VectorXd::LinSpaced(7, -1, 1);
  a.dq_policy = Eigen::VectorXd::LinSpaced(7, 0.5, -0.5);
  std::vector<std::uint8_t> bytes(requestBytes(7));
  encodeRequest(a, bytes.data());
  RobotRequest b;
  b.q.setZero(7);
  b.dq_policy.setZero(7);
  ASSERT_TRUE(decodeRequest(bytes.data(), bytes.size(), 7, &b));
  EXPECT_EQ(b.sequence, a.sequence);
  EXPECT_EQ(b.state_time_s, a.state_time_s);
  EXPECT_EQ(b.action_time_s, a.action_time_s);
  EXPECT_EQ(b.q, a.q);
  EXPECT_EQ(b.dq_policy, a.dq_policy);

  RobotReply r;
  r.sequence = 77;
  r.status = FilterStatus::kStale;
  r.stale_inputs = kStalePerception | kStaleAction;
  r.k_max = -0.0123;
  r.k_max_row = 42;
  r.perception_age_s = 0.6;
  r.filter_time_s = 12.5;
  r.dq_safe = Eigen::VectorXd::LinSpaced(7, 0.1, 0.7);
  r.touching.count = 2;
  r.touching.row[0] = 5;
  r.touching.k[0] = -1e-4;
  r.touching.row[1] = 9;
  r.touching.k[1] = -2e-4;
  std::vector<std::uint8_t> reply(replyBytes(7));
  encodeReply(r, reply.data());
  RobotReply s;
  s.dq_safe.setZero(7);
  ASSERT_TRUE(decodeReply(reply.data(), reply.size(), 7, &s));
  EXPECT_EQ(s.sequence, 77u);
  EXPECT_EQ(s.status, FilterStatus::kStale);
  EXPECT_EQ(s.stale_inputs, kStalePerception | kStaleAction);
  EXPECT_EQ(s.k_max, r.k_max);
  EXPECT_EQ(s.k_max_row, 42);
  EXPECT_EQ(s.perception_age_s, 0.6);
  EXPECT_EQ(s.filter_time_s, 12.5);
  EXPECT_EQ(s.dq_safe, r.dq_safe);
  ASSERT_EQ(s.touching.count, 2);
  EXPECT_EQ(s.touching.row[1], 9);
  EXPECT_EQ(s.touching.k[1], -2e-4);
}

TEST(RobotLink, MalformedDatagramsAreRefused) {
  RobotRequest a;
  a.q.setZero(7);
  a.dq_policy.setZero(7);
  std::vector<std::uint8_t> bytes(requestBytes(7));
  encodeRequest(a, bytes.data());
  RobotRequest b = a;
  const char* why = nullptr;
  EXPECT_FALSE(decodeRequest(bytes.data(), bytes.size() - 1, 7, &b, &why));
  EXPECT_STREQ(why, "wrong size for a request of this robot");
  EXPECT_FALSE(decodeRequest(bytes.data(), bytes.size(), 6, &b, &why)) << "a 6-joint server";
  auto spoiled = bytes;
  spoiled[0] = 'X';
  EXPECT_FALSE(decodeRequest(spoiled.data(), spoiled.size(), 7, &b, &why));
  EXPECT_STREQ(why, "not a request: the magic is not TGQ1");
  spoiled = bytes;
  spoiled[4] = 6;  // says 6 joints in a 7-joint-sized datagram
  EXPECT_FALSE(decodeRequest(spoiled.data(), spoiled.size(), 7, &b, &why));
  EXPECT_STREQ(why, "joint count is not the robot's");
  RobotReply r;
  r.dq_safe.setZero(7);
  std::vector<std::uint8_t> reply(replyBytes(7));
  encodeReply(r, reply.data());
  reply[16] = 9;  // status
  EXPECT_FALSE(decodeReply(reply.data(), reply.size(), 7, &r, &why));
  EXPECT_STREQ(why, "unknown status");
  EXPECT_FALSE(RobotLinkServer::bind("tcp://127.0.0.1:0", 7).ok());
  EXPECT_FALSE(RobotLinkServer::bind("udp://127.0.0.1:0", 0).ok());
  EXPECT_FALSE(RobotLinkClient::connect("udp://127.0.0.1", 7).ok());
}

struct Pick {
  Robot robot = loadBundled("fr3");
  AtacomFilter make() {
    std::mt19937 rng(3);
    RowSetOptions o;
    o.scene_links = *robot.config.scene_links;
    return AtacomFilter::create(RowSet::build(robot.model, robot.cover, tableWithBoxes(rng, 2), o).value(),
                                pickPreset(robot.model))
        .value();
  }
};

TEST(RobotLink, OverLoopbackTheClientGetsTheInProcessStep) {
  Pick p;
  AtacomFilter served = p.make(), reference = p.make();
  auto server = RobotLinkServer::bind("udp://127.0.0.1:0", 7);
  ASSERT_TRUE(server.ok()) << server.message();
  std::atomic<bool> stop{false};
  std::thread thread([&] {
    while (!stop.load())
      server->serveOne(0.05, [&](const RobotRequest& request, RobotReply& reply) {
        const FilterStep r = served.step(request.q, request.dq_policy,
                                         StepTimes{request.state_time_s, request.action_time_s, request.state_time_s},
                                         reply.dq_safe);
        reply.status = r.status;
        reply.stale_inputs = r.stale_inputs;
        reply.k_max = r.k_max;
        reply.k_max_row = r.k_max_row;
        reply.perception_age_s = r.perception_age_s;
        reply.filter_time_s = request.state_time_s;
        reply.touching = r.touching_rows;
      });
  });
  auto client = RobotLinkClient::connect("udp://127.0.0.1:" + std::to_string(server->port()), 7);
  ASSERT_TRUE(client.ok()) << client.message();
  Eigen::VectorXd q(7), dq = Eigen::VectorXd::Constant(7, 0.4), expected(7);
  q << 0, -0.5, 0, -2.0, 0, 1.8, 0.7;
  RobotReply reply;
  reply.dq_safe.setZero(7);
  std::vector<double> round_trip_us;
  const double dt = reference.config().dt_s;
  for (int i = 0; i < 2000; ++i) {
    double t = i * dt, t_action = t;
    Eigen::VectorXd q_sent = q;
    if (i % 500 == 250) q_sent[3] = std::nan("");  // a robot sending NaN
    if (i % 500 >= 400) t_action = 0;               // the policy stopped: stale
    const auto start = std::chrono::steady_clock::now();
    ASSERT_TRUE(client->call(q_sent, dq, t, t_action, 1.0, &reply)) << i;
    round_trip_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
    const FilterStep r = reference.step(q_sent, dq, StepTimes{t, t_action, t}, expected);
    ASSERT_EQ(reply.status, r.status) << i;
    ASSERT_EQ(reply.dq_safe, expected) << i;
    ASSERT_EQ(reply.touching.count, r.touching_rows.count) << i;
    if (i % 500 == 250) {
      EXPECT_EQ(reply.status, FilterStatus::kInvalid);
    }
    if (i % 500 == 450) {
      EXPECT_EQ(reply.stale_inputs, kStaleAction);
    }
    if (reply.status != FilterStatus::kInvalid) q += dt * reply.dq_safe;
  }
  // a datagram that is not a request is not answered: the client's call times out
  std::sort(round_trip_us.begin(), round_trip_us.end());
  std::printf("robot link round trip over loopback (filter step included): p50 %.0f us, p99 %.0f us, max %.0f us\n",
              round_trip_us[round_trip_us.size() / 2], round_trip_us[round_trip_us.size() * 99 / 100], round_trip_us.back());
  auto junk = RobotLinkClient::connect("udp://127.0.0.1:" + std::to_string(server->port()), 6);  // the wrong robot
  ASSERT_TRUE(junk.ok());
  RobotReply none;
  none.dq_safe.setZero(6);
  EXPECT_FALSE(junk->call(Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6), 0, 0, 0.1, &none));
  stop = true;
  thread.join();
  EXPECT_EQ(server->served(), 2000);
  EXPECT_EQ(server->malformed(), 1);
}

}  // namespace
}  // namespace tangent::constraints
