#include "mimic/stage.hpp"

#include <cstring>

#include "mimic/plugin.hpp"

namespace mimic {

void Emitter::emit(const std::string& port, Packet p) {
  int index = spec ? spec->output_index(port) : -1;
  if (index < 0)
    throw std::logic_error("stage '" + (spec ? spec->name() : std::string("?")) +
                           "' emitted on undeclared output port '" + port + "'");
  emit(index, std::move(p));
}

std::shared_ptr<const void> Resources::find(const std::string& name) const {
  for (const auto& [n, v] : items_)
    if (n == name) return v;
  return nullptr;
}

void Resources::add(const std::string& name, std::shared_ptr<const void> value) {
  items_.emplace_back(name, std::move(value));
}

namespace detail {
void write_error(mimic_error_buffer* error, const char* text) {
  if (!error || !error->text || error->capacity == 0) return;
  std::strncpy(error->text, text, error->capacity - 1);
  error->text[error->capacity - 1] = '\0';
}
}  // namespace detail

}  // namespace mimic
