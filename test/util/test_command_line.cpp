#include <gtest/gtest.h>

#include <sstream>

#include "common/error_of.h"
#include "listereo/util/command_line.h"

using namespace listereo;
using namespace listereo::util;
using listereo::test::errorOf;

namespace {

struct Tool {
  std::string out = "out/x";
  int frames = 10;
  double rate = 0.5;
  bool verbose = false;
  std::vector<std::string> bags, inputs;
  std::string resume = "-";
  CommandLine cl{"tool", "[options] INPUT...", "Does a thing."};

  Tool() {
    cl.option("--out", out, "DIR", "where to write").alias("-o", false);
    cl.option("--max-frames", frames, "N", "frames per bag").alias("--max_frames");
    cl.option("--rate", rate, "HZ", "");
    cl.flag("--verbose", verbose, "say more");
    cl.repeated("--bag", bags, "FILE", "a bag");
    cl.option("--resume", "[FILE]", "continue", "", [this](const std::string& v) { resume = v; })
        .optionalValue([](const std::string& v) { return v.find(".ckpt") != std::string::npos; });
    cl.positional("INPUT", inputs, "input files");
    cl.epilog("Writes OUT/summary.md.");
  }
  bool parse(std::vector<std::string> args, std::ostream& notes) { return cl.parse(args, notes); }
};

}  // namespace

TEST(CommandLine, ReadsOptionsInEveryGnuForm) {
  Tool t;
  std::ostringstream notes;
  EXPECT_TRUE(t.parse({"a", "--out", "o1", "--max-frames=5", "--rate", "-2.5", "--verbose", "--bag", "x.bag", "--bag=y.bag",
                       "__name:=tool", "_param:=3", "remap:=/to", "b", "--", "--c"},
                      notes));
  EXPECT_EQ(t.out, "o1");
  EXPECT_EQ(t.frames, 5);
  EXPECT_DOUBLE_EQ(t.rate, -2.5) << "a value may start with '-'";
  EXPECT_TRUE(t.verbose);
  EXPECT_EQ(t.bags, (std::vector<std::string>{"x.bag", "y.bag"}));
  EXPECT_EQ(t.inputs, (std::vector<std::string>{"a", "b", "--c"})) << "ROS's arguments left to ROS; -- ends the options";
  EXPECT_EQ(notes.str(), "");
  Tool s;
  EXPECT_TRUE(s.parse({"-o", "o2"}, notes));
  EXPECT_EQ(s.out, "o2");
}

TEST(CommandLine, OldSpellingsWorkWithOneNote) {
  Tool t;
  std::ostringstream notes;
  EXPECT_TRUE(t.parse({"--max_frames", "4", "--max_frames", "6"}, notes));
  EXPECT_EQ(t.frames, 6);
  EXPECT_EQ(notes.str(), "tool: --max_frames is deprecated, use --max-frames\n");
}

TEST(CommandLine, OptionalValues) {
  Tool t;
  std::ostringstream notes;
  t.parse({"--resume", "a.bag"}, notes);
  EXPECT_EQ(t.resume, "");
  EXPECT_EQ(t.inputs, (std::vector<std::string>{"a.bag"}));
  Tool u;
  u.parse({"--resume", "run.ckpt"}, notes);
  EXPECT_EQ(u.resume, "run.ckpt");
}

TEST(CommandLine, ErrorsNameTheOption) {
  std::ostringstream notes;
  const auto err = [&](std::vector<std::string> args) {
    Tool t;
    return errorOf([&] { t.parse(args, notes); });
  };
  EXPECT_EQ(err({"--colour", "red"}), "unknown option --colour (see --help)");
  EXPECT_EQ(err({"--out"}), "--out: missing value");
  EXPECT_EQ(err({"--max-frames", "ten"}), "--max-frames ten: expected an integer");
  EXPECT_EQ(err({"--rate=fast"}), "--rate fast: expected a number");
  EXPECT_EQ(err({"--verbose=yes"}), "--verbose takes no value");
  CommandLine none("bare", "");
  EXPECT_NE(errorOf([&] { none.parse({"x"}, notes); }).find("unexpected argument \"x\""), std::string::npos);
}

TEST(CommandLine, HelpListsEveryOptionWithItsDefaultAndExitsZero) {
  Tool t;
  std::ostringstream notes;
  EXPECT_FALSE(t.parse({"--out", "x", "-h", "--colour"}, notes)) << "nothing after --help is read";
  const std::string help = t.cl.help();
  EXPECT_EQ(help.rfind("usage: tool [options] INPUT...\nDoes a thing.\n", 0), 0u) << help;
  for (const char* line : {"-o, --out DIR", "where to write (default: out/x)", "--max-frames N", "(default: 10)",
                           "--rate HZ", "(default: 0.5)", "--verbose", "--bag FILE", "--resume [[FILE]]",
                           "-h, --help", "INPUT", "Older spellings", "Writes OUT/summary.md.\n"})
    EXPECT_NE(help.find(line), std::string::npos) << line << " in\n" << help;

  std::vector<std::string> words = {"tool", "--help"};
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  std::ostringstream out, err;
  Tool h;
  EXPECT_EQ(h.cl.parseOrExit(2, argv.data(), {}, out, err), 0);
  EXPECT_EQ(out.str(), help);
  words[1] = "--colour";
  argv = {words[0].data(), words[1].data()};
  Tool e;
  EXPECT_EQ(e.cl.parseOrExit(2, argv.data(), {}, out, err), 2);
  EXPECT_EQ(err.str(), "tool: unknown option --colour (see --help)\nusage: tool [options] INPUT...\n(tool --help lists every option)\n");
  Tool c;
  words[1] = "a";
  argv = {words[0].data(), words[1].data()};
  EXPECT_EQ(c.cl.parseOrExit(2, argv.data(), [] { throw UsageError("give --bag"); }, out, err), 2);
  Tool r;
  EXPECT_EQ(r.cl.parseOrExit(2, argv.data(), {}, out, err), std::nullopt);
}

TEST(CommandLine, NumberAndListHelpers) {
  EXPECT_EQ(parseInteger("12"), 12);
  EXPECT_EQ(errorOf([] { parseInteger("12x"); }), "expected an integer");
  EXPECT_EQ(errorOf([] { parseInteger("0", 1, 5); }), "must be in [1, 5]");
  EXPECT_EQ(errorOf([] { parseNumber("inf"); }), "expected a number");
  EXPECT_EQ(errorOf([] { parseNumber("1e999"); }), "expected a number");
  EXPECT_EQ(errorOf([] { parseNumber("2.5m"); }), "expected a number");
  EXPECT_EQ(errorOf([] { parseNumber(""); }), "expected a number");
  EXPECT_DOUBLE_EQ(parseNumber("-2.5e-1"), -0.25);
  EXPECT_EQ(splitList("a,,b"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(dashCase("max_frames"), "max-frames");
}
