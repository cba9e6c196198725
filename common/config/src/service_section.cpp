#include "pivot/config/service_section.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace pivot {

InputDelivery parse_input_delivery(const std::string& text) {
  if (text == "listener") return InputDelivery::Listener;
  if (text == "waitset") return InputDelivery::Waitset;
  throw std::invalid_argument("delivery must be listener or waitset, not '" + text + "'");
}

const char* input_delivery_name(InputDelivery d) { return d == InputDelivery::Listener ? "listener" : "waitset"; }

namespace {

// "0", "0,1": a list of cores; "": none.
std::vector<int> parse_cpus(const YamlReader& s, const std::string& key) {
  std::vector<int> out;
  const std::string text = s.text(key);
  if (text.empty()) return out;  // "": none
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    try {
      std::size_t used = 0;
      const int cpu = std::stoi(item, &used);
      if (used != item.size() || cpu < 0 || cpu > 1023) throw std::invalid_argument(item);
      out.push_back(cpu);
    } catch (const std::exception&) {
      s.fail(key, "must be a comma-separated list of core numbers 0..1023, e.g. \"1\" or \"0,1\"");
    }
  }
  if (out.empty()) s.fail(key, "names no core (\"\" for none)");
  return out;
}

}  // namespace

ServiceSection load_service_section(const YamlReader& config, const std::string& default_name) {
  ServiceSection out;
  out.name = default_name;
  if (config.has("service")) {
    const YamlReader s = config.child("service");
    s.only_keys({"name", "domain", "status_period_s", "delivery", "cpus", "fifo_priority", "receive_fifo_priority", "lock_memory",
                 "idle_poll_cpus", "receive_cpus"});
    out.name = s.text("name", out.name);
    out.domain = static_cast<int>(s.integer("domain", out.domain));
    out.status_period_s = s.number("status_period_s", out.status_period_s);
    if (out.status_period_s <= 0) s.fail("status_period_s", "must be > 0");
    if (out.domain < 0 || out.domain > 232) s.fail("domain", "must be 0..232");
    try {
      out.delivery = parse_input_delivery(s.text("delivery", "listener"));
    } catch (const std::invalid_argument& e) {
      s.fail("delivery", e.what());
    }
    if (s.has("cpus")) out.placement.cpus = parse_cpus(s, "cpus");
    if (s.has("idle_poll_cpus")) out.placement.idle_poll_cpus = parse_cpus(s, "idle_poll_cpus");
    if (s.has("receive_cpus")) out.placement.receive_cpus = parse_cpus(s, "receive_cpus");
    out.placement.fifo_priority = static_cast<int>(s.integer("fifo_priority", 0));
    if (out.placement.fifo_priority < 0 || out.placement.fifo_priority > 98) s.fail("fifo_priority", "must be 0 (off) .. 98");
    out.placement.receive_fifo_priority = static_cast<int>(s.integer("receive_fifo_priority", 0));
    if (out.placement.receive_fifo_priority < 0 || out.placement.receive_fifo_priority > 98)
      s.fail("receive_fifo_priority", "must be 0 (as fifo_priority) .. 98");
    out.placement.lock_memory = s.boolean("lock_memory", false);
  }
  // Overrides for comparing runs (pivot bench --levers): PIVOT_DELIVERY=listener|waitset,
  // PIVOT_PLACEMENT=off (no pinning, normal scheduler, no memory lock, no idle polling), then
  // PIVOT_IDLE_POLL=CPUS (idle polling on those cores, "" none; for a service that has the key),
  // PIVOT_RECEIVE_FIFO=P (receive threads' priority, 0: the service's; for a service that has the key).
  if (const char* d = std::getenv("PIVOT_DELIVERY"); d && *d) out.delivery = parse_input_delivery(d);
  if (const char* p = std::getenv("PIVOT_PLACEMENT"); p && std::string(p) == "off") out.placement = CpuPlacement{};
  if (const char* p = std::getenv("PIVOT_IDLE_POLL"); p && config.has("service") && config.child("service").has("idle_poll_cpus"))
    out.placement.idle_poll_cpus =
        parse_cpus(YamlReader::from_string(std::string("idle_poll_cpus: \"") + p + "\"", "$PIVOT_IDLE_POLL"), "idle_poll_cpus");
  // A controller lane (docs/operations.md, redundant lanes): PIVOT_LANE=NAME appends "-NAME" to
  // the service's name and puts its lane-internal topics under lane_topic(); PIVOT_CPUS=LIST
  // places it on other cores (a standby lane on the core the primary does not use).
  if (const char* l = std::getenv("PIVOT_LANE"); l && *l) {
    const std::string lane = l;
    const bool ok =
        lane.size() <= 8 && std::all_of(lane.begin(), lane.end(), [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'); });
    if (!ok) YamlReader::from_string("lane: " + lane, "$PIVOT_LANE").fail("lane", "must be 1..8 characters a-z, 0-9");
    out.lane = lane;
    out.name += "-" + lane;
  }
  if (const char* c = std::getenv("PIVOT_CPUS"); c && *c && !out.placement.cpus.empty())
    out.placement.cpus = parse_cpus(YamlReader::from_string(std::string("cpus: \"") + c + "\"", "$PIVOT_CPUS"), "cpus");
  if (const char* p = std::getenv("PIVOT_RECEIVE_FIFO");
      p && *p && config.has("service") && config.child("service").has("receive_fifo_priority")) {
    const YamlReader r = YamlReader::from_string(std::string("receive_fifo_priority: ") + p, "$PIVOT_RECEIVE_FIFO");
    out.placement.receive_fifo_priority = static_cast<int>(r.integer("receive_fifo_priority", 0));
    if (out.placement.receive_fifo_priority < 0 || out.placement.receive_fifo_priority > 98)
      r.fail("receive_fifo_priority", "must be 0 (as fifo_priority) .. 98");
  }
  // PIVOT_RECEIVE_CPUS=LIST: the receive threads' cores, for a placed service (the plant beside
  // a standby lane: pivot up --standby sets it, deploy/launch/stack.yaml standby_env).
  if (const char* c = std::getenv("PIVOT_RECEIVE_CPUS"); c && *c && !out.placement.cpus.empty())
    out.placement.receive_cpus =
        parse_cpus(YamlReader::from_string(std::string("receive_cpus: \"") + c + "\"", "$PIVOT_RECEIVE_CPUS"), "receive_cpus");
  return out;
}

std::string lane_topic(const std::string& base, const std::string& lane) { return lane.empty() ? base : base + "_" + lane; }

}  // namespace pivot
