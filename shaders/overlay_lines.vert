#version 450 core
// Overlay lines: ends on the sphere at R + h·k, camera-relative.
layout(location = 0) in vec3 aUp;
layout(location = 1) in float aHeight;

#include "common_camera.glsl"

uniform float uExaggeration;

out vec3 vRel;
out vec3 vUp;

void main() {
    vRel = uEarthCenter + aUp * (uEarthRadius + aHeight * uExaggeration);
    vUp = aUp;
    gl_Position = uViewProjection * vec4(vRel, 1.0);
}
