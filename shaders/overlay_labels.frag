#version 450 core
#include "common_bindings.glsl"
// Glyphs from the baked atlas with a dark halo; dots as rings. Output is premultiplied and
// sRGB-encoded, blended over the finished (encoded) frame.
#include "common_color.glsl"

in vec2 vUv;
in vec4 vColor;
flat in float vKind;

layout(binding = ATMO_LABELS_ATLAS) uniform sampler2D uAtlas;  // R8 coverage

out vec4 outColor;

void main() {
    float cover, halo;
    if (vKind > 0.5) {
        float r = length(vUv) * 5.0;  // pixels: the quad is 10 px across
        cover = 1.0 - smoothstep(2.5, 3.5, r);
        halo = 1.0 - smoothstep(3.5, 4.8, r);
    } else {
        vec2 texel = 1.0 / vec2(textureSize(uAtlas, 0));
        cover = texture(uAtlas, vUv * texel).r;
        halo = cover;
        for (int i = 0; i < 8; ++i) {
            float a = float(i) * 0.785398;
            halo = max(halo, texture(uAtlas, (vUv + 1.3 * vec2(cos(a), sin(a))) * texel).r);
        }
    }
    // The text over a black halo, premultiplied.
    vec3 text = linearToSrgb(vColor.rgb);
    float haloAlpha = 0.75 * halo;
    float a = (cover + (1.0 - cover) * haloAlpha) * vColor.a;
    if (a <= 0.0) discard;
    outColor = vec4(text * cover * vColor.a, a);
}
