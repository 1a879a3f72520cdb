#pragma once
/// @file The files rendered from the node's parameter schema (node_schema.h): config/listereo.yaml,
/// config/pipeline.yaml, cfg/ListereoNode.cfg, the README's parameter table and the launch files'
/// parameter arguments (roslaunch ignores an argument no file declares). listereo_params
/// writes them into the package; ctest parameter_files checks that the checked-in ones are these,
/// so a parameter is added in the schema alone (docs/development.md, "Adding a parameter").

#include <functional>
#include <string>
#include <vector>

namespace listereo::nodelets {

/// One rendered file, or one marked part of a file (`begin` and `end` non-empty: the lines between
/// the lines holding the two markers are rendered, the rest of the file is the author's).
struct ParameterFile {
  std::string path;        ///< relative to the package folder
  std::string begin, end;  ///< the markers; empty: the whole file
  /// The rendering. `outside`: the file's text outside the marked lines (a launch file's block leaves
  /// out the arguments the author declares there with a default of their own); "" for a whole file.
  std::function<std::string(const std::string& outside)> render;
};

std::vector<ParameterFile> parameterFiles();

/// `current` with the rendering of `file` in its place: the whole text, or the lines between the markers.
/// @throws std::runtime_error when `current` lacks a marker
std::string renderedInto(const ParameterFile& file, const std::string& current);

}  // namespace listereo::nodelets
