// Extra loopback addresses for Aravis's GigE simulator. Linux answers every address of
// 127.0.0.0/8 on the loopback interface, but ArvGvFakeCamera only listens on an address that
// getifaddrs() lists, and the loopback interface lists 127.0.0.1 alone. The program that links
// loopback_aliases.cpp (the mimic-fake-cameras tool, never a library) lists the given addresses
// as further addresses of "lo" in its own getifaddrs(); nothing on the system changes.
#pragma once

#include <string>
#include <vector>

namespace mimic::fake_cameras {

// Before the cameras start; IPv4 dotted addresses inside 127.0.0.0/8.
void set_loopback_aliases(const std::vector<std::string>& addresses);

}  // namespace mimic::fake_cameras
