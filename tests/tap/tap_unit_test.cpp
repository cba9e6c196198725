// The DDS-free half of pivot tap: CDR decoding against hand-assembled XCDR1/XCDR2 bytes (per
// the OMG XTypes 1.3 encoding rules), IDL text round trips and the MCAP container.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "pivot/tap/cdr_decode.hpp"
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
  template <class T> Bytes& put(T v) {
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
  Bytes w(0x0009, 4);  // D_CDR2_LE
  w.put<std::uint32_t>(0);  // DHEADER, patched below
  w.put<std::int32_t>(42).str("abc");
  w.put<std::uint32_t>(0);  // DHEADER of the sequence of (non-primitive) structs
  const std::size_t seq_start = w.size();
  w.put<std::uint32_t>(2).put<float>(1).put<double>(2).put<float>(3).put<double>(4);
  w.patch_u32(seq_start - 4, static_cast<std::uint32_t>(w.size() - seq_start));
  w.put<std::int32_t>(5);  // GREEN
  w.patch_u32(0, static_cast<std::uint32_t>(w.size() - 4));
  EXPECT_EQ(to_json(decode_sample(w.b, *t)),
            R"({"id":42,"tag":"abc","path":[{"x":1,"y":2},{"x":3,"y":4}],"color":"GREEN"})");
}

TEST(TapCdr, MutableXcdr2ReadsMembersByIdAndSkipsUnknownOnes) {
  const TypePtr t = parse_idl(kIdl, "demo::Opts");
  Bytes w(0x000b, 4);  // PL_CDR2_LE
  w.put<std::uint32_t>(0);
  w.put<std::uint32_t>((1u << 28) | 3u).put<std::int16_t>(-7);   // id 3, LC 1 (2 bytes)
  w.put<std::uint32_t>((2u << 28) | 77u).put<std::int32_t>(1);   // id 77: unknown, skipped
  w.put<std::uint32_t>((4u << 28) | 9u).put<std::uint32_t>(7).str("hi");  // id 9, LC 4 (NEXTINT = 4 + 3)
  w.patch_u32(0, static_cast<std::uint32_t>(w.size() - 4));
  EXPECT_EQ(to_json(decode_sample(w.b, *t)), R"({"a":-7,"note":"hi"})");
}

TEST(TapCdr, BigEndianAndMalformedInput) {
  const TypePtr t = parse_idl(kIdl, "demo::Point");
  std::vector<std::uint8_t> be = {0, 0, 0, 0, 0x3f, 0xc0, 0, 0, 0, 0, 0, 0, 0xc0, 0x02, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(to_json(decode_sample(be, *t)), R"({"x":1.5,"y":-2.25})");
  be.resize(14);
  EXPECT_THROW(decode_sample(be, *t), CdrError);                                      // truncated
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
  const std::string path = (std::filesystem::temp_directory_path() / "pivot_tap_unit.mcap").string();
  {
    mcap::Writer w(path);
    w.add_schema({1, "demo::Point", "omgidl", "module demo { @final struct Point { float x; double y; }; };"});
    w.add_channel({1, 1, "Points", "cdr", {{"dds.type_name", "demo::Point"}}});
    for (std::uint32_t i = 0; i < 3; ++i) w.add_message({1, i, 100 + i, 50 + i, {0, 1, 0, 0, static_cast<std::uint8_t>(i)}});
  }
  const mcap::File f = mcap::read_file(path);
  ASSERT_EQ(f.messages.size(), 3u);
  EXPECT_EQ(f.channels.at(1).metadata.at("dds.type_name"), "demo::Point");
  EXPECT_EQ(f.schemas.at(1).encoding, "omgidl");
  EXPECT_EQ(f.messages[2].log_time, 102u);
  EXPECT_EQ(f.messages[2].publish_time, 52u);
  EXPECT_EQ(f.messages[2].data.back(), 2);
  // A file cut short is refused.
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 30);
  EXPECT_THROW(mcap::read_file(path), mcap::Error);
  std::filesystem::remove(path);
}
