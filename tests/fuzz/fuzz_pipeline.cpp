// Fuzz target for pipeline parsing and validation: any text must give either a pipeline or
// diagnostics with positions, never a crash, a hang or an exception escaping.
//
// With clang and -DMIMIC_FUZZ=ON this is a libFuzzer target (fuzz_pipeline); otherwise it is
// linked with a small driver that replays files given on the command line (the CTest run over the
// malformed-pipeline corpus).
#include <mimic/pipeline.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // One registry for the whole run: plugins are loaded once and never unloaded.
  static mimic::Registry* registry = [] {
    auto* r = new mimic::Registry({MIMIC_TEST_PLUGIN_DIR});
    r->load_all();
    return r;
  }();
  std::string text(reinterpret_cast<const char*>(data), size);
  mimic::Diagnostics diag;
  mimic::Pipeline p = mimic::load_pipeline_text(text, "/tmp/fuzz/p.yaml", {}, *registry, diag);
  // Invariant: a pipeline either validates or says where it is wrong.
  if (!diag.ok())
    for (const auto& d : diag.errors())
      if (d.loc.file.empty() || d.message.empty()) __builtin_trap();
  return 0;
}
