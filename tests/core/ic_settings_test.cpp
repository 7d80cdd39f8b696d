// The settings field list (src/ic/ic_settings_fields.h): every field with an option goes from the
// command line's input into IcSettings and out to the EXR attributes and stats JSON it is listed
// for, and exactly the fields that shape records make records unreusable when they change.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <type_traits>

#include "ic/cache_file.h"
#include "ic/ic_settings.h"

namespace {

using icvk::IcSettings;
using icvk::IcSettingsInput;

// Another valid value for a field, whatever its type (valid alone, with the Hessian metric).
float other(float v) { return v == 0.0f ? 0.5f : 0.9f * v; }
uint32_t other(uint32_t v) { return v <= 1 ? 2 : v / 2; }
bool other(bool v) { return !v; }
template <class E>
  requires std::is_enum_v<E>
E other(E v) {
  return static_cast<E>((static_cast<size_t>(v) + 1) % icvk::ic_enum_names(v).size());
}

nlohmann::json json_of(const IcSettings& s) {
  nlohmann::json j = nlohmann::json::object();
  icvk::for_each_ic_output(s, icvk::k_ic_out_json, [&](const char* name, auto v) {
    if constexpr (std::is_enum_v<decltype(v)>)
      j[name] = icvk::ic_enum_name(v);
    else
      j[name] = v;
  });
  return j;
}

// The base of each change: the Hessian metric, so that Hessian-only options are accepted.
IcSettingsInput hessian_input() {
  IcSettingsInput in;
  in.metric = icvk::IcMetric::Hessian;
  return in;
}

TEST(IcSettingsFields, DefaultsAreTheDocumentedOnes) {
  const IcSettings s;
  EXPECT_EQ(s.accuracy, 0.4f);
  EXPECT_EQ(s.rays, 1024u);
  EXPECT_EQ(s.metric, icvk::IcMetric::Ward);
  EXPECT_EQ(s.min_px, 6.0f);
  EXPECT_EQ(s.max_px, 48.0f);
  EXPECT_EQ(s.max_records, 1u << 19);
  EXPECT_EQ(s.error, 3e-4f);
  EXPECT_TRUE(s.gradients && s.behind_test && s.screen_clamp);
  EXPECT_FALSE(s.neighbor_clamp || s.cache_direct || s.second_order);
  // No input: the defaults, validated.
  const IcSettings from = icvk::ic_settings_from({});
  EXPECT_TRUE(icvk::same_record_settings(from, s));
  EXPECT_EQ(from.gradients, s.gradients);
}

TEST(IcSettingsFields, EveryOptionReachesItsFieldAndOnlyIt) {
  const IcSettings base = icvk::ic_settings_from(hessian_input());
  EXPECT_EQ(base.min_px, 1.5f) << "the Hessian metric's pixel clamps";
  std::set<std::string> flags;
  size_t options = 0;
#define ICVK_TEST_FIELD(type, member, value, cli, help, cli_max, out, records)                                         \
  if (const char* flag = cli) do {                                                                                     \
    ++options;                                                                                                         \
    EXPECT_TRUE(flags.insert(flag).second) << flag << " twice";                                                        \
    EXPECT_GT(std::strlen(help), 0u) << flag;                                                                          \
    IcSettingsInput in = hessian_input();                                                                              \
    const type asked = other(base.member);                                                                             \
    in.member = asked;                                                                                                 \
    IcSettings s;                                                                                                      \
    try {                                                                                                              \
      s = icvk::ic_settings_from(in);                                                                                  \
    } catch (const std::exception& e) {                                                                                \
      ADD_FAILURE() << flag << ": " << e.what();                                                                       \
      continue;                                                                                                        \
    }                                                                                                                  \
    EXPECT_EQ(s.member, asked) << flag;                                                                                \
    IcSettings back = s;                                                                                               \
    back.member = base.member;                                                                                         \
    if (std::string(#member) != "metric") {                                                                            \
      EXPECT_TRUE(icvk::same_record_settings(back, base)) << flag << " changed another field";                         \
      EXPECT_EQ(back.gradients, base.gradients) << flag;                                                               \
      EXPECT_EQ(back.second_order, base.second_order) << flag;                                                         \
    }                                                                                                                  \
    /* Written where the list says, with the value asked. */                                                           \
    const std::map<std::string, std::string> a = icvk::ic_attributes(s);                                               \
    const std::string key = "icvk.ic." #member;                                                                        \
    if ((out) & icvk::k_ic_out_attr) {                                                                                 \
      ASSERT_TRUE(a.count(key)) << key;                                                                                \
      EXPECT_EQ(a.at(key), icvk::ic_attribute_text(asked)) << key;                                                     \
      EXPECT_NE(a.at(key), icvk::ic_attributes(base).at(key)) << key;                                                  \
    }                                                                                                                  \
    const nlohmann::json j = json_of(s);                                                                               \
    if ((out) & icvk::k_ic_out_json) {                                                                                 \
      ASSERT_TRUE(j.contains(#member)) << #member;                                                                     \
      EXPECT_NE(j[#member], json_of(base)[#member]) << #member;                                                        \
    }                                                                                                                  \
  } while (false);
  ICVK_IC_SETTINGS_FIELDS(ICVK_TEST_FIELD)
#undef ICVK_TEST_FIELD
  EXPECT_EQ(options, 31u);
  // The strata and footprint are written from their fields too.
  IcSettingsInput in = hessian_input();
  in.rays = 64;
  in.min_px = 2;
  in.max_px = 8;
  const std::map<std::string, std::string> a = icvk::ic_attributes(icvk::ic_settings_from(in));
  EXPECT_EQ(a.at("icvk.ic.rays"), "5x13");
  EXPECT_EQ(a.at("icvk.ic.screen_px"), "2.000000..8.000000");
}

TEST(IcSettingsFields, AttributesAndJsonKeepTheirNamesAndValues) {
  IcSettings s;
  std::map<std::string, std::string> a = icvk::ic_attributes(s);
  const std::map<std::string, std::string> ward = {{"icvk.ic.accuracy", "0.400000"}, {"icvk.ic.metric", "ward"},
                                                   {"icvk.ic.rays", "18x57"},        {"icvk.ic.gradients", "on"},
                                                   {"icvk.ic.screen_px", "6.000000..48.000000"},
                                                   {"icvk.ic.leak_control", "on"},   {"icvk.ic.radiance_cache", "on"},
                                                   {"icvk.ic.rc_order", "0"},        {"icvk.ic.rc_min_view_cos", "0.000000"},
                                                   {"icvk.ic.volume_direct_single", "off"},
                                                   {"icvk.ic.record_error", "0.000000"},
                                                   {"icvk.ic.record_budget", "4.000000"},
                                                   {"icvk.ic.light_strata", "off"}};
  EXPECT_EQ(a, ward);
  const nlohmann::json j = json_of(s);
  EXPECT_EQ(j, nlohmann::json({{"accuracy", 0.4f}, {"metric", "ward"}, {"gradients", true}, {"gradient", "wh"}, {"leak_control", true},
                               {"radiance_cache", true}, {"rc_order", 0}, {"rc_min_view_cos", 0.0f},
                               {"volume_direct_single", false}, {"record_error", 0.0f}, {"record_budget", 4.0f},
                               {"light_strata", false}}));
  icvk::use_metric(s, icvk::IcMetric::Hessian);
  s.second_order = true;
  s.gradient = icvk::IcGradient::Triangles;
  a = icvk::ic_attributes(s);
  EXPECT_EQ(a.at("icvk.ic.hessian"), "occlusion");
  EXPECT_EQ(a.at("icvk.ic.error"), "0.000300");
  EXPECT_EQ(a.at("icvk.ic.screen_px"), "1.500000..64.000000");
  const nlohmann::json h = json_of(s);
  EXPECT_EQ(h["hessian"], "occlusion");
  EXPECT_EQ(h["second_order"], true);
  EXPECT_EQ(h["gradient"], "triangles");
  EXPECT_EQ(h["error"], 3e-4f);
}

TEST(IcSettingsFields, TheBudgetSearchStatesTheKnobItFound) {
  IcSettings s;
  s.target_records = 100;
  icvk::IcStats st;
  st.budget_tries = 3;
  st.budget_knob = 0.25f;
  EXPECT_EQ(icvk::ic_attributes(icvk::ic_reported_settings(s, st)).at("icvk.ic.accuracy"), "0.250000");
  icvk::use_metric(s, icvk::IcMetric::Hessian);
  st.budget_knob = 1e-3f;
  const IcSettings r = icvk::ic_reported_settings(s, st);
  EXPECT_EQ(r.accuracy, s.accuracy);
  EXPECT_EQ(r.error, 1e-3f);
  EXPECT_EQ(icvk::ic_reported_settings(s, {}).error, s.error);
}

TEST(IcSettingsFields, SameRecordsReactsToEveryRecordShapingField) {
  const IcSettings base;
  size_t shaping = 0;
#define ICVK_TEST_SAME(type, member, value, cli, help, cli_max, out, records)                                          \
  {                                                                                                                    \
    IcSettings s = base;                                                                                               \
    s.member = other(base.member);                                                                                     \
    EXPECT_EQ(icvk::same_record_settings(base, s), !(records)) << #member;                                             \
    shaping += (records) ? 1 : 0;                                                                                      \
  }
  ICVK_IC_SETTINGS_FIELDS(ICVK_TEST_SAME)
#undef ICVK_TEST_SAME
  // All but the interpolation's switches: gradients and second-order extrapolation.
  EXPECT_EQ(shaping, 34u);
}

TEST(IcSettingsFields, HessianOptionsNeedTheHessianMetricAndValidationStillApplies) {
  IcSettingsInput in;
  in.error = 1e-3f;
  try {
    icvk::ic_settings_from(in);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--hessian, --ic-error and --ic-max-aspect need --ic-metric hessian");
  }
  in = {};
  in.min_px = 10;
  in.max_px = 5;
  try {
    icvk::ic_settings_from(in);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--ic-min-px 10.000000 is larger than --ic-max-px 5.000000");
  }
  // An explicit pixel clamp wins over the metric's.
  in = hessian_input();
  in.max_px = 20;
  const IcSettings s = icvk::ic_settings_from(in);
  EXPECT_EQ(s.min_px, 1.5f);
  EXPECT_EQ(s.max_px, 20.0f);
}

TEST(IcSettingsFields, EnumNamesRoundTrip) {
  for (const char* n : icvk::k_ic_metric_names) EXPECT_STREQ(icvk::metric_name(icvk::parse_metric(n)), n);
  for (const char* n : icvk::k_ic_hessian_names) EXPECT_STREQ(icvk::hessian_name(icvk::parse_hessian(n)), n);
  for (const char* n : icvk::k_ic_gradient_names)
    EXPECT_STREQ(icvk::ic_enum_name(*icvk::ic_enum_from_name<icvk::IcGradient>(n)), n);
  EXPECT_FALSE(icvk::ic_enum_from_name<icvk::IcMetric>("bogus"));
  EXPECT_THROW(icvk::parse_metric("bogus"), std::invalid_argument);
}

// The cache file's settings words: every field of the list goes through the header and back.
TEST(CacheFileSettingsFields, EveryFieldRoundTrips) {
  icvk::CacheFile f;
  icvk::CacheFileSettings& s = f.settings;
  uint32_t i = 0;
  auto set = [&](auto& v) {
    ++i;
    using T = std::remove_reference_t<decltype(v)>;
    if constexpr (std::is_same_v<T, float>)
      v = 1.0f / float(i);  // accuracy must be in (0, 1]
    else if constexpr (std::is_same_v<T, uint32_t>)
      v = i % 4;  // hessian must be a k_ic_hessian_* code
    else
      v = icvk::IcMetric::Hessian;
  };
#define ICVK_TEST_SET(type, member) set(s.member);
  ICVK_CACHE_FILE_SETTINGS_FIELDS(ICVK_TEST_SET)
#undef ICVK_TEST_SET
  EXPECT_EQ(i, 17u);
  const std::vector<uint8_t> bytes = icvk::encode_cache_file(f);
  ASSERT_EQ(bytes.size(), size_t{icvk::k_cache_header_bytes + icvk::k_cache_checksum_bytes});
  const icvk::CacheFile back = icvk::decode_cache_file(bytes, "test.icc");
#define ICVK_TEST_SAME_WORD(type, member) EXPECT_EQ(back.settings.member, s.member) << #member;
  ICVK_CACHE_FILE_SETTINGS_FIELDS(ICVK_TEST_SAME_WORD)
#undef ICVK_TEST_SAME_WORD
}

}  // namespace
