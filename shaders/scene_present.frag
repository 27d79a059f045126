#version 450 core
#include "common_bindings.glsl"
// Final pass: the G-buffer colour over the sky, the volume over both, screen-space marks, sRGB
// encoding (exact: the target's own encoding, on llvmpipe, rounds ~2 % of the bytes the other
// way from the reference's).
// VOLUME: the ray caster's image is composited (drawn only over the ray caster's footprint;
// elsewhere it is empty). MARKER: the target's ring.
// Sky, where nothing is over it, is written as the exact code uSkySrgb, as the renderer's clear
// writes it outside the rectangle that can hold more than sky.
#include "common_color.glsl"

layout(binding = ATMO_PRESENT_COLOR) uniform sampler2D uColor;
layout(binding = ATMO_PRESENT_VOLUME) uniform sampler2D uVolume;  // premultiplied RGBA
layout(binding = ATMO_PRESENT_VOLUME_STATS) uniform sampler2D uVolumeStats;  // y = 1: the ray composited the surface
uniform float uGlobeAlpha;  // below 1: a translucent globe
uniform vec3 uSky;
uniform vec3 uSkySrgb;  // the sky's exact 8-bit code / 255
uniform vec2 uMarkerPx;  // window pixels, origin bottom-left

out vec4 outColor;

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 surface = texelFetch(uColor, px, 0);
    vec3 color = mix(uSky, surface.rgb, surface.a * uGlobeAlpha);
    bool sky = surface.a * uGlobeAlpha == 0.0;
#ifdef VOLUME
    vec4 v = texelFetch(uVolume, px, 0);
    // A translucent globe was composited inside the ray where the ray crossed it.
    vec3 behind = texelFetch(uVolumeStats, px, 0).y > 0.5 ? uSky : color;
    color = v.rgb + (1.0 - v.a) * behind;
    sky = sky && v == vec4(0.0);
#endif
#ifdef MARKER
    // A 2-pixel ring of radius 7 px with a dark halo so it reads on any background.
    float r = length(gl_FragCoord.xy - uMarkerPx);
    float ring = 1.0 - smoothstep(1.0, 2.0, abs(r - 7.0));
    float halo = 1.0 - smoothstep(2.0, 3.5, abs(r - 7.0));
    color = mix(color, vec3(0.0), 0.6 * halo);
    color = mix(color, vec3(1.0, 0.78, 0.1), ring);
    sky = sky && halo == 0.0;
#endif
    outColor = vec4(sky ? uSkySrgb : linearToSrgb(color), 1.0);
}
