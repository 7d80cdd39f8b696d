// json_reader.h: strict reading of a JSON document. Every value is read through a JsonValue that
// knows its file and its path ("meshes[1].transform.scale"), so every error says exactly where the
// problem is: "scene.json: camera.fov: must be in (0, 180), got 200".
// Internal to src/scene (it exposes nlohmann::json, which icvk_core links privately).
#pragma once
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

namespace icvk {

// Reads and parses `file`. Malformed JSON, a duplicate key or a number out of double range is an
// InputError naming `display` and, where the parser knows them, the line and column.
nlohmann::json parse_json_file(const std::filesystem::path& file, const std::string& display);

class JsonObject;

class JsonValue {
 public:
  JsonValue(const nlohmann::json& value, std::string path, const std::string& file)
      : value_(&value), path_(std::move(path)), file_(&file) {}

  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }
  const nlohmann::json& raw() const { return *value_; }

  // Throws InputError "file: path: problem".
  [[noreturn]] void fail(const std::string& problem) const;

  std::string string() const;
  bool boolean() const;
  double number() const;  // any finite JSON number
  // A number in [lo, hi], or (lo, hi) where open (hi may be infinity: "must be >= 0"); the
  // message spells the interval out: "must be in (0, 180), got 200".
  float number_in(double lo, double hi, bool open_lo = false, bool open_hi = false) const;
  uint32_t integer(uint64_t lo, uint64_t hi) const;  // an integral JSON number in [lo, hi]
  glm::vec3 vec3() const;                           // [x, y, z], finite
  // A number (all three channels) or [r, g, b], each in [lo, hi].
  glm::vec3 color(float lo, float hi) const;

  std::vector<JsonValue> array() const;              // any length
  std::vector<JsonValue> array(size_t length) const; // exactly `length` elements
  // An object whose keys must all be in `allowed`.
  JsonObject object(std::initializer_list<std::string_view> allowed) const;
  // An object with arbitrary keys (a map such as "materials"), sorted by key.
  std::vector<std::pair<std::string, JsonValue>> members() const;

 private:
  void expect(bool ok, const char* what) const;

  const nlohmann::json* value_;
  std::string path_;
  const std::string* file_;
};

class JsonObject {
 public:
  explicit JsonObject(const JsonValue& value) : value_(value) {}

  const JsonValue& value() const { return value_; }
  bool has(std::string_view key) const { return value_.raw().contains(key); }
  std::optional<JsonValue> find(std::string_view key) const;
  JsonValue at(std::string_view key) const;  // required: "missing required key 'position'"
  [[noreturn]] void fail(const std::string& problem) const { value_.fail(problem); }

 private:
  JsonValue value_;
};

// "a.b" or "b" when the parent is the root.
std::string json_child_path(const std::string& parent, std::string_view key);

}  // namespace icvk
