// The plugin scanner: foreign code runs in a child process first, and only a library that loaded
// there is loaded into the caller (the design of GStreamer's gst-plugin-scanner and registry
// cache).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "mimic/plugin.hpp"
#include "mimic/plugin_probe.hpp"
#include "mimic/plugin_report.hpp"
#include "mimic/plugin_scan_reply.hpp"
#include "mimic/registry.hpp"

namespace fs = std::filesystem;

namespace mimic {

namespace {

// A plugin whose init has not finished after this long is taken as hung.
constexpr int kScanTimeoutMs = 60'000;

std::string signal_text(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  const char* desc = sigdescr_np(sig);
  std::string s = abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
  if (desc) s += std::string(" (") + desc + ")";
  return s;
}

PluginScanVerdict verdict(PluginScanVerdict::Kind kind, std::string reason) {
  PluginScanVerdict v;
  v.kind = kind;
  v.reason = std::move(reason);
  return v;
}

// The child keeps what the plugin registers, to describe it to the parent.
class RecordingRegistrar : public Registrar {
 public:
  void add_stage(StageFactory f) override { report.stages.push_back(std::move(f.spec)); }
  void add_resource(ResourceFactory f) override { report.resources.push_back(std::move(f.spec)); }
  PluginReport report;
};

void write_all(int fd, const std::string& s) {
  size_t done = 0;
  while (done < s.size()) {
    ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += size_t(n);
  }
}

const char* text_or_empty(const char* s) { return s ? s : ""; }

// The child's work: load, init, report what was registered.
void scan_into(const std::string& file, int fd) {
  RecordingRegistrar r;
  const mimic_plugin_descriptor* entry = nullptr;
  std::string why = open_plugin(file, r, &entry);
  if (!why.empty()) {
    write_all(fd, "refused\n" + why);
    return;
  }
  r.report.name = text_or_empty(entry->name);
  r.report.doc = text_or_empty(entry->doc);
  r.report.compiler = text_or_empty(entry->compiler);
  r.report.role = entry->role && *entry->role ? entry->role : "other";
  write_all(fd, "ok\n" + write_plugin_report(r.report));
}

// --- verdict cache ------------------------------------------------------------------------------

struct CacheKey {
  std::string path;
  uint64_t size = 0;
  int64_t mtime_ns = 0;
};

fs::path cache_file() {
  fs::path dir;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x == '/')
    dir = fs::path(x) / "mimic";
  else if (const char* h = std::getenv("HOME"); h && *h == '/')
    dir = fs::path(h) / ".cache" / "mimic";
  else
    return {};
  // One file per mimic build: another toolchain or core gives other verdicts.
  std::ostringstream name;
  name << "plugin-scan-" << std::hex
       << std::hash<std::string>{}(std::string(MIMIC_TOOLCHAIN) + "|" + install_lib_dir().string())
       << ".txt";
  return dir / name.str();
}

const char* kind_word(PluginScanVerdict::Kind k) {
  switch (k) {
    case PluginScanVerdict::Kind::ok:
      return "ok";
    case PluginScanVerdict::Kind::refused:
      return "refused";
    case PluginScanVerdict::Kind::crashed:
      return "crashed";
  }
  return "?";
}

using CacheMap = std::map<std::string, std::pair<CacheKey, PluginScanVerdict>>;

// Lines `v2 <tab> size <tab> mtime_ns <tab> kind <tab> reason <tab> report <tab> path`, every
// field escaped (plugin_report.hpp); any other line is ignored, so a corrupt or foreign cache costs
// only rescans.
CacheMap read_cache(const fs::path& file) {
  CacheMap m;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    size_t start = 0;
    for (;;) {
      size_t tab = line.find('\t', start);
      auto field = unescape_field(
          std::string_view(line).substr(start, tab == std::string::npos ? tab : tab - start));
      if (!field) break;
      f.push_back(std::move(*field));
      if (tab == std::string::npos) break;
      start = tab + 1;
    }
    if (f.size() != 7 || f[0] != "v2" || f[6].empty()) continue;
    CacheKey k;
    k.path = f[6];
    char* end = nullptr;
    errno = 0;
    k.size = std::strtoull(f[1].c_str(), &end, 10);
    if (errno || *end || f[1].empty()) continue;
    k.mtime_ns = std::strtoll(f[2].c_str(), &end, 10);
    if (errno || *end || f[2].empty()) continue;
    PluginScanVerdict v;
    if (f[3] == "ok")
      v.kind = PluginScanVerdict::Kind::ok;
    else if (f[3] == "refused")
      v.kind = PluginScanVerdict::Kind::refused;
    else if (f[3] == "crashed")
      v.kind = PluginScanVerdict::Kind::crashed;
    else
      continue;
    v.reason = f[4];
    v.report = f[5];
    m[k.path] = {k, v};
  }
  return m;
}

// Merges one verdict into the cache file, written beside it and renamed into place.
void write_cache(const fs::path& file, const CacheKey& k, const PluginScanVerdict& v) {
  if (file.empty()) return;
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  CacheMap m = read_cache(file);
  m[k.path] = {k, v};
  const fs::path part = file.string() + "." + std::to_string(::getpid()) + ".part";
  {
    std::ofstream out(part, std::ios::trunc);
    if (!out) return;
    for (const auto& [_, e] : m)
      out << "v2\t" << e.first.size << '\t' << e.first.mtime_ns << '\t' << kind_word(e.second.kind)
          << '\t' << escape_field(e.second.reason) << '\t' << escape_field(e.second.report) << '\t'
          << escape_field(e.first.path) << '\n';
    out.flush();
    if (!out) {
      fs::remove(part, ec);
      return;
    }
  }
  fs::rename(part, file, ec);
  if (ec) fs::remove(part, ec);
}

// --- the child ----------------------------------------------------------------------------------

// Forks the child that loads `file` and writes its reply to `reply_fd`: the scanner helper when
// it is installed, else this process's own copy (scan_into). -1 when fork fails.
pid_t start_scanner(const std::string& file, int read_fd, int reply_fd) {
  const fs::path helper = install_lib_dir() / "mimic" / "mimic-plugin-scanner";
  const bool exec_helper = ::access(helper.c_str(), X_OK) == 0;
  const std::string fd_text = std::to_string(reply_fd);
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  ::close(read_fd);
  // The plugin's own output must not mix into the caller's stdout (a listing, a program).
  int devnull = ::open("/dev/null", O_WRONLY);
  if (devnull >= 0) ::dup2(devnull, STDOUT_FILENO);
  if (exec_helper) {
    ::fcntl(reply_fd, F_SETFD, 0);
    const char* argv[] = {helper.c_str(), "--fd", fd_text.c_str(), file.c_str(), nullptr};
    ::execv(helper.c_str(), const_cast<char* const*>(argv));
  }
  scan_into(file, reply_fd);
  ::_exit(0);
}

// Reads until the child closes the pipe, the deadline passes, or it writes more than a report
// may hold.
ScanReply read_reply(int fd, std::chrono::milliseconds timeout) {
  ScanReply r;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                    deadline - std::chrono::steady_clock::now())
                    .count();
    if (left <= 0) {
      r.timed_out = true;
      return r;
    }
    pollfd p{fd, POLLIN, 0};
    int n_ready = ::poll(&p, 1, int(left));
    if (n_ready < 0 && errno == EINTR) continue;
    if (n_ready == 0) continue;
    char buf[4096];
    ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return r;
    r.text.append(buf, size_t(n));
    if (r.text.size() > kMaxPluginReportBytes + 64) {
      r.flooded = true;
      return r;
    }
  }
}

PluginScanVerdict run_child(const std::string& file, bool& timed_out) {
  timed_out = false;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    return verdict(PluginScanVerdict::Kind::refused,
                   file + " could not be checked: " + std::strerror(errno) + ".");
  const pid_t pid = start_scanner(file, fds[0], fds[1]);
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return verdict(PluginScanVerdict::Kind::refused,
                   file + " could not be checked: " + std::strerror(err) + ".");
  }
  ::close(fds[1]);
  const ScanReply reply = read_reply(fds[0], std::chrono::milliseconds(kScanTimeoutMs));
  ::close(fds[0]);
  timed_out = reply.timed_out;
  if (reply.timed_out || reply.flooded) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return scan_verdict(file, reply, status, kScanTimeoutMs / 1000);
}

}  // namespace

PluginScanVerdict scan_verdict(const std::string& name, const ScanReply& reply, int status,
                               int timeout_s) {
  if (reply.timed_out)
    return verdict(PluginScanVerdict::Kind::crashed,
                   name + " did not finish loading within " + std::to_string(timeout_s) +
                       " s (hung in its initialisation); it is skipped.");
  if (WIFSIGNALED(status))
    return verdict(PluginScanVerdict::Kind::crashed, name + " crashed while being loaded (" +
                                                         signal_text(WTERMSIG(status)) +
                                                         "); it is skipped.");
  const std::string& text = reply.text;
  if (text.rfind("ok\n", 0) == 0) {
    // The report is read here once, so that only a readable one is cached as good.
    std::string why;
    if (!read_plugin_report(std::string_view(text).substr(3), why))
      return verdict(
          PluginScanVerdict::Kind::refused,
          name + " loaded but did not describe its stages readably (" + why + "); it is skipped.");
    return {PluginScanVerdict::Kind::ok, {}, text.substr(3)};
  }
  if (text.rfind("refused\n", 0) == 0)
    return verdict(PluginScanVerdict::Kind::refused, text.substr(8));
  return verdict(PluginScanVerdict::Kind::crashed,
                 name + " ended the process while being loaded (exit status " +
                     std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                     "); it is skipped.");
}

PluginScanVerdict scan_plugin(const fs::path& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0)
    return verdict(PluginScanVerdict::Kind::refused,
                   file.string() + " cannot be read: " + std::strerror(errno) + ".");
  CacheKey key{file.string(), uint64_t(st.st_size),
               int64_t(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec};
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  const fs::path cache = cache_file();
  if (!cache.empty()) {
    CacheMap m = read_cache(cache);
    auto it = m.find(key.path);
    if (it != m.end() && it->second.first.size == key.size &&
        it->second.first.mtime_ns == key.mtime_ns)
      return it->second.second;
  }
  bool timed_out = false;
  PluginScanVerdict v = run_child(key.path, timed_out);
  // A hang may be the machine's, not the plugin's: it is not remembered.
  if (!timed_out) write_cache(cache, key, v);
  return v;
}

int plugin_scanner_main(int argc, char** argv) {
  if (argc != 4 || std::string(argv[1]) != "--fd") {
    std::fprintf(stderr, "mimic-plugin-scanner is run by mimic: --fd N <plugin file>\n");
    return 2;
  }
  scan_into(argv[3], std::atoi(argv[2]));
  return 0;
}

}  // namespace mimic
