#pragma once
/** @file
 * The texture units, uniform-block binding points and shared constants the shaders use, from
 * the one file both languages read: shaders/common_bindings.glsl (on the public include path of
 * atmo::core). C++ passes bind at these names, never at bare numbers; no GL is involved, so the
 * GL-free modules (the brick size of volume_core) read it too.
 */
#include "common_bindings.glsl"
