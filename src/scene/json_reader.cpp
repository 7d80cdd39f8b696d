#include "scene/json_reader.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>

#include "scene/scene_loader.h"

namespace icvk {
namespace {

using nlohmann::json;

// "a string", "an array": for "must be a number, got a string".
std::string with_article(const char* type_name) {
  const std::string name = type_name;
  const bool vowel = !name.empty() && std::string_view("aeiou").find(name[0]) != std::string_view::npos;
  return (vowel ? "an " : "a ") + name;
}

// nlohmann's what() starts with "[json.exception.parse_error.101] "; users need only the rest.
std::string strip_exception_id(const std::string& what) {
  const size_t close = what.find("] ");
  return what.rfind("[json.exception.", 0) == 0 && close != std::string::npos ? what.substr(close + 2) : what;
}

// Rejects duplicate keys while parsing: nlohmann would silently keep the last one, and a scene
// with two "camera" objects is a mistake the user wants to hear about. It tracks the path of the
// container being filled so the message can say where.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const std::string& display) : display_(&display) {}

  bool operator()(int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        // A scene nests a few levels; a file nested thousands deep is broken or hostile, and
        // paths (and the parser's recursion when the document is freed) grow with the depth.
        if (depth >= k_max_depth) {
          throw InputError(*display_ + ": " + element_path() + ": nested deeper than " + std::to_string(k_max_depth) +
                           " levels");
        }
        frames_.push_back({event == json::parse_event_t::object_start, {}, element_path(), 0, {}});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        break;
      case json::parse_event_t::key: {
        Frame& frame = frames_.back();
        std::string key = parsed.get<std::string>();
        if (!frame.keys.insert(key).second) {
          throw InputError(*display_ + ": " + json_child_path(frame.path, key) + ": duplicate key");
        }
        frame.pending_key = std::move(key);
        break;
      }
      case json::parse_event_t::value:
        if (!frames_.empty() && !frames_.back().is_object) ++frames_.back().next_index;
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool is_object;
    std::set<std::string> keys;
    std::string path;
    size_t next_index;
    std::string pending_key;
  };

  // The path of the value that starts now, inside the innermost open container.
  std::string element_path() {
    if (frames_.empty()) return {};
    Frame& parent = frames_.back();
    if (parent.is_object) return json_child_path(parent.path, parent.pending_key);
    return parent.path + "[" + std::to_string(parent.next_index++) + "]";
  }

  static constexpr int k_max_depth = 64;
  const std::string* display_;
  std::vector<Frame> frames_;
};

std::string format_double(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

}  // namespace

std::string json_child_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

json parse_json_file(const std::filesystem::path& file, const std::string& display) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(display + ": cannot open");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(display + ": read error");
  try {
    return json::parse(text, DuplicateKeyCheck(display));
  } catch (const json::exception& e) {
    // parse_error carries "parse error at line L, column C: ..."; out_of_range (a number
    // like 1e999) has no position, but names the number.
    throw InputError(display + ": " + strip_exception_id(e.what()));
  }
}

void JsonValue::fail(const std::string& problem) const {
  throw InputError(*file_ + ": " + (path_.empty() ? std::string() : path_ + ": ") + problem);
}

void JsonValue::expect(bool ok, const char* what) const {
  if (!ok) fail(std::string("must be ") + what + ", got " + with_article(value_->type_name()));
}

std::string JsonValue::string() const {
  expect(value_->is_string(), "a string");
  return value_->get<std::string>();
}

bool JsonValue::boolean() const {
  expect(value_->is_boolean(), "true or false");
  return value_->get<bool>();
}

double JsonValue::number() const {
  expect(value_->is_number(), "a number");
  const double v = value_->get<double>();
  // The parser never yields NaN or Inf, but a huge integer converted to double stays finite, and
  // keeping the check here means every number read is known finite.
  if (!std::isfinite(v)) fail("must be finite");
  return v;
}

float JsonValue::number_in(double lo, double hi, bool open_lo, bool open_hi) const {
  const double v = number();
  const bool ok = (open_lo ? v > lo : v >= lo) && (open_hi ? v < hi : v <= hi);
  if (!ok) {
    const std::string interval =
        std::isinf(hi) ? std::string(open_lo ? "> " : ">= ") + format_double(lo)
                       : "in " + std::string(open_lo ? "(" : "[") + format_double(lo) + ", " + format_double(hi) +
                             (open_hi ? ")" : "]");
    fail("must be " + interval + ", got " + format_double(v));
  }
  const float f = static_cast<float>(v);
  if (!std::isfinite(f)) fail("must be within float range, got " + format_double(v));
  return f;
}

uint32_t JsonValue::integer(uint64_t lo, uint64_t hi) const {
  if (value_->is_number_float()) {
    fail("must be an integer, got " + format_double(value_->get<double>()));
  }
  expect(value_->is_number_integer(), "an integer");
  const std::string range = "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got ";
  if (value_->is_number_unsigned()) {
    const uint64_t v = value_->get<uint64_t>();
    if (v < lo || v > hi) fail(range + std::to_string(v));
    return static_cast<uint32_t>(v);
  }
  const int64_t v = value_->get<int64_t>();
  if (v < 0 || static_cast<uint64_t>(v) < lo || static_cast<uint64_t>(v) > hi) fail(range + std::to_string(v));
  return static_cast<uint32_t>(v);
}

glm::vec3 JsonValue::vec3() const {
  const std::vector<JsonValue> items = array(3);
  glm::vec3 v;
  for (int i = 0; i < 3; ++i) {
    v[i] = static_cast<float>(items[static_cast<size_t>(i)].number());
    if (!std::isfinite(v[i])) items[static_cast<size_t>(i)].fail("must be within float range");
  }
  return v;
}

glm::vec3 JsonValue::color(float lo, float hi) const {
  if (value_->is_number()) return glm::vec3(number_in(double(lo), double(hi)));
  if (!value_->is_array()) fail("must be a number or [r, g, b], got " + with_article(value_->type_name()));
  const std::vector<JsonValue> items = array(3);
  glm::vec3 c;
  for (int i = 0; i < 3; ++i) c[i] = items[static_cast<size_t>(i)].number_in(double(lo), double(hi));
  return c;
}

std::vector<JsonValue> JsonValue::array() const {
  expect(value_->is_array(), "an array");
  std::vector<JsonValue> items;
  items.reserve(value_->size());
  for (size_t i = 0; i < value_->size(); ++i) {
    items.emplace_back((*value_)[i], path_ + "[" + std::to_string(i) + "]", *file_);
  }
  return items;
}

std::vector<JsonValue> JsonValue::array(size_t length) const {
  std::vector<JsonValue> items = array();
  if (items.size() != length) {
    fail("must have " + std::to_string(length) + " elements, got " + std::to_string(items.size()));
  }
  return items;
}

JsonObject JsonValue::object(std::initializer_list<std::string_view> allowed) const {
  expect(value_->is_object(), "an object");
  for (const auto& [key, item] : value_->items()) {
    bool known = false;
    for (std::string_view a : allowed) known = known || a == key;
    if (!known) {
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      JsonValue(item, json_child_path(path_, key), *file_).fail("unknown key (expected one of: " + list + ")");
    }
  }
  return JsonObject(*this);
}

std::vector<std::pair<std::string, JsonValue>> JsonValue::members() const {
  expect(value_->is_object(), "an object");
  std::vector<std::pair<std::string, JsonValue>> result;
  for (const auto& [key, item] : value_->items()) {
    result.emplace_back(key, JsonValue(item, json_child_path(path_, key), *file_));
  }
  return result;
}

std::optional<JsonValue> JsonObject::find(std::string_view key) const {
  const auto it = value_.raw().find(key);
  if (it == value_.raw().end()) return std::nullopt;
  return JsonValue(*it, json_child_path(value_.path(), key), value_.file());
}

JsonValue JsonObject::at(std::string_view key) const {
  std::optional<JsonValue> v = find(key);
  if (!v) value_.fail("missing required key '" + std::string(key) + "'");
  return *v;
}

}  // namespace icvk
