#version 450 core
#include "common_bindings.glsl"
// Pass 1, terrain tiles: imagery (or a hypsometric ramp), lit with normals from the heightfield's
// slopes at the current exaggeration; writes colour and camera-relative position.
#include "common_globe.glsl"

in vec3 vRel;
in vec3 vUp;
in vec2 vUv;
in vec2 vSlope;
in float vRawHeight;

layout(binding = ATMO_TERRAIN_IMAGERY) uniform sampler2D uImagery;  // sRGB texture: sampled as linear colour
uniform int uHasImagery;
uniform int uShade;       // 0: unlit (elevation only)
uniform vec3 uLightDir;   // unit, towards the light

layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outPosition;

void main() {
    vec3 up = normalize(vUp);
    // East and north from up; at the poles any horizontal pair will do (the slope is zero).
    vec3 east = vec3(-up.y, up.x, 0.0);
    float el = length(east);
    east = el > 1e-6 ? east / el : vec3(0.0, 1.0, 0.0);
    vec3 north = cross(up, east);
    vec3 n = normalize(up - vSlope.x * east - vSlope.y * north);

    vec3 base = uHasImagery != 0 ? texture(uImagery, vUv).rgb : hypsometric(vRawHeight);
    float diffuse = max(dot(n, uLightDir), 0.0);
    vec3 color = uShade != 0 ? base * (0.25 + 0.75 * diffuse) : base;

    outColor = vec4(color, 1.0);
    outPosition = vec4(vRel, 1.0);
}
