// Functions taken from a shared library opened at run time (dlopen), as the
// GL backends' libraries are.
#pragma once

#include <dlfcn.h>

#include <stdexcept>
#include <string>

namespace millfire::render {

// Points function at the library's symbol name; throws std::runtime_error
// naming the library and the symbol when it has none.
template <class Function>
void take_symbol(void* handle, Function& function, const char* name, const char* library) {
  function = reinterpret_cast<Function>(dlsym(handle, name));
  if (function == nullptr) throw std::runtime_error(std::string("millfire render: ") + library + " has no " + name);
}

}  // namespace millfire::render
