#include <cstdio>
#include "app/commands.h"
namespace hummingbird {
int cmd_compare(const CompareArgs&, const std::string&) { std::fprintf(stderr, "compare: not built yet\n"); return kExitBadInput; }
}
