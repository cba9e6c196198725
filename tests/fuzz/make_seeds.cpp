// Seed corpus of the fuzz targets from a real recording (tests/fuzz/README in run_fuzz.sh):
//   make_seeds REC.mcap OUT_DIR
// writes OUT_DIR/idl/<topic>.idl (each schema), OUT_DIR/cdr/<topic>-<k>.bin (u16 IDL length,
// the IDL with the root renamed R, one sample) and OUT_DIR/mcap/{zstd,plain}.mcap (a few
// samples of every channel, compressed and not).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "pivot/tap/idl_text.hpp"
#include "pivot/tap/mcap.hpp"

using namespace pivot::tap;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_seeds REC.mcap OUT_DIR\n");
    return 2;
  }
  const std::filesystem::path out = argv[2];
  for (const char* d : {"idl", "cdr", "mcap"}) std::filesystem::create_directories(out / d);
  const mcap::File f = mcap::read_file(argv[1]);
  std::map<std::uint16_t, int> taken;
  mcap::Writer zstd((out / "mcap" / "zstd.mcap").string(), {mcap::Compression::Zstd, 4096});
  mcap::Writer plain((out / "mcap" / "plain.mcap").string(), {mcap::Compression::None, 4096});
  for (const auto& [id, s] : f.schemas) {
    zstd.add_schema(s);
    plain.add_schema(s);
  }
  for (const auto& [id, c] : f.channels) {
    zstd.add_channel(c);
    plain.add_channel(c);
    const mcap::Schema& s = f.schemas.at(c.schema_id);
    std::ofstream(out / "idl" / (c.topic + ".idl")) << s.data;
  }
  for (const auto& m : f.messages) {
    int& k = taken[m.channel_id];
    if (k >= 3) continue;
    ++k;
    zstd.add_message(m);
    plain.add_message(m);
    const mcap::Channel& c = f.channels.at(m.channel_id);
    // The root type renamed R at global scope: a typedef after the schema's own text.
    const mcap::Schema& s = f.schemas.at(c.schema_id);
    const std::string idl = s.data + "\ntypedef " + s.name + " R;\n";
    std::ofstream b(out / "cdr" / (c.topic + "-" + std::to_string(k) + ".bin"), std::ios::binary);
    const std::uint16_t n = static_cast<std::uint16_t>(idl.size());
    b.put(static_cast<char>(n & 0xff)).put(static_cast<char>(n >> 8));
    b << idl;
    b.write(reinterpret_cast<const char*>(m.data.data()), static_cast<std::streamsize>(m.data.size()));
  }
  std::printf("seeds from %zu channels in %s\n", f.channels.size(), out.c_str());
  return 0;
}
