#pragma once
// The MCAP container (https://mcap.dev/spec).
// Writer: Header, the Schema and Channel records, then Message records in chunks compressed
// with zstd (or stored uncompressed), each chunk closed when it reaches the chunk size or on
// flush() and followed by its MessageIndex records (what indexed readers such as Foxglove's
// need); on close the summary section (schemas, channels, statistics, chunk indexes, summary
// offsets) and the footer. A recording cut off by SIGKILL keeps every chunk written before.
// Reader: streams a file record by record holding one chunk at a time, so a long recording
// needs no more memory than a chunk. A file that ends inside a record (no footer) is read up
// to its last complete record and reported as truncated. Everything read is bounded: record
// and chunk sizes against the bytes there are and kMaxChunkBytes, no chunk inside a chunk.
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace pivot::tap::mcap {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr std::uint64_t kMaxChunkBytes = 256ull << 20;  // uncompressed records of one chunk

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

enum class Compression { None, Zstd };

struct WriterOptions {
  Compression compression = Compression::Zstd;
  std::size_t chunk_size = 1 << 20;  // uncompressed bytes at which a chunk is closed
  int zstd_level = 3;
};

class Writer {
 public:
  explicit Writer(const std::string& path, const WriterOptions& options = {}, const std::string& profile = "",
                  const std::string& library = "pivot tap");
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  void add_schema(const Schema& s);
  void add_channel(const Channel& c);
  void add_message(const Message& m);
  // Closes the current chunk and flushes the file: what was added so far survives a kill.
  void flush();
  // Writes the last chunk, DataEnd, the summary, the footer and the closing magic; called by
  // the destructor if not before.
  void close();
  std::uint64_t messages() const { return message_count_; }
  std::uint64_t bytes_written() const { return offset_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, compressed_size, uncompressed_size;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;  // channel -> its MessageIndex record
    std::uint64_t message_index_length;
  };
  void record(std::uint8_t op, const std::string& body);
  void close_chunk();
  std::ofstream out_;
  WriterOptions options_;
  std::uint64_t offset_ = 0;
  std::string chunk_;                                                                             // records of the open chunk, uncompressed
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_messages_;  // (log time, offset in chunk_)
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::vector<ChunkIndex> index_;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0, first_time_ = UINT64_MAX, last_time_ = 0;
  bool closed_ = false;
};

// What a read found besides the records handed out.
struct ReadReport {
  bool footer = false;       // the file ends with a footer: it was closed properly
  bool truncated = false;    // the file ends inside a record (a recording cut short)
  std::uint64_t chunks = 0;  // complete chunks read
  std::uint64_t messages = 0;
  std::uint64_t valid_bytes = 0;  // where the last complete record ends
};

struct Handlers {
  std::function<void(const Schema&)> schema;
  std::function<void(const Channel&)> channel;
  std::function<void(const Message&)> message;
};

// Streams the records of an MCAP file (or of a byte buffer) to the handlers in file order;
// throws Error on a bad magic or a malformed record.
ReadReport read_stream(const std::string& path, const Handlers& handlers);
ReadReport read_bytes(std::span<const std::uint8_t> bytes, const Handlers& handlers);

struct File {
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Message> messages;  // in file order
  ReadReport report;
};

// Reads a whole file into memory (small recordings, tests); a truncated file gives what its
// complete records hold, with report.truncated set. Throws Error on a message of an unknown
// channel as well.
File read_file(const std::string& path);

}  // namespace pivot::tap::mcap
