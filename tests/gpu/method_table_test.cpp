// The method table (host/methods/render_methods.h): a row for every method, each row either a
// per-pixel sample method with an embedded kernel or a cache method, and the names the command
// line parses and prints.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include "methods/render_methods.h"
#include "render/pass_shaders.h"

namespace icvk::test {
namespace {

TEST(MethodTable, EveryMethodHasOneWellFormedRow) {
  const RenderMethod all[] = {RenderMethod::PathTrace, RenderMethod::Direct, RenderMethod::IrradianceCache};
  EXPECT_EQ(render_methods().size(), std::size(all));
  std::set<std::string> names;
  for (RenderMethod m : all) {
    const MethodInfo& info = method_info(m);
    EXPECT_EQ(info.method, m);
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_EQ(find_method(info.name), &info);
    EXPECT_EQ(parse_method(info.name), m);
    const bool sample_method = info.kernel != nullptr;
    EXPECT_NE(sample_method, info.render_cache != nullptr) << info.name << ": a kernel or a cache render, not both";
    if (sample_method) {
      EXPECT_NE(pass_shaders::find(info.kernel), nullptr) << info.kernel;
      EXPECT_NE(info.pass, nullptr) << info.name;
    }
  }
}

TEST(MethodTable, NamesAndHelp) {
  EXPECT_EQ(method_names(), (std::vector<std::string>{"pt", "direct", "ic"}));
  EXPECT_EQ(method_names(MethodSet::Preview), (std::vector<std::string>{"pt", "ic"}));
  EXPECT_EQ(method_list(MethodSet::CpuBackend), "pt or direct");
  EXPECT_EQ(method_list(MethodSet::All, true), "pt (path tracer), direct (direct lighting only) or ic (irradiance cache)");
  EXPECT_EQ(find_method("bogus"), nullptr);
  EXPECT_THROW(parse_method("bogus"), std::invalid_argument);
  EXPECT_THROW(parse_method("direct", MethodSet::Preview), std::invalid_argument);
}

}  // namespace
}  // namespace icvk::test
