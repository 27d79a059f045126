#version 450 core
// Entry/exit pass: the bounding mesh, vertices relative to the mesh origin, drawn camera-relative.
layout(location = 0) in vec3 aPosition;
#include "common_camera.glsl"

uniform vec3 uOriginRel;      // mesh origin minus camera, metres (formed in double), grid axes
uniform mat3 uGridToScene;    // the mesh's (the grid's) axes → the scene's (a rotated pole)
void main() {
    gl_Position = uViewProjection * vec4(uGridToScene * (aPosition + uOriginRel), 1.0);
}
