#version 450 core
#include "common_bindings.glsl"
#include "common_camera.glsl"
#include "common_peel.glsl"
// Pass 1, glTF models: base colour (factor × texture, sRGB decoded), lit by the scene's light as
// the terrain is; MASK discards below the cutoff. Writes colour and camera-relative position, so
// the volume stops at an opaque model exactly.
// PEEL: a BLEND primitive as a peel pass of the translucent layers (frame::TranslucentLayers,
// common_peel.glsl): its premultiplied colour and its distance from the camera.
in vec3 vRel;
in vec3 vNormal;
in vec2 vUv;

layout(binding = ATMO_MODEL_BASE_COLOR) uniform sampler2D uBaseColor;
uniform int uHasTexture;
uniform vec4 uBaseFactor;  // linear
uniform int uMask;         // 1: discard where alpha < uCutoff
uniform float uCutoff;
uniform vec3 uLightDir;    // unit, towards the light
uniform int uShade;

layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outPosition;

void main() {
    vec4 base = uBaseFactor;
    if (uHasTexture != 0) base *= texture(uBaseColor, vUv);
    if (uMask != 0 && base.a < uCutoff) discard;
    vec3 n = normalize(vNormal);
    // Two-sided: a face seen from behind is lit as its front.
    if (dot(n, vRel) > 0.0) n = -n;
    float diffuse = max(dot(n, uLightDir), 0.0);
    vec3 color = uShade != 0 ? base.rgb * (0.3 + 0.7 * diffuse) : base.rgb;
#ifdef PEEL
    if (!peelKeeps(vRel, gl_FragCoord.z)) discard;
    outColor = vec4(color * base.a, base.a);
    outPosition = vec4(length(vRel));
#else
    outColor = vec4(color, 1.0);
    outPosition = vec4(vRel, 1.0);
#endif
}
