// listereo_params: renders the files that list the node's parameters from its schema
// (src/nodelets/node_schema.cpp): config/listereo.yaml, config/pipeline.yaml, cfg/ListereoNode.cfg
// and the README's parameter table. --check (ctest parameter_files) fails naming each file that
// differs; --write rewrites them. Adding a parameter: docs/development.md.
#include <fstream>
#include <iostream>
#include <sstream>

#include "listereo/util/command_line.h"
#include "parameter_files.h"

using namespace listereo;

int main(int argc, char** argv) {
  std::string root = LISTEREO_SOURCE_DIR;
  bool write = false, check = false;
  util::CommandLine cl("listereo_params", "(--check | --write) [--root DIR]",
                       "Renders config/listereo.yaml, config/pipeline.yaml, cfg/ListereoNode.cfg and the README's parameter\n"
                       "table from the node's parameter schema (src/nodelets/node_schema.cpp).");
  cl.flag("--check", check, "exit 1 naming each file that is not the schema's rendering");
  cl.flag("--write", write, "rewrite the files that are not");
  cl.option("--root", root, "DIR", "the package folder");
  if (const auto exit_code = cl.parseOrExit(argc, argv, [&] {
        if (check == write) throw util::UsageError("give one of --check and --write");
      }))
    return *exit_code;
  int stale = 0;
  try {
    for (const nodelets::ParameterFile& file : nodelets::parameterFiles()) {
      const std::string path = root + "/" + file.path;
      std::ifstream in(path);
      if (!in) throw std::runtime_error("cannot read " + path);
      std::stringstream current;
      current << in.rdbuf();
      const std::string rendered = nodelets::renderedInto(file, current.str());
      if (rendered == current.str()) continue;
      ++stale;
      if (check) {
        std::cerr << "listereo_params: " << file.path << " is not the schema's rendering: run listereo_params --write\n";
      } else {
        std::ofstream(path) << rendered;
        std::cout << "listereo_params: wrote " << file.path << "\n";
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "listereo_params: " << e.what() << "\n";
    return 1;
  }
  if (check && stale == 0) std::cout << "listereo_params: every parameter file is the schema's rendering\n";
  return check && stale > 0 ? 1 : 0;
}
