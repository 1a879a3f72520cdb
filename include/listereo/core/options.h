#pragma once
/// @file Reflection for settings structs (ModelConfig, TrainConfig): each struct lists its fields
/// once, as an options::Fields (key, reference, one-line doc), and this file reads them from YAML
/// (an unknown key is an error naming it and the file), writes them, compares two structs key by
/// key and sets one from command-line text. One implementation for every settings struct, so
/// their YAML, their checkpoints and their command lines behave alike.

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace listereo::options {

/// An enum field, read and written by its names.
struct Choice {
  std::function<std::string()> get;
  std::function<void(const std::string&)> set;  ///< @throws std::invalid_argument for a name not in `names`
  std::string names;                            ///< "a | b" (messages)
};

using Ref = std::variant<bool*, int*, std::uint64_t*, float*, double*, std::string*, std::vector<int>*,
                         std::vector<std::string>*, Choice>;

struct Field {
  std::string key;
  Ref ref;
  std::string doc;  ///< one line; may be empty
};

/// The fields of one settings struct, in the order they are written.
class Fields {
 public:
  template <class T>
  Fields& add(const char* key, T& value, const char* doc = "") {
    fields_.push_back({key, Ref(&value), doc});
    return *this;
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
    fields_.push_back({key, Ref(std::move(c)), doc});
    return *this;
  }
  /// Appends every field of `other` (a nested struct's fields).
  Fields& add(const Fields& other);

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
  std::vector<Field> fields_;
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

/// @throws std::invalid_argument "SCOPE: WHAT" unless `ok` (validate() of a settings struct).
void require(bool ok, const std::string& scope, const std::string& what);

}  // namespace listereo::options
