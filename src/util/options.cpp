#include "listereo/util/options.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>

#include <yaml-cpp/yaml.h>

namespace listereo::util::options {
namespace {

template <class T>
const char* kind() {
  if constexpr (std::is_same_v<T, bool>) return "not true or false";
  else if constexpr (std::is_integral_v<T>) return "not an integer";
  else if constexpr (std::is_floating_point_v<T>) return "not a number";
  else return "not a text";
}

template <class T>
void parse(const YAML::Node& n, T* out) {
  try {
    *out = n.as<T>();
  } catch (const YAML::BadConversion&) {
    throw std::invalid_argument(kind<T>());
  }
}
template <class T>
void parse(const YAML::Node& n, std::vector<T>* out) {
  if (n.IsNull()) return out->clear();
  if (!n.IsSequence()) throw std::invalid_argument("expected a list");
  *out = n.as<std::vector<T>>();
}
void parse(const YAML::Node& n, const Choice& c) { c.set(n.as<std::string>()); }

std::string joined(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : separator) + i;
  return out;
}

// @throws std::invalid_argument unless `text` is one of the field's allowed values (any, when it lists none)
void requireAllowed(const Field& f, const std::string& text) {
  if (!f.allowed.empty() && std::find(f.allowed.begin(), f.allowed.end(), text) == f.allowed.end())
    throw std::invalid_argument("'" + text + "' is not one of " + joined(f.allowed, " | "));
}

void parseField(const YAML::Node& n, const Field& f, const std::string& source) {
  try {
    if (const auto text = std::get_if<std::string*>(&f.ref)) {
      std::string value;
      parse(n, &value);
      requireAllowed(f, value);  // before the field changes: a refused value leaves it as it was
      **text = std::move(value);
      return;
    }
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

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string unknownKey(const Fields& fields, const std::string& source, const std::string& key) {
  return source + ": unknown key '" + key + "' (keys: " + fields.keyList() + ")";
}

}  // namespace

bool Range::contains(double v) const {
  return std::isfinite(v) && (!min || (min_exclusive ? v > *min : v >= *min)) && (!max || v <= *max);
}

std::string Range::text() const {
  if (min && max && !min_exclusive) return number(*min) + " to " + number(*max);
  std::string out;
  if (min) out = (min_exclusive ? "> " : ">= ") + number(*min);
  if (max) out += (out.empty() ? "<= " : " and <= ") + number(*max);
  return out;
}

Fields& Fields::add(const Fields& other) {
  fields_.insert(fields_.end(), other.fields_.begin(), other.fields_.end());
  return *this;
}

Fields& Fields::push(const char* key, Ref ref, const char* doc) {
  Field f;
  f.key = key;
  f.ref = std::move(ref);
  f.doc = doc;
  f.group = group_;
  fields_.push_back(std::move(f));
  return *this;
}

Field& Fields::last() {
  if (fields_.empty()) throw std::logic_error("options::Fields: a property before the first field");
  return fields_.back();
}

Fields& Fields::unit(const char* unit) {
  last().unit = unit;
  return *this;
}
Fields& Fields::atLeast(double min) {
  last().range.min = min;
  last().range.min_exclusive = false;
  return *this;
}
Fields& Fields::above(double min) {
  last().range.min = min;
  last().range.min_exclusive = true;
  return *this;
}
Fields& Fields::atMost(double max) {
  last().range.max = max;
  return *this;
}
Fields& Fields::note(const char* note) {
  last().note = note;
  return *this;
}
Fields& Fields::oneOf(std::vector<std::string> allowed) {
  if (!std::holds_alternative<std::string*>(last().ref))
    throw std::logic_error("options::Fields: oneOf on '" + last().key + "', which is not a string");
  last().allowed = std::move(allowed);
  return *this;
}
Fields& Fields::runtime() {
  last().runtime = true;
  return *this;
}
Fields& Fields::group(const char* name) {
  group_ = name;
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
    try {
      requireAllowed(*f, value);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source + ": key '" + key + "': " + e.what());
    }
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

std::optional<double> numberOf(const Field& field) {
  return std::visit(
      [](const auto& ref) -> std::optional<double> {
        using T = std::remove_cv_t<std::remove_pointer_t<std::decay_t<decltype(ref)>>>;
        if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) return static_cast<double>(*ref);
        else return std::nullopt;
      },
      field.ref);
}

std::vector<std::string> rangeProblems(const Fields& fields) {
  std::vector<std::string> out;
  for (const auto& f : fields.all()) {
    const std::optional<double> v = numberOf(f);
    if (!v || f.range.empty() || f.range.contains(*v)) continue;
    const bool integer = !std::holds_alternative<float*>(f.ref) && !std::holds_alternative<double*>(f.ref);
    out.push_back(f.key + " = " + (integer ? valueText(f) : number(*v)) + (f.unit.empty() ? "" : " [" + f.unit + "]") +
                  ": must be " + f.range.text() + (f.note.empty() ? "" : " (" + f.note + ")"));
  }
  return out;
}

void require(bool ok, const std::string& scope, const std::string& what) {
  if (!ok) throw std::invalid_argument(scope + ": " + what);
}

}  // namespace listereo::util::options
