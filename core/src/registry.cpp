#include "mimic/registry.hpp"

#include <dlfcn.h>
#include <elf.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "mimic/plugin.hpp"

namespace fs = std::filesystem;

namespace mimic {

namespace {

// The first fields of the entry descriptor (struct_size, abi_major, abi_minor) are plain
// integers, so they can be read straight from the ELF file. That lets the loader refuse a plugin
// of another ABI before dlopen runs any of its code (static constructors included).
struct ElfEntryHeader {
  uint32_t struct_size = 0;
  uint16_t abi_major = 0, abi_minor = 0;
};

enum class ElfProbe { ok, not_elf, no_symbol };

ElfProbe probe_entry(const fs::path& file, ElfEntryHeader& out) {
  std::ifstream in(file, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < sizeof(Elf64_Ehdr) || std::memcmp(bytes.data(), ELFMAG, SELFMAG) != 0 ||
      bytes[EI_CLASS] != ELFCLASS64)
    return ElfProbe::not_elf;
  Elf64_Ehdr eh;
  std::memcpy(&eh, bytes.data(), sizeof eh);
  if (eh.e_type != ET_DYN || eh.e_shoff == 0 || eh.e_shentsize != sizeof(Elf64_Shdr) ||
      eh.e_shoff + uint64_t(eh.e_shnum) * sizeof(Elf64_Shdr) > bytes.size())
    return ElfProbe::not_elf;
  std::vector<Elf64_Shdr> sections(eh.e_shnum);
  std::memcpy(sections.data(), bytes.data() + eh.e_shoff, eh.e_shnum * sizeof(Elf64_Shdr));
  auto in_file = [&](uint64_t off, uint64_t len) { return off + len <= bytes.size(); };
  for (const auto& sh : sections) {
    if (sh.sh_type != SHT_DYNSYM || sh.sh_link >= sections.size()) continue;
    const auto& strtab = sections[sh.sh_link];
    if (!in_file(sh.sh_offset, sh.sh_size) || !in_file(strtab.sh_offset, strtab.sh_size))
      return ElfProbe::not_elf;
    for (uint64_t off = 0; off + sizeof(Elf64_Sym) <= sh.sh_size; off += sizeof(Elf64_Sym)) {
      Elf64_Sym sym;
      std::memcpy(&sym, bytes.data() + sh.sh_offset + off, sizeof sym);
      if (sym.st_name >= strtab.sh_size || sym.st_shndx == SHN_UNDEF ||
          sym.st_shndx >= sections.size())
        continue;
      const char* name = bytes.data() + strtab.sh_offset + sym.st_name;
      if (std::strncmp(name, MIMIC_PLUGIN_ENTRY_SYMBOL, strtab.sh_size - sym.st_name) != 0)
        continue;
      const auto& home = sections[sym.st_shndx];
      if (home.sh_type == SHT_NOBITS) return ElfProbe::no_symbol;
      uint64_t file_off = sym.st_value - home.sh_addr + home.sh_offset;
      if (!in_file(file_off, 8)) return ElfProbe::not_elf;
      std::memcpy(&out.struct_size, bytes.data() + file_off, 4);
      std::memcpy(&out.abi_major, bytes.data() + file_off + 4, 2);
      std::memcpy(&out.abi_minor, bytes.data() + file_off + 6, 2);
      return ElfProbe::ok;
    }
  }
  return ElfProbe::no_symbol;
}

std::string version_text(unsigned major, unsigned minor) {
  return std::to_string(major) + "." + std::to_string(minor);
}

}  // namespace

// Collects one plugin's registrations, so that a plugin is accepted or refused as a whole.
class Registry::Collector : public Registrar {
 public:
  void add_stage(StageFactory f) override { stages.push_back(std::move(f)); }
  void add_resource(ResourceFactory f) override { resources.push_back(std::move(f)); }
  std::vector<StageFactory> stages;
  std::vector<ResourceFactory> resources;
};

fs::path install_lib_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&install_lib_dir), &info) && info.dli_fname)
    return fs::weakly_canonical(fs::path(info.dli_fname)).parent_path();
  return fs::current_path();
}
fs::path builtin_plugin_dir() { return install_lib_dir() / "mimic" / "plugins"; }
fs::path builtin_pipeline_dir() {
  return install_lib_dir().parent_path() / "share" / "mimic" / "pipelines";
}

Registry::Registry(std::vector<fs::path> extra_dirs) : dirs_(std::move(extra_dirs)) {
  if (const char* env = std::getenv("MIMIC_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string dir;
    while (std::getline(ss, dir, ':'))
      if (!dir.empty()) dirs_.emplace_back(dir);
  }
  dirs_.push_back(builtin_plugin_dir());
  load_builtins();
}

Registry::~Registry() = default;

void Registry::load_builtins() {
  Collector c;
  register_builtin_resources(c);
  for (auto& r : c.resources) {
    r.plugin_file = "libmimic (built in)";
    std::string kind = r.spec.kind();
    resources_.emplace(kind, std::move(r));
  }
}

bool Registry::load_file(const fs::path& path) {
  std::error_code ec;
  fs::path file = fs::weakly_canonical(path, ec);
  if (ec) file = path;
  const std::string name = file.string();
  if (std::find(tried_files_.begin(), tried_files_.end(), name) != tried_files_.end()) {
    return std::any_of(loaded_.begin(), loaded_.end(),
                       [&](const LoadedPlugin& p) { return p.file == name; });
  }
  tried_files_.push_back(name);
  auto refuse = [&](std::string reason) {
    refused_.push_back({name, std::move(reason)});
    return false;
  };

  if (!fs::is_regular_file(file, ec)) return refuse(name + " does not exist or is not a file.");
  ElfEntryHeader header;
  switch (probe_entry(file, header)) {
    case ElfProbe::not_elf:
      return refuse(name + " is not a shared library (no ELF 64-bit shared object header).");
    case ElfProbe::no_symbol:
      return refuse(name + " is not a mimic plugin: it exports no '" MIMIC_PLUGIN_ENTRY_SYMBOL
                           "' symbol (define one with MIMIC_PLUGIN).");
    case ElfProbe::ok:
      break;
  }
  // Same major, plugin minor not newer than ours (the rule GStreamer and OBS converged on).
  if (header.abi_major != MIMIC_ABI_MAJOR || header.abi_minor > MIMIC_ABI_MINOR)
    return refuse(name + " was built for plugin ABI " +
                  version_text(header.abi_major, header.abi_minor) + " but this mimic expects " +
                  version_text(MIMIC_ABI_MAJOR, MIMIC_ABI_MINOR) +
                  "; rebuild it against this mimic.");
  if (header.struct_size < offsetof(mimic_plugin_descriptor, init) + sizeof(void*))
    return refuse(name + " has a truncated plugin descriptor (" +
                  std::to_string(header.struct_size) + " bytes).");

  // RTLD_NODELETE: a loaded plugin is never unloaded, so no code or destructor it provides can
  // disappear under a live object (the class_loader / rcutils#564 lesson).
  void* handle = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!handle) {
    const char* err = dlerror();
    return refuse(name + " could not be opened: " + (err ? err : "unknown dlopen error") + ".");
  }
  auto* entry =
      static_cast<const mimic_plugin_descriptor*>(dlsym(handle, MIMIC_PLUGIN_ENTRY_SYMBOL));
  if (!entry)
    return refuse(name + " is not a mimic plugin: it exports no '" MIMIC_PLUGIN_ENTRY_SYMBOL
                         "' symbol.");
  if (!entry->toolchain || std::strcmp(entry->toolchain, MIMIC_TOOLCHAIN) != 0)
    return refuse(name + " was built with toolchain '" +
                  (entry->toolchain ? entry->toolchain : "?") + "' but this mimic is '" +
                  MIMIC_TOOLCHAIN "'; rebuild it against this mimic.");
  if (!entry->init) return refuse(name + " has no init function in its plugin descriptor.");

  Collector c;
  char text[1024] = {0};
  mimic_error_buffer error{text, sizeof text};
  if (entry->init(&c, &error) != 0)
    return refuse(name + " failed to register its stages: " + (text[0] ? text : "unknown error") +
                  ".");
  for (const auto& s : c.stages) {
    if (s.spec.name().empty()) return refuse(name + " registers a stage kind without a name.");
    auto it = stages_.find(s.spec.name());
    if (it != stages_.end())
      return refuse(name + " registers stage kind '" + s.spec.name() + "', which " +
                    it->second.plugin_file + " already provides.");
  }
  for (const auto& r : c.resources) {
    auto it = resources_.find(r.spec.kind());
    if (it != resources_.end())
      return refuse(name + " registers resource kind '" + r.spec.kind() + "', which " +
                    it->second.plugin_file + " already provides.");
  }
  LoadedPlugin info{name,
                    entry->name ? entry->name : "",
                    entry->doc ? entry->doc : "",
                    entry->compiler ? entry->compiler : "",
                    {},
                    {},
                    entry->role && *entry->role ? entry->role : "other"};
  for (auto& s : c.stages) {
    s.plugin_file = name;
    info.stages.push_back(s.spec.name());
    std::string key = s.spec.name();
    stages_.emplace(key, std::move(s));
  }
  for (auto& r : c.resources) {
    r.plugin_file = name;
    info.resources.push_back(r.spec.kind());
    std::string key = r.spec.kind();
    resources_.emplace(key, std::move(r));
  }
  loaded_.push_back(std::move(info));
  return true;
}

void Registry::load_all() {
  if (all_loaded_) return;
  all_loaded_ = true;
  for (const auto& dir : dirs_) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().extension() == ".so") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) load_file(f);
  }
}

bool Registry::try_named(const std::string& kind) {
  for (const auto& dir : dirs_) {
    fs::path candidate = dir / (kind + ".so");
    std::error_code ec;
    if (fs::exists(candidate, ec)) {
      load_file(candidate);
      if (stages_.count(kind) || resources_.count(kind)) return true;
    }
  }
  return false;
}

const StageFactory* Registry::require_stage(const std::string& kind) {
  if (auto* f = find_stage(kind)) return f;
  if (!try_named(kind)) load_all();
  return find_stage(kind);
}

const ResourceFactory* Registry::require_resource(const std::string& kind) {
  if (auto* f = find_resource(kind)) return f;
  if (!try_named(kind)) load_all();
  return find_resource(kind);
}

const StageFactory* Registry::find_stage(const std::string& kind) const {
  auto it = stages_.find(kind);
  return it == stages_.end() ? nullptr : &it->second;
}
const ResourceFactory* Registry::find_resource(const std::string& kind) const {
  auto it = resources_.find(kind);
  return it == resources_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::stage_names() const {
  std::vector<std::string> v;
  for (const auto& [k, _] : stages_) v.push_back(k);
  return v;
}
std::vector<std::string> Registry::resource_names() const {
  std::vector<std::string> v;
  for (const auto& [k, _] : resources_) v.push_back(k);
  return v;
}

static size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::vector<std::string> closest_names(const std::string& wanted,
                                       const std::vector<std::string>& known, size_t max) {
  std::vector<std::pair<size_t, std::string>> scored;
  const size_t limit = std::max<size_t>(2, wanted.size() / 3);
  for (const auto& k : known) {
    size_t d = edit_distance(wanted, k);
    bool prefix = !wanted.empty() && k.find(wanted) != std::string::npos;
    if (d <= limit || prefix) scored.emplace_back(prefix ? std::min(d, limit) : d, k);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (size_t i = 0; i < scored.size() && i < max; ++i) out.push_back(scored[i].second);
  return out;
}

}  // namespace mimic
