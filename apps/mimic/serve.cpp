#include <vector>
#include <string>
namespace mimic::cli { int serve_command(const std::vector<std::string>&) { return 2; } }
