// The files rendered from the node's parameter schema (src/nodelets/parameter_files.h): they read back as the
// schema's defaults, and a marked part replaces only its own lines. ctest parameter_files checks that the
// checked-in files are these renderings.
#include <gtest/gtest.h>

#include "common/error_of.h"
#include "node_schema.h"
#include "parameter_files.h"

using namespace listereo;
using namespace listereo::nodelets;

namespace {

const ParameterFile& fileOf(const std::vector<ParameterFile>& files, const std::string& path) {
  for (const auto& f : files)
    if (f.path == path) return f;
  throw std::runtime_error("no rendering of " + path);
}

}  // namespace

// Every default survives its text (the shortest decimal of a double reads back as that double).
TEST(ParameterFiles, TheParamsFilesReadBackAsTheSchemasDefaults) {
  const auto files = parameterFiles();
  NodeParameters read;
  const util::options::Fields fields = nodeFields(read);
  read.pipeline.sync.queue_size = 77;
  read.points_max_range = 1;
  read.device = "changed";
  for (const char* path : {"config/listereo.yaml", "config/pipeline.yaml"})
    util::options::readYaml(fileOf(files, path).render(""), fields, path);
  const NodeDefaults defaults;
  EXPECT_EQ(util::options::writeYaml(fields), util::options::writeYaml(defaults.fields));
}

TEST(ParameterFiles, AMarkedPartReplacesOnlyItsLines) {
  const ParameterFile block{"x.launch", "<!-- parameter arguments: begin", "<!-- parameter arguments: end",
                            [](const std::string& outside) { return "  [" + std::to_string(outside.size()) + "]\n"; }};
  const std::string head = "<launch>\n  <!-- parameter arguments: begin (rendered) -->\n";
  const std::string tail = "  <!-- parameter arguments: end -->\n</launch>\n";
  EXPECT_EQ(renderedInto(block, head + "  old\n  lines\n" + tail), head + "  [" + std::to_string((head + tail).size()) + "]\n" + tail);
  EXPECT_EQ(test::errorOf([&] { renderedInto(block, "<launch/>\n"); }),
            "x.launch: no lines with '<!-- parameter arguments: begin' and '<!-- parameter arguments: end' around the "
            "rendered part");
}

// A launch file's block leaves out what the author declares outside it, with a default of the file's own.
TEST(ParameterFiles, ALaunchFilesOwnArgumentsStayItsOwn) {
  const auto files = parameterFiles();
  const ParameterFile& demo = fileOf(files, "launch/demo.launch");
  const std::string own = "  <arg name=\"approximate_sync\" default=\"false\" />\n";
  const std::string without = demo.render(""), with = demo.render(own);
  EXPECT_NE(without.find("<arg name=\"approximate_sync\" default=\"\" />"), std::string::npos) << without;
  EXPECT_EQ(with.find("approximate_sync"), std::string::npos) << with;
  EXPECT_NE(with.find("<arg name=\"queue_size\" default=\"\" />"), std::string::npos);
}
