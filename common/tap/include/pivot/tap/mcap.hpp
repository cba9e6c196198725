#pragma once
// The MCAP container (https://mcap.dev/spec): the writer emits an unchunked, unindexed file
// (Header, Schema, Channel, Message records, DataEnd, Footer) that @mcap/core, Foxglove and
// the mcap CLI read; the reader takes such files and files with uncompressed chunks.
#include <cstdint>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace pivot::tap::mcap {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Schema {
  std::uint16_t id = 0;
  std::string name;      // "pivot::msg::SensorState"
  std::string encoding;  // "omgidl"
  std::string data;      // IDL text
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // "cdr"
  std::map<std::string, std::string> metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      // receive time [ns since the Unix epoch]
  std::uint64_t publish_time = 0;  // DDS source time stamp [ns since the Unix epoch]
  std::vector<std::uint8_t> data;  // serialized sample, encapsulation header included
};

class Writer {
 public:
  explicit Writer(const std::string& path, const std::string& profile = "", const std::string& library = "pivot tap");
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  void add_schema(const Schema& s);
  void add_channel(const Channel& c);
  void add_message(const Message& m);
  void flush() { out_.flush(); }
  // Writes DataEnd, Footer and the closing magic; called by the destructor if not before.
  void close();

 private:
  void record(std::uint8_t op, const std::string& body);
  std::ofstream out_;
  bool closed_ = false;
};

struct File {
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Message> messages;  // in file order
};

// Reads a whole file; throws Error on a bad magic, truncation or compressed chunks.
File read_file(const std::string& path);

}  // namespace pivot::tap::mcap
