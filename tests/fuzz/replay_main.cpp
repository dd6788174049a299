// Replays inputs through the fuzz target without libFuzzer (gcc builds, CTest).
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string s = ss.str();
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(s.data()), s.size());
    // Every prefix too: truncated files are the commonest malformed input.
    for (size_t n = 0; n < s.size(); n += 7)
      LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(s.data()), n);
  }
  std::printf("replayed %d inputs\n", argc - 1);
  return 0;
}
