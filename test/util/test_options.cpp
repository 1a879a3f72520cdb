#include <gtest/gtest.h>

#include "common/error_of.h"
#include "listereo/util/options.h"

using namespace listereo;
using namespace listereo::util;
using listereo::test::errorOf;

namespace {

enum class Shape { round, square };

struct Settings {
  std::string name = "a";
  int count = 3;
  double rate = 0.25;
  float slope = 0.5f;
  bool on = true;
  std::uint64_t seed = 7;
  std::vector<int> sizes{1, 2};
  std::vector<std::string> bags;
  Shape shape = Shape::round;
};

options::Fields fields(Settings& s) {
  options::Fields f;
  f.add("name", s.name, "free text")
      .add("count", s.count)
      .add("rate", s.rate)
      .add("slope", s.slope)
      .add("on", s.on)
      .add("seed", s.seed)
      .add("sizes", s.sizes)
      .add("bags", s.bags)
      .choice("shape", s.shape, {{Shape::round, "round"}, {Shape::square, "square"}});
  return f;
}

}  // namespace

TEST(Options, WritesAndReadsEveryTypeBack) {
  Settings s;
  s.name = "b: c";
  s.count = -4;
  s.rate = 0.1;
  s.on = false;
  s.seed = 1ull << 60;
  s.sizes = {};
  s.bags = {"x.bag", "y z.bag"};
  s.shape = Shape::square;
  const std::string yaml = options::writeYaml(fields(s));
  EXPECT_NE(yaml.find("shape: square\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("rate: 0.10000000000000001\n"), std::string::npos) << "doubles round-trip: " << yaml;
  Settings back;
  options::readYaml(yaml, fields(back), "test");
  EXPECT_TRUE(options::differences(fields(back), fields(s)).empty()) << yaml;
  EXPECT_EQ(back.name, "b: c");
  EXPECT_EQ(back.seed, 1ull << 60);
  EXPECT_EQ(back.bags, s.bags);
  EXPECT_TRUE(back.sizes.empty());

  Settings untouched;
  options::readYaml("", fields(untouched), "test");  // an empty file: the defaults
  EXPECT_EQ(untouched.count, 3);
}

TEST(Options, ErrorsNameTheSourceAndTheKey) {
  Settings s;
  const auto err = [&](const std::string& yaml) { return errorOf([&] { options::readYaml(yaml, fields(s), "f.yaml"); }); };
  EXPECT_EQ(err("cuont: 3"), "f.yaml: unknown key 'cuont' (keys: name, count, rate, slope, on, seed, sizes, bags, shape)");
  EXPECT_NE(err("count: many").find("f.yaml: key 'count': cannot read 'many'"), std::string::npos) << err("count: many");
  EXPECT_NE(err("shape: oval").find("'oval' is not one of round | square"), std::string::npos) << err("shape: oval");
  EXPECT_NE(err("sizes: 3").find("expected a list"), std::string::npos);
  EXPECT_NE(err("[1, 2]").find("f.yaml: expected a map"), std::string::npos);
  EXPECT_NE(err("name: [unclosed").find("f.yaml: not valid YAML"), std::string::npos);
  EXPECT_EQ(errorOf([&] { options::readYaml("cuont: 3\ncount: 9", fields(s), "f", true); }), "");
  EXPECT_EQ(s.count, 9) << "a subset of the keys read, the others skipped";
  EXPECT_EQ(errorOf([] { options::require(false, "settings", "count must be > 0"); }), "settings: count must be > 0");
}

TEST(Options, SetsFromCommandLineText) {
  Settings s;
  options::setFromText(fields(s), "name", "[not, yaml]");
  EXPECT_EQ(s.name, "[not, yaml]") << "strings verbatim";
  options::setFromText(fields(s), "bags", "a.bag,b.bag");
  EXPECT_EQ(s.bags, (std::vector<std::string>{"a.bag", "b.bag"}));
  options::setFromText(fields(s), "sizes", "[4, 5]");
  EXPECT_EQ(s.sizes, (std::vector<int>{4, 5}));
  options::setFromText(fields(s), "on", "false");
  EXPECT_FALSE(s.on);
  EXPECT_NE(errorOf([&] { options::setFromText(fields(s), "cuont", "1"); }).find("command line: unknown key 'cuont'"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { options::setFromText(fields(s), "count", "x"); }).find("key 'count'"), std::string::npos);
  EXPECT_EQ(options::splitSetting("a=b=c"), (std::pair<std::string, std::string>{"a", "b=c"}));
  EXPECT_EQ(errorOf([] { options::splitSetting("a"); }), "expected KEY=VALUE");
}

TEST(Options, DifferencesListTheChangedKeysInOrder) {
  Settings a, b;
  b.count = 4;
  b.shape = Shape::square;
  const auto d = options::differences(fields(a), fields(b));
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].key, "count");
  EXPECT_EQ(d[0].mine, "3");
  EXPECT_EQ(d[0].theirs, "4");
  EXPECT_EQ(d[1].key, "shape");
  EXPECT_EQ(d[1].theirs, "square");
  EXPECT_EQ(fields(a).keyList(), "name, count, rate, slope, on, seed, sizes, bags, shape");
  EXPECT_EQ(fields(a).find("name")->doc, "free text");
}

// What a value may be, beside its type: the ranges the readers check and the docs render, stated once.
TEST(Options, RangesAndAllowedValuesAreCheckedAndSaid) {
  std::string mode = "fast";
  int queue = 10;
  double window = 10, timeout = 0.1;
  options::Fields f;
  f.group("sync")
      .add("mode", mode, "how")
      .oneOf({"fast", "exact"})
      .add("queue", queue)
      .atLeast(1)
      .atMost(100)
      .note("messages kept")
      .group("timing")
      .add("window", window)
      .unit("s")
      .above(0)
      .atMost(86400)
      .runtime()
      .add("timeout", timeout)
      .unit("s");
  const auto& all = f.all();
  EXPECT_EQ(all[0].group, "sync");
  EXPECT_EQ(all[2].group, "timing");
  EXPECT_TRUE(all[2].runtime);
  EXPECT_FALSE(all[3].runtime);
  EXPECT_EQ(all[1].range.text(), "1 to 100");
  EXPECT_EQ(all[2].range.text(), "> 0 and <= 86400");
  EXPECT_TRUE(all[3].range.empty());
  EXPECT_TRUE(options::rangeProblems(f).empty());

  queue = 0;
  window = 0;
  timeout = -5;  // no range: any finite value
  EXPECT_EQ(options::rangeProblems(f),
            (std::vector<std::string>{"queue = 0: must be 1 to 100 (messages kept)", "window = 0 [s]: must be > 0 and <= 86400"}));
  EXPECT_EQ(options::numberOf(all[1]), 0.0);
  EXPECT_FALSE(options::numberOf(all[0]));

  EXPECT_NE(errorOf([&] { options::readYaml("mode: slow", f, "f.yaml"); }).find("f.yaml: key 'mode': cannot read 'slow' ('slow' is not one of fast | exact)"),
            std::string::npos);
  options::readYaml("mode: exact", f, "f.yaml");
  EXPECT_EQ(mode, "exact");
  EXPECT_THROW(f.oneOf({"a"}), std::logic_error) << "timeout is not a string";
  EXPECT_THROW(options::Fields().unit("m"), std::logic_error) << "no field to describe";
}

TEST(Options, ARefusedValueLeavesTheFieldAsItWas) {
  std::string mode = "fast";
  options::Fields f;
  f.add("mode", mode).oneOf({"fast", "exact"});
  EXPECT_THROW(options::readYaml("mode: slow", f, "f.yaml"), std::invalid_argument);
  EXPECT_THROW(options::setFromText(f, "mode", "slow"), std::invalid_argument);
  EXPECT_EQ(mode, "fast");
}
