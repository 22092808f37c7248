// SPDX-License-Identifier: Apache-2.0
/// @file options_tree.h
/// @brief The options tree: one listing per options struct of its fields by key
///        (`VisitOptions(OptionsVisitor&, T&)`, next to the struct's module), from which come
///        both the JSON tree of a struct's values (run.json "parameters", the defaults that
///        config/*.yaml are tested against) and the reading of a YAML options file
///        (`obscura reconstruct --config FILE.yaml`). A default thus has one source: the struct.
///
/// Keys are the field names (units in the name: voxel_size_m). Nested structs are sections.
/// Reading is strict: a key that names no field, or a value of the wrong type, is an InputError
/// naming the file and the dotted key; keys absent from the file keep their current values.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace obscura {

struct FrameRange;

/// What VisitOptions calls for each field of an options struct.
class OptionsVisitor {
 public:
  virtual ~OptionsVisitor() = default;
  virtual void Value(const char* key, bool& v) = 0;
  virtual void Value(const char* key, int& v) = 0;
  virtual void Value(const char* key, long& v) = 0;
  virtual void Value(const char* key, std::uint64_t& v) = 0;
  virtual void Value(const char* key, float& v) = 0;
  virtual void Value(const char* key, double& v) = 0;
  virtual void Value(const char* key, std::string& v) = 0;
  virtual void Value(const char* key, std::filesystem::path& v) = 0;
  /// A field with its own JSON form (an enum as its name, an optional range): `get` gives the
  /// value, `set` takes one read from a file (throwing std::invalid_argument with the reason).
  virtual void Custom(const char* key, const std::function<nlohmann::json()>& get,
                      const std::function<void(const nlohmann::json&)>& set) = 0;
  /// A nested struct's fields follow, until the matching EndSection.
  virtual void BeginSection(const char* key) = 0;
  virtual void EndSection() = 0;
};

/// `key: { fields of sub }`.
template <typename T>
void Section(OptionsVisitor& v, const char* key, T& sub) {
  v.BeginSection(key);
  VisitOptions(v, sub);
  v.EndSection();
}

/// An optional inclusive frame range: null (unset) or [first, last].
void FrameRangeField(OptionsVisitor& v, const char* key, std::optional<FrameRange>& range);

namespace options_tree_internal {
/// Builds the JSON tree of the visited values.
class TreeWriter : public OptionsVisitor {
 public:
  TreeWriter();
  void Value(const char* key, bool& v) override;
  void Value(const char* key, int& v) override;
  void Value(const char* key, long& v) override;
  void Value(const char* key, std::uint64_t& v) override;
  void Value(const char* key, float& v) override;
  void Value(const char* key, double& v) override;
  void Value(const char* key, std::string& v) override;
  void Value(const char* key, std::filesystem::path& v) override;
  void Custom(const char* key, const std::function<nlohmann::json()>& get,
              const std::function<void(const nlohmann::json&)>& set) override;
  void BeginSection(const char* key) override;
  void EndSection() override;
  nlohmann::json Result() const;

 private:
  nlohmann::json& Current();
  nlohmann::json root_;
  std::vector<std::string> path_;
};

/// Assigns the values of a tree to the visited fields; remembers which keys it used.
class TreeReader : public OptionsVisitor {
 public:
  TreeReader(const nlohmann::json& tree, std::string source);
  void Value(const char* key, bool& v) override;
  void Value(const char* key, int& v) override;
  void Value(const char* key, long& v) override;
  void Value(const char* key, std::uint64_t& v) override;
  void Value(const char* key, float& v) override;
  void Value(const char* key, double& v) override;
  void Value(const char* key, std::string& v) override;
  void Value(const char* key, std::filesystem::path& v) override;
  void Custom(const char* key, const std::function<nlohmann::json()>& get,
              const std::function<void(const nlohmann::json&)>& set) override;
  void BeginSection(const char* key) override;
  void EndSection() override;
  /// InputError naming the first key of the tree that no field used.
  void CheckEveryKeyUsed() const;

 private:
  /// The value at `key` in the current section (nullptr if absent); marks it used.
  const nlohmann::json* Find(const char* key);
  [[noreturn]] void Fail(const char* key, const std::string& what) const;
  std::string Dotted(const char* key) const;
  const nlohmann::json& tree_;
  std::string source_;
  std::vector<const nlohmann::json*> sections_;
  std::vector<std::string> path_;
  std::vector<std::string> used_;    // dotted keys
  std::vector<std::string> custom_;  // dotted keys of Custom values (not walked into)
};
}  // namespace options_tree_internal

/// The JSON tree of every field VisitOptions lists for `options`, with the C++ types' JSON kinds
/// (bool, integer, floating point, string).
template <typename T>
nlohmann::json OptionsTree(const T& options) {
  options_tree_internal::TreeWriter w;
  T copy = options;  // the visitor interface takes references; the writer only reads
  VisitOptions(w, copy);
  return w.Result();
}

/// Sets the fields of *options named by `tree` (a subset of OptionsTree's keys); `source` (the file)
/// names the culprit in errors. Throws InputError on an unknown key or a value of the wrong type.
template <typename T>
void ApplyOptionsTree(const nlohmann::json& tree, T* options, const std::string& source) {
  options_tree_internal::TreeReader r(tree, source);
  VisitOptions(r, *options);
  r.CheckEveryKeyUsed();
}

/// A YAML file as JSON: maps, sequences, and scalars typed as YAML 1.2 core reads them (null,
/// true/false, integers, floats; anything else, and every quoted scalar, a string). Throws
/// InputError naming the file if it is missing or not YAML.
nlohmann::json LoadYamlTree(const std::filesystem::path& file);

/// Dotted keys at which two trees differ: a key in one only, or a different value (numbers equal
/// when they are the same double). Objects are compared key by key, anything else as a whole.
/// What the config tests report.
std::vector<std::string> TreeDifferences(const nlohmann::json& expected, const nlohmann::json& actual,
                                         const std::string& prefix = "");

}  // namespace obscura
