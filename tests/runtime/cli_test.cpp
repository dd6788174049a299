// The `mimic` command's introspection: describe, plugins, --broken, --help, --version.
#include <gtest/gtest.h>

#include "support/command.hpp"

namespace {

std::string cli(const std::string& args) {
  return std::string(MIMIC_CLI) + " " + args;
}

TEST(Cli, DescribePrintsPortsAndParametersWithDefaultsAndUnits) {
  auto r = mimic_test::run_command(cli("describe test_params --plugin-path ") +
                                   MIMIC_TEST_PLUGIN_DIR);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("test_params — declares one parameter of every type"), std::string::npos);
  EXPECT_NE(r.output.find("inputs:\n  poses"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("default 50 mm  ([1, 1000])"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("marker radius"), std::string::npos);
  EXPECT_NE(r.output.find("(fast | precise)"), std::string::npos);
  EXPECT_NE(r.output.find("(kind test_resource)"), std::string::npos);
  auto sink = mimic_test::run_command(cli("describe test_sink --plugin-path ") +
                                      MIMIC_TEST_PLUGIN_DIR);
  EXPECT_NE(sink.output.find("default (required)"), std::string::npos) << sink.output;
  EXPECT_NE(sink.output.find("(optional)"), std::string::npos) << sink.output;
}

TEST(Cli, DescribeAResourceKindAndAnUnknownKind) {
  auto r = mimic_test::run_command(cli("describe test_resource --plugin-path ") +
                                   MIMIC_TEST_PLUGIN_DIR);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("fields:"), std::string::npos);
  auto bad = mimic_test::run_command(cli("describe test_sinc --plugin-path ") +
                                     MIMIC_TEST_PLUGIN_DIR);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("did you mean 'test_sink'"), std::string::npos) << bad.output;
}

TEST(Cli, PluginsListsKindsAndBrokenListsRefusals) {
  auto r = mimic_test::run_command(cli("plugins --plugin-path ") + MIMIC_TEST_PLUGIN_DIR +
                                   " --plugin-path " + MIMIC_BAD_PLUGIN_DIR);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("test_pose_source"), std::string::npos);
  EXPECT_NE(r.output.find("plugin file(s) refused; see mimic plugins --broken"),
            std::string::npos)
      << r.output;
  auto b = mimic_test::run_command(cli("plugins --broken --plugin-path ") + MIMIC_BAD_PLUGIN_DIR);
  ASSERT_EQ(b.exit_code, 0);
  EXPECT_NE(b.output.find("abi_mismatch.so was built for plugin ABI 99.0"), std::string::npos)
      << b.output;
  EXPECT_NE(b.output.find("not_a_library.so is not a shared library"), std::string::npos);
  EXPECT_NE(b.output.find("throws.so failed to register"), std::string::npos);
}

TEST(Cli, HelpVersionAndBadArguments) {
  auto h = mimic_test::run_command(cli("--help"));
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.output.find("mimic run FILE"), std::string::npos);
  auto v = mimic_test::run_command(cli("--version"));
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.output.find("plugin ABI 4.0"), std::string::npos);
  EXPECT_EQ(mimic_test::run_command(cli("run a.yaml --set nodot")).exit_code, 2);
  EXPECT_EQ(mimic_test::run_command(cli("run")).exit_code, 2);
  EXPECT_EQ(mimic_test::run_command(cli("--frob")).exit_code, 2);
}

}  // namespace
