// Parameters bound to an options struct: the member's initialiser is the declared default, the
// declared type follows the member's type, and fill() sets every bound member from the values.
#include <gtest/gtest.h>

#include <mimic/spec.hpp>

namespace {

enum class Mode { fast, careful, exact };

struct Options {
  Mode mode = Mode::careful;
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
  s.bind_choice("mode", &Options::mode,
                {{"fast", Mode::fast}, {"careful", Mode::careful}, {"exact", Mode::exact}});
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
  // an enum member: the choices in their order, the default the word of the initialiser
  EXPECT_EQ(s.find_param("mode")->type, ParamType::choice);
  EXPECT_EQ(s.find_param("mode")->choices, (std::vector<std::string>{"fast", "careful", "exact"}));
  EXPECT_EQ(std::get<std::string>(s.find_param("mode")->default_value), "careful");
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
  p.set("mode", std::string("exact"));
  p.set("refine", false);
  p.set("min_leds", int64_t{7});
  p.set("radius_mm", 42.5);
  p.set("method", std::string("thesis"));
  p.set("file", std::string("/tmp/b.csv"));
  p.set("offset_mm", std::vector<double>{4, 5, 6});
  p.set("limit_mm", std::monostate{});
  Options o = s.fill<Options>(p);
  EXPECT_EQ(o.mode, Mode::exact);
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

TEST(SpecBind, AnEnumDefaultOutsideTheChoicesIsAPluginBug) {
  mimic::StageSpec s;
  EXPECT_THROW(s.bind_choice("mode", &Options::mode, {{"fast", Mode::fast}}), std::logic_error);
}

// A group of options shared with an algorithm is bound where it lives, inside the stage's struct.
struct Search {
  int min_leds = 4;
  double tol_mm = 6.0;
  bool partial = true;
  std::optional<double> cap_mm;
};
struct Outer {
  double huber_px = 1.0;
  Search search;
};

TEST(SpecBind, NestedMembersGiveTheirDefaultsAndAreFilled) {
  mimic::StageSpec s;
  s.bind("huber_px", &Outer::huber_px);
  s.bind("min_leds", &Outer::search, &Search::min_leds).range(4, 1000);
  s.bind("tol_mm", &Outer::search, &Search::tol_mm).unit("mm");
  s.bind("partial", &Outer::search, &Search::partial);
  s.bind("cap_mm", &Outer::search, &Search::cap_mm);
  using mimic::ParamType;
  EXPECT_EQ(s.find_param("min_leds")->type, ParamType::integer);
  EXPECT_EQ(std::get<int64_t>(s.find_param("min_leds")->default_value), 4);
  EXPECT_EQ(*s.find_param("min_leds")->min, 4.0);
  EXPECT_EQ(*s.find_param("min_leds")->max, 1000.0);
  EXPECT_EQ(s.find_param("tol_mm")->type, ParamType::real);
  EXPECT_EQ(std::get<double>(s.find_param("tol_mm")->default_value), 6.0);
  EXPECT_EQ(s.find_param("tol_mm")->unit, "mm");
  EXPECT_EQ(std::get<bool>(s.find_param("partial")->default_value), true);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(s.find_param("cap_mm")->default_value));

  mimic::Params p;
  p.set("huber_px", 2.5);
  p.set("min_leds", int64_t{9});
  p.set("tol_mm", 1.25);
  p.set("partial", false);
  const Outer o = s.fill<Outer>(p);
  EXPECT_EQ(o.huber_px, 2.5);
  EXPECT_EQ(o.search.min_leds, 9);
  EXPECT_EQ(o.search.tol_mm, 1.25);
  EXPECT_FALSE(o.search.partial);
  EXPECT_FALSE(o.search.cap_mm.has_value());
  p.set("cap_mm", 30.0);
  EXPECT_EQ(s.fill<Outer>(p).search.cap_mm, 30.0);
  // The inner struct alone is another options type: its bindings belong to Outer.
  EXPECT_THROW(s.fill<Search>(p), std::logic_error);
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
