// Every shared resource type declares its kind name once, beside its definition:
//   MIMIC_RESOURCE_KIND(RigCalibration, "rig_calibration");
// A stage declares a resource parameter by type (StageSpec::resource<RigCalibration>("rig")) and
// reads it by type (ctx.resource<RigCalibration>("rig")); the runtime checks that the resource
// handed over was loaded as that kind.
#pragma once

#include <string_view>

namespace mimic {

template <typename T>
struct ResourceTraits;

#define MIMIC_RESOURCE_KIND(T, KIND)               \
  template <>                                      \
  struct ResourceTraits<T> {                       \
    static constexpr std::string_view kind = KIND; \
  }

}  // namespace mimic
