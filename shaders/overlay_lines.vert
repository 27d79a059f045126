#version 450 core
// Overlay lines: ends on the sphere at R + h·k, camera-relative.
layout(location = 0) in vec3 aUp;
layout(location = 1) in float aHeight;

uniform vec3 uEarthCenterRel;  // Earth's centre minus camera, metres
uniform float uRadius;
uniform float uExaggeration;
uniform mat4 uViewProjection;

out vec3 vRel;
out vec3 vUp;

void main() {
    vRel = uEarthCenterRel + aUp * (uRadius + aHeight * uExaggeration);
    vUp = aUp;
    gl_Position = uViewProjection * vec4(vRel, 1.0);
}
