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
// when that is no folder, installed_prefix(dir)'s, else the configured prefix's share/hummingbird if
// it is one (a library installed elsewhere than beside bin/, such as the Python module).
std::string installed_data_dir(const std::string& dir);
// The prefix a library installed away from bin/ was installed to: the nearest folder above DIR that
// holds <libdir>/hummingbird/plugins, the tree `cmake --install --prefix P` makes (the Python module
// in P/lib/python3.11/dist-packages/hummingbird, the Octave one in P/lib/hummingbird/octave); ""
// when there is none. So a prefix chosen at install time, not only the configured one, is found.
std::string installed_prefix(const std::string& dir);
// installed_prefix(dir)'s <libdir>/hummingbird (its plugins/ and the render module), or "".
std::string installed_lib_dir(const std::string& dir);

}  // namespace hummingbird
