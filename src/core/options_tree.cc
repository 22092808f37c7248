// SPDX-License-Identifier: Apache-2.0
/// @file options_tree.cc
/// @brief Options tree writer and strict reader, YAML -> JSON (see options_tree.h).
#include "obscura/core/options_tree.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <regex>
#include <stdexcept>

#include "obscura/core/error.h"
#include "obscura/core/scene.h"

namespace obscura {

void FrameRangeField(OptionsVisitor& v, const char* key, std::optional<FrameRange>& range) {
  v.Custom(
      key, [&] { return range ? nlohmann::json{range->first, range->last} : nlohmann::json(nullptr); },
      [&](const nlohmann::json& j) {
        if (j.is_null()) {
          range.reset();
        } else if (j.is_array() && j.size() == 2 && j[0].is_number_integer() && j[1].is_number_integer()) {
          range = FrameRange{j[0].get<int>(), j[1].get<int>()};
        } else {
          throw std::invalid_argument("expected null or [first, last] (inclusive), got " + j.dump());
        }
      });
}

namespace options_tree_internal {

TreeWriter::TreeWriter() : root_(nlohmann::json::object()) {}

nlohmann::json& TreeWriter::Current() {
  nlohmann::json* j = &root_;
  for (const std::string& k : path_) j = &(*j)[k];
  return *j;
}

void TreeWriter::Value(const char* key, bool& v) { Current()[key] = v; }
void TreeWriter::Value(const char* key, int& v) { Current()[key] = v; }
void TreeWriter::Value(const char* key, long& v) { Current()[key] = v; }
void TreeWriter::Value(const char* key, std::uint64_t& v) { Current()[key] = v; }
void TreeWriter::Value(const char* key, float& v) { Current()[key] = v; }
void TreeWriter::Value(const char* key, double& v) { Current()[key] = v; }
void TreeWriter::Value(const char* key, std::string& v) { Current()[key] = v; }
void TreeWriter::Value(const char* key, std::filesystem::path& v) { Current()[key] = v.string(); }
void TreeWriter::Custom(const char* key, const std::function<nlohmann::json()>& get,
                        const std::function<void(const nlohmann::json&)>&) {
  Current()[key] = get();
}
void TreeWriter::BeginSection(const char* key) {
  Current()[key] = nlohmann::json::object();
  path_.push_back(key);
}
void TreeWriter::EndSection() { path_.pop_back(); }
nlohmann::json TreeWriter::Result() const { return root_; }

TreeReader::TreeReader(const nlohmann::json& tree, std::string source) : tree_(tree), source_(std::move(source)) {
  if (!tree_.is_object() && !tree_.is_null()) Fail("", "the options file must be a map of keys");
  sections_.push_back(tree_.is_object() ? &tree_ : nullptr);
}

std::string TreeReader::Dotted(const char* key) const {
  std::string s;
  for (const std::string& p : path_) s += p + ".";
  return s + key;
}

void TreeReader::Fail(const char* key, const std::string& what) const {
  throw InputError(source_ + ": key '" + Dotted(key) + "': " + what);
}

const nlohmann::json* TreeReader::Find(const char* key) {
  const nlohmann::json* section = sections_.back();
  if (!section) return nullptr;
  const auto it = section->find(key);
  if (it == section->end()) return nullptr;
  used_.push_back(Dotted(key));
  return &*it;
}

void TreeReader::Value(const char* key, bool& v) {
  if (const nlohmann::json* j = Find(key)) {
    if (!j->is_boolean()) Fail(key, "expected true or false, got " + j->dump());
    v = j->get<bool>();
  }
}

namespace {
template <typename T>
bool IntegerIn(const nlohmann::json& j, T* out) {
  if (j.is_number_unsigned()) {
    const auto u = j.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) return false;
    *out = static_cast<T>(u);
    return true;
  }
  if (j.is_number_integer()) {
    const auto i = j.get<std::int64_t>();
    if (std::is_unsigned<T>::value && i < 0) return false;
    if (!std::is_unsigned<T>::value && (i < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
                                        i > static_cast<std::int64_t>(std::numeric_limits<T>::max())))
      return false;
    *out = static_cast<T>(i);
    return true;
  }
  return false;
}
}  // namespace

void TreeReader::Value(const char* key, int& v) {
  if (const nlohmann::json* j = Find(key))
    if (!IntegerIn(*j, &v)) Fail(key, "expected an integer, got " + j->dump());
}
void TreeReader::Value(const char* key, long& v) {
  if (const nlohmann::json* j = Find(key))
    if (!IntegerIn(*j, &v)) Fail(key, "expected an integer, got " + j->dump());
}
void TreeReader::Value(const char* key, std::uint64_t& v) {
  if (const nlohmann::json* j = Find(key))
    if (!IntegerIn(*j, &v)) Fail(key, "expected a non-negative integer, got " + j->dump());
}
void TreeReader::Value(const char* key, float& v) {
  if (const nlohmann::json* j = Find(key)) {
    if (!j->is_number()) Fail(key, "expected a number, got " + j->dump());
    v = j->get<float>();
  }
}
void TreeReader::Value(const char* key, double& v) {
  if (const nlohmann::json* j = Find(key)) {
    if (!j->is_number()) Fail(key, "expected a number, got " + j->dump());
    v = j->get<double>();
  }
}
void TreeReader::Value(const char* key, std::string& v) {
  if (const nlohmann::json* j = Find(key)) {
    if (!j->is_string()) Fail(key, "expected a string, got " + j->dump());
    v = j->get<std::string>();
  }
}
void TreeReader::Value(const char* key, std::filesystem::path& v) {
  if (const nlohmann::json* j = Find(key)) {
    if (!j->is_string()) Fail(key, "expected a path (string), got " + j->dump());
    v = j->get<std::string>();
  }
}
void TreeReader::Custom(const char* key, const std::function<nlohmann::json()>&,
                        const std::function<void(const nlohmann::json&)>& set) {
  if (const nlohmann::json* j = Find(key)) {
    custom_.push_back(Dotted(key));
    try {
      set(*j);
    } catch (const std::invalid_argument& e) {
      Fail(key, e.what());
    }
  }
}
void TreeReader::BeginSection(const char* key) {
  const nlohmann::json* j = Find(key);
  if (j && j->is_null()) j = nullptr;  // `key:` with nothing under it: no values
  if (j && !j->is_object()) Fail(key, "expected a map of keys, got " + j->dump());
  path_.push_back(key);
  sections_.push_back(j);
}
void TreeReader::EndSection() {
  path_.pop_back();
  sections_.pop_back();
}

void TreeReader::CheckEveryKeyUsed() const {
  std::function<void(const nlohmann::json&, const std::string&)> walk = [&](const nlohmann::json& j,
                                                                            const std::string& prefix) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string k = prefix + it.key();
      if (std::find(used_.begin(), used_.end(), k) == used_.end())
        throw InputError(source_ + ": unknown key '" + k + "' (config/*.yaml list every key)");
      // A section's keys are checked one by one; a Custom value (e.g. a range) is taken whole.
      if (it->is_object() && std::find(custom_.begin(), custom_.end(), k) == custom_.end()) walk(*it, k + ".");
    }
  };
  if (tree_.is_object()) walk(tree_, "");
}

}  // namespace options_tree_internal

namespace {

nlohmann::json ScalarJson(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (n.Tag() == "!") return s;  // quoted: always a string
  static const std::regex null_re("^(null|Null|NULL|~|)$");
  static const std::regex true_re("^(true|True|TRUE)$");
  static const std::regex false_re("^(false|False|FALSE)$");
  static const std::regex int_re("^[-+]?[0-9]+$");
  static const std::regex float_re(R"(^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$)");
  if (std::regex_match(s, null_re)) return nullptr;
  if (std::regex_match(s, true_re)) return true;
  if (std::regex_match(s, false_re)) return false;
  if (std::regex_match(s, int_re)) {
    try {
      if (s[0] == '-') return std::stoll(s);
      return std::stoull(s[0] == '+' ? s.substr(1) : s);
    } catch (const std::out_of_range&) {
      return std::stod(s);
    }
  }
  if (std::regex_match(s, float_re)) return std::stod(s);
  return s;
}

nlohmann::json NodeJson(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      nlohmann::json j = nlohmann::json::object();
      for (const auto& kv : n) j[kv.first.as<std::string>()] = NodeJson(kv.second);
      return j;
    }
    case YAML::NodeType::Sequence: {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& e : n) j.push_back(NodeJson(e));
      return j;
    }
    case YAML::NodeType::Scalar:
      return ScalarJson(n);
    default:
      return nullptr;
  }
}

bool SameValue(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) return a.get<double>() == b.get<double>();
  if (a.is_array() && b.is_array()) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (!SameValue(a[i], b[i])) return false;
    return true;
  }
  return a == b;
}

}  // namespace

nlohmann::json LoadYamlTree(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) throw InputError(file.string() + ": no such options file");
  try {
    return NodeJson(YAML::LoadFile(file.string()));
  } catch (const YAML::Exception& e) {
    throw InputError(file.string() + ": not valid YAML: " + e.what());
  }
}

std::vector<std::string> TreeDifferences(const nlohmann::json& expected, const nlohmann::json& actual,
                                         const std::string& prefix) {
  std::vector<std::string> out;
  if (expected.is_object() && actual.is_object()) {
    for (auto it = expected.begin(); it != expected.end(); ++it) {
      const std::string k = prefix + it.key();
      if (!actual.contains(it.key())) {
        out.push_back(k + " (missing)");
        continue;
      }
      for (std::string& d : TreeDifferences(*it, actual.at(it.key()), k + ".")) out.push_back(std::move(d));
    }
    for (auto it = actual.begin(); it != actual.end(); ++it)
      if (!expected.contains(it.key())) out.push_back(prefix + it.key() + " (unknown key)");
    return out;
  }
  if (!SameValue(expected, actual)) {
    std::string k = prefix.empty() ? std::string("<root>") : prefix.substr(0, prefix.size() - 1);
    out.push_back(k + " (" + actual.dump() + ", default " + expected.dump() + ")");
  }
  return out;
}

}  // namespace obscura
