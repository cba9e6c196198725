// What every Pivot program's command line does with good and bad words (common/cli,
// pivot/cli/command_line.hpp), and the services' shared line on it (pivot/dds/service.hpp).
#include <gtest/gtest.h>

#include "pivot/cli/command_line.hpp"
#include "pivot/dds/service.hpp"

using namespace pivot;

namespace {

// The exit code parse() asks for (nullopt: go on) for one option checked by `check`.
std::optional<int> parse_one(const CLI::Validator& check, const std::string& value) {
  CLI::App app("test", "test");
  double x = 0;
  app.add_option("--x", x)->check(check);
  return cli::parse(app, {"--x", value});
}

}  // namespace

TEST(CommandLine, GoodNumbersPass) {
  EXPECT_EQ(parse_one(cli::Finite, "-1.5e3"), std::nullopt);
  EXPECT_EQ(parse_one(cli::NonNegative, "0"), std::nullopt);
  EXPECT_EQ(parse_one(cli::Positive, "0.001"), std::nullopt);
  EXPECT_EQ(parse_one(cli::PositiveInteger, "12"), std::nullopt);
  EXPECT_EQ(parse_one(cli::NonNegativeInteger, "0"), std::nullopt);
  EXPECT_EQ(parse_one(cli::DomainId, "232"), std::nullopt);
}

TEST(CommandLine, EveryBadNumberExitsTwo) {
  const std::vector<std::pair<const CLI::Validator*, std::string>> bad = {
      {&cli::Finite, "nan"},        {&cli::Finite, "inf"},          {&cli::Finite, "5x"},
      {&cli::Finite, ""},           {&cli::NonNegative, "-0.1"},    {&cli::Positive, "0"},
      {&cli::PositiveInteger, "0"}, {&cli::PositiveInteger, "1.5"}, {&cli::NonNegativeInteger, "-1"},
      {&cli::DomainId, "233"},      {&cli::DomainId, "7.5"},        {&cli::DomainId, "1e400"},
  };
  for (const auto& [check, value] : bad) EXPECT_EQ(parse_one(*check, value), cli::kUsageExit) << check->get_name() << " '" << value << "'";
}

TEST(CommandLine, HelpExitsZeroAndUnknownOrMissingExitsTwo) {
  CLI::App app("test", "test");
  int n = 0;
  app.add_option("--n", n)->check(cli::PositiveInteger);
  EXPECT_EQ(cli::parse(app, {"--help"}), 0);
  CLI::App b("test", "test");
  b.add_option("--n", n);
  EXPECT_EQ(cli::parse(b, {"--bogus"}), cli::kUsageExit);
  CLI::App c("test", "test");
  c.add_option("--n", n);
  EXPECT_EQ(cli::parse(c, {"--n"}), cli::kUsageExit);
  CLI::App d("test", "test");
  d.add_option("--n", n);
  EXPECT_EQ(cli::parse(d, {"--n", "7"}), std::nullopt);
  EXPECT_EQ(n, 7);
}

TEST(ServiceCommandLine, ParsesTheSharedFlagsAndChecksTheServicesOwn) {
  const dds::ServiceSpec spec{"test", "plant.yaml", "a test", {{"--port", "a port", CLI::Range(1, 65535)}, {"--name", "free text"}}};
  auto parse = [&](std::vector<std::string> words) {
    words.insert(words.begin(), "pivot_test");
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    return dds::parse_service_args(static_cast<int>(argv.size()), argv.data(), spec);
  };
  const std::optional<dds::ServiceArgs> a = parse({"--domain", "7", "--max-seconds", "2.5", "--port", "80", "--name", "x y"});
  ASSERT_TRUE(a);
  EXPECT_EQ(a->domain, 7);
  EXPECT_DOUBLE_EQ(a->max_seconds, 2.5);
  EXPECT_EQ(a->option("--port"), "80");
  EXPECT_EQ(a->option("--name"), "x y");
  EXPECT_FALSE(parse({})->option("--port")) << "an option not given is absent, not empty";
  EXPECT_NE(parse({})->config.find("plant.yaml"), std::string::npos);
  EXPECT_FALSE(parse({"--help"}));
  for (const auto& bad : std::vector<std::vector<std::string>>{{"--domain", "5x"},
                                                               {"--domain", "300"},
                                                               {"--max-seconds", "nan"},
                                                               {"--max-seconds", "-1"},
                                                               {"--port", "0"},
                                                               {"--port", "80x"},
                                                               {"--bogus", "1"},
                                                               {"--domain"},
                                                               {"stray"}})
    EXPECT_THROW(parse(bad), dds::UsageError) << bad[0];
}
