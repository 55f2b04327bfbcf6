// A deliberately badly exported library for tests/symbols: a C++ (mangled)
// export, a rover_ function that no header declares and no map lists, and
// none of the declared API.
#include <string>

std::string leaked_cxx_helper(int n) { return std::to_string(n); }

extern "C" int rover_not_in_map(void) { return 0; }
