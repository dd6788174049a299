// JSON text shared by the stages that speak it (the live feed, MQTT): one string escaper.
#pragma once

#include <string>
#include <string_view>

namespace mimic {

// `s` as a JSON string literal, quotes included: '"' and '\' escaped, control characters as
// \u00XX (RFC 8259 §7); other bytes, UTF-8 included, pass as they are.
std::string json_string(std::string_view s);

}  // namespace mimic
