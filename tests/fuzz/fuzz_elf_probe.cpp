// Fuzz target for the plugin ELF probe: any bytes must give a verdict, never a crash, a read
// outside the input or an unbounded allocation.
//
// With clang and -DMIMIC_FUZZ=ON this is a libFuzzer target (fuzz_elf_probe); otherwise it is
// linked with the replay driver and CTest replays the seed corpus (real plugins and crafted
// headers written by the elf_probe_seeds step) and every prefix of each.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <mimic/plugin_probe.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mimic::ByteSource src;
  src.size = size;
  src.read = [&](uint64_t off, size_t len, void* out) {
    // The probe must never ask for bytes outside the file it was told about.
    if (off > size || len > size - off) __builtin_trap();
    std::memcpy(out, data + off, len);
    return true;
  };
  const mimic::PluginAbiProbe p = mimic::probe_plugin_abi(src);
  if (p.status == mimic::PluginAbiProbe::Status::ok && p.struct_size == 0 && size < 64)
    __builtin_trap();  // a descriptor cannot come from fewer bytes than an ELF header
  return 0;
}
