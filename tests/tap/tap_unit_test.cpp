// The DDS-free half of pivot tap: CDR decoding against hand-assembled XCDR1/XCDR2 bytes (per
// the OMG XTypes 1.3 encoding rules), IDL text round trips and the MCAP container.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "pivot/tap/cdr_decode.hpp"
#include "pivot/tap/cdr_encode.hpp"
#include "pivot/tap/value_text.hpp"
#include "pivot/tap/idl_text.hpp"
#include "pivot/tap/mcap.hpp"

using namespace pivot::tap;

namespace {

// Little-endian byte builder with alignment relative to the end of the 4-byte header.
struct Bytes {
  std::vector<std::uint8_t> b;
  int max_align;
  explicit Bytes(std::uint16_t encapsulation, int max_align_) : max_align(max_align_) {
    b = {static_cast<std::uint8_t>(encapsulation >> 8), static_cast<std::uint8_t>(encapsulation), 0, 0};
  }
  void align(int a) {
    a = std::min(a, max_align);
    while ((b.size() - 4) % a) b.push_back(0);
  }
  template <class T>
  Bytes& put(T v) {
    align(sizeof(T));
    std::uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    b.insert(b.end(), raw, raw + sizeof(T));
    return *this;
  }
  Bytes& str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
    return *this;
  }
  std::size_t size() const { return b.size() - 4; }
  void patch_u32(std::size_t body_offset, std::uint32_t v) { std::memcpy(b.data() + 4 + body_offset, &v, 4); }
};

const char* kIdl = R"(
module demo {
  enum Color { RED, @value(5) GREEN, BLUE };
  @final struct Point { float x; double y; };
  @appendable struct Tagged { @key long id; string<8> tag; sequence<Point> path; Color color; };
  @mutable struct Opts { @id(3) short a; @id(9) string note; };
};
)";

}  // namespace

TEST(TapCdr, FinalStructXcdr1AlignsEightByteMembersToEight) {
  const TypePtr t = parse_idl(kIdl, "demo::Point");
  Bytes w(0x0001, 8);
  w.put<float>(1.5f).put<double>(-2.25);
  ASSERT_EQ(w.size(), 16u);  // 4 bytes of padding before the double in XCDR1
  EXPECT_EQ(to_json(decode_sample(w.b, *t)), R"({"x":1.5,"y":-2.25})");
}

TEST(TapCdr, FinalStructXcdr2AlignsEightByteMembersToFour) {
  const TypePtr t = parse_idl(kIdl, "demo::Point");
  Bytes w(0x0007, 4);
  w.put<float>(1.5f).put<double>(-2.25);
  ASSERT_EQ(w.size(), 12u);
  EXPECT_EQ(to_json(decode_sample(w.b, *t)), R"({"x":1.5,"y":-2.25})");
}

TEST(TapCdr, AppendableXcdr2HasDheadersAndEnumValues) {
  const TypePtr t = parse_idl(kIdl, "demo::Tagged");
  Bytes w(0x0009, 4);       // D_CDR2_LE
  w.put<std::uint32_t>(0);  // DHEADER, patched below
  w.put<std::int32_t>(42).str("abc");
  w.put<std::uint32_t>(0);  // DHEADER of the sequence of (non-primitive) structs
  const std::size_t seq_start = w.size();
  w.put<std::uint32_t>(2).put<float>(1).put<double>(2).put<float>(3).put<double>(4);
  w.patch_u32(seq_start - 4, static_cast<std::uint32_t>(w.size() - seq_start));
  w.put<std::int32_t>(5);  // GREEN
  w.patch_u32(0, static_cast<std::uint32_t>(w.size() - 4));
  EXPECT_EQ(to_json(decode_sample(w.b, *t)), R"({"id":42,"tag":"abc","path":[{"x":1,"y":2},{"x":3,"y":4}],"color":"GREEN"})");
}

TEST(TapCdr, MutableXcdr2ReadsMembersByIdAndSkipsUnknownOnes) {
  const TypePtr t = parse_idl(kIdl, "demo::Opts");
  Bytes w(0x000b, 4);  // PL_CDR2_LE
  w.put<std::uint32_t>(0);
  w.put<std::uint32_t>((1u << 28) | 3u).put<std::int16_t>(-7);            // id 3, LC 1 (2 bytes)
  w.put<std::uint32_t>((2u << 28) | 77u).put<std::int32_t>(1);            // id 77: unknown, skipped
  w.put<std::uint32_t>((4u << 28) | 9u).put<std::uint32_t>(7).str("hi");  // id 9, LC 4 (NEXTINT = 4 + 3)
  w.patch_u32(0, static_cast<std::uint32_t>(w.size() - 4));
  EXPECT_EQ(to_json(decode_sample(w.b, *t)), R"({"a":-7,"note":"hi"})");
}

TEST(TapCdr, BigEndianAndMalformedInput) {
  const TypePtr t = parse_idl(kIdl, "demo::Point");
  std::vector<std::uint8_t> be = {0, 0, 0, 0, 0x3f, 0xc0, 0, 0, 0, 0, 0, 0, 0xc0, 0x02, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(to_json(decode_sample(be, *t)), R"({"x":1.5,"y":-2.25})");
  be.resize(14);
  EXPECT_THROW(decode_sample(be, *t), CdrError);                                        // truncated
  EXPECT_THROW(decode_sample(std::vector<std::uint8_t>{0, 0x42, 0, 0}, *t), CdrError);  // unknown encoding
  const TypePtr tagged = parse_idl(kIdl, "demo::Tagged");
  Bytes w(0x0001, 8);
  w.put<std::int32_t>(1).str("far too long");  // bound 8
  EXPECT_THROW(decode_sample(w.b, *tagged), CdrError);
}

TEST(TapIdl, EmitThenParseGivesTheSameType) {
  const TypePtr t = parse_idl(kIdl, "demo::Tagged");
  const std::string text = emit_idl(*t);
  const TypePtr back = parse_idl(text, "demo::Tagged");
  EXPECT_EQ(emit_idl(*back), text);
  EXPECT_NE(text.find("@appendable struct Tagged"), std::string::npos) << text;
  EXPECT_NE(text.find("@key long id;"), std::string::npos) << text;
  EXPECT_NE(text.find("@value(5) GREEN"), std::string::npos) << text;
  EXPECT_TRUE(has_key(*back));
  EXPECT_THROW(parse_idl("module a { struct B { unknown_t x; }; };", "a::B"), IdlError);
  EXPECT_THROW(parse_idl(kIdl, "demo::Missing"), IdlError);
}

TEST(TapMcap, WriteThenReadBack) {
  for (const auto compression : {mcap::Compression::Zstd, mcap::Compression::None}) {
    const std::string path = (std::filesystem::temp_directory_path() / "pivot_tap_unit.mcap").string();
    {
      mcap::Writer w(path, {compression, 64});  // small chunks: several of them
      w.add_schema({1, "demo::Point", "omgidl", "module demo { @final struct Point { float x; double y; }; };"});
      w.add_channel({1, 1, "Points", "cdr", {{"dds.type_name", "demo::Point"}}});
      for (std::uint32_t i = 0; i < 30; ++i) w.add_message({1, i, 100 + i, 50 + i, {0, 1, 0, 0, static_cast<std::uint8_t>(i)}});
    }
    const mcap::File f = mcap::read_file(path);
    ASSERT_EQ(f.messages.size(), 30u);
    EXPECT_TRUE(f.report.footer);
    EXPECT_FALSE(f.report.truncated);
    EXPECT_GE(f.report.chunks, 5u);
    EXPECT_EQ(f.channels.size(), 1u);  // the summary's copies are not handed out again
    EXPECT_EQ(f.channels.at(1).metadata.at("dds.type_name"), "demo::Point");
    EXPECT_EQ(f.schemas.at(1).encoding, "omgidl");
    EXPECT_EQ(f.messages[29].log_time, 129u);
    EXPECT_EQ(f.messages[29].publish_time, 79u);
    EXPECT_EQ(f.messages[29].data.back(), 29);
    std::filesystem::remove(path);
  }
}

// A recorder killed mid-write leaves a file without summary and footer, and a last record cut
// in the middle: every complete chunk before it is still read, and the cut is reported.
TEST(TapMcap, FileCutShortKeepsItsCompleteChunks) {
  const std::string path = (std::filesystem::temp_directory_path() / "pivot_tap_cut.mcap").string();
  std::uint64_t first_chunk_end = 0, flushed_bytes = 0;
  {
    mcap::Writer w(path, {mcap::Compression::Zstd, 1 << 20});
    w.add_schema({1, "demo::Point", "omgidl", "module demo { @final struct Point { float x; double y; }; };"});
    w.add_channel({1, 1, "Points", "cdr", {}});
    for (std::uint32_t i = 0; i < 100; ++i) w.add_message({1, i, i, i, {0, 1, 0, 0, 7}});
    w.flush();  // one complete chunk of 100 messages (and its message index)
    first_chunk_end = w.bytes_written();
    for (std::uint32_t i = 100; i < 150; ++i) w.add_message({1, i, i, i, {0, 1, 0, 0, 7}});
    w.flush();  // a second one of 50
    flushed_bytes = w.bytes_written();
  }
  const auto full = std::filesystem::file_size(path);
  ASSERT_GT(full, flushed_bytes);
  std::filesystem::resize_file(path, first_chunk_end + 30);  // the second chunk cut in its header
  const mcap::File f = mcap::read_file(path);
  EXPECT_TRUE(f.report.truncated);
  EXPECT_FALSE(f.report.footer);
  EXPECT_EQ(f.report.chunks, 1u);
  EXPECT_EQ(f.messages.size(), 100u);
  std::filesystem::remove(path);
}

// Bytes of an MCAP file: magic, then records (op, u64 length, body).
std::vector<std::uint8_t> mcap_bytes(const std::vector<std::pair<std::uint8_t, std::string>>& records) {
  std::string s("\x89MCAP0\r\n", 8);
  for (const auto& [op, body] : records) {
    s += static_cast<char>(op);
    for (int i = 0; i < 8; ++i) s += static_cast<char>((static_cast<std::uint64_t>(body.size()) >> (8 * i)) & 0xff);
    s += body;
  }
  return {s.begin(), s.end()};
}

std::string le64(std::uint64_t v) {
  std::string s;
  for (int i = 0; i < 8; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
  return s;
}

// An uncompressed chunk whose records are `inner`.
std::string chunk_body(const std::string& inner) {
  return le64(0) + le64(0) + le64(inner.size()) + std::string(4, '\0') + std::string(4, '\0') + le64(inner.size()) + inner;
}

TEST(TapMcap, HostileFilesGiveAClearErrorQuickly) {
  // 20,000 chunks nested inside each other: refused at the first nesting, no recursion.
  std::string inner;
  for (int i = 0; i < 20000; ++i) {
    const std::string rec = chunk_body(inner);
    inner.assign(1, '\x06');
    inner.append(le64(rec.size())).append(rec);
  }
  const auto nested = mcap_bytes({{0x06, chunk_body(inner)}});
  const auto t0 = std::chrono::steady_clock::now();
  try {
    mcap::read_bytes(nested, {});
    ADD_FAILURE() << "nested chunks were accepted";
  } catch (const mcap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("chunk inside a chunk"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));
  // A record claiming more bytes than any record may have.
  EXPECT_THROW(mcap::read_bytes(mcap_bytes({{0x05, std::string()}}), {}), mcap::Error);  // message shorter than its header
  auto huge = mcap_bytes({});
  huge.push_back(0x05);
  for (int i = 0; i < 8; ++i) huge.push_back(0xff);
  EXPECT_THROW(mcap::read_bytes(huge, {}), mcap::Error);
  // A chunk claiming a huge uncompressed size.
  const std::string bomb = le64(0) + le64(0) + le64(1ull << 40) + std::string(4, '\0') + std::string("\4\0\0\0zstd", 8) + le64(0);
  EXPECT_THROW(mcap::read_bytes(mcap_bytes({{0x06, bomb}}), {}), mcap::Error);
  // Records with an empty body (found by fuzz_mcap_reader: memcpy to a null buffer, UB).
  EXPECT_THROW(mcap::read_bytes(mcap_bytes({{0x03, std::string()}}), {}), mcap::Error);
  EXPECT_NO_THROW(mcap::read_bytes(mcap_bytes({{0x01, std::string()}}), {}));  // an empty Header is skipped
  // Not an MCAP file at all.
  EXPECT_THROW(mcap::read_bytes(std::vector<std::uint8_t>{1, 2, 3}, {}), mcap::Error);
}

TEST(TapCdr, ArraysAndSequencesLongerThanTheSampleAreRefusedQuickly) {
  const TypePtr t = parse_idl("enum E { A, B }; struct R { E e[4000000000]; };", "R");
  const std::vector<std::uint8_t> sample = {0, 1, 0, 0, 1, 0, 0, 0};  // CDR_LE + one 4-byte enum
  const auto t0 = std::chrono::steady_clock::now();
  try {
    decode_sample(sample, *t);
    ADD_FAILURE() << "a 4e9-element array was decoded from 4 bytes";
  } catch (const CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("4000000000 elements"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));
  // A sequence whose length field claims more elements than the bytes left could hold.
  const TypePtr s = parse_idl("struct S { sequence<double> v; };", "S");
  EXPECT_THROW(decode_sample(std::vector<std::uint8_t>{0, 1, 0, 0, 100, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8}, *s), CdrError);
  // A struct of nothing but an array of empty sequences still costs 4 bytes per element.
  const TypePtr n = parse_idl("struct N { sequence<long> v[1000000]; };", "N");
  EXPECT_THROW(decode_sample(std::vector<std::uint8_t>{0, 1, 0, 0, 0, 0, 0, 0}, *n), CdrError);
}

TEST(TapIdl, HostileTextGivesIdlErrors) {
  std::string deep;
  for (int i = 0; i < 10000; ++i) deep.append("module m").append(std::to_string(i)).append(" { ");
  EXPECT_THROW(parse_idl(deep, "x"), IdlError);
  std::string seq = "struct S { ";
  for (int i = 0; i < 10000; ++i) seq += "sequence<";
  EXPECT_THROW(parse_idl(seq + "long", "S"), IdlError);
  EXPECT_THROW(parse_idl("struct A { long x[99999999999]; };", "A"), IdlError);  // beyond 32 bits
  EXPECT_THROW(parse_idl("struct A { long x[-1]; };", "A"), IdlError);
  EXPECT_THROW(parse_idl("struct A { @id(zz) long x; };", "A"), IdlError);  // std::stoul would throw invalid_argument
  EXPECT_THROW(parse_idl("@bit_bound(0) enum E { A };", "E"), IdlError);
  EXPECT_THROW(parse_idl(std::string(kMaxIdlBytes + 1, ' '), "A"), IdlError);
}

// tap pub: the encoder writes the XTypes bytes assembled by hand above (padding to 4 aside),
// and what it writes decodes back to the same sample.
TEST(TapEncode, WritesTheHandAssembledBytesOfEveryExtensibility) {
  auto body_of = [](std::vector<std::uint8_t> v) { return std::vector<std::uint8_t>(v.begin() + 4, v.end()); };
  auto padded = [](Bytes w) {
    while (w.b.size() % 4) w.b.push_back(0);
    return std::vector<std::uint8_t>(w.b.begin() + 4, w.b.end());
  };
  const TypePtr point = parse_idl(kIdl, "demo::Point");
  const Value p = value_from_text("{x: 1.5, y: -2.25}", *point);
  Bytes x1(0x0001, 8);
  x1.put<float>(1.5f).put<double>(-2.25);
  EXPECT_EQ(body_of(encode_sample(p, *point, 1)), padded(x1));
  Bytes x2(0x0007, 4);
  x2.put<float>(1.5f).put<double>(-2.25);
  EXPECT_EQ(body_of(encode_sample(p, *point, 2)), padded(x2));
  EXPECT_EQ(encode_sample(p, *point, 2)[1], 0x07);  // CDR2_LE

  const TypePtr tagged = parse_idl(kIdl, "demo::Tagged");
  const Value t = value_from_text(R"({"id": 42, "tag": "abc", "path": [{"x": 1, "y": 2}, {"x": 3, "y": 4}], "color": "GREEN"})", *tagged);
  Bytes w(0x0009, 4);
  w.put<std::uint32_t>(0);
  w.put<std::int32_t>(42).str("abc");
  w.put<std::uint32_t>(0);
  const std::size_t seq_start = w.size();
  w.put<std::uint32_t>(2).put<float>(1).put<double>(2).put<float>(3).put<double>(4);
  w.patch_u32(seq_start - 4, static_cast<std::uint32_t>(w.size() - seq_start));
  w.put<std::int32_t>(5);
  w.patch_u32(0, static_cast<std::uint32_t>(w.size() - 4));
  const std::vector<std::uint8_t> enc = encode_sample(t, *tagged, 2);
  EXPECT_EQ(enc[1], 0x09);  // D_CDR2_LE
  EXPECT_EQ(body_of(enc), padded(w));
  EXPECT_EQ(to_json(decode_sample(enc, *tagged)), R"({"id":42,"tag":"abc","path":[{"x":1,"y":2},{"x":3,"y":4}],"color":"GREEN"})");
  EXPECT_EQ(to_json(decode_sample(encode_sample(t, *tagged, 1), *tagged)), to_json(decode_sample(enc, *tagged)));

  const TypePtr opts = parse_idl(kIdl, "demo::Opts");
  const Value o = value_from_text("a: -7\nnote: hi\n", *opts);  // YAML block style
  const std::vector<std::uint8_t> m = encode_sample(o, *opts, 2);
  EXPECT_EQ(m[1], 0x0b);  // PL_CDR2_LE
  EXPECT_EQ(to_json(decode_sample(m, *opts)), R"({"a":-7,"note":"hi"})");
  EXPECT_THROW(encode_sample(o, *opts, 1), EncodeError);  // no XCDR1 parameter lists
}

TEST(TapValueText, MembersLeftOutAreZeroAndEnumsTakeNamesOrValues) {
  const char* idl = R"(
module m {
  @bit_bound(8) enum Cmd { RESET, PAUSE, PUSH };
  @final struct Control { unsigned long long seq; Cmd command; char name[4]; double force[3]; double duration; boolean on; };
};
)";
  const TypePtr c = parse_idl(idl, "m::Control");
  EXPECT_EQ(to_json(value_from_text("{command: PUSH, force: [0, 120, 0], duration: 0.5}", *c)),
            R"({"seq":0,"command":"PUSH","name":[" "," "," "," "],"force":[0,120,0],"duration":0.5,"on":false})");
  EXPECT_EQ(to_json(value_from_text(R"({"command": 1})", *c)), to_json(value_from_text("{command: PAUSE}", *c)));
  EXPECT_EQ(to_json(value_from_text("", *c)), to_json(zero_value(*c)));
  // The enum of bit bound 8 takes one byte: 8 (seq) + 1 + 4 chars, padded to 8, 3 doubles, 1 double, 1 bool.
  const std::vector<std::uint8_t> b = encode_sample(value_from_text("{command: PUSH, on: true}", *c), *c, 1);
  EXPECT_EQ(b.size(), 4u + 8 + 1 + 4 + 3 + 24 + 8 + 1 + 3);
  EXPECT_EQ(b[4 + 8], 2);  // PUSH
}

TEST(TapValueText, EveryBadSampleIsRefusedNamingTheMember) {
  const TypePtr tagged = parse_idl(kIdl, "demo::Tagged");
  auto refused = [&](const std::string& text, const std::string& says) {
    try {
      encode_sample(value_from_text(text, *tagged), *tagged, 2);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << text << " -> " << e.what();
    }
  };
  refused("{idd: 1}", "no member 'idd'");
  refused("{tag: far too long}", "tag");
  refused("{color: PURPLE}", "not an enumerator");
  refused("{color: 7}", "not an enumerator");
  refused("{id: 99999999999}", "id");
  refused("{id: one}", "not an integer");
  refused("{path: [{x: 1, z: 2}]}", "path[0]");
  refused("{path: 3}", "expected a list");
  refused("{id: [1]}", "expected a single value");
  refused("{id: 1", "not JSON or YAML");
  refused(std::string(100, '[') + std::string(100, ']'), "deeper");
  refused(std::string(kMaxValueTextBytes + 1, ' '), "longer than");
  const TypePtr point = parse_idl(kIdl, "demo::Point");
  EXPECT_THROW(value_from_text("[1, 2]", *point), ValueTextError);
}
