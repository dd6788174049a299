// The plugin entry point. A plugin exports exactly one C data symbol, `mimic_plugin_entry`, a
// plain struct the loader reads before any plugin code runs: ABI version, struct size, toolchain
// and core version. Only when they match does the loader call `init`, which registers the
// plugin's stage kinds. Nothing is registered from static constructors.
//
//   #include <mimic/plugin.hpp>
//   MIMIC_PLUGIN("led_blobs", "LED blob detector (thesis §4.3.1.3)") {
//     registrar.add_stage<LedBlobs>();
//   }
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <type_traits>

#include "mimic/stage.hpp"
#include "mimic/version.hpp"

// Bumped on any change to the entry struct or to the C++ types that cross the boundary (stage.hpp,
// spec.hpp, params.hpp, packet.hpp, packets/). A plugin with another major, or a newer minor, is
// refused.
#define MIMIC_ABI_MAJOR 4
#define MIMIC_ABI_MINOR 0

// Stage classes cross the boundary as C++ objects, so plugin and core must agree on the compiler
// family, the C++ standard library ABI and the core version they were built with.
#define MIMIC_STRINGIFY2(x) #x
#define MIMIC_STRINGIFY(x) MIMIC_STRINGIFY2(x)
#if defined(__clang__)
#define MIMIC_COMPILER "clang-" MIMIC_STRINGIFY(__clang_major__)
#elif defined(__GNUC__)
#define MIMIC_COMPILER "gcc-" MIMIC_STRINGIFY(__GNUC__)
#else
#define MIMIC_COMPILER "unknown"
#endif
#if defined(_GLIBCXX_USE_CXX11_ABI)
#define MIMIC_STDLIB "libstdc++-cxx11abi" MIMIC_STRINGIFY(_GLIBCXX_USE_CXX11_ABI)
#elif defined(_LIBCPP_VERSION)
#define MIMIC_STDLIB "libc++-" MIMIC_STRINGIFY(_LIBCPP_VERSION)
#else
#define MIMIC_STDLIB "unknown-stdlib"
#endif
// gcc and clang share the Itanium ABI and libstdc++, so the compiler is informative only; the
// standard library ABI and the core version must match.
#define MIMIC_TOOLCHAIN MIMIC_STDLIB " mimic-" MIMIC_VERSION_STRING

namespace mimic {

class Registrar {
 public:
  virtual ~Registrar() = default;
  virtual void add_stage(StageFactory factory) = 0;
  virtual void add_resource(ResourceFactory factory) = 0;

  template <typename T>
  void add_stage() {
    StageFactory f;
    T::declare(f.spec);
    if constexpr (std::is_base_of_v<Source, T>) f.spec.role = StageRole::source;
    f.create = [](const StageContext& ctx) -> std::unique_ptr<Stage> {
      // A stage with an options struct (`using Options = ...;`) receives it filled.
      if constexpr (requires { typename T::Options; })
        return std::make_unique<T>(ctx, ctx.options<typename T::Options>());
      else
        return std::make_unique<T>(ctx);
    };
    add_stage(std::move(f));
  }
};

}  // namespace mimic

extern "C" {

// Written into by init on failure; the loader reports it with the file name.
typedef struct mimic_error_buffer {
  char* text;
  size_t capacity;
} mimic_error_buffer;

typedef struct mimic_plugin_descriptor {
  uint32_t struct_size;  // sizeof(mimic_plugin_descriptor) the plugin was built with
  uint16_t abi_major;
  uint16_t abi_minor;
  const char* toolchain;  // MIMIC_TOOLCHAIN
  const char* compiler;   // MIMIC_COMPILER, shown in listings
  const char* name;
  const char* doc;
  // Registers the stage kinds. Returns 0 on success; on failure writes a message and returns
  // non-zero. Exceptions never cross: the macro below catches them.
  int (*init)(mimic::Registrar* registrar, mimic_error_buffer* error);
  // What the plugin's stages are for ("sources", "detectors", "writers", ...): the plugins/<role>/
  // folder it is built in, MIMIC_PLUGIN_ROLE; `mimic plugins` groups by it.
  const char* role;
} mimic_plugin_descriptor;
}

namespace mimic::detail {
void write_error(mimic_error_buffer* error, const char* text);
}

#define MIMIC_PLUGIN_ENTRY_SYMBOL "mimic_plugin_entry"

// Set by mimic_add_plugin(... ROLE <role>) or, in the mimic tree, from plugins/<role>/.
#ifndef MIMIC_PLUGIN_ROLE
#define MIMIC_PLUGIN_ROLE "other"
#endif

#define MIMIC_PLUGIN(NAME, DOC)                                                          \
  static void mimic_plugin_register(mimic::Registrar& registrar);                        \
  static int mimic_plugin_init(mimic::Registrar* registrar, mimic_error_buffer* error) { \
    try {                                                                                \
      mimic_plugin_register(*registrar);                                                 \
      return 0;                                                                          \
    } catch (const std::exception& e) {                                                  \
      mimic::detail::write_error(error, e.what());                                       \
    } catch (...) {                                                                      \
      mimic::detail::write_error(error, "unknown exception");                            \
    }                                                                                    \
    return 1;                                                                            \
  }                                                                                      \
  extern "C" __attribute__((visibility("default")))                                      \
  const mimic_plugin_descriptor mimic_plugin_entry = {sizeof(mimic_plugin_descriptor),   \
                                                      MIMIC_ABI_MAJOR,                   \
                                                      MIMIC_ABI_MINOR,                   \
                                                      MIMIC_TOOLCHAIN,                   \
                                                      MIMIC_COMPILER,                    \
                                                      NAME,                              \
                                                      DOC,                               \
                                                      &mimic_plugin_init,                \
                                                      MIMIC_PLUGIN_ROLE};                \
  static void mimic_plugin_register(mimic::Registrar& registrar)
