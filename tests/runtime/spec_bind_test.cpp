// Parameters bound to an options struct: the member's initialiser is the declared default, the
// declared type follows the member's type, and fill() sets every bound member from the values.
#include <gtest/gtest.h>

#include <mimic/spec.hpp>

namespace {

struct Options {
  bool refine = true;
  int min_leds = 4;
  double radius_mm = 50.0;
  std::string method = "model";
  std::string file = "a.csv";
  std::vector<double> offset_mm{1.0, 2.0, 3.0};
  std::optional<double> limit_mm;
};

mimic::StageSpec declared() {
  mimic::StageSpec s;
  s.bind("refine", &Options::refine);
  s.bind("min_leds", &Options::min_leds).range(3, 20);
  s.bind("radius_mm", &Options::radius_mm).unit("mm");
  s.bind_choice("method", &Options::method, {"model", "thesis"});
  s.bind_path("file", &Options::file);
  s.bind("offset_mm", &Options::offset_mm);
  s.bind("limit_mm", &Options::limit_mm);
  return s;
}

TEST(SpecBind, DefaultsAndTypesComeFromTheMembers) {
  mimic::StageSpec s = declared();
  using mimic::ParamType;
  const auto* refine = s.find_param("refine");
  ASSERT_NE(refine, nullptr);
  EXPECT_EQ(refine->type, ParamType::boolean);
  EXPECT_EQ(std::get<bool>(refine->default_value), true);
  EXPECT_EQ(s.find_param("min_leds")->type, ParamType::integer);
  EXPECT_EQ(std::get<int64_t>(s.find_param("min_leds")->default_value), 4);
  EXPECT_EQ(*s.find_param("min_leds")->min, 3.0);
  EXPECT_EQ(s.find_param("radius_mm")->type, ParamType::real);
  EXPECT_EQ(std::get<double>(s.find_param("radius_mm")->default_value), 50.0);
  EXPECT_EQ(s.find_param("radius_mm")->unit, "mm");
  EXPECT_EQ(s.find_param("method")->type, ParamType::choice);
  EXPECT_EQ(s.find_param("method")->choices.size(), 2u);
  EXPECT_EQ(s.find_param("file")->type, ParamType::path);
  EXPECT_EQ(s.find_param("offset_mm")->type, ParamType::real_list);
  EXPECT_EQ(std::get<std::vector<double>>(s.find_param("offset_mm")->default_value)[2], 3.0);
  EXPECT_EQ(s.find_param("limit_mm")->type, ParamType::real);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(s.find_param("limit_mm")->default_value));
  EXPECT_FALSE(s.find_param("limit_mm")->required);
}

TEST(SpecBind, FillSetsEveryBoundMember) {
  mimic::StageSpec s = declared();
  mimic::Params p;
  p.set("refine", false);
  p.set("min_leds", int64_t{7});
  p.set("radius_mm", 42.5);
  p.set("method", std::string("thesis"));
  p.set("file", std::string("/tmp/b.csv"));
  p.set("offset_mm", std::vector<double>{4, 5, 6});
  p.set("limit_mm", std::monostate{});
  Options o = s.fill<Options>(p);
  EXPECT_FALSE(o.refine);
  EXPECT_EQ(o.min_leds, 7);
  EXPECT_EQ(o.radius_mm, 42.5);
  EXPECT_EQ(o.method, "thesis");
  EXPECT_EQ(o.file, "/tmp/b.csv");
  EXPECT_EQ(o.offset_mm, (std::vector<double>{4, 5, 6}));
  EXPECT_FALSE(o.limit_mm.has_value());
  p.set("limit_mm", 9.0);
  EXPECT_EQ(s.fill<Options>(p).limit_mm, 9.0);
}

TEST(SpecBind, RequiredHasNoDefault) {
  mimic::StageSpec s;
  s.bind_path("file", &Options::file).required();
  EXPECT_TRUE(s.find_param("file")->required);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(s.find_param("file")->default_value));
}

TEST(SpecBind, OptionalPathIsSetOnlyWhenGiven) {
  struct WithCsv {
    std::optional<std::string> csv;
  };
  mimic::StageSpec s;
  s.bind_path("csv", &WithCsv::csv);
  const auto* csv = s.find_param("csv");
  ASSERT_NE(csv, nullptr);
  EXPECT_EQ(csv->type, mimic::ParamType::path);
  EXPECT_FALSE(csv->required);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(csv->default_value));
  mimic::Params p;
  EXPECT_FALSE(s.fill<WithCsv>(p).csv.has_value());
  p.set("csv", std::string("/tmp/samples.csv"));
  EXPECT_EQ(s.fill<WithCsv>(p).csv, "/tmp/samples.csv");
}

TEST(SpecBind, FillingAnotherStructIsAPluginBug) {
  struct Other {
    int x = 0;
  };
  mimic::StageSpec s = declared();
  mimic::Params p;
  EXPECT_THROW(s.fill<Other>(p), std::logic_error);
}

}  // namespace
