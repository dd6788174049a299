// getifaddrs()/freeifaddrs() of this program: the C library's list, then one entry per alias
// (flags, netmask 255.0.0.0 and broadcast address of the loopback interface). Aravis calls them
// through the dynamic linker, which finds the program's definitions first.
#include "mimic/fake_cameras/loopback_aliases.hpp"

#include <arpa/inet.h>
#include <dlfcn.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <unordered_set>

namespace {

struct Alias {
  ifaddrs entry;
  sockaddr_in addr, netmask;
  char name[IFNAMSIZ];
};

std::mutex g_mu;
std::vector<in_addr> g_aliases;

std::unordered_set<const ifaddrs*> g_entries;  // alias entries handed out and not yet freed

bool is_alias(const ifaddrs* e) {
  std::lock_guard lock(g_mu);
  return g_entries.count(e) > 0;
}

}  // namespace

namespace mimic::fake_cameras {

void set_loopback_aliases(const std::vector<std::string>& addresses) {
  std::vector<in_addr> parsed;
  for (const auto& a : addresses) {
    in_addr v{};
    if (inet_pton(AF_INET, a.c_str(), &v) != 1 || (ntohl(v.s_addr) >> 24) != 127)
      throw std::invalid_argument("'" + a + "' is not a loopback address (127.x.y.z)");
    parsed.push_back(v);
  }
  std::lock_guard lock(g_mu);
  g_aliases = std::move(parsed);
}

}  // namespace mimic::fake_cameras

extern "C" int getifaddrs(ifaddrs** out) {
  using Fn = int (*)(ifaddrs**);
  static const auto real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "getifaddrs"));
  if (!real) return -1;
  const int rc = real(out);
  if (rc != 0) return rc;
  ifaddrs** tail = out;
  while (*tail) tail = &(*tail)->ifa_next;
  std::lock_guard lock(g_mu);
  for (const in_addr& a : g_aliases) {
    auto* e = static_cast<Alias*>(std::calloc(1, sizeof(Alias)));
    if (!e) break;
    e->addr.sin_family = AF_INET;
    e->addr.sin_addr = a;
    e->netmask.sin_family = AF_INET;
    e->netmask.sin_addr.s_addr = htonl(0xff000000u);
    std::strncpy(e->name, "lo", sizeof e->name - 1);
    e->entry.ifa_name = e->name;
    e->entry.ifa_flags = IFF_UP | IFF_LOOPBACK | IFF_RUNNING;
    e->entry.ifa_addr = reinterpret_cast<sockaddr*>(&e->addr);
    e->entry.ifa_netmask = reinterpret_cast<sockaddr*>(&e->netmask);
    // The loopback interface reports its own address as broadcast address.
    e->entry.ifa_broadaddr = reinterpret_cast<sockaddr*>(&e->addr);
    g_entries.insert(&e->entry);
    *tail = &e->entry;
    tail = &e->entry.ifa_next;
  }
  return 0;
}

extern "C" void freeifaddrs(ifaddrs* list) {
  using Fn = void (*)(ifaddrs*);
  static const auto real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "freeifaddrs"));
  // The aliases are the tail of the list.
  ifaddrs** p = &list;
  while (*p && !is_alias(*p)) p = &(*p)->ifa_next;
  ifaddrs* alias = *p;
  *p = nullptr;
  while (alias) {
    ifaddrs* next = alias->ifa_next;
    {
      std::lock_guard lock(g_mu);
      g_entries.erase(alias);
    }
    std::free(alias);
    alias = next;
  }
  if (list && real) real(list);
}
