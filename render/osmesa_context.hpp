// GlContext backed by Mesa's off-screen library (llvmpipe), opened at run time.
#pragma once

#include <string>
#include <vector>

#include "gl_context.hpp"

namespace millfire::render {

// Empty where libOSMesa opens here (checked once), else why this backend cannot run.
std::string osmesa_missing();

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext();
  ~OsmesaContext() override;
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void make_current() override;
  std::string description() const override;

 private:
  void* context_ = nullptr;  // OSMesaContext, kept opaque so osmesa.h stays in the .cpp
  // OSMesa wants a client buffer to make a context current; frames go to FBOs,
  // so this one only needs to exist.
  std::vector<unsigned char> placeholder_buffer_;
};

}  // namespace millfire::render
