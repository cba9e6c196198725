// Test peer of pivot tap, compiled with foreign::Telemetry (which the tap is not):
//   tap_probe publish DOMAIN COUNT RATE_HZ EXPECTED.jsonl   publishes COUNT samples once a
//       reader matched, and writes what it sent as JSON lines (the ground truth)
//   tap_probe subscribe DOMAIN SECONDS OUT.hex [SensorState]  writes every received sample's
//       serialized bytes (dds_takecdr) as one hex line
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "SensorState.h"
#include "Telemetry.h"
#include "pivot/dds/dds.hpp"

using namespace std::chrono;

static void fill(foreign_Telemetry& t, int i, char* label, double* samples) {
  t.id = 7 + i % 3;
  std::snprintf(label, 32, "probe-%d", i);
  t.label = label;
  t.mode = static_cast<foreign_Mode>(i % 3);
  t.samples._length = t.samples._maximum = static_cast<uint32_t>(i % 5);
  for (int k = 0; k < i % 5; ++k) samples[k] = 0.5 * i + k;
  t.samples._buffer = samples;
  t.samples._release = false;
  t.corner = {0.25f * i, -1.5f};
  t.weights[0] = 3.0f;
  t.weights[1] = static_cast<float>(i);
  t.weights[2] = -0.125f * i;
  t.s = static_cast<int16_t>(-i);
  t.o = static_cast<uint8_t>(i & 0xff);
  t.flag = (i % 2) == 0;
  t.c = static_cast<char>('a' + i % 26);
  t.big = 1000000000000ull + static_cast<unsigned long long>(i);
  t.extra.a = 100 + i;
  t.extra.note = const_cast<char*>(i % 2 ? "odd" : "even");
}

static void json(std::FILE* f, const foreign_Telemetry& t) {
  static const char* modes[] = {"MODE_IDLE", "MODE_ACTIVE", "MODE_FAULT"};
  std::fprintf(f, "{\"id\":%d,\"label\":\"%s\",\"mode\":\"%s\",\"samples\":[", t.id, t.label, modes[t.mode]);
  for (uint32_t k = 0; k < t.samples._length; ++k) std::fprintf(f, "%s%.17g", k ? "," : "", t.samples._buffer[k]);
  std::fprintf(f, "],\"corner\":{\"x\":%.9g,\"y\":%.9g},\"weights\":[%.9g,%.9g,%.9g],", t.corner.x, t.corner.y, t.weights[0], t.weights[1],
               t.weights[2]);
  std::fprintf(f, "\"s\":%d,\"o\":%u,\"flag\":%s,\"c\":\"%c\",\"big\":%llu,\"extra\":{\"a\":%d,\"note\":\"%s\"}}\n", t.s, t.o,
               t.flag ? "true" : "false", t.c, static_cast<unsigned long long>(t.big), t.extra.a, t.extra.note);
}

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: tap_probe publish DOMAIN COUNT RATE_HZ EXPECTED.jsonl | subscribe DOMAIN SECONDS OUT.hex [SensorState]\n");
    return 2;
  }
  const std::string mode = argv[1];
  pivot::dds::Participant p(std::stoi(argv[2]));
  if (mode == "publish") {
    const int count = std::stoi(argv[3]);
    const double rate = std::stod(argv[4]);
    pivot::dds::Topic topic(p, &foreign_Telemetry_desc, "Telemetry", pivot::dds::qos::stream());
    pivot::dds::Qos q = pivot::dds::qos::stream();
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
    pivot::dds::Writer<foreign_Telemetry> w(p, topic, q);
    const auto wait_end = steady_clock::now() + seconds(20);
    while (w.matched() == 0 && steady_clock::now() < wait_end) std::this_thread::sleep_for(milliseconds(10));
    if (w.matched() == 0) {
      std::fprintf(stderr, "tap_probe: no reader matched\n");
      return 4;
    }
    std::this_thread::sleep_for(milliseconds(200));
    std::FILE* out = std::fopen(argv[5], "w");
    const auto start = steady_clock::now();
    for (int i = 0; i < count; ++i) {
      foreign_Telemetry t{};
      char label[32];
      double samples[5];
      fill(t, i, label, samples);
      w.write(t);
      json(out, t);
      std::this_thread::sleep_until(start + duration_cast<steady_clock::duration>(duration<double>((i + 1) / rate)));
    }
    std::fclose(out);
    dds_wait_for_acks(w.get(), DDS_SECS(5));
    std::this_thread::sleep_for(milliseconds(300));
    return 0;
  }
  if (mode == "subscribe") {
    const double secs = std::stod(argv[3]);
    const bool sensor = argc > 5 && std::string(argv[5]) == "SensorState";
    pivot::dds::Topic topic(p, sensor ? &pivot_msg_SensorState_desc : &foreign_Telemetry_desc, sensor ? "SensorState" : "Telemetry",
                            pivot::dds::qos::stream());
    pivot::dds::Qos q = pivot::dds::qos::stream();
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
    const dds_entity_t r = dds_create_reader(p.get(), topic.get(), q.get(), nullptr);
    std::ofstream out(argv[4]);
    long n = 0;
    const auto end = steady_clock::now() + duration_cast<steady_clock::duration>(duration<double>(secs));
    while (steady_clock::now() < end) {
      struct ddsi_serdata* sd[32];
      dds_sample_info_t si[32];
      const int k = dds_takecdr(r, sd, 32, si, DDS_ANY_STATE);
      for (int i = 0; i < k; ++i) {
        if (si[i].valid_data) {
          std::string bytes(ddsi_serdata_size(sd[i]), '\0');
          ddsi_serdata_to_ser(sd[i], 0, bytes.size(), bytes.data());
          static const char* hex = "0123456789abcdef";
          for (const unsigned char c : bytes) out << hex[c >> 4] << hex[c & 15];
          out << '\n';
          ++n;
        }
        ddsi_serdata_unref(sd[i]);
      }
      if (k <= 0) std::this_thread::sleep_for(milliseconds(2));
    }
    std::fprintf(stderr, "tap_probe: received %ld samples\n", n);
    return 0;
  }
  return 2;
}
