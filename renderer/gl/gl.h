#pragma once
// The one way this project includes OpenGL: the glad2 loader generated at build time. Never
// include GL/gl.h (or link libGL) beside it; see gl_context.h for how the functions are loaded.

#include <glad/gl.h>
