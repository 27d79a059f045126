#pragma once
// Private to engine/gl: the generated loader and enum translations.
#include <glad/gl.h>

#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/gl/state.hpp"

namespace atmo::gl::detail {

GLenum internalFormat(Format format);
GLenum primitive(Primitive p);
GLenum filter(Filter f);
/** @brief A new object name from one of GL 4.5's glCreate* functions (count, names). */
template <typename Create>
GLuint newName(Create create) {
  GLuint n = 0;
  create(1, &n);
  return n;
}

}  // namespace atmo::gl::detail
