#include "listereo/core/options.h"

#include <type_traits>

#include <yaml-cpp/yaml.h>

namespace listereo::options {
namespace {

template <class T>
void parse(const YAML::Node& n, T* out) {
  *out = n.as<T>();
}
template <class T>
void parse(const YAML::Node& n, std::vector<T>* out) {
  if (n.IsNull()) return out->clear();
  if (!n.IsSequence()) throw std::invalid_argument("expected a list");
  *out = n.as<std::vector<T>>();
}
void parse(const YAML::Node& n, const Choice& c) { c.set(n.as<std::string>()); }

void parseField(const YAML::Node& n, const Field& f, const std::string& source) {
  try {
    std::visit([&](const auto& ref) { parse(n, ref); }, f.ref);
  } catch (const std::exception& e) {
    throw std::invalid_argument(source + ": key '" + f.key + "': cannot read '" + YAML::Dump(n) + "' (" + e.what() + ")");
  }
}

template <class T>
void emit(YAML::Emitter& e, const T* v) {
  if constexpr (std::is_same_v<T, std::uint64_t>) e << static_cast<unsigned long long>(*v);
  else if constexpr (std::is_same_v<T, double>) e << YAML::Precision(17) << *v;
  else if constexpr (std::is_same_v<T, std::string>) e << YAML::DoubleQuoted << *v;
  else if constexpr (std::is_same_v<T, std::vector<std::string>>) e << YAML::Flow << YAML::DoubleQuoted << *v;
  else if constexpr (std::is_same_v<T, std::vector<int>>) e << YAML::Flow << *v;
  else e << *v;
}
void emit(YAML::Emitter& e, const Choice& c) { e << c.get(); }

std::string unknownKey(const Fields& fields, const std::string& source, const std::string& key) {
  return source + ": unknown key '" + key + "' (keys: " + fields.keyList() + ")";
}

}  // namespace

Fields& Fields::add(const Fields& other) {
  fields_.insert(fields_.end(), other.fields_.begin(), other.fields_.end());
  return *this;
}

const Field* Fields::find(const std::string& key) const {
  for (const auto& f : fields_)
    if (f.key == key) return &f;
  return nullptr;
}

std::vector<std::string> Fields::keys() const {
  std::vector<std::string> out;
  for (const auto& f : fields_) out.push_back(f.key);
  return out;
}

std::string Fields::keyList() const {
  std::string s;
  for (const auto& f : fields_) s += (s.empty() ? "" : ", ") + f.key;
  return s;
}

void readYaml(const std::string& text, const Fields& fields, const std::string& source, bool unknown_keys_allowed) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": not valid YAML: " + e.what());
  }
  if (!root.IsDefined() || root.IsNull()) return;
  if (!root.IsMap()) throw std::invalid_argument(source + ": expected a map of key: value");
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (const Field* f = fields.find(key)) parseField(kv.second, *f, source);
    else if (!unknown_keys_allowed) throw std::invalid_argument(unknownKey(fields, source, key));
  }
}

void setFromText(const Fields& fields, const std::string& key, const std::string& value, const std::string& source) {
  const Field* f = fields.find(key);
  if (!f) throw std::invalid_argument(unknownKey(fields, source, key));
  if (const auto s = std::get_if<std::string*>(&f->ref)) {
    **s = value;  // verbatim: a topic or path is never reinterpreted as YAML
    return;
  }
  YAML::Node n;
  try {
    n = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": key '" + key + "': cannot parse '" + value + "': " + e.what());
  }
  const bool list = std::holds_alternative<std::vector<int>*>(f->ref) || std::holds_alternative<std::vector<std::string>*>(f->ref);
  if (list && !n.IsSequence() && !n.IsNull()) n = YAML::Load("[" + value + "]");  // "a.bag,b.bag"
  parseField(n, *f, source);
}

std::pair<std::string, std::string> splitSetting(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw std::invalid_argument("expected KEY=VALUE");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::string valueText(const Field& field) {
  YAML::Emitter e;
  std::visit([&](const auto& ref) { emit(e, ref); }, field.ref);
  return e.c_str();
}

std::string writeYaml(const Fields& fields) {
  std::string out;
  for (const auto& f : fields.all()) out += f.key + ": " + valueText(f) + "\n";
  return out;
}

std::vector<Difference> differences(const Fields& mine, const Fields& theirs) {
  std::vector<Difference> out;
  const auto& a = mine.all();
  const auto& b = theirs.all();
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    std::string x = valueText(a[i]), y = valueText(b[i]);
    if (x != y) out.push_back({a[i].key, std::move(x), std::move(y)});
  }
  return out;
}

void require(bool ok, const std::string& scope, const std::string& what) {
  if (!ok) throw std::invalid_argument(scope + ": " + what);
}

}  // namespace listereo::options
