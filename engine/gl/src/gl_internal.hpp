#pragma once
// Private to engine/gl: the generated loader and enum translations.
#include <glad/gl.h>

#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/gl/state.hpp"

namespace atmo::gl::detail {

GLenum internalFormat(Format format);
GLenum primitive(Primitive p);

}  // namespace atmo::gl::detail
