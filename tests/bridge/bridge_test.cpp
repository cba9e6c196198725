// The bridge's pure parts: the Foxglove protocol messages and client input (bounded), the
// per-client queue, and the scene built from ground truth.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "pivot/bridge/foxglove_protocol.hpp"
#include "pivot/bridge/client_session.hpp"
#include "pivot/bridge/latest_per_channel.hpp"
#include "pivot/model/body_states.hpp"
#include "pivot/viz/estimate_pose.hpp"
#include "pivot/viz/scene_update.hpp"
#include "pivot/viz/view_update.hpp"
#include "test_support.hpp"

using namespace pivot;
using namespace pivot::bridge;
using nlohmann::json;

TEST(FoxgloveProtocol, ServerMessagesAndTheBinaryFrame) {
  const json info = json::parse(server_info_json("pivot bridge", "s1"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "pivot bridge");
  EXPECT_TRUE(info["capabilities"].empty());  // no client publishing
  EXPECT_TRUE(info["metadata"].empty());
  EXPECT_EQ(json::parse(server_info_json("pivot bridge", "s1", false, "off (--insecure)"))["metadata"]["dds_security"], "off (--insecure)");
  const json adv = json::parse(advertise_json({{3, "SensorState", "cdr", "pivot::msg::SensorState", "module pivot {};", "omgidl"}}));
  EXPECT_EQ(adv["channels"][0]["id"], 3);
  EXPECT_EQ(adv["channels"][0]["schemaEncoding"], "omgidl");
  const std::uint8_t payload[3] = {0xaa, 0xbb, 0xcc};
  const auto f = message_data_frame(0x01020304u, 0x1122334455667788ull, payload, 3);
  ASSERT_EQ(f.size(), 16u);
  EXPECT_EQ(f[0], 0x01);
  EXPECT_EQ(f[1], 0x04);  // little endian
  EXPECT_EQ(f[4], 0x01);
  EXPECT_EQ(f[5], 0x88);
  EXPECT_EQ(f[12], 0x11);
  EXPECT_EQ(f[15], 0xcc);
}

TEST(FoxgloveProtocol, ClientMessagesAreBounded) {
  const auto s = parse_client_text(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":5},{"id":1,"channelId":6}]})");
  ASSERT_TRUE(std::holds_alternative<Subscribe>(s));
  EXPECT_EQ(std::get<Subscribe>(s).subscriptions[1].channel_id, 6u);
  const auto u = parse_client_text(R"({"op":"unsubscribe","subscriptionIds":[0,1]})");
  ASSERT_TRUE(std::holds_alternative<Unsubscribe>(u));
  auto refused = [](const std::string& text) {
    const auto m = parse_client_text(text);
    return std::holds_alternative<Refused>(m) ? std::get<Refused>(m).reason : std::string();
  };
  EXPECT_TRUE(std::holds_alternative<ClientAdvertise>(parse_client_text(R"({"op":"advertise","channels":[]})")));  // the session decides
  EXPECT_NE(refused(R"({"op":"advertise","channels":[{"id":1,"topic":7,"encoding":"cdr"}]})").find("'topic' must be a string"),
            std::string::npos);
  EXPECT_NE(refused(R"({"op":"advertise","channels":[{"id":1,"topic":")" + std::string(300, 'a') + R"(","encoding":"cdr"}]})").find("256"),
            std::string::npos);
  const std::uint8_t bad_op[6] = {2, 0, 0, 0, 0, 0};
  EXPECT_TRUE(std::holds_alternative<Refused>(parse_client_binary(bad_op, sizeof bad_op)));
  EXPECT_NE(refused("not json").find("not a JSON object"), std::string::npos);
  EXPECT_NE(refused(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":5}]})").find("unsigned"), std::string::npos);
  EXPECT_NE(refused(R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":5}]})").find("32-bit"), std::string::npos);
  EXPECT_NE(refused(R"({"op":"subscribe"})").find("malformed"), std::string::npos);
  EXPECT_NE(refused(std::string(100, '[') + std::string(100, ']')).find("deeper"), std::string::npos);
  EXPECT_NE(refused(std::string(70000, ' ')).find("limit"), std::string::npos);
  std::string many = R"({"op":"subscribe","subscriptions":[)";
  for (int i = 0; i < 300; ++i) many += (i ? "," : "") + std::string(R"({"id":1,"channelId":1})");
  EXPECT_NE(refused(many + "]}").find("256"), std::string::npos);
  EXPECT_NE(refused(R"({"op":"publish"})").find("unknown op"), std::string::npos);
}

TEST(LatestPerChannel, KeepsUpToCapacityNewestAndCountsTheDropped) {
  LatestPerChannel q(3);
  for (std::uint8_t i = 0; i < 5; ++i) q.put(7, {i});
  q.put(8, {100});
  EXPECT_EQ(q.pending(), 4u);
  EXPECT_EQ(q.dropped(), 2u);  // samples 0 and 1 of subscription 7
  const auto out = q.take_all();
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0].frame[0], 2);  // in the order they were put
  EXPECT_EQ(out[2].frame[0], 4);
  EXPECT_EQ(out[3].frame[0], 100);
  EXPECT_EQ(q.pending(), 0u);
  EXPECT_EQ(q.pending_bytes(), 0u);
  q.put(9, {1, 2, 3});
  EXPECT_EQ(q.pending_bytes(), 3u);
  q.forget(9);
  EXPECT_EQ(q.pending(), 0u);
  EXPECT_EQ(q.dropped(), 2u);
}

TEST(SceneUpdate, LinksSitOnTheGroundTruth) {
  GroundTruthSample g;
  const RobotParameters& p = test::robot().params();
  g.stamp_ns = 12'345'678'901;
  for (int l = 0; l < kNumLinks; ++l) {
    g.bodies[l].p = Eigen::Vector3d(1.0 + l, 0.1 * l, 0.5);
    g.bodies[l].R = Eigen::AngleAxisd(0.2 * l, Eigen::Vector3d::UnitY()).toRotationMatrix();
  }
  g.frame.origin = Eigen::Vector3d(1.2, -0.1, 0);
  const json s = json::parse(viz::scene_update_json(g, p));
  const json& e = s["entities"][0];
  EXPECT_EQ(e["timestamp"]["sec"], 12);
  EXPECT_EQ(e["timestamp"]["nsec"], 345678901);
  EXPECT_EQ(e["cubes"][0]["pose"]["position"]["x"], 1.0);  // torso at its COM
  EXPECT_EQ(e["cylinders"].size(), 4u);
  // A femur cylinder: centred between hip (COM + femur_com up its axis) and knee.
  const viz::LinkPrimitive f = viz::link_primitive(g, p, 1);
  const Eigen::Vector3d hip = g.bodies[1].p + g.bodies[1].R * Eigen::Vector3d(0, 0, p.femur_com);
  const Eigen::Vector3d knee = hip - g.bodies[1].R * Eigen::Vector3d(0, 0, p.femur_length);
  EXPECT_TRUE(f.center.isApprox((hip + knee) / 2, 1e-12));
  EXPECT_NEAR(e["cylinders"][0]["pose"]["position"]["x"].get<double>(), f.center.x(), 1e-8);
  EXPECT_EQ(e["cylinders"][0]["size"]["z"], p.femur_length);
  EXPECT_EQ(e["spheres"][0]["pose"]["position"]["x"], 1.2);  // the stance foot
  EXPECT_NO_THROW(json::parse(viz::scene_update_json_schema()));
}

TEST(ClientSession, SubscribesRefusesAndQueuesPerSubscription) {
  ClientSession c(4);
  const auto exists = [](std::uint32_t ch) { return ch == 1 || ch == 2; };
  EXPECT_TRUE(c.on_text(R"({"op":"subscribe","subscriptions":[{"id":10,"channelId":1},{"id":11,"channelId":1}]})", exists).empty());
  const auto r = c.on_text(R"({"op":"subscribe","subscriptions":[{"id":12,"channelId":9}]})", exists);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NE(r[0].find("no channel 9"), std::string::npos);
  EXPECT_EQ(c.subscriptions(), 2u);
  const std::uint8_t sample[2] = {7, 8};
  c.deliver(1, 5, sample, 2);
  c.deliver(2, 5, sample, 2);  // nobody subscribed to channel 2
  auto out = c.queue().take_all();
  ASSERT_EQ(out.size(), 2u);  // once per subscription to channel 1
  EXPECT_EQ(out[0].frame[1], 10);
  EXPECT_EQ(out[1].frame[1], 11);
  EXPECT_EQ(out[0].frame.size(), 15u);
  c.on_text(R"({"op":"unsubscribe","subscriptionIds":[10]})", exists);
  c.deliver(1, 6, sample, 2);
  EXPECT_EQ(c.queue().take_all().size(), 1u);
  const std::uint8_t frame[9] = {1, 5, 0, 0, 0, 0, 1, 0, 0};
  EXPECT_TRUE(std::holds_alternative<std::string>(c.on_binary(frame, sizeof frame)));  // reads only
  const auto adv = c.on_text(
      R"({"op":"advertise","channels":[{"id":5,"topic":"SimControl","encoding":"cdr","schemaName":"pivot::msg::SimControl"}]})", exists);
  ASSERT_EQ(adv.size(), 1u);
  EXPECT_NE(adv[0].find("reads only"), std::string::npos);
  EXPECT_EQ(c.refused(), 3u);
}

TEST(ClientSession, PublishesOnlyOnTheAllowedTopics) {
  ClientSession c(4, {"SimControl"});
  const auto none = [](std::uint32_t) { return false; };
  EXPECT_TRUE(
      c.on_text(R"({"op":"advertise","channels":[{"id":5,"topic":"SimControl","encoding":"cdr","schemaName":"pivot::msg::SimControl"}]})",
                none)
          .empty());
  const auto bad =
      c.on_text(R"({"op":"advertise","channels":[{"id":6,"topic":"JointCommand","encoding":"cdr","schemaName":"pivot::msg::JointCommand"},)"
                R"({"id":7,"topic":"SimControl","encoding":"json","schemaName":"x"}]})",
                none);
  ASSERT_EQ(bad.size(), 2u);
  EXPECT_NE(bad[0].find("JointCommand is not allowed"), std::string::npos);
  EXPECT_NE(bad[1].find("only cdr"), std::string::npos);
  const std::uint8_t frame[11] = {1, 5, 0, 0, 0, 0, 1, 0, 0, 42, 43};
  const auto p = c.on_binary(frame, sizeof frame);
  ASSERT_TRUE(std::holds_alternative<Publication>(p));
  EXPECT_EQ(std::get<Publication>(p).topic, "SimControl");
  EXPECT_EQ(std::get<Publication>(p).type_name, "pivot::msg::SimControl");
  EXPECT_EQ(std::get<Publication>(p).cdr.size(), 6u);
  const std::uint8_t unknown[9] = {1, 6, 0, 0, 0, 0, 1, 0, 0};
  EXPECT_TRUE(std::holds_alternative<std::string>(c.on_binary(unknown, sizeof unknown)));  // channel 6 was refused
  const std::uint8_t short_frame[3] = {1, 5, 0};
  EXPECT_TRUE(std::holds_alternative<std::string>(c.on_binary(short_frame, sizeof short_frame)));
  EXPECT_EQ(c.published(), 1u);
  EXPECT_EQ(c.refused(), 4u);
}

TEST(SceneUpdate, OnHardwareTheEstimateIsDrawnInTheStanceFrame) {
  const BipedModel& model = test::robot();
  std::mt19937 rng(5);
  RobotStateSample s;
  s.stance = Leg::Left;
  s.step_index = 3;
  s.q = test::random_posture(rng);
  s.qd = test::random_velocity(rng);
  s.com = model.com<double>(s.q);
  const GroundTruthSample g = viz::pose_from_estimate(model, s);
  // The stance foot sits at the frame's origin, the COM where the model puts it.
  EXPECT_LT(foot_position(model, g.bodies, Leg::Left).norm(), 1e-9);
  EXPECT_TRUE(g.com.isApprox(g.frame.point_to_world(model.com<double>(s.q)), 1e-12));
  EXPECT_EQ(g.step_index, 3u);
  const json scene = json::parse(viz::scene_update_json(g, model.params()));
  EXPECT_EQ(scene["entities"][0]["spheres"][0]["pose"]["position"]["x"], 0.0);
}

TEST(ViewUpdate, CarriesThePlantsLateCommandTicksAndItsServices) {
  GroundTruthSample g;
  g.late_command_ticks = 7;
  viz::ServiceView plant;
  plant.state = "RUNNING";
  plant.inputs_lost = 3;
  const json v = json::parse(viz::view_json(g, 67.7, 250, {{"plant", plant}}));
  EXPECT_EQ(v["late_command_ticks"], 7);
  EXPECT_EQ(v["services"][0]["inputs_lost"], 3);
  const json schema = json::parse(viz::view_json_schema());
  EXPECT_EQ(schema["properties"]["late_command_ticks"]["type"], "integer");
}

TEST(ViewUpdate, GivesTheComAndTheStanceFootInTheWorld) {
  GroundTruthSample g;
  g.com = Eigen::Vector3d(1.5, -0.1, 0.9);
  g.frame.origin = Eigen::Vector3d(1.2, -0.08, 0.0);
  const json v = json::parse(viz::view_json(g, 67.7, 250, {}));
  EXPECT_EQ(v["com"], json::array({1.5, -0.1, 0.9}));
  EXPECT_EQ(v["stance_foot"], json::array({1.2, -0.08, 0.0}));
  EXPECT_EQ(json::parse(viz::view_json_schema())["properties"]["stance_foot"]["type"], "array");
}

TEST(ViewUpdate, NamesTheJointOfEachTorque) {
  GroundTruthSample g;
  g.applied_torque << 1, 2, 3, 4, 5, 6;
  const json v = json::parse(viz::view_json(g, 67.7, 250, {}));
  ASSERT_EQ(v["torque_joints"].size(), v["torque"].size());
  EXPECT_EQ(v["torque_joints"][0], "right_hip_roll");
  EXPECT_EQ(v["torque_joints"][5], "left_knee");
  EXPECT_EQ(v["torque"][2], 3.0);
  EXPECT_EQ(json::parse(viz::view_json_schema())["properties"]["torque_joints"]["items"]["type"], "string");
}
