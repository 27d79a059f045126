#version 450 core
#include "common_camera.glsl"
// Pass 1, terrain tiles: vertices relative to the tile centre, moved camera-relative in double on
// the CPU (uTileRel), raised to R + h·k so terrain and volume scale together.
layout(location = 0) in vec3 aOffset;
layout(location = 1) in vec3 aUp;
layout(location = 2) in float aHeight;
layout(location = 3) in float aRawHeight;
layout(location = 4) in vec2 aUv;
layout(location = 5) in vec2 aSlope;
layout(location = 6) in float aSkirt;

uniform vec3 uTileRel;        // tile centre minus camera, metres
uniform float uExaggeration;  // vertical exaggeration k: heights drawn at R + h·k
uniform float uSkirtDepth;    // metres below the surface for skirt vertices

out vec3 vRel;
out vec3 vUp;
out vec2 vUv;
out vec2 vSlope;
out float vRawHeight;

void main() {
    float lift = aHeight * uExaggeration - aSkirt * uSkirtDepth;
    vRel = uTileRel + aOffset + aUp * lift;
    vUp = aUp;
    vUv = aUv;
    vSlope = aSlope * uExaggeration;
    vRawHeight = aRawHeight;
    gl_Position = uViewProjection * vec4(vRel, 1.0);
}
