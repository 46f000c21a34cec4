// Strict JSON reading for the project's files (project.json, projector.json, k.json).
// JsonReader walks a parsed document while tracking the file and the JSON path, so every
// error names both ("project.json: at /projectors/1/intrinsics/fx: expected a number > 0").
// Each object reader remembers which keys were read; Finish() rejects the rest as unknown.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "shaderlamps/core/error.h"

namespace shaderlamps {

// Parses `text` as JSON; a syntax error is an InputError naming `file`, line and column.
nlohmann::json ParseJson(const std::string& text, const std::string& file);
// Reads and parses a JSON file.
nlohmann::json ReadJsonFile(const std::string& path);
// Serialises with 2-space indentation and writes atomically.
void WriteJsonFile(const std::string& path, const nlohmann::json& json);

class JsonReader {
 public:
  JsonReader(const nlohmann::json& node, std::string file, std::string path = "");

  const nlohmann::json& json() const { return *node_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  bool IsObject() const { return node_->is_object(); }
  bool IsArray() const { return node_->is_array(); }
  bool IsString() const { return node_->is_string(); }
  bool IsNumber() const { return node_->is_number(); }
  bool Has(const std::string& key) const;

  // Object members. Each Get*(key) fails if the key is missing; the (key, fallback)
  // forms return the fallback when it is missing. Numbers must be finite.
  JsonReader Child(const std::string& key) const;
  std::optional<JsonReader> OptionalChild(const std::string& key) const;
  double GetDouble(const std::string& key) const;
  double GetDouble(const std::string& key, double fallback) const;
  int64_t GetInt(const std::string& key) const;
  int64_t GetInt(const std::string& key, int64_t fallback) const;
  bool GetBool(const std::string& key, bool fallback) const;
  std::string GetString(const std::string& key) const;
  std::string GetString(const std::string& key, const std::string& fallback) const;
  // An array of finite numbers; `expected_size` < 0 accepts any length.
  std::vector<double> GetDoubleArray(const std::string& key, int expected_size = -1) const;

  // This node as a value.
  double AsDouble() const;
  int64_t AsInt() const;
  std::string AsString() const;
  std::vector<double> AsDoubleArray(int expected_size = -1) const;

  // Array elements.
  size_t size() const;
  JsonReader At(size_t index) const;

  // Fails if this node is not an object / array.
  void ExpectObject() const;
  void ExpectArray() const;
  // Fails on any key of this object that no accessor has asked for.
  void Finish() const;

  [[noreturn]] void Fail(const std::string& message) const;

 private:
  void MarkRead(const std::string& key) const;
  const nlohmann::json& Member(const std::string& key) const;

  const nlohmann::json* node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> read_keys_;
};

// Escapes a key for a JSON pointer path component (RFC 6901).
std::string JsonPathJoin(const std::string& path, const std::string& key);

}  // namespace shaderlamps
