#version 450 core
// Pass 1, after the globe: a surface of the volume's values drawn into the G-buffer like any
// surface, so terrain, overlays and the volume merge with it by depth, coloured by its own
// transfer function, unlit (the colour bar's colours). The point is located in the volume's
// grid as the ray caster locates its samples. Missing data and the outside of the data are
// holes.
//   slice (default): a horizontal slice at a constant height H above sea level, at R + H·k.
//     A full-screen pass: each pixel's ray meets the slice's sphere exactly (the root in the
//     form that does not cancel, c from the CPU in double).
//   CURTAIN: a vertical section along great-circle segments (volume_surface.vert draws the
//     mesh, whose triangles lie in the segments' planes): the point is the interpolated mesh
//     position; outside the data's height range it is discarded, so the mesh's outline does
//     not show.
//   ABOVE_GROUND: a slice H above the data's ground g (volume_surface.vert draws a grid mesh
//     at R + (g + H)·k): the mesh places the fragment, which takes its longitude and latitude
//     and samples the data exactly at g + H there, g bilinear in the grid's index space.
//   PEEL          translucent (opacity below 1): a peel pass of frame::TranslucentLayers
//                 (common_peel.glsl), writing its premultiplied colour and its distance from
//                 the camera to the pass's layer; a slice's sphere offers both of its roots.
//   TIME_BLEND    blend the next time step in by uTimeFraction
//   NON_UNIFORM   some axis is non-uniform (common_volume.glsl)
#include "common_camera.glsl"
#include "common_volume.glsl"
#include "common_peel.glsl"

layout(binding = ATMO_SLICE_TRANSFER) uniform sampler1D uSliceTransfer;  // linear RGB

uniform float uSliceMin;      // the surface's value range
uniform float uSliceMax;
uniform float uSliceOpacity;  // 1: opaque; below 1 over what pass 1 drew before it
#if defined(CURTAIN) || defined(ABOVE_GROUND)
in vec3 vPosition;            // camera-relative, on the mesh
#else
uniform float uSliceC;        // |c|² − (R + H·k)², c the Earth's centre from the camera (double)
#endif
#ifdef ABOVE_GROUND
layout(binding = ATMO_SLICE_GROUND) uniform sampler2D uGround;  // metres at each grid column
uniform float uSliceHeight;   // H above the ground, metres

// The ground at fractional column index f, bilinear (texel centres at the grid's columns; the
// last column joins the first on a global grid).
float groundAt(vec2 f) {
    ivec2 n = textureSize(uGround, 0);
    vec2 c = vec2(uGlobal != 0 ? float(n.x) : float(n.x - 1), float(n.y - 1));
    f = vec2(uGlobal != 0 ? mod(f.x, c.x) : clamp(f.x, 0.0, c.x), clamp(f.y, 0.0, c.y));
    ivec2 i0 = min(ivec2(f), ivec2(uGlobal != 0 ? n.x - 1 : n.x - 2, n.y - 2));
    vec2 t = f - vec2(i0);
    int i1 = uGlobal != 0 ? (i0.x + 1) % n.x : i0.x + 1;
    float g00 = texelFetch(uGround, i0, 0).r, g10 = texelFetch(uGround, ivec2(i1, i0.y), 0).r;
    float g01 = texelFetch(uGround, ivec2(i0.x, i0.y + 1), 0).r;
    float g11 = texelFetch(uGround, ivec2(i1, i0.y + 1), 0).r;
    return mix(mix(g00, g10, t.x), mix(g01, g11, t.x), t.y);
}
#endif

layout(location = 0) out vec4 outColor;  // premultiplied (with PEEL, the layer's colour)
// The G-buffer's position (w = 1), or with PEEL the distance from the camera (a layer's R32F).
layout(location = 1) out vec4 outPosition;

// The surface's premultiplied colour at camera-relative point p; false where it is a hole
// (outside the data, missing).
bool surfaceColor(vec3 p, out vec4 color) {
    color = vec4(0.0);
    VolumePoint pt = locate(toGrid(p));
    if (any(lessThan(pt.uvs.xy, vec2(0.0))) || any(greaterThan(pt.uvs.xy, vec2(1.0)))) return false;
#ifdef CURTAIN
    if (pt.uvs.z < 0.0 || pt.uvs.z > 1.0) return false;
#endif
#ifdef ABOVE_GROUND
    // The exact surface's height at this longitude and latitude, not the mesh's.
    float s = (groundAt(gridIndex(vec3(pt.uvs.xy, 0.0)).xy) + uSliceHeight - uBottom) / (uTop - uBottom);
    if (s < 0.0 || s > 1.0) return false;
    vec3 index = gridIndex(vec3(pt.uvs.xy, s));
#else
    vec3 index = gridIndex(vec3(pt.uvs.xy, clamp(pt.uvs.z, 0.0, 1.0)));
#endif
    vec2 sv = storedValue(index);
    if (sv.y < 0.5) return false;  // missing
    float x = clamp((sv.x - uSliceMin) / (uSliceMax - uSliceMin), 0.0, 1.0);
    color = vec4(textureLod(uSliceTransfer, x, 0.0).rgb * uSliceOpacity, uSliceOpacity);
    return true;
}

// Writes the fragment at p; false where the surface has a hole there or (PEEL) the pass does
// not keep it.
bool emit(vec3 p) {
    vec4 color;
    float depth = reversedDepth(p);
#ifdef PEEL
    if (!peelKeeps(p, depth)) return false;
#endif
    if (!surfaceColor(p, color)) return false;
    outColor = color;
#ifdef PEEL
    outPosition = vec4(length(p));
#else
    outPosition = vec4(p, 1.0);
#endif
    gl_FragDepth = depth;
    return true;
}

void main() {
#if defined(CURTAIN) || defined(ABOVE_GROUND)
    if (!emit(vPosition)) discard;
#else
    vec3 d = cameraRayDirection(gl_FragCoord.xy);
    float b = dot(d, uEarthCenter);
    float disc = b * b - uSliceC;
    if (disc < 0.0) discard;
    float s = sqrt(disc);
    // Outside the slice's sphere: the near root (c / q does not cancel); inside: the far one.
    float tNear = uSliceC > 0.0 ? (b > 0.0 ? uSliceC / (b + s) : -1.0) : b + s;
#ifdef PEEL
    // Translucent, the ray's way out of the sphere shows too (from above: beyond the limb, or
    // where the near crossing is off the data).
    if (tNear > 0.0 && emit(tNear * d)) return;
    float tFar = b + s;
    if (uSliceC > 0.0 && b > 0.0 && emit(tFar * d)) return;
    discard;
#else
    if (tNear <= 0.0 || !emit(tNear * d)) discard;
#endif
#endif
}
