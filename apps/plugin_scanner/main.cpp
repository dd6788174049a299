// mimic-plugin-scanner --fd N <plugin>: run by libmimic, never by hand (see
// mimic/plugin_probe.hpp).
#include <mimic/plugin_probe.hpp>

int main(int argc, char** argv) { return mimic::plugin_scanner_main(argc, argv); }
