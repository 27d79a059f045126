#version 450 core
// Pass 1, after the globe: a horizontal slice of the volume at a constant height H above sea
// level, drawn at R + H·k into the G-buffer like any surface, so terrain, overlays and the volume
// merge with it by depth. Each pixel's ray meets the slice's sphere exactly (the root in the
// form that does not cancel, c from the CPU in double); the point is located in the volume's
// grid as the ray caster locates its samples, and coloured by the slice's own transfer
// function, unlit (the colour bar's colours). Missing data and the outside of the extent are
// holes.
//   TIME_BLEND    blend the next time step in by uTimeFraction
//   NON_UNIFORM   some axis is non-uniform (common_volume.glsl)
#include "common_camera.glsl"
#include "common_volume.glsl"

layout(binding = ATMO_RAYCAST_VOLUME) uniform sampler3D uVolume;
layout(binding = ATMO_RAYCAST_VOLUME_NEXT) uniform sampler3D uVolumeNext;
layout(binding = ATMO_SLICE_TRANSFER) uniform sampler1D uSliceTransfer;  // linear RGB

uniform float uSliceC;        // |c|² − (R + H·k)², c the Earth's centre from the camera (double)
uniform float uSliceMin;      // the slice's value range
uniform float uSliceMax;
uniform float uSliceOpacity;  // 1: opaque; below 1 over what pass 1 drew before it

layout(location = 0) out vec4 outColor;  // premultiplied (blended onto target 0 only)
layout(location = 1) out vec4 outPosition;

void main() {
    vec3 d = cameraRayDirection(gl_FragCoord.xy);
    float b = dot(d, uEarthCenter);
    float disc = b * b - uSliceC;
    if (disc < 0.0) discard;
    float s = sqrt(disc);
    // Outside the slice's sphere: the near root (c / q does not cancel); inside: the far one.
    float t = uSliceC > 0.0 ? (b > 0.0 ? uSliceC / (b + s) : -1.0) : b + s;
    if (t <= 0.0) discard;
    vec3 p = t * d;
    VolumePoint pt = locate(p);
    if (any(lessThan(pt.uvs.xy, vec2(0.0))) || any(greaterThan(pt.uvs.xy, vec2(1.0)))) discard;
    vec3 index = gridIndex(vec3(pt.uvs.xy, clamp(pt.uvs.z, 0.0, 1.0)));
    vec3 tc = (index + 0.5) / uTexSize;
    vec2 sv = textureLod(uVolume, tc, 0.0).rg;
#ifdef TIME_BLEND
    sv = mix(sv, textureLod(uVolumeNext, tc, 0.0).rg, uTimeFraction);
#endif
    if (sv.g < 0.5) discard;  // missing
    float value = uNormalized != 0 ? uNormMin + sv.r * uNormRange : sv.r;
    float x = clamp((value - uSliceMin) / (uSliceMax - uSliceMin), 0.0, 1.0);
    vec3 color = textureLod(uSliceTransfer, x, 0.0).rgb;
    outColor = vec4(color * uSliceOpacity, uSliceOpacity);
    outPosition = vec4(p, 1.0);
    gl_FragDepth = reversedDepth(p);
}
