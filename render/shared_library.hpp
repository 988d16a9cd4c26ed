// Functions taken from a shared library opened at run time (dlopen), as the
// GL backends' libraries are.
#pragma once

#include <dlfcn.h>

#include <initializer_list>
#include <stdexcept>
#include <string>

namespace millfire::render {

// The first of names that dlopen opens, or nullptr.
inline void* open_first_library(std::initializer_list<const char*> names) {
  for (const char* name : names)
    if (void* handle = dlopen(name, RTLD_NOW | RTLD_LOCAL)) return handle;
  return nullptr;
}

// Whether one of names opens here (the handle is closed again).
inline bool library_opens(std::initializer_list<const char*> names) {
  void* handle = open_first_library(names);
  if (handle != nullptr) dlclose(handle);
  return handle != nullptr;
}

// Points function at the library's symbol name; throws std::runtime_error
// naming the library and the symbol when it has none.
template <class Function>
void take_symbol(void* handle, Function& function, const char* name, const char* library) {
  function = reinterpret_cast<Function>(dlsym(handle, name));
  if (function == nullptr) throw std::runtime_error(std::string("millfire render: ") + library + " has no " + name);
}

}  // namespace millfire::render
