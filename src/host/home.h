// Where the library's own code lives: the folder of the file that holds it (the `hummingbird`
// executable, or a Python module or MEX file the library is linked into). Shipped plugins, scenes and
// the render module are found from here, so every front end finds them the same way.
#pragma once

#include <string>

namespace hummingbird {

// The canonical folder of the ELF file holding this function's code.
std::string library_dir();
// The folder the shipped plugins are found from (plugins/ under it, as host/plugin_host.h searches):
// the build tree's top for a library anywhere in the build tree (a test program in build/tests, a
// Python module in build/python), else library_dir().
std::string shipped_root();
// <dir>/../share/hummingbird: where an installed program's scenes/ and sweeps/ are, for its home dir;
// when that is no folder, the configured prefix's share/hummingbird if it is one (a library installed
// elsewhere than beside bin/, such as the Python module).
std::string installed_data_dir(const std::string& dir);

}  // namespace hummingbird
