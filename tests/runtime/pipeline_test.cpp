// Pipeline validation: a corpus of malformed files, each declaring in `# expect: L:C: words`
// comments exactly the diagnostics it must produce (position and the words a user needs); and
// valid pipelines that must pass.
#include <gtest/gtest.h>

#include <mimic/pipeline.hpp>
#include <regex>

#include "support/command.hpp"

namespace fs = std::filesystem;

namespace {

struct Expected {
  int line = 0, column = 0;
  std::string words;
};

std::vector<Expected> expectations(const std::string& text) {
  std::vector<Expected> out;
  std::regex re(R"(# expect: (\d+):(\d+): (.*))");
  std::stringstream ss(text);
  std::string line;
  std::smatch m;
  while (std::getline(ss, line))
    if (std::regex_match(line, m, re)) out.push_back({std::stoi(m[1]), std::stoi(m[2]), m[3]});
  return out;
}

std::vector<fs::path> bad_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(MIMIC_TEST_PIPELINES) / "bad"))
    files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

class BadPipeline : public ::testing::TestWithParam<fs::path> {};

TEST_P(BadPipeline, ReportsEveryErrorAtItsPosition) {
  const fs::path file = GetParam();
  const auto expected = expectations(mimic_test::read_file(file));
  ASSERT_FALSE(expected.empty()) << file << " has no '# expect:' line";
  mimic::Registry registry({MIMIC_TEST_PLUGIN_DIR});
  mimic::Diagnostics diag;
  mimic::load_pipeline(file, {}, registry, diag);
  ASSERT_FALSE(diag.ok()) << file << " validated";
  const std::string all = diag.str();
  for (const auto& e : expected) {
    bool found = false;
    for (const auto& d : diag.errors())
      found = found || (d.loc.line == e.line && d.loc.column == e.column &&
                        d.message.find(e.words) != std::string::npos);
    EXPECT_TRUE(found) << "expected at " << e.line << ":" << e.column << ": " << e.words
                       << "\ngot:\n"
                       << all;
  }
  EXPECT_EQ(diag.errors().size(), expected.size()) << all;
  // Every message carries file:line:column.
  for (const auto& d : diag.errors()) {
    EXPECT_EQ(d.loc.file, file.string());
    EXPECT_GT(d.loc.line, 0) << d.message;
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadPipeline, ::testing::ValuesIn(bad_files()),
                         [](const auto& info) { return info.param.stem().string(); });

TEST(Pipeline, CorpusHasAtLeastTwentyFiles) { EXPECT_GE(bad_files().size(), 20u); }

TEST(Pipeline, AllFeaturesValidate) {
  mimic::Registry registry({MIMIC_TEST_PLUGIN_DIR});
  mimic::Diagnostics diag;
  fs::path file = fs::path(MIMIC_TEST_PIPELINES) / "good" / "all_features.yaml";
  auto p = mimic::load_pipeline(file, {}, registry, diag);
  ASSERT_TRUE(diag.ok()) << diag.str();
  ASSERT_EQ(p.stages.size(), 4u);
  // Topological order: the source first, the sink last.
  EXPECT_EQ(p.stages.front().name, "source");
  EXPECT_EQ(p.stages.back().name, "sink");
  const auto& check = p.stages[p.stage_index("check")];
  EXPECT_EQ(check.queue_capacity, 4);
  EXPECT_EQ(check.params.boolean("enabled"), false);
  EXPECT_EQ(check.params.integer("count"), 10);
  EXPECT_DOUBLE_EQ(check.params.real("radius_mm"), 50.0);  // integer accepted for a real
  EXPECT_EQ(check.params.string("label"), "hello");
  // Relative paths resolve against the pipeline file's folder.
  EXPECT_EQ(check.params.string("file"), (file.parent_path() / "data/some.csv").string());
  EXPECT_EQ(check.params.strings("globs")[1], (file.parent_path() / "cam1/*.png").string());
  EXPECT_EQ(check.params.string("mode"), "precise");
  EXPECT_EQ(check.params.strings("names"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(check.params.reals("box_mm"), (std::vector<double>{700, 1700.5}));
  EXPECT_EQ(check.params.string("marker"), "other");
  ASSERT_EQ(check.inputs.size(), 1u);
  EXPECT_EQ(check.inputs[0].from_port, "poses");  // bare stage name resolved by type
  // Defaults are filled in, never left unset.
  const auto& src = p.stages[p.stage_index("source")];
  EXPECT_DOUBLE_EQ(src.params.real("delay_ms"), 0.0);
  EXPECT_EQ(*static_cast<const double*>(p.resources[1].value.get()), 50.0);
}

mimic::Override ov(const std::string& text) {
  mimic::Override o;
  std::string why;
  EXPECT_TRUE(mimic::parse_override(text, o, why)) << why;
  return o;
}

TEST(Pipeline, OverridesAreValidatedLikeTheFile) {
  mimic::Registry registry({MIMIC_TEST_PLUGIN_DIR});
  fs::path file = fs::path(MIMIC_TEST_PIPELINES) / "good" / "all_features.yaml";
  {
    mimic::Diagnostics diag;
    auto p = mimic::load_pipeline(
        file, {ov("check.radius_mm=12.5"), ov("marker.value=7"), ov("check.file=rel/x.csv")},
        registry, diag);
    ASSERT_TRUE(diag.ok()) << diag.str();
    const auto& check = p.stages[p.stage_index("check")];
    EXPECT_DOUBLE_EQ(check.params.real("radius_mm"), 12.5);
    // --set paths resolve against the current directory.
    EXPECT_EQ(check.params.string("file"), (fs::current_path() / "rel/x.csv").string());
    EXPECT_EQ(*static_cast<const double*>(p.resources[0].value.get()), 7.0);
  }
  {
    mimic::Diagnostics diag;
    mimic::load_pipeline(file, {ov("check.radius_mm=huge"), ov("nosuch.x=1"), ov("check.nope=1")},
                         registry, diag);
    ASSERT_EQ(diag.errors().size(), 3u) << diag.str();
    EXPECT_EQ(diag.errors()[0].loc.file, "--set nosuch.x=1");
    EXPECT_NE(diag.errors()[0].message.find("no stage or resource named 'nosuch'"),
              std::string::npos);
    EXPECT_NE(diag.str().find("--set check.radius_mm=huge: error: parameter 'radius_mm'"),
              std::string::npos)
        << diag.str();
    EXPECT_NE(diag.str().find("unknown parameter 'nope'"), std::string::npos);
  }
}

TEST(Pipeline, PluginOverrideSwapsTheStageKind) {
  mimic::Registry registry({MIMIC_TEST_PLUGIN_DIR});
  fs::path file = fs::path(MIMIC_TEST_PIPELINES) / "good" / "all_features.yaml";
  mimic::Diagnostics diag;
  // A frame source behind 'source' no longer fits the pose inputs downstream.
  mimic::load_pipeline(file, {ov("source.plugin=test_frame_source")}, registry, diag);
  ASSERT_FALSE(diag.ok());
  EXPECT_NE(diag.str().find("unknown parameter 'rate_hz' for stage 'source' (test_frame_source)"),
            std::string::npos)
      << diag.str();
  EXPECT_NE(diag.str().find("input 'poses' names stage 'source' but none of its outputs carry "
                            "'pose'"),
            std::string::npos)
      << diag.str();
}

TEST(Pipeline, ListOverrideFromCommaSeparatedText) {
  mimic::Registry registry({MIMIC_TEST_PLUGIN_DIR});
  fs::path file = fs::path(MIMIC_TEST_PIPELINES) / "good" / "all_features.yaml";
  mimic::Diagnostics diag;
  auto p = mimic::load_pipeline(file, {ov("check.globs=a/*.png,b/*.png"), ov("check.box_mm=1,2,3")},
                                registry, diag);
  ASSERT_TRUE(diag.ok()) << diag.str();
  const auto& check = p.stages[p.stage_index("check")];
  EXPECT_EQ(check.params.strings("globs"),
            (std::vector<std::string>{(fs::current_path() / "a/*.png").string(),
                                      (fs::current_path() / "b/*.png").string()}));
  EXPECT_EQ(check.params.reals("box_mm"), (std::vector<double>{1, 2, 3}));
}

TEST(Pipeline, MalformedOverrideText) {
  mimic::Override o;
  std::string why;
  EXPECT_FALSE(mimic::parse_override("novalue", o, why));
  EXPECT_NE(why.find("NAME.key=value"), std::string::npos);
  EXPECT_FALSE(mimic::parse_override(".x=1", o, why));
  EXPECT_FALSE(mimic::parse_override("a.=1", o, why));
}

TEST(Pipeline, MissingFileIsAnError) {
  mimic::Registry registry;
  mimic::Diagnostics diag;
  mimic::load_pipeline("/nonexistent/p.yaml", {}, registry, diag);
  ASSERT_EQ(diag.errors().size(), 1u);
  EXPECT_NE(diag.str().find("cannot open the pipeline file"), std::string::npos);
}

TEST(Pipeline, CommandLineValidateExitCodes) {
  const std::string cli = std::string(MIMIC_CLI) + " --plugin-path " + MIMIC_TEST_PLUGIN_DIR;
  auto ok = mimic_test::run_command(cli + " validate " + MIMIC_TEST_PIPELINES +
                                    "/good/all_features.yaml");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  auto bad = mimic_test::run_command(cli + " validate " + MIMIC_TEST_PIPELINES +
                                     "/bad/several_errors.yaml");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("several_errors.yaml:12:12: error:"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("4 errors"), std::string::npos) << bad.output;
  auto args = mimic_test::run_command(cli + " validate");
  EXPECT_EQ(args.exit_code, 2);
  auto unknown = mimic_test::run_command(cli + " frobnicate");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("unknown command 'frobnicate'"), std::string::npos);
}

}  // namespace
