// pivot_tap: list, echo, hz, record, replay and export DDS topics of any type, from the
// XTypes type information that writers publish. See docs/tools.md.
#include <dds/dds.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "pivot/cli/command_line.hpp"
#include "pivot/dds/dds.hpp"
#include "pivot/dds/service.hpp"
#include "pivot/tap/cdr_decode.hpp"
#include "pivot/tap/cdr_encode.hpp"
#include "pivot/tap/value_text.hpp"
#include "pivot/tap/idl_text.hpp"
#include "pivot/tap/mcap.hpp"
#include "pivot/dds/raw_cdr_type.hpp"
#include "pivot/dds/recording_writers.hpp"
#include "pivot/dds/topic_probe.hpp"
#include "pivot/dds/topic_publisher.hpp"

namespace {

using namespace std::chrono;
using namespace pivot::tap;

constexpr int kUsage = 2, kBadInput = 3, kNotFound = 4;

struct Args {
  std::string command;
  std::vector<std::string> positional;
  std::vector<std::string> topics;  // --topic
  std::string out, csv;
  double seconds = 0, rate = 1.0, wait = 5.0, discovery_timeout = 10.0;
  long count = 0;
  int domain = 0;
  bool rate_given = false;
  long strength = 1;  // pub on an EXCLUSIVE topic
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The command line: one CLI11 subcommand per command, the common options on the top level
// (given before or after the command). `a` receives the values; its command is the one chosen.
std::unique_ptr<CLI::App> command_line(Args& a) {
  using pivot::cli::NonNegative;
  using pivot::cli::NonNegativeInteger;
  auto app = std::make_unique<CLI::App>(
      "The stack's DDS tool: any topic, its type learnt from XTypes discovery. DDS config: "
      "$CYCLONEDDS_URI, else the project's loopback-only deploy/dds/loopback.xml.",
      "pivot tap");
  app->require_subcommand(1);
  app->add_option("--domain", a.domain, "DDS domain id (default $PIVOT_DOMAIN or 0)")->check(pivot::cli::DomainId);
  app->add_option("--discovery-timeout", a.discovery_timeout, "wait this long for a topic's writers [s]")
      ->check(NonNegative)
      ->capture_default_str();
  app->add_option_function<std::string>(
      "--identity", [](const std::string& id) { setenv("PIVOT_IDENTITY", id.c_str(), 1); },
      "DDS Security: an identity of the keystore $PIVOT_KEYS, e.g. tap");
  const auto seconds = [&](CLI::App* c, const std::string& what) { c->add_option("--seconds", a.seconds, what)->check(NonNegative); };
  const auto count = [&](CLI::App* c, const std::string& what) { c->add_option("--count", a.count, what)->check(NonNegativeInteger); };
  const auto words = [&](CLI::App* c, const std::string& name, const std::string& what) {
    c->add_option(name, a.positional, what)->required();
  };
  CLI::App* list = app->add_subcommand("list", "topics, types, writers and readers");
  seconds(list, "survey this long (default 2)");
  CLI::App* echo = app->add_subcommand("echo", "one JSON object per sample on stdout");
  words(echo, "TOPIC", "the topic");
  count(echo, "stop after N samples");
  seconds(echo, "stop after S seconds");
  CLI::App* hz = app->add_subcommand("hz", "sample rate and inter-arrival times");
  words(hz, "TOPIC", "the topic");
  seconds(hz, "stop after S seconds");
  CLI::App* pub = app->add_subcommand("pub",
                                      "publish a sample typed in (members left out are zero): once, or at --rate until "
                                      "--count samples / --seconds / Ctrl-C");
  words(pub, "TOPIC SAMPLE", "the topic and the sample ('{member: value, ...}', JSON or YAML)");
  pub->add_option("--rate", a.rate, "samples per second")->check(pivot::cli::Positive);
  count(pub, "samples to publish");
  seconds(pub, "publish this long");
  pub->add_option("--strength", a.strength, "ownership strength on an EXCLUSIVE topic")->check(NonNegativeInteger)->capture_default_str();
  pub->add_option("--wait", a.wait, "wait this long for a reader [s]")->check(NonNegative)->capture_default_str();
  CLI::App* record = app->add_subcommand("record", "serialized samples into an MCAP file");
  words(record, "TOPIC", "the topics");
  record->add_option("-o,--output", a.out, "the MCAP file")->required();
  seconds(record, "record this long");
  count(record, "stop after N samples in all");
  CLI::App* replay = app->add_subcommand("replay", "samples back onto the bus, original timing");
  words(replay, "FILE", "the MCAP recording");
  replay->add_option("--rate", a.rate, "speed factor on the original timing")->check(pivot::cli::Positive)->capture_default_str();
  replay->add_option("--topic", a.topics, "replay only this topic (repeatable)");
  replay->add_option("--wait", a.wait, "wait this long for readers [s]")->check(NonNegative)->capture_default_str();
  CLI::App* export_csv = app->add_subcommand("export", "one CSV per topic (decoded from the IDL schemas)");
  words(export_csv, "FILE", "the MCAP recording");
  export_csv->add_option("--csv", a.csv, "the folder of the CSV files")->required();
  CLI::App* info = app->add_subcommand("info", "channels, sample counts and duration");
  words(info, "FILE", "the MCAP recording");
  for (CLI::App* c : {list, echo, hz, pub, record, replay, export_csv, info}) {
    c->fallthrough();
    c->callback([&a, c] { a.command = c->get_name(); });
  }
  pub->callback([&a, pub] {
    a.command = "pub";
    a.rate_given = pub->count("--rate") > 0;
  });
  return app;
}

// Secured with --identity / $PIVOT_IDENTITY (pivot/dds/security.hpp), like every Pivot participant.
using pivot::dds::Participant;

bool time_up(steady_clock::time_point start, double seconds) {
  return seconds > 0 && steady_clock::now() - start >= duration<double>(seconds);
}

// ---- list ----
int list(const Args& a) {
  Participant p(a.domain);
  const auto topics = survey(p.get(), milliseconds(static_cast<long>(1000 * (a.seconds > 0 ? a.seconds : 2.0))));
  std::printf("%-28s %-40s %7s %7s %s\n", "TOPIC", "TYPE", "WRITERS", "READERS", "TYPE INFO");
  for (const auto& [name, s] : topics)
    std::printf("%-28s %-40s %7d %7d %s\n", name.c_str(), s.type_name.c_str(), s.writers, s.readers,
                s.writers == 0 ? "-"
                : s.type_info  ? "yes"
                               : "no");
  std::fprintf(stderr, "%zu topics on domain %d\n", topics.size(), a.domain);
  return 0;
}

std::unique_ptr<TopicTap> open_tap(const Participant& p, TypeResolver& types, const std::string& topic, const Args& a, bool keep_all) {
  return std::make_unique<TopicTap>(p.get(), types, topic, milliseconds(static_cast<long>(1000 * a.discovery_timeout)), keep_all);
}

// One waitset with one read condition per reader, made once: a condition is a child of its
// reader and lives until the reader does (making them per wait piled up thousands of
// conditions per second, each evaluated on every arriving sample).
class DataWait {
 public:
  DataWait(const Participant& p, const std::vector<dds_entity_t>& readers) : ws_(dds_create_waitset(p.get())) {
    if (ws_ < 0) throw std::runtime_error(std::string("cannot create a waitset: ") + dds_strretcode(ws_));
    for (const auto r : readers) {
      const dds_entity_t c = dds_create_readcondition(r, DDS_ANY_STATE);
      if (c < 0 || dds_waitset_attach(ws_, c, 0) < 0) throw std::runtime_error("cannot attach a read condition");
      conditions_.push_back(c);
    }
  }
  ~DataWait() {
    dds_delete(ws_);
    for (const auto c : conditions_) dds_delete(c);
  }
  DataWait(const DataWait&) = delete;
  DataWait& operator=(const DataWait&) = delete;
  void wait(milliseconds timeout) const { dds_waitset_wait(ws_, nullptr, 0, duration_cast<nanoseconds>(timeout).count()); }

 private:
  dds_entity_t ws_;
  std::vector<dds_entity_t> conditions_;
};

// ---- echo ----
int echo(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("echo needs exactly one TOPIC");
  Participant p(a.domain);
  TypeResolver types(p.get());
  auto tap = open_tap(p, types, a.positional[0], a, false);
  std::fprintf(stderr, "echo %s (%s)\n", tap->topic().c_str(), tap->type_name().c_str());
  const DataWait data(p, {tap->reader()});
  const auto start = steady_clock::now();
  long printed = 0, undecodable = 0;
  bool told = false;
  while (!pivot::dds::stop_requested() && !time_up(start, a.seconds) && (a.count == 0 || printed < a.count)) {
    data.wait(milliseconds(100));
    if (!told && printed == 0 && steady_clock::now() - start > seconds(2)) {
      std::fprintf(stderr, "no sample yet; matched writers: %u\n", tap->matched_writers());
      told = true;
    }
    for (const auto& s : tap->take()) {
      if (a.count && printed >= a.count) break;
      try {
        std::cout << to_json(decode_sample(s.bytes, *tap->type())) << '\n';
        ++printed;
      } catch (const CdrError& e) {
        if (undecodable++ < 5) std::fprintf(stderr, "undecodable sample (%zu bytes): %s\n", s.bytes.size(), e.what());
      }
    }
    std::cout.flush();
  }
  if (undecodable) std::fprintf(stderr, "%ld samples could not be decoded\n", undecodable);
  return undecodable ? kBadInput : 0;
}

// ---- hz ----
// Inter-arrival statistics in constant memory (a run of any length).
struct GapStats {
  long n = 0;
  double mean = 0, m2 = 0, min = 0, max = 0;
  void add(double g) {
    if (n == 0) min = max = g;
    min = std::min(min, g);
    max = std::max(max, g);
    ++n;
    const double d = g - mean;
    mean += d / n;
    m2 += d * (g - mean);
  }
  double sd() const { return n > 1 ? std::sqrt(m2 / n) : 0.0; }
};

int hz(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("hz needs exactly one TOPIC");
  Participant p(a.domain);
  TypeResolver types(p.get());
  auto tap = open_tap(p, types, a.positional[0], a, false);
  std::fprintf(stderr, "hz %s (%s)\n", tap->topic().c_str(), tap->type_name().c_str());
  const DataWait data(p, {tap->reader()});
  const auto start = steady_clock::now();
  auto window_start = start;
  GapStats window, all;
  std::int64_t last = 0;
  long total = 0;
  auto report = [&](const char* label, const GapStats& g, double seconds) {
    if (g.n == 0) {
      std::printf("%s: no samples\n", label);
      return;
    }
    // The rate is 1 / mean inter-arrival time: the time before the first sample (discovery,
    // matching) is not the stream's, and counting it under-reported a 1 kHz stream by 6 %.
    std::printf("%s: rate %.1f Hz  (%ld samples in %.2f s)  gap mean %.3f ms  min %.3f  max %.3f  std %.3f ms  lost %llu\n", label,
                g.mean > 0 ? 1 / g.mean : 0.0, g.n + 1, seconds, g.mean * 1e3, g.min * 1e3, g.max * 1e3, g.sd() * 1e3,
                static_cast<unsigned long long>(tap->lost()));
    std::fflush(stdout);
  };
  while (!pivot::dds::stop_requested() && !time_up(start, a.seconds)) {
    data.wait(milliseconds(50));
    for (const auto& s : tap->take()) {
      if (last) {
        window.add((s.receive_ns - last) * 1e-9);
        all.add((s.receive_ns - last) * 1e-9);
      }
      last = s.receive_ns;
      ++total;
    }
    if (steady_clock::now() - window_start >= seconds(1)) {
      report("window", window, duration<double>(steady_clock::now() - window_start).count());
      window = GapStats{};
      window_start = steady_clock::now();
    }
  }
  report("total", all, duration<double>(steady_clock::now() - start).count());
  return total > 0 ? 0 : kNotFound;
}

// ---- record ----
std::string reliability_name(bool reliable) { return reliable ? "reliable" : "best_effort"; }

int record(const Args& a) {
  if (a.out.empty()) throw UsageError("record needs -o FILE");
  if (a.positional.empty()) throw UsageError("record needs at least one TOPIC");
  Participant p(a.domain);
  TypeResolver types(p.get());
  std::vector<std::unique_ptr<TopicTap>> taps;
  for (const auto& t : a.positional) taps.push_back(open_tap(p, types, t, a, true));
  mcap::Writer w(a.out);
  for (std::size_t i = 0; i < taps.size(); ++i) {
    const auto& t = *taps[i];
    const auto id = static_cast<std::uint16_t>(i + 1);
    w.add_schema({id, t.type()->name.empty() ? t.type_name() : t.type()->name, "omgidl", emit_idl(*t.type())});
    w.add_channel({id,
                   id,
                   t.topic(),
                   "cdr",
                   {{"dds.type_name", t.type_name()},
                    {"dds.reliability", reliability_name(t.reliable())},
                    {"dds.ownership", t.exclusive() ? "exclusive" : "shared"},
                    {"dds.keyed", has_key(*t.type()) ? "true" : "false"}}});
  }
  std::vector<dds_entity_t> readers;
  for (const auto& t : taps) readers.push_back(t->reader());
  const DataWait data(p, readers);
  std::fprintf(stderr, "recording %zu topics to %s (zstd chunks, closed every second)\n", taps.size(), a.out.c_str());
  const auto start = steady_clock::now();
  auto last_report = start;
  std::vector<std::uint32_t> seq(taps.size(), 0);
  long total = 0;
  auto lost_line = [&] {
    std::string line;
    for (const auto& t : taps)
      if (t->lost()) line += " " + t->topic() + " " + std::to_string(t->lost());
    return line;
  };
  while (!pivot::dds::stop_requested() && !time_up(start, a.seconds) && (a.count == 0 || total < a.count)) {
    data.wait(milliseconds(100));
    for (std::size_t i = 0; i < taps.size(); ++i)
      for (auto& s : taps[i]->take()) {
        if (a.count && total >= a.count) break;
        w.add_message({static_cast<std::uint16_t>(i + 1), seq[i]++, static_cast<std::uint64_t>(s.receive_ns),
                       static_cast<std::uint64_t>(s.source_ns), std::move(s.bytes)});
        ++total;
      }
    if (steady_clock::now() - last_report >= seconds(1)) {
      std::string line;
      for (std::size_t i = 0; i < taps.size(); ++i) line += " " + taps[i]->topic() + " " + std::to_string(seq[i]);
      const std::string lost = lost_line();
      std::fprintf(stderr, "recorded %ld samples:%s%s%s\n", total, line.c_str(), lost.empty() ? "" : "; LOST by DDS:", lost.c_str());
      w.flush();  // a complete chunk on disk every second: a killed recorder loses at most this second
      last_report = steady_clock::now();
    }
  }
  w.close();
  const std::string lost = lost_line();
  std::fprintf(stderr, "wrote %ld samples to %s (%.1f MB)\n", total, a.out.c_str(), w.bytes_written() / 1e6);
  if (!lost.empty()) {
    std::fprintf(stderr, "pivot tap: samples lost before they reached the recorder:%s\n", lost.c_str());
    return kBadInput;
  }
  return 0;
}

void warn_if_cut_short(const std::string& path, const mcap::ReadReport& r) {
  if (r.truncated || !r.footer)
    std::fprintf(stderr,
                 "pivot tap: warning: %s was cut short (%s; the recorder was killed?): recovered %llu complete "
                 "chunks, %llu messages, up to byte %llu\n",
                 path.c_str(), r.truncated ? "it ends inside a record" : "no footer", static_cast<unsigned long long>(r.chunks),
                 static_cast<unsigned long long>(r.messages), static_cast<unsigned long long>(r.valid_bytes));
}

// ---- pub ----
int pub(const Args& a) {
  if (a.positional.size() != 2) throw UsageError("pub needs a TOPIC and a sample ('{member: value, ...}', JSON or YAML)");
  Participant p(a.domain);
  TypeResolver types(p.get());
  TopicPublisher out(p.get(), types, a.positional[0], milliseconds(static_cast<long>(1000 * a.discovery_timeout)),
                     static_cast<std::int32_t>(a.strength));
  Value sample;
  std::vector<std::uint8_t> bytes;
  try {
    sample = value_from_text(a.positional[1], *out.type());
    bytes = encode_sample(sample, *out.type(), out.xcdr_version());
  } catch (const std::runtime_error& e) {  // ValueTextError, EncodeError: the user's sample
    std::fprintf(stderr, "pivot tap: %s: %s\n", a.positional[0].c_str(), e.what());
    return kBadInput;
  }
  // Wait for the readers discovery saw (a sample into nobody is almost always a mistake).
  const auto wait_end = steady_clock::now() + duration<double>(a.wait);
  while (out.matched_readers() < static_cast<std::uint32_t>(std::max(1, out.readers_seen())) && steady_clock::now() < wait_end &&
         !pivot::dds::stop_requested())
    std::this_thread::sleep_for(milliseconds(10));
  if (out.matched_readers() == 0) {
    std::fprintf(stderr, "pivot tap: nobody reads %s on domain %d (within %.0f s)\n", a.positional[0].c_str(), a.domain, a.wait);
    return kNotFound;
  }
  std::fprintf(stderr, "pub %s (%s, XCDR%d, %s%s, %u reader(s)): %s\n", a.positional[0].c_str(), out.type_name().c_str(),
               out.xcdr_version(), out.reliable() ? "reliable" : "best effort", out.exclusive() ? ", exclusive" : "", out.matched_readers(),
               to_json(sample).c_str());
  const long count = a.rate_given ? a.count : (a.count > 0 ? a.count : 1);
  const auto start = steady_clock::now();
  long written = 0;
  while (!pivot::dds::stop_requested() && (count <= 0 || written < count) && !time_up(start, a.seconds)) {
    if (written > 0 || a.rate_given)
      std::this_thread::sleep_until(start + duration_cast<steady_clock::duration>(duration<double>(written / a.rate)));
    out.write(bytes);
    ++written;
  }
  if (out.reliable() && !out.wait_for_acks(seconds(5)))
    std::fprintf(stderr, "pivot tap: not every reader acknowledged the samples within 5 s\n");
  std::fprintf(stderr, "published %ld sample(s) on %s\n", written, a.positional[0].c_str());
  return 0;
}

// ---- replay ----
int replay(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("replay needs exactly one FILE");
  const mcap::File f = mcap::read_file(a.positional[0]);
  warn_if_cut_short(a.positional[0], f.report);
  Participant p(a.domain);
  RecordingWriters outs(p, f, a.topics);  // one writer per CDR channel, its QoS as recorded
  for (const auto& why : outs.skipped()) std::fprintf(stderr, "skipping channel %s\n", why.c_str());
  if (outs.empty()) throw UsageError("no channel of the recording to replay");
  // Give readers time to match (a replay into nobody is almost always a mistake).
  for (const auto& topic : outs.wait_for_readers(a.wait)) std::fprintf(stderr, "warning: nobody reads %s\n", topic.c_str());
  std::vector<const mcap::Message*> order;
  for (const auto& m : f.messages)
    if (outs.has(m.channel_id)) order.push_back(&m);
  std::stable_sort(order.begin(), order.end(), [](auto* x, auto* y) { return x->log_time < y->log_time; });
  std::fprintf(stderr, "replaying %zu samples from %s at rate %.2f\n", order.size(), a.positional[0].c_str(), a.rate);
  const auto start = steady_clock::now();
  auto last_report = start;
  const std::uint64_t t0 = order.empty() ? 0 : order.front()->log_time;
  long written = 0;
  for (const auto* m : order) {
    if (pivot::dds::stop_requested()) break;
    const auto due = start + duration_cast<steady_clock::duration>(duration<double>((m->log_time - t0) * 1e-9 / a.rate));
    std::this_thread::sleep_until(due);
    outs.write(*m);
    ++written;
    if (steady_clock::now() - last_report >= seconds(1)) {
      std::fprintf(stderr, "replayed %ld of %zu samples\n", written, order.size());
      last_report = steady_clock::now();
    }
  }
  outs.wait_for_acks(5);
  std::fprintf(stderr, "replayed %ld samples in %.2f s\n", written, duration<double>(steady_clock::now() - start).count());
  return 0;
}

// ---- export / info ----
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string file_name_of(const std::string& topic) {
  std::string n;
  for (const char c : topic) n += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') ? c : '_';
  return n + ".csv";
}

// Reads the channels and schemas of a recording, then streams its messages to `on_message`
// with the channel's decoded type (null if its schema is not OMG IDL or does not parse).
struct ChannelType {
  mcap::Channel channel;
  std::string schema_name;
  TypePtr type;
  std::string problem;
};

mcap::ReadReport stream_recording(const std::string& path, std::map<std::uint16_t, ChannelType>& channels,
                                  const std::function<void(const mcap::Message&, ChannelType&)>& on_message) {
  std::map<std::uint16_t, mcap::Schema> schemas;
  mcap::Handlers h;
  h.schema = [&](const mcap::Schema& s) { schemas[s.id] = s; };
  h.channel = [&](const mcap::Channel& c) {
    ChannelType ct{c, "", nullptr, ""};
    auto it = schemas.find(c.schema_id);
    if (it == schemas.end())
      ct.problem = "unknown schema " + std::to_string(c.schema_id);
    else if (it->second.encoding != "omgidl")
      ct.problem = "schema encoding " + it->second.encoding;
    else {
      ct.schema_name = it->second.name;
      try {
        ct.type = parse_idl(it->second.data, it->second.name);
      } catch (const IdlError& e) {
        ct.problem = std::string("bad IDL schema: ") + e.what();
      }
    }
    channels[c.id] = std::move(ct);
  };
  h.message = [&](const mcap::Message& m) {
    auto it = channels.find(m.channel_id);
    if (it == channels.end()) throw mcap::Error("message on unknown channel " + std::to_string(m.channel_id));
    on_message(m, it->second);
  };
  return mcap::read_stream(path, h);
}

// Two passes over the file in constant memory: the columns are the union over all samples
// (sequences vary in length), then the rows. A sample that does not decode is counted and
// left out; the export carries on.
int export_csv(const Args& a) {
  if (a.positional.size() != 1 || a.csv.empty()) throw UsageError("export needs FILE and --csv DIR");
  const std::string& path = a.positional[0];
  std::filesystem::create_directories(a.csv);
  struct Table {
    std::vector<std::string> header;
    std::set<std::string> seen;
    std::unique_ptr<std::ofstream> out;
    long rows = 0, bad = 0;
    std::string first_error;
  };
  std::map<std::uint16_t, Table> tables;
  std::map<std::uint16_t, ChannelType> channels;
  std::vector<std::pair<std::string, std::string>> cols;
  const mcap::ReadReport first = stream_recording(path, channels, [&](const mcap::Message& m, ChannelType& ct) {
    if (!ct.type) return;
    Table& t = tables[m.channel_id];
    cols.clear();
    try {
      flatten(decode_sample(m.data, *ct.type), "", cols);
    } catch (const CdrError& e) {
      if (t.bad++ == 0) t.first_error = e.what();
      return;
    }
    for (const auto& c : cols)
      if (t.seen.insert(c.first).second) t.header.push_back(c.first);
  });
  warn_if_cut_short(path, first);
  for (const auto& [id, ct] : channels) {
    if (!ct.type) {
      std::fprintf(stderr, "skipping %s: %s\n", ct.channel.topic.c_str(), ct.problem.c_str());
      continue;
    }
    Table& t = tables[id];
    const std::string out = (std::filesystem::path(a.csv) / file_name_of(ct.channel.topic)).string();
    t.out = std::make_unique<std::ofstream>(out);
    if (!*t.out) throw std::runtime_error("cannot write " + out);
    *t.out << "log_time_ns,publish_time_ns";
    for (const auto& h : t.header) *t.out << ',' << csv_field(h);
    *t.out << '\n';
  }
  channels.clear();
  std::map<std::string, std::string> byname;
  stream_recording(path, channels, [&](const mcap::Message& m, ChannelType& ct) {
    if (!ct.type) return;
    Table& t = tables[m.channel_id];
    cols.clear();
    try {
      flatten(decode_sample(m.data, *ct.type), "", cols);
    } catch (const CdrError&) {
      return;  // counted in the first pass
    }
    byname.clear();
    byname.insert(cols.begin(), cols.end());
    *t.out << m.log_time << ',' << m.publish_time;
    for (const auto& h : t.header) {
      auto it = byname.find(h);
      *t.out << ',' << (it != byname.end() ? csv_field(it->second) : "");
    }
    *t.out << '\n';
    ++t.rows;
  });
  long bad = 0;
  for (const auto& [id, ct] : channels) {
    if (!ct.type) continue;
    const Table& t = tables[id];
    std::fprintf(stderr, "%s: %ld rows -> %s\n", ct.channel.topic.c_str(), t.rows,
                 (std::filesystem::path(a.csv) / file_name_of(ct.channel.topic)).string().c_str());
    if (t.bad)
      std::fprintf(stderr, "%s: %ld samples could not be decoded and were left out (first: %s)\n", ct.channel.topic.c_str(), t.bad,
                   t.first_error.c_str());
    bad += t.bad;
  }
  return bad ? kBadInput : 0;
}

int info(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("info needs exactly one FILE");
  struct Count {
    long n = 0;
    std::uint64_t lo = UINT64_MAX, hi = 0;
  };
  std::map<std::uint16_t, Count> counts;
  std::map<std::uint16_t, ChannelType> channels;
  const mcap::ReadReport r = stream_recording(a.positional[0], channels, [&](const mcap::Message& m, ChannelType&) {
    Count& c = counts[m.channel_id];
    ++c.n;
    c.lo = std::min(c.lo, m.log_time);
    c.hi = std::max(c.hi, m.log_time);
  });
  std::printf("%-24s %-36s %9s %10s\n", "TOPIC", "SCHEMA", "SAMPLES", "RATE [Hz]");
  for (const auto& [id, ct] : channels) {
    const Count& c = counts[id];
    const double span = c.n > 1 ? (c.hi - c.lo) * 1e-9 : 0;
    std::printf("%-24s %-36s %9ld %10.1f\n", ct.channel.topic.c_str(), ct.schema_name.empty() ? ct.problem.c_str() : ct.schema_name.c_str(),
                c.n, span > 0 ? (c.n - 1) / span : 0.0);
  }
  std::printf("%llu chunks, %llu messages%s\n", static_cast<unsigned long long>(r.chunks), static_cast<unsigned long long>(r.messages),
              r.truncated ? ", CUT SHORT inside a record (recovered up to the last complete one)"
              : r.footer  ? ""
                          : ", CUT SHORT (no footer)");
  warn_if_cut_short(a.positional[0], r);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  a.domain = pivot::dds::domain_from_env(0);
  const std::unique_ptr<CLI::App> app = command_line(a);
  if (const std::optional<int> exit = pivot::cli::parse(*app, argc, argv)) return *exit;
  try {
    pivot::dds::ensure_loopback_config();
    pivot::dds::install_stop_handlers();
    if (a.command == "list") return list(a);
    if (a.command == "echo") return echo(a);
    if (a.command == "hz") return hz(a);
    if (a.command == "record") return record(a);
    if (a.command == "replay") return replay(a);
    if (a.command == "pub") return pub(a);
    if (a.command == "export") return export_csv(a);
    if (a.command == "info") return info(a);
    throw UsageError("unknown command '" + a.command + "'");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "pivot tap: %s\n(pivot tap %s --help lists its options)\n", e.what(), a.command.c_str());
    return kUsage;
  } catch (const mcap::Error& e) {
    std::fprintf(stderr, "pivot tap: %s\n", e.what());
    return kBadInput;
  } catch (const IdlError& e) {
    std::fprintf(stderr, "pivot tap: bad IDL schema: %s\n", e.what());
    return kBadInput;
  } catch (const CdrError& e) {
    std::fprintf(stderr, "pivot tap: undecodable sample: %s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pivot tap: %s\n", e.what());
    return kNotFound;
  }
}
