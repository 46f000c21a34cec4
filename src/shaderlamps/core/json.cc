#include "shaderlamps/core/json.h"

#include <cmath>

#include <fmt/format.h>

#include "shaderlamps/core/atomic_file.h"

namespace shaderlamps {
namespace {

const char* TypeName(const nlohmann::json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "something else";
}

}  // namespace

std::string JsonPathJoin(const std::string& path, const std::string& key) {
  std::string escaped;
  for (char c : key) {
    if (c == '~') escaped += "~0";
    else if (c == '/') escaped += "~1";
    else escaped += c;
  }
  return path + "/" + escaped;
}

nlohmann::json ParseJson(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Turn nlohmann's byte offset into line and column.
    const size_t offset = std::min<size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    int line = 1;
    size_t line_start = 0;
    for (size_t i = 0; i < offset; ++i) {
      if (text[i] == '\n') {
        ++line;
        line_start = i + 1;
      }
    }
    std::string what = e.what();
    const size_t colon = what.rfind(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throw LineError(file, line,
                    fmt::format("column {}: invalid JSON: {}", offset - line_start + 1, what));
  } catch (const nlohmann::json::exception& e) {
    // Found by fuzzing: a number too large for a double is out_of_range, not parse_error.
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    throw FileError(file, "invalid JSON: " + what);
  }
}

nlohmann::json ReadJsonFile(const std::string& path) {
  return ParseJson(ReadFileToString(path), path);
}

void WriteJsonFile(const std::string& path, const nlohmann::json& json) {
  WriteFileAtomically(path, json.dump(2) + "\n");
}

JsonReader::JsonReader(const nlohmann::json& node, std::string file, std::string path)
    : node_(&node),
      file_(std::move(file)),
      path_(std::move(path)),
      read_keys_(std::make_shared<std::set<std::string>>()) {}

void JsonReader::Fail(const std::string& message) const {
  throw JsonError(file_, path_, message);
}

void JsonReader::ExpectObject() const {
  if (!node_->is_object()) Fail(fmt::format("expected an object, found {}", TypeName(*node_)));
}

void JsonReader::ExpectArray() const {
  if (!node_->is_array()) Fail(fmt::format("expected an array, found {}", TypeName(*node_)));
}

bool JsonReader::Has(const std::string& key) const {
  ExpectObject();
  MarkRead(key);
  return node_->contains(key);
}

void JsonReader::MarkRead(const std::string& key) const { read_keys_->insert(key); }

const nlohmann::json& JsonReader::Member(const std::string& key) const {
  ExpectObject();
  MarkRead(key);
  auto it = node_->find(key);
  if (it == node_->end()) {
    throw JsonError(file_, JsonPathJoin(path_, key), "missing required key");
  }
  return *it;
}

JsonReader JsonReader::Child(const std::string& key) const {
  return JsonReader(Member(key), file_, JsonPathJoin(path_, key));
}

std::optional<JsonReader> JsonReader::OptionalChild(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return Child(key);
}

double JsonReader::AsDouble() const {
  if (!node_->is_number()) Fail(fmt::format("expected a number, found {}", TypeName(*node_)));
  const double value = node_->get<double>();
  if (!std::isfinite(value)) Fail("expected a finite number");
  return value;
}

int64_t JsonReader::AsInt() const {
  if (!node_->is_number_integer()) {
    if (node_->is_number_float()) {
      const double value = node_->get<double>();
      if (std::isfinite(value) && value == std::round(value) && std::abs(value) < 9e15) {
        return static_cast<int64_t>(value);
      }
    }
    Fail(fmt::format("expected an integer, found {}", TypeName(*node_)));
  }
  return node_->get<int64_t>();
}

std::string JsonReader::AsString() const {
  if (!node_->is_string()) Fail(fmt::format("expected a string, found {}", TypeName(*node_)));
  return node_->get<std::string>();
}

std::vector<double> JsonReader::AsDoubleArray(int expected_size) const {
  ExpectArray();
  if (expected_size >= 0 && node_->size() != static_cast<size_t>(expected_size)) {
    Fail(fmt::format("expected an array of {} numbers, found {} elements", expected_size,
                     node_->size()));
  }
  std::vector<double> values;
  values.reserve(node_->size());
  for (size_t i = 0; i < node_->size(); ++i) values.push_back(At(i).AsDouble());
  return values;
}

double JsonReader::GetDouble(const std::string& key) const { return Child(key).AsDouble(); }
double JsonReader::GetDouble(const std::string& key, double fallback) const {
  return Has(key) ? GetDouble(key) : fallback;
}
int64_t JsonReader::GetInt(const std::string& key) const { return Child(key).AsInt(); }
int64_t JsonReader::GetInt(const std::string& key, int64_t fallback) const {
  return Has(key) ? GetInt(key) : fallback;
}
bool JsonReader::GetBool(const std::string& key, bool fallback) const {
  if (!Has(key)) return fallback;
  JsonReader child = Child(key);
  if (!child.json().is_boolean()) {
    child.Fail(fmt::format("expected true or false, found {}", TypeName(child.json())));
  }
  return child.json().get<bool>();
}
std::string JsonReader::GetString(const std::string& key) const { return Child(key).AsString(); }
std::string JsonReader::GetString(const std::string& key, const std::string& fallback) const {
  return Has(key) ? GetString(key) : fallback;
}
std::vector<double> JsonReader::GetDoubleArray(const std::string& key, int expected_size) const {
  return Child(key).AsDoubleArray(expected_size);
}

size_t JsonReader::size() const {
  ExpectArray();
  return node_->size();
}

JsonReader JsonReader::At(size_t index) const {
  ExpectArray();
  if (index >= node_->size()) Fail(fmt::format("expected at least {} elements", index + 1));
  return JsonReader((*node_)[index], file_, fmt::format("{}/{}", path_, index));
}

void JsonReader::Finish() const {
  ExpectObject();
  for (auto it = node_->begin(); it != node_->end(); ++it) {
    if (read_keys_->count(it.key()) == 0) {
      std::string known;
      for (const std::string& key : *read_keys_) known += (known.empty() ? "" : ", ") + key;
      throw JsonError(file_, JsonPathJoin(path_, it.key()),
                      fmt::format("unknown key (expected one of: {})", known));
    }
  }
}

}  // namespace shaderlamps
