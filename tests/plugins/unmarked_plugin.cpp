// A shared library without HPSIM_PLUGIN: not accepted as a plugin.
extern "C" int unmarked_plugin_answer() { return 42; }
