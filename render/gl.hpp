// The one place that chooses the OpenGL header. GL 4.5 core entry points are
// linked directly: libOSMesa exports all of them (as libOpenGL.so would for
// an EGL backend), so no loader is needed.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
