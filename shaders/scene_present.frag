#version 450 core
#include "common_bindings.glsl"
// Final pass: the G-buffer colour over the sky, the volume over both, screen-space marks, sRGB
// encoding (exact: the target's own encoding, on llvmpipe, rounds ~2 % of the bytes the other
// way from the reference's).
// VOLUME: the ray caster's image is composited (drawn only over the ray caster's footprint;
// elsewhere it is empty). UPSAMPLE (with VOLUME): that image was cast at reduced resolution
// and is upsampled against the G-buffer's depths. MARKER: the target's ring. LAYERS (without
// VOLUME): the translucent surfaces' layers (frame::TranslucentLayers) where no ray was cast,
// composited with the surface in their order (inside its footprint the ray caster composited
// them, in depth order with the volume).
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

#ifdef LAYERS
layout(binding = ATMO_PRESENT_LAYER_COLOR) uniform sampler2DArray uLayerColor;  // premultiplied
layout(binding = ATMO_PRESENT_LAYER_DISTANCE) uniform sampler2DArray uLayerDistance;  // 0: none
layout(binding = ATMO_PRESENT_POSITION) uniform sampler2D uSurfacePosition;  // w = 1 on surfaces
uniform int uLayerCount;
uniform vec2 uLayerScale;  // frame pixels per layer pixel (above 1: peeled at reduced resolution)

// The layers at px and the surface (colour `surface`, coverage a) composited front to back in
// their order: behind a translucent globe lie the layers farther than it. Peeled at reduced
// resolution (a moving frame), the layer pixel holding px's centre.
vec4 layersAt(ivec2 px, vec3 surface, float a) {
    vec4 s = texelFetch(uSurfacePosition, px, 0);
    float tSurface = s.w != 0.0 ? length(s.xyz) : 3.0e38;
    ivec2 lpx = ivec2((vec2(px) + 0.5) / uLayerScale);
    vec4 acc = vec4(0.0);
    bool passed = false;
    for (int k = 0; k < uLayerCount; ++k) {
        float t = texelFetch(uLayerDistance, ivec3(lpx, k), 0).r;
        if (t <= 0.0) break;
        if (!passed && t > tSurface) {
            acc += (1.0 - acc.a) * vec4(surface * a, a);
            passed = true;
        }
        acc += (1.0 - acc.a) * texelFetch(uLayerColor, ivec3(lpx, k), 0);
    }
    if (!passed) acc += (1.0 - acc.a) * vec4(surface * a, a);
    return acc;
}
#endif

#ifdef UPSAMPLE
layout(binding = ATMO_PRESENT_POSITION) uniform sampler2D uPosition;  // G-buffer (w = 1 on surfaces)
uniform vec2 uVolumeSize;  // the volume image's pixels
uniform vec2 uFrameSize;   // this image's pixels

// How far the ray of pixel p runs before the G-buffer stops it (the sky: never).
float surfaceDistance(ivec2 p) {
    vec4 s = texelFetch(uPosition, p, 0);
    return s.w != 0.0 ? length(s.xyz) : 1.0e30;
}

// The volume at pixel px from the reduced image: bilinear among the four nearest reduced
// pixels, each weighted down as the surface its ray stopped at (the G-buffer pixel holding its
// centre, as volume_raycast.frag takes it) lies farther, relatively, from px's own: a Gaussian
// of σ = 2 % in distance, so that across a silhouette (a ridge against the sea, the limb
// against the sky) the volume does not bleed from one side to the other, while on a smooth
// surface the weights stay bilinear. Where no neighbour is within a few σ, the nearest in
// distance stands in alone. `crossed`: that ray composited the translucent globe.
vec4 upsampledVolume(ivec2 px, out float crossed) {
    vec2 scale = uFrameSize / uVolumeSize;
    vec2 pos = (vec2(px) + 0.5) / scale - 0.5;
    ivec2 base = ivec2(floor(pos));
    vec2 f = pos - vec2(base);
    float own = surfaceDistance(px);
    vec4 sum = vec4(0.0);
    float weights = 0.0, bestGap = 3.0e38;
    vec4 best = vec4(0.0);
    crossed = 0.0;
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) {
            ivec2 q = clamp(base + ivec2(i, j), ivec2(0), ivec2(uVolumeSize) - 1);
            float d = surfaceDistance(ivec2((vec2(q) + 0.5) * scale));
            float gap = abs(d - own) / min(d, own);
            float w = (i == 0 ? 1.0 - f.x : f.x) * (j == 0 ? 1.0 - f.y : f.y) *
                      exp(-0.5 * (gap / 0.02) * (gap / 0.02));
            vec4 v = texelFetch(uVolume, q, 0);
            sum += w * v;
            weights += w;
            if (gap < bestGap) {
                bestGap = gap;
                best = v;
                crossed = texelFetch(uVolumeStats, q, 0).y;
            }
        }
    }
    return weights > 1e-4 ? sum / weights : best;
}
#endif

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 surface = texelFetch(uColor, px, 0);
    vec3 color = mix(uSky, surface.rgb, surface.a * uGlobeAlpha);
    bool sky = surface.a * uGlobeAlpha == 0.0;
#ifdef VOLUME
#ifdef UPSAMPLE
    float crossed;
    vec4 v = upsampledVolume(px, crossed);
#else
    vec4 v = texelFetch(uVolume, px, 0);
    float crossed = texelFetch(uVolumeStats, px, 0).y;
#endif
    // A translucent globe was composited inside the ray where the ray crossed it.
    vec3 behind = crossed > 0.5 ? uSky : color;
    color = v.rgb + (1.0 - v.a) * behind;
    sky = sky && v == vec4(0.0);
#elif defined(LAYERS)
    vec4 v = layersAt(px, surface.rgb, surface.a * uGlobeAlpha);
    color = v.rgb + (1.0 - v.a) * uSky;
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
