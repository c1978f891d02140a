// A plugin built for another version of the component API.
extern "C" __attribute__((visibility("default"))) int hpsim_plugin_abi_version() { return 999; }
extern "C" __attribute__((visibility("default"))) const char* hpsim_plugin_name() {
  return "wrong ABI test plugin";
}
