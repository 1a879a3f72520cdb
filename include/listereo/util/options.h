#pragma once
/// @file Reflection for settings structs (ModelConfig, TrainConfig, PipelineOptions, the node's
/// parameters): each struct lists its fields once, as an options::Fields (key, reference, one-line
/// doc, and where a reader takes them from outside: unit, range, allowed values), and this file
/// reads them from YAML (an unknown key is an error naming it and the file), writes them, compares
/// two structs key by key, checks their ranges and sets one from command-line text. One schema for
/// every settings struct, so their YAML, their checkpoints, their command lines and the files
/// rendered from them (config/*.yaml, cfg/ListereoNode.cfg, the README's table) behave alike.

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace listereo::util::options {

/// An enum field, read and written by its names.
struct Choice {
  std::function<std::string()> get;
  std::function<void(const std::string&)> set;  ///< @throws std::invalid_argument for a name not in `names`
  std::string names;                            ///< "a | b" (messages)
};

using Ref = std::variant<bool*, int*, std::uint64_t*, float*, double*, std::string*, std::vector<int>*,
                         std::vector<std::string>*, Choice>;

/// The values a number may take besides its type. Empty: any finite value.
struct Range {
  std::optional<double> min, max;
  bool min_exclusive = false;  ///< "> min" (a duration, a rate), not ">= min"
  bool empty() const { return !min && !max; }
  /// Finite and within the bounds.
  bool contains(double v) const;
  /// ">= 0", "> 0", "<= 60", "1 to 100" (both bounds inclusive), "> 0 and <= 86400" (messages, docs).
  std::string text() const;
};

struct Field {
  std::string key;
  Ref ref;
  std::string doc;   ///< one line; may be empty
  std::string unit;  ///< "m", "s", "Hz", "px"; empty: none (docs, messages)
  Range range;       ///< numbers only; checked by rangeProblems and the node's parameter checks
  std::string note;  ///< what a bound or a special value means ("0 = off"), after the range in messages
  std::vector<std::string> allowed;  ///< a string's only values; empty: any
  std::string group;     ///< the section it is listed under (config files, dynamic_reconfigure groups)
  bool runtime = false;  ///< may change while the program runs (dynamic_reconfigure)
};

/// The fields of one settings struct, in the order they are written.
class Fields {
 public:
  template <class T>
  Fields& add(const char* key, T& value, const char* doc = "") {
    return push(key, Ref(&value), doc);
  }
  /// An enum `E` written as one of `names`.
  template <class E>
  Fields& choice(const char* key, E& value, std::vector<std::pair<E, std::string>> names, const char* doc = "") {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : " | ") + n.second;
    Choice c;
    c.names = list;
    c.get = [&value, names] {
      for (const auto& n : names)
        if (n.first == value) return n.second;
      return std::string("?");
    };
    c.set = [&value, names, list](const std::string& text) { value = pick(names, text, list); };
    return push(key, Ref(std::move(c)), doc);
  }
  /// Appends every field of `other` (a nested struct's fields).
  Fields& add(const Fields& other);

  // What the field added last may be, and how it is listed: fields.add("tf_timeout", p.tf_timeout, "...")
  // .unit("s").atLeast(0).atMost(60).
  Fields& unit(const char* unit);
  Fields& atLeast(double min);  ///< >= min
  Fields& above(double min);    ///< > min
  Fields& atMost(double max);   ///< <= max
  Fields& note(const char* note);
  /// A string field's only values. @throws std::logic_error on a field that is not a string
  Fields& oneOf(std::vector<std::string> allowed);
  Fields& runtime();
  /// The group of the fields added from now on.
  Fields& group(const char* name);

  const std::vector<Field>& all() const { return fields_; }
  const Field* find(const std::string& key) const;
  std::vector<std::string> keys() const;
  /// "a, b, c" (messages).
  std::string keyList() const;

 private:
  template <class E>
  static E pick(const std::vector<std::pair<E, std::string>>& names, const std::string& text, const std::string& list) {
    for (const auto& n : names)
      if (n.second == text) return n.first;
    throw std::invalid_argument("'" + text + "' is not one of " + list);
  }
  Fields& push(const char* key, Ref ref, const char* doc);
  Field& last();
  std::vector<Field> fields_;
  std::string group_;
};

/// Reads a YAML map into `fields`; keys not in the text keep their values. `source` (a file name,
/// "checkpoint X") starts every message. An empty text changes nothing.
/// @param unknown_keys_allowed true: keys not in `fields` are skipped (a subset of a larger struct)
/// @throws std::invalid_argument "SOURCE: not valid YAML: ...", "SOURCE: expected a map of key: value",
///   "SOURCE: unknown key 'K' (keys: ...)" or "SOURCE: key 'K': cannot read 'V' (why)"
void readYaml(const std::string& text, const Fields& fields, const std::string& source,
              bool unknown_keys_allowed = false);

/// Sets one key from command-line text: strings verbatim (a topic or a path is never YAML), other
/// values as YAML ("12", "true", "[a.bag, b.bag]"); a list also as "a.bag,b.bag".
/// @throws std::invalid_argument for an unknown key (listing the keys) or a bad value, naming `source`
void setFromText(const Fields& fields, const std::string& key, const std::string& value,
                 const std::string& source = "command line");

/// "KEY=VALUE" (--set's and a launch file's form) -> {KEY, VALUE}. @throws std::invalid_argument "expected KEY=VALUE"
std::pair<std::string, std::string> splitSetting(const std::string& text);

/// One "key: value" line per field (a YAML map; what checkpoints store).
std::string writeYaml(const Fields& fields);
/// The YAML text of one value ("12", "\"a\"", "[1, 2]"), as writeYaml writes it.
std::string valueText(const Field& field);

struct Difference {
  std::string key, mine, theirs;  ///< values as valueText writes them
};
/// The keys whose values differ, in field order. `mine` and `theirs` list the same struct's fields.
std::vector<Difference> differences(const Fields& mine, const Fields& theirs);

/// "KEY = VALUE [UNIT]: must be RANGE (NOTE)" for every number outside its Range, in field order.
std::vector<std::string> rangeProblems(const Fields& fields);

/// The value of a number field as a double (ranges); nullopt for other types.
std::optional<double> numberOf(const Field& field);

/// @throws std::invalid_argument "SCOPE: WHAT" unless `ok` (validate() of a settings struct).
void require(bool ok, const std::string& scope, const std::string& what);

}  // namespace listereo::util::options
