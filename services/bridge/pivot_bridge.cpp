// pivot bridge: a Foxglove WebSocket server (foxglove.websocket.v1) for the DDS domain, read
// only unless --allow-publish names topics clients may publish on. Every topic whose writers carry XTypes type information is advertised with its OMG IDL
// schema and sent as CDR; the robot is also sent as a foxglove.SceneUpdate (JSON) built from
// GroundTruth (on hardware: from RobotState and the model). Each client gets, per subscription, the newest sample it can take
// (pivot::bridge::LatestPerChannel): a slow client drops samples, never slows the stack.
// With --web DIR the same port serves the live view (pivot view). Binds 127.0.0.1 by default.
// With --play FILE.mcap it joins no DDS domain: it plays the recording (pivot::tap::
// RecordingPlayer: play, pause, seek, step, speed, from the page through POST /playback) onto
// an isolated domain of its own, where its readers decode the samples as they would live.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <nlohmann/json.hpp>

#include "GroundTruth.h"
#include "RobotState.h"
#include "ServiceStatus.h"
#include "pivot/bridge/access_gate.hpp"
#include "pivot/bridge/foxglove_protocol.hpp"
#include "pivot/bridge/client_session.hpp"
#include "pivot/config/yaml_reader.hpp"
#include "pivot/dds/convert.hpp"
#include "pivot/dds/dds.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/log.hpp"
#include "pivot/log_throttle.hpp"
#include "pivot/dds/raw_cdr_type.hpp"
#include "pivot/dds/recording_playback.hpp"
#include "pivot/dds/security.hpp"
#include "pivot/model/robot_parameters_config.hpp"
#include "pivot/tap/idl_text.hpp"
#include "pivot/viz/estimate_pose.hpp"
#include "pivot/plant/plant_config_loader.hpp"
#include "pivot/terrain/terrain_loader.hpp"
#include "pivot/viz/scene_update.hpp"
#include "pivot/viz/terrain_scene.hpp"
#include "pivot/viz/service_table.hpp"
#include "pivot/viz/view_update.hpp"
#include "pivot/dds/topic_probe.hpp"

namespace {

using namespace pivot;
using Server = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
namespace fs = std::filesystem;

constexpr std::uint32_t kSceneChannel = 1, kViewChannel = 2, kTerrainChannel = 3;
constexpr const char* kSceneTopic = "/pivot/scene";
constexpr const char* kViewTopic = "/pivot/view";

constexpr double kSceneRateHz = 30;

struct BridgeOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 8765;
  std::string web_dir;
  std::size_t max_client_buffer = 1 << 20;  // bytes in a connection's send buffer before we hold back
  std::set<std::string> publish_topics;     // --allow-publish: topics clients may publish on
  bridge::AccessConfig access;              // token, origins, max clients, idle timeout
  std::string token_file;                   // --token-file: the token written there (0600)
  std::string play;                         // --play: an MCAP recording instead of a domain
  Terrain terrain;                          // the ground drawn on /pivot/terrain (--terrain, else plant.yaml's)
};

constexpr double kTerrainResendS = 2;  // a client that came since gets the ground within this long

constexpr int kPlaybackDomain = 232;  // the isolated domain a recording is played onto (in this process only)

// --allow-publish under DDS Security: the bridge's identity must be granted a writer on `topic`
// (deploy/launch/topics.yaml; the `bridge` identity writes nothing, `operator` the operator's
// topics), or a client's publication would fail at its first sample. Checked at the start with
// a writer created and deleted at once (its type a placeholder: the grant is by topic name).
void check_may_publish(const dds::Participant& p, const std::string& topic, const std::string& identity) {
  struct ddsi_sertype* st = tap::make_raw_cdr_type("pivot::bridge::PublishCheck", false);
  const dds_entity_t t = dds_create_topic_sertype(p.get(), topic.c_str(), &st, nullptr, nullptr, nullptr);
  const dds_entity_t w = t < 0 ? t : dds_create_writer(p.get(), t, nullptr, nullptr);
  if (w >= 0) dds_delete(w);
  if (t >= 0) dds_delete(t);
  if (w < 0)
    throw dds::UsageError("--allow-publish " + topic + ": the identity '" + identity + "' may not publish it (" + dds_strretcode(w) +
                          "; deploy/launch/topics.yaml: give the bridge an identity granted it, e.g. --identity operator)");
  log::info("--allow-publish ", topic, ": the identity '", identity, "' is granted it");
}

class Bridge {
 public:
  // `p` bridges the topics (typeless readers); `scene` reads GroundTruth typed, for the scene
  // (a participant cannot hold two types of one topic).
  // `playback`: the recording played instead of a domain (--play), or null.
  Bridge(const BridgeOptions& o, const dds::Participant& p, const dds::Participant& scene, const RobotParameters& robot,
         tap::RecordingPlayback* playback = nullptr)
      : o_(o), p_(p), scene_p_(scene), robot_(robot), model_(robot), types_(p.get()), gate_(o.access), playback_(playback) {
    ws_.clear_access_channels(websocketpp::log::alevel::all);
    ws_.clear_error_channels(websocketpp::log::elevel::all);
    ws_.init_asio();
    ws_.set_reuse_addr(true);
    ws_.set_max_message_size(bridge::kMaxClientFrameBytes);
    ws_.set_max_http_body_size(4096);
    ws_.set_validate_handler([this](Hdl h) { return validate(h); });
    ws_.set_open_handler([this](Hdl h) { open(h); });
    ws_.set_close_handler([this](Hdl h) { close(h); });
    ws_.set_message_handler([this](Hdl h, Server::message_ptr m) { message(h, m); });
    ws_.set_http_handler([this](Hdl h) { http(h); });
    channels_[kSceneChannel] = {kSceneChannel, kSceneTopic, "json", viz::kSceneUpdateSchemaName, viz::scene_update_json_schema(),
                                "jsonschema"};
    channels_[kViewChannel] = {kViewChannel, kViewTopic, "json", viz::kViewSchemaName, viz::view_json_schema(), "jsonschema"};
    if (draws_terrain())
      channels_[kTerrainChannel] = {
          kTerrainChannel, viz::kTerrainSceneTopic, "json", viz::kSceneUpdateSchemaName, viz::terrain_scene_json_schema(), "jsonschema"};
    asio::error_code ec;
    ws_.listen(asio::ip::tcp::endpoint(asio::ip::make_address(o.address), o.port), ec);
    if (ec) throw std::runtime_error("cannot listen on " + o.address + ":" + std::to_string(o.port) + ": " + ec.message());
    ws_.start_accept();
    io_ = std::thread([this] { ws_.run(); });
    const std::string q = o.access.token.empty() ? "" : "/?token=" + o.access.token;
    log::info("Foxglove WebSocket server on ws://", o.address, ":", o.port, q,
              o.web_dir.empty() ? "" : " (live view: http://" + o.address + ":" + std::to_string(o.port) + (q.empty() ? "/" : q) + ")");
  }
  ~Bridge() {
    ws_.get_io_service().post([this] {
      asio::error_code ec;
      ws_.stop_listening(ec);
      std::lock_guard lock(mutex_);
      for (auto& [h, c] : clients_) ws_.close(h, websocketpp::close::status::going_away, "bridge stopping", ec);
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ws_.stop();
    if (io_.joinable()) io_.join();
  }

  void run(double seconds) {
    const auto start = std::chrono::steady_clock::now();
    auto next_survey = start, next_scene = start, next_report = start + std::chrono::seconds(5), terrain_due = start;
    viz::TerrainWindowTracker terrain_window(o_.terrain);
    std::optional<viz::TerrainWindow> window;
    dds::Topic tt(scene_p_, &pivot_msg_GroundTruth_desc, "GroundTruth", dds::qos::stream());
    dds::Reader<pivot_msg_GroundTruth> truth(scene_p_, tt, dds::qos::stream_history(4));
    dds::Topic ts(scene_p_, &pivot_msg_ServiceStatus_desc, "ServiceStatus", dds::qos::status());
    dds::Reader<pivot_msg_ServiceStatus> status(scene_p_, ts, dds::qos::status_reader());
    viz::ServiceTable table;
    // On hardware (no GroundTruth for 0.5 s) the scene shows the estimate, in the stance frame.
    dds::Topic tr(scene_p_, &pivot_msg_RobotState_desc, "RobotState", dds::qos::stream());
    dds::Reader<pivot_msg_RobotState> estimates(scene_p_, tr, dds::qos::stream_history(4));
    auto last_truth = start - std::chrono::seconds(10);
    std::optional<GroundTruthSample> newest, shown;  // the next to show, the last shown
    auto shown_at = start;
    while (!dds::stop_requested() && !(seconds > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(seconds))) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= next_survey) {
        close_idle();
        discover();
        next_survey = now + std::chrono::seconds(1);
      }
      bool any = false;
      for (auto& [id, tap] : taps_)
        for (auto& s : tap->take()) {
          deliver(id, s.receive_ns, s.bytes.data(), s.bytes.size());
          any = true;
        }
      while (auto g = truth.take()) {  // the newest waits for the next scene time (a paused playback's last one too)
        newest = dds::from_msg(*g);
        last_truth = now;
      }
      while (auto r = estimates.take())
        if (now - last_truth > std::chrono::milliseconds(500) && !dds::robot_state_problem(*r))
          newest = viz::pose_from_estimate(model_, dds::from_msg(*r));
      const double now_s = std::chrono::duration<double>(now - start).count();
      while (auto h = status.take())
        table.heartbeat({h->name, dds::service_state_name(h->state), h->pid, h->uptime_s, h->loop_rate_hz, h->rejected, h->inputs_lost,
                         h->fallbacks, h->source_switches, h->last_error, h->helper_restarts},
                        now_s);
      // Without a new sample for a second (a paused playback, a stalled plant), the last picture
      // again, with the services' table as it is now: a client that came since sees the robot.
      if (!newest && shown && now - shown_at > std::chrono::seconds(1)) newest = shown;
      if (newest && now >= next_scene) {
        const GroundTruthSample& g = *newest;
        shown = newest, shown_at = now;
        const std::string scene = viz::scene_update_json(g, robot_, o_.terrain.flat());
        deliver(kSceneChannel, dds::wall_ns(), reinterpret_cast<const std::uint8_t*>(scene.data()), scene.size());
        // The ground around the robot: a new window as it walks on, the current one again for
        // clients that came since
        if (draws_terrain()) {
          if (auto w = terrain_window.update(g.frame.origin.x(), g.frame.origin.y())) window = *w, terrain_due = now;
          if (window && now >= terrain_due) {
            const std::string t = viz::terrain_scene_json(o_.terrain, *window, dds::wall_ns());
            deliver(kTerrainChannel, dds::wall_ns(), reinterpret_cast<const std::uint8_t*>(t.data()), t.size());
            terrain_due =
                now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(kTerrainResendS));
          }
        }
        const std::string view = viz::view_json(g, robot_.total_mass(), robot_.torque_limit, table.rows(now_s));
        deliver(kViewChannel, dds::wall_ns(), reinterpret_cast<const std::uint8_t*>(view.data()), view.size());
        next_scene = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1 / kSceneRateHz));
        newest.reset();
        any = true;
      }
      if (any) ws_.get_io_service().post([this] { flush(); });
      if (now >= next_report) {
        report();
        next_report = now + std::chrono::seconds(5);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    report();
  }

 private:
  // The gate's verdict on a request; a refusal is logged (throttled) and answered 403.
  template <class Con>
  bool admitted(const Con& con, std::size_t open_clients) {
    const bridge::AccessVerdict v =
        gate_.check(con->get_resource(), con->get_request_header("Origin"), open_clients, con->get_request_header("Cookie"));
    if (v.allowed) return true;
    con->set_status(websocketpp::http::status_code::forbidden);
    con->set_body("refused: " + v.reason + "\n");
    if (const auto n = throttle_.admit(std::string("refused-") + bridge::refusal_name(v.refusal), dds::steady_seconds()))
      log::warn("refused a client: ", v.reason, *n ? log::cat(" (+", *n, " similar)") : std::string());
    return false;
  }
  bool validate(Hdl h) {
    auto con = ws_.get_con_from_hdl(h);
    std::size_t open_clients;
    {
      std::lock_guard lock(mutex_);
      open_clients = clients_.size();
    }
    if (!admitted(con, open_clients)) return false;
    for (const auto& p : con->get_requested_subprotocols())
      if (p == bridge::kSubprotocol) {
        con->select_subprotocol(p);
        return true;
      }
    log::warn("refused a WebSocket client without subprotocol ", bridge::kSubprotocol);
    return false;
  }
  void open(Hdl h) {
    std::vector<bridge::Channel> list;
    {
      std::lock_guard lock(mutex_);
      clients_.emplace(h, bridge::ClientSession(64, o_.publish_topics));
      opened_[h] = {dds::steady_seconds(), -1};
      for (const auto& [id, c] : channels_) list.push_back(c);
    }
    const std::string security = playback_               ? "not on DDS: playing " + o_.play
                                 : p_.identity().empty() ? "off (--insecure)"
                                                         : "secured as identity " + p_.identity();
    send_text(h, bridge::server_info_json("pivot bridge", std::to_string(dds::wall_ns()), !o_.publish_topics.empty(), security));
    send_text(h, bridge::advertise_json(list));
    log::info("client connected (", clients_.size(), " now)");
  }
  void close(Hdl h) {
    std::lock_guard lock(mutex_);
    const auto it = clients_.find(h);
    if (it != clients_.end()) {
      log::info("client left: ", it->second.sent(), " messages sent, ", it->second.queue().dropped(), " dropped (slow client), ",
                it->second.refused(), " requests refused");
      clients_.erase(it);
    }
    opened_.erase(h);
  }
  // What the client asks for: pivot::bridge::ClientSession decides, the replies go back.
  void message(Hdl h, Server::message_ptr m) {
    std::lock_guard lock(mutex_);
    auto it = clients_.find(h);
    if (it == clients_.end()) return;
    if (m->get_opcode() == websocketpp::frame::opcode::text) {
      for (const auto& r : it->second.on_text(m->get_payload(), [this](std::uint32_t c) { return channels_.count(c) > 0; }))
        send_text(h, r);
      return;
    }
    const std::string& bytes = m->get_payload();
    auto p = it->second.on_binary(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    if (auto* refusal = std::get_if<std::string>(&p)) {
      send_text(h, *refusal);
      return;
    }
    try {
      publish(std::get<bridge::Publication>(p));
    } catch (const std::exception& e) {
      send_text(h, bridge::status_json(2, e.what()));
      if (throttle_.admit("publish", dds::steady_seconds())) log::warn("client publication refused: ", e.what());
    }
  }

  // --allow-publish: a client's CDR sample written to DDS unchanged, by one raw writer per topic.
  void publish(const bridge::Publication& p) {
    auto it = writers_.find(p.topic);
    if (it == writers_.end()) {
      struct ddsi_sertype* st = tap::make_raw_cdr_type(p.type_name, false);
      const dds_entity_t topic = dds_create_topic_sertype(scene_p_.get(), p.topic.c_str(), &st, nullptr, nullptr, nullptr);
      if (topic < 0) throw std::runtime_error("cannot create topic " + p.topic + ": " + dds_strretcode(topic));
      dds_qos_t* q = dds_create_qos();
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
      const dds_entity_t w = dds_create_writer(scene_p_.get(), topic, q, nullptr);
      dds_delete_qos(q);
      if (w < 0) throw std::runtime_error("cannot create a writer on " + p.topic + ": " + dds_strretcode(w));
      it = writers_.emplace(p.topic, std::make_pair(w, st)).first;
      log::info("a client publishes on ", p.topic, " (", p.type_name, ")");
    }
    const dds_return_t rc = dds_writecdr(it->second.first, tap::make_raw_cdr_sample(it->second.second, p.cdr, dds_time()));
    if (rc < 0) throw std::runtime_error("write on " + p.topic + ": " + dds_strretcode(rc));
  }
  void send_text(Hdl h, const std::string& s) {
    asio::error_code ec;
    ws_.send(h, s, websocketpp::frame::opcode::text, ec);
  }

  // Serves the live view's files (GET only, inside --web).
  void http(Hdl h) {
    auto con = ws_.get_con_from_hdl(h);
    if (!admitted(con, 0)) return;
    std::string path = con->get_resource();
    if (const auto q = path.find('?'); q != std::string::npos) path.resize(q);
    if (path == "/playback") {  // the timeline: GET its state, POST a command (pivot::tap::RecordingPlayer::control)
      con->append_header("Content-Type", "application/json");
      con->append_header("Cache-Control", "no-store");
      if (!playback_) {
        con->set_status(websocketpp::http::status_code::not_found);
        con->set_body("{\"error\":\"not playing a recording\"}");
        return;
      }
      if (con->get_request().get_method() == "POST") {
        const auto [ok, reply] = playback_->control(con->get_request_body());
        con->set_status(ok ? websocketpp::http::status_code::ok : websocketpp::http::status_code::bad_request);
        con->set_body(ok ? reply : nlohmann::json{{"error", reply}}.dump());
        if (!ok && throttle_.admit("playback", dds::steady_seconds())) log::warn("playback command refused: ", reply);
        return;
      }
      con->set_status(websocketpp::http::status_code::ok);
      con->set_body(playback_->state());
      return;
    }
    if (path == "/") path = "/index.html";
    const fs::path file = fs::weakly_canonical(fs::path(o_.web_dir) / path.substr(1));
    const fs::path root = fs::weakly_canonical(o_.web_dir);
    const bool inside = !o_.web_dir.empty() && file.string().rfind(root.string(), 0) == 0;
    std::error_code ec;
    if (!inside || !fs::is_regular_file(file, ec) || fs::file_size(file, ec) > (8u << 20)) {
      con->set_status(websocketpp::http::status_code::not_found);
      con->set_body("not found\n");
      return;
    }
    std::ifstream f(file, std::ios::binary);
    const std::string body((std::istreambuf_iterator<char>(f)), {});
    const std::string ext = file.extension().string();
    const char* type = ext == ".html"                  ? "text/html; charset=utf-8"
                       : ext == ".js" || ext == ".mjs" ? "text/javascript"
                       : ext == ".css"                 ? "text/css"
                       : ext == ".png"                 ? "image/png"
                                                       : "application/octet-stream";
    con->append_header("Content-Type", type);
    con->append_header("Cache-Control", "no-store");
    if (!o_.access.token.empty())  // the page's own scripts and WebSocket carry it; no other site's page gets it
      con->append_header("Set-Cookie", std::string(bridge::kTokenCookie) + "=" + o_.access.token + "; Path=/; HttpOnly; SameSite=Strict");
    con->set_body(body);
    con->set_status(websocketpp::http::status_code::ok);
  }

  void discover() {
    const auto topics = tap::survey(p_.get(), std::chrono::milliseconds(50));
    for (const auto& [name, s] : topics) {
      if (!s.type_info || s.writers == 0 || known_topics_.count(name)) continue;
      try {
        auto t = std::make_unique<tap::TopicTap>(p_.get(), types_, name, std::chrono::milliseconds(2000), false);
        const std::uint32_t id = next_channel_++;
        bridge::Channel c{id, name, "cdr", t->type()->name.empty() ? t->type_name() : t->type()->name, tap::emit_idl(*t->type()), "omgidl"};
        known_topics_.insert(name);
        taps_[id] = std::move(t);
        std::lock_guard lock(mutex_);
        channels_[id] = c;
        const std::string adv = bridge::advertise_json({c});
        ws_.get_io_service().post([this, adv] {
          std::lock_guard lock(mutex_);
          for (auto& [h, cl] : clients_) send_text(h, adv);
        });
        log::info("advertising ", name, " (", c.schema_name, ") as channel ", id);
      } catch (const std::exception& e) {
        if (failed_topics_.insert(name).second) log::warn("cannot bridge ", name, ": ", e.what());
      }
    }
  }

  // A ground with height features or friction patches has its own channel; flat ground of one
  // friction is the robot scene's slab.
  bool draws_terrain() const { return !o_.terrain.flat() || !o_.terrain.friction.empty(); }

  void deliver(std::uint32_t channel, std::int64_t stamp_ns, const std::uint8_t* data, std::size_t size) {
    std::lock_guard lock(mutex_);
    for (auto& [h, c] : clients_) c.deliver(channel, static_cast<std::uint64_t>(stamp_ns), data, size);
  }

  // In the server's thread: what each client can take now; the rest waits, newest only.
  void flush() {
    std::lock_guard lock(mutex_);
    for (auto& [h, c] : clients_) {
      asio::error_code ec;
      auto con = ws_.get_con_from_hdl(h, ec);
      if (ec || con->get_buffered_amount() > o_.max_client_buffer) continue;
      for (auto& p : c.queue().take_all()) {
        ws_.send(h, p.frame.data(), p.frame.size(), websocketpp::frame::opcode::binary, ec);
        if (!ec) c.count_sent(1);
      }
    }
  }

  // Connections without a subscription for the gate's idle time: closed.
  void close_idle() {
    std::lock_guard lock(mutex_);
    const double now = dds::steady_seconds();
    for (auto& [h, c] : clients_) {
      auto& [opened, last_sub] = opened_[h];
      if (c.subscriptions() > 0) last_sub = now;
      if (!gate_.idle(opened, last_sub, c.subscriptions(), now)) continue;
      ++idle_closed_;
      log::info("closing an idle client (no subscription for ", o_.access.idle_s, " s)");
      opened = now;  // once
      ws_.get_io_service().post([this, h = h] {
        asio::error_code ec;
        ws_.close(h, websocketpp::close::status::policy_violation, "idle", ec);
      });
    }
  }

  void report() {
    std::lock_guard lock(mutex_);
    std::uint64_t sent = 0, dropped = 0;
    for (auto& [h, c] : clients_) {
      sent += c.sent();
      dropped += c.queue().dropped();
    }
    log::info(clients_.size(), " client(s), ", channels_.size(), " channels; sent ", sent, ", dropped for slow clients ", dropped,
              "; refused ", gate_.refused(bridge::Refusal::Token), " without the token, ", gate_.refused(bridge::Refusal::Origin),
              " of another origin, ", gate_.refused(bridge::Refusal::Full), " beyond ", o_.access.max_clients, " clients; ", idle_closed_,
              " closed idle");
  }

  BridgeOptions o_;
  const dds::Participant& p_;
  const dds::Participant& scene_p_;
  RobotParameters robot_;
  BipedModel model_;
  tap::TypeResolver types_;
  Server ws_;
  std::thread io_;
  std::mutex mutex_;
  std::map<Hdl, bridge::ClientSession, std::owner_less<Hdl>> clients_;
  std::map<Hdl, std::pair<double, double>, std::owner_less<Hdl>> opened_;  // opened, last subscribed
  bridge::AccessGate gate_;
  std::uint64_t idle_closed_ = 0;
  std::map<std::uint32_t, bridge::Channel> channels_;
  std::map<std::uint32_t, std::unique_ptr<tap::TopicTap>> taps_;
  std::set<std::string> known_topics_, failed_topics_;
  std::map<std::string, std::pair<dds_entity_t, struct ddsi_sertype*>> writers_;  // --allow-publish
  log::Throttle throttle_;
  std::uint32_t next_channel_ = 4;
  tap::RecordingPlayback* playback_;
};

}  // namespace

int main(int argc, char** argv) {
  const dds::ServiceSpec spec{
      "bridge",
      "",
      "Foxglove WebSocket bridge of the DDS domain (read only), and the live view.",
      {{"--port", "TCP port (default 8765)", CLI::Range(1, 65535)},
       {"--address", "address to bind (default 127.0.0.1)"},
       {"--web", "folder of the live view's page"},
       {"--identity", "DDS Security identity (e.g. bridge)"},
       {"--allow-publish", "topics clients may publish on, comma-separated (e.g. SimControl,GaitParametersCommand)"},
       {"--token-file", "write the access token to this file (0600), for scripts"},
       {"--allow-origin", "further allowed browser origins, comma-separated (default: the bridge's own)"},
       {"--max-clients", "connections at most (default 16)", CLI::Range(1, 1000)},
       {"--idle-s", "close a connection without a subscription after this long (default 60)", cli::Positive & CLI::Range(0.0, 86400.0)},
       {"--token", "random (default: a new token each start) | none (any program or page on this host may read every topic)",
        CLI::IsMember({"random", "none"})},
       {"--play", "an MCAP recording to play instead of a DDS domain (pivot view FILE.mcap): a timeline on the page", CLI::ExistingFile},
       {"--terrain", "the ground to draw: a terrain file (deploy/config/terrain/*.yaml; default plant.yaml's terrain:)"}}};
  return dds::service_main(argc, argv, spec, [](const dds::ServiceArgs& args) {
    log::service_name() = "bridge";
    BridgeOptions o;
    if (auto a = args.option("--address")) o.address = *a;
    if (auto p = args.option("--port")) o.port = static_cast<std::uint16_t>(std::stol(*p));  // checked: 1..65535
    if (auto w = args.option("--web")) o.web_dir = *w;
    if (auto t = args.option("--allow-publish")) {
      std::stringstream list(*t);
      for (std::string topic; std::getline(list, topic, ',');)
        if (!topic.empty()) o.publish_topics.insert(topic);
      log::warn("clients may publish on: ", *t);
    }
    if (auto id = args.option("--identity")) setenv("PIVOT_IDENTITY", id->c_str(), 1);
    const std::string token_mode = args.option("--token").value_or("random");
    if (token_mode == "none")
      log::warn("--token none: any program, and any web page open in a browser on this host, may read every topic");
    else
      o.access.token = bridge::random_token();
    o.access.origins = {"http://127.0.0.1:" + std::to_string(o.port), "http://localhost:" + std::to_string(o.port),
                        "http://" + o.address + ":" + std::to_string(o.port)};
    if (auto list = args.option("--allow-origin")) {
      std::stringstream in(*list);
      for (std::string origin; std::getline(in, origin, ',');)
        if (!origin.empty()) o.access.origins.insert(origin);
    }
    if (auto m = args.option("--max-clients")) o.access.max_clients = static_cast<std::size_t>(std::stol(*m));  // checked: 1..1000
    if (auto i = args.option("--idle-s")) o.access.idle_s = std::stod(*i);                                      // checked: (0, 86400]
    if (!o.publish_topics.empty() && o.access.token.empty())
      throw dds::UsageError("--allow-publish needs the token: not with --token none");
    if (auto f = args.option("--token-file")) {
      std::ofstream out(*f, std::ios::trunc);
      if (!out) throw std::runtime_error("cannot write the token file " + *f);
      fs::permissions(*f, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
      out << o.access.token << "\n";
    }
    if (o.address != "127.0.0.1" && o.address != "localhost") log::warn("binding ", o.address, ": reachable beyond this host");
    const RobotParameters robot = load_robot_parameters(resolve_config("robot.yaml"));
    {  // the ground the plant walks on, for the view (the controller never reads it)
      const std::string plant = resolve_config("plant.yaml");
      const std::string file =
          args.option("--terrain") ? resolve_config(*args.option("--terrain")) : plant_terrain_path(YamlReader::from_file(plant), plant);
      if (!file.empty()) o.terrain = load_terrain_file(file);
      if (!o.terrain.flat() || !o.terrain.friction.empty()) log::info("drawing the terrain of ", file, " on ", viz::kTerrainSceneTopic);
    }
    if (auto file = args.option("--play")) {  // no domain joined: the recording onto an isolated one
      if (!o.publish_topics.empty()) throw dds::UsageError("--allow-publish: a recording takes no publications");
      o.play = *file;
      const dds::Participant p = dds::Participant::isolated(kPlaybackDomain), scene = dds::Participant::isolated(kPlaybackDomain);
      tap::RecordingPlayback playback(p, *file);
      Bridge b(o, p, scene, robot, &playback);
      b.run(args.max_seconds);
      return 0;
    }
    log::info("DDS config ", dds::ensure_loopback_config());
    const int domain = dds::domain_from_env(args.domain.value_or(0));
    const dds::Participant p(domain), scene(domain);
    if (const auto id = dds::security_identity_from_env())
      for (const std::string& topic : o.publish_topics) check_may_publish(scene, topic, id->name);
    Bridge b(o, p, scene, robot);
    b.run(args.max_seconds);
    return 0;
  });
}
