#include "parameter_files.h"

#include <algorithm>
#include <charconv>
#include <stdexcept>

#include "node_schema.h"

namespace listereo::nodelets {
namespace {

using util::options::Field;

const char* const kSource = "src/nodelets/node_schema.cpp";

// The shortest text that reads back as `v`, with a decimal point (YAML and Python then type it a float).
std::string real(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

bool isReal(const Field& f) { return std::holds_alternative<double*>(f.ref) || std::holds_alternative<float*>(f.ref); }

std::string defaultText(const Field& f) {
  if (const auto d = std::get_if<double*>(&f.ref)) return real(**d);
  return util::options::valueText(f);
}

std::string unitPrefix(const Field& f) { return f.unit.empty() ? "" : "[" + f.unit + "] "; }

// "1 to 100 (note)", "auto | float32 | bfloat16"; empty when any value of the type goes.
std::string rangeText(const Field& f) {
  std::string out;
  for (const auto& a : f.allowed) out += (out.empty() ? "" : " | ") + a;
  if (!f.range.empty()) out = f.range.text();
  if (!f.note.empty()) out += (out.empty() ? "" : " ") + ("(" + f.note + ")");
  return out;
}

// config/*.yaml: one "key: value  # [unit] doc; range" line per field, a comment line per group.
std::string yamlFile(const std::string& header, const std::vector<const Field*>& fields) {
  std::size_t width = 0;
  for (const Field* f : fields) width = std::max(width, f->key.size() + 2 + defaultText(*f).size());
  std::string out = header, group;
  for (const Field* f : fields) {
    if (f->group != group) out += "\n# " + (group = f->group) + "\n";
    std::string line = f->key + ": " + defaultText(*f);
    line.resize(width + 2, ' ');
    const std::string range = rangeText(*f);
    out += line + "# " + unitPrefix(*f) + f->doc + (range.empty() ? "" : "; " + range) + "\n";
  }
  return out;
}

std::string python(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += (c == '"' || c == '\\' ? "\\" : "") + std::string(1, c);
  return out + "\"";
}

// dynamic_reconfigure pastes a description into C++ unescaped: no double quote may be in it.
std::string plainQuotes(std::string text) {
  std::replace(text.begin(), text.end(), '"', '\'');
  return text;
}

// dynamic_reconfigure's generator script: the runtime() fields by group, with the schema's bounds.
std::string reconfigureCfg(const util::options::Fields& fields) {
  std::string out = std::string("#!/usr/bin/python3\n") +
                    "# Rendered from " + kSource + " by `listereo_params --write`: edit the schema, not this file\n"
                    "# (ctest parameter_files checks the two agree). Run at build time by dynamic_reconfigure with the\n"
                    "# build's PYTHON_EXECUTABLE (/usr/bin/python3 on Debian, which has the dynamic_reconfigure module).\n"
                    "# The parameters that may change while listereo/DenseDepthNodelet runs (runtimeParameterKeys), with\n"
                    "# the schema's defaults and bounds (rqt_reconfigure's sliders); a new value still meets the node's\n"
                    "# start-up checks over the running values (checkReconfiguration), which refuse it with a reason.\n"
                    "from dynamic_reconfigure.parameter_generator_catkin import ParameterGenerator, bool_t, double_t, int_t\n\n"
                    "PACKAGE = \"listereo\"\ngen = ParameterGenerator()\n";
  std::vector<std::string> groups;
  for (const Field& f : fields.all())
    if (f.runtime && std::find(groups.begin(), groups.end(), f.group) == groups.end()) groups.push_back(f.group);
  for (const std::string& g : groups) {
    out += "group = gen.add_group(" + python(g) + ")\n";
    for (const Field& f : fields.all()) {
      if (!f.runtime || f.group != g) continue;
      const bool b = std::holds_alternative<bool*>(f.ref), integer = std::holds_alternative<int*>(f.ref);
      if (!b && !integer && !isReal(f)) throw std::logic_error("run-time parameter " + f.key + ": not a bool, int or double");
      const auto bound = [&](double v) { return integer ? std::to_string(static_cast<int>(v)) : real(v); };
      out += "group.add(" + python(f.key) + ", " + (b ? "bool_t" : integer ? "int_t" : "double_t") + ", 0, " +
             python(plainQuotes(unitPrefix(f) + f.doc)) + ", " + (b ? (*std::get<bool*>(f.ref) ? "True" : "False") : defaultText(f));
      if (f.range.min) out += ", min=" + bound(*f.range.min);
      if (f.range.max) out += ", max=" + bound(*f.range.max);
      out += ")\n";
    }
  }
  return out + "\nexit(gen.generate(PACKAGE, \"listereo_node\", \"ListereoNode\"))\n";
}

std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

// The README's table: name (P: a pipeline.yaml key, R: reconfigurable), default, unit, range, meaning.
std::string readmeTable(const util::options::Fields& fields, const util::options::Fields& pipeline) {
  std::string out = "| name | default | unit | range | meaning |\n|---|---|---|---|---|\n";
  for (const Field& f : fields.all()) {
    std::string marks = pipeline.find(f.key) ? "P" : "";
    if (f.runtime) marks += marks.empty() ? "R" : ", R";
    const bool text = std::holds_alternative<std::string*>(f.ref);
    std::string range;
    for (const auto& a : f.allowed) range += (range.empty() ? "" : ", ") + ("`" + a + "`");
    if (f.allowed.empty()) range = rangeText(f);
    else if (!f.note.empty()) range += " (" + f.note + ")";
    out += "| `" + f.key + "`" + (marks.empty() ? "" : " (" + marks + ")") + " | " +
           (text ? "`" + (std::get<std::string*>(f.ref)->empty() ? "\"\"" : *std::get<std::string*>(f.ref)) + "`" : defaultText(f)) + " | " + f.unit + " | " + cell(range) + " | " +
           cell(f.doc) + " |\n";
  }
  return out;
}

std::string xml(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '"' ? "&quot;" : c == '&' ? "&amp;" : c == '<' ? "&lt;" : c == '>' ? "&gt;" : std::string(1, c);
  return out;
}

// Whether a line of `text` holds `<TAG` and `name="KEY"`: the author's own declaration of the key.
bool declares(const std::string& text, const std::string& tag, const std::string& key) {
  std::size_t at = 0;
  while ((at = text.find("name=\"" + key + "\"", at)) != std::string::npos) {
    const auto line = text.rfind('\n', at) + 1;  // npos + 1 = 0: the first line
    if (text.find("<" + tag + " ", line) < at) return true;
    ++at;
  }
  return false;
}

// A launch file's arguments, one per key (empty: the params files' value); `with_docs`: listereo.launch's,
// the others refer to it.
std::string launchArguments(const util::options::Fields& fields, const std::string& outside, bool with_docs) {
  std::string out, group;
  for (const Field& f : fields.all()) {
    if (declares(outside, "arg", f.key)) continue;
    if (with_docs && f.group != group) out += "  <!-- " + (group = f.group) + " -->\n";
    out += "  <arg name=\"" + f.key + "\" default=\"\"" +
           (with_docs ? " doc=\"" + xml(unitPrefix(f) + f.doc) + "\"" : std::string()) + " />\n";
  }
  return out;
}

// listereo.launch's node: each argument given, as a parameter of the schema's type (rosparam would type "7" an int).
std::string launchParameters(const util::options::Fields& fields, const std::string& outside) {
  std::string out;
  for (const Field& f : fields.all()) {
    if (declares(outside, "param", f.key)) continue;
    const char* type = std::holds_alternative<bool*>(f.ref)  ? "bool"
                       : std::holds_alternative<int*>(f.ref) ? "int"
                       : isReal(f)                           ? "double"
                                                             : "str";
    out += "      <param if=\"$(eval " + f.key + " != '')\" name=\"" + f.key + "\" type=\"" + type +
           "\" value=\"$(arg " + f.key + ")\" />\n";
  }
  return out;
}

}  // namespace

std::vector<ParameterFile> parameterFiles() {
  // Each rendering lists its own defaults: the fields refer to the struct they were made from.
  const auto yaml = [](bool pipeline_keys, std::string header) {
    return [pipeline_keys, header](const std::string&) {
      const NodeDefaults defaults;
      PipelineOptions pipeline_defaults;
      const util::options::Fields pipeline = pipelineFields(pipeline_defaults);
      std::vector<const Field*> listed;
      for (const Field& f : defaults.fields.all())
        if (bool(pipeline.find(f.key)) == pipeline_keys) listed.push_back(&f);
      return yamlFile(header, listed);
    };
  };
  const auto rendered = [](const std::string& source) {
    return "# Rendered from " + source + " by `listereo_params --write`: edit the schema there,\n"
           "# not this file (ctest parameter_files checks the two agree). Units in brackets.\n";
  };
  const auto launch = [](const std::string& name, bool with_docs) {
    return ParameterFile{"launch/" + name, "<!-- parameter arguments: begin", "<!-- parameter arguments: end",
                         [with_docs](const std::string& outside) {
                           const NodeDefaults defaults;
                           return launchArguments(defaults.fields, outside, with_docs);
                         }};
  };
  return {
      {"config/listereo.yaml", "", "",
       yaml(false, "# Parameters of the LiStereo nodelet (private namespace). The settings it shares with listereo_train and\n"
                   "# listereo_eval (projection ranges, sync, anchoring, mask above the scan) are in pipeline.yaml, loaded "
                   "beside it.\n" + rendered(kSource))},
      {"config/pipeline.yaml", "", "",
       yaml(true, "# The settings that decide what the network sees and what the node publishes (core/pipeline_options.h).\n"
                  "# One file for every reader, so that offline figures are those of the pipeline the vehicle runs:\n"
                  "# the nodelet (listereo.launch loads this file into its private namespace, beside listereo.yaml),\n"
                  "# listereo_train (train.yaml's `pipeline`), listereo_eval (--pipeline, this file by default) and the "
                  "demo.\n" + rendered("pipelineFields (src/core/pipeline_options.cpp)"))},
      {"cfg/ListereoNode.cfg", "", "",
       [](const std::string&) {
         const NodeDefaults defaults;
         return reconfigureCfg(defaults.fields);
       }},
      {"README.md", "<!-- parameter table: begin", "<!-- parameter table: end",
       [](const std::string&) {
         const NodeDefaults defaults;
         PipelineOptions pipeline_defaults;
         return readmeTable(defaults.fields, pipelineFields(pipeline_defaults));
       }},
      launch("listereo.launch", true),
      {"launch/listereo.launch", "<!-- parameter values: begin", "<!-- parameter values: end",
       [](const std::string& outside) {
         const NodeDefaults defaults;
         return launchParameters(defaults.fields, outside);
       }},
      launch("replay.launch", false),
      launch("vehicle.launch", false),
      launch("evaluate.launch", false),
      launch("demo.launch", false),
  };
}

std::string renderedInto(const ParameterFile& file, const std::string& current) {
  if (file.begin.empty()) return file.render("");
  const auto begin = current.find(file.begin);
  const auto from = begin == std::string::npos ? begin : current.find('\n', begin);
  const auto end = from == std::string::npos ? from : current.find(file.end, from);
  if (end == std::string::npos)
    throw std::runtime_error(file.path + ": no lines with '" + file.begin + "' and '" + file.end + "' around the rendered part");
  const std::string head = current.substr(0, from + 1), tail = current.substr(current.rfind('\n', end) + 1);
  return head + file.render(head + tail) + tail;
}

}  // namespace listereo::nodelets
