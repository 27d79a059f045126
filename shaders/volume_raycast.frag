#version 450 core
// Pass 3: march each pixel's ray through the spherical volume texture between its entry and
// exit, stop at the G-buffer surface, composite front to back with premultiplied alpha.
//
// Variants (#define), so that each program holds only the code its settings run (on a SIMD
// software rasteriser such as llvmpipe every branch of a loop body costs, taken or not):
//   PAPER          the paper's method: N equidistant samples per ray; otherwise adaptive
//   SKIPPING       adaptive: jump over layers the brick columns mark as invisible
//   PREINTEGRATED  adaptive: segments from the pre-integrated table
//   TIME_BLEND     blend the next time step in by uTimeFraction
//   TRANSLUCENT    the globe's surface is a translucent layer on the ray, not a cut
//   NON_UNIFORM    some axis is non-uniform (common_volume.glsl)
//   ISO            adaptive: isosurfaces (uIso), with the volume or alone (uShowVolume)
//   NO_FACES       adaptive, an experiment: in visible layers, steps of uStepVoxels cells in
//                  every direction, no level or face stops (RayCastSettings::faceStops)
//   LAYERS         translucent surfaces (frame::TranslucentLayers) composited on the ray where
//                  it crosses them, in depth order
//
// This file is the skeleton every variant shares: the bindings, classification and main() (the
// entry and exit, the G-buffer's surface as a cut or a translucent layer). The marches are
// parts of their own: raycast/paper.glsl, and raycast/adaptive.glsl with its segment,
// geometry, steps and iso parts. A new variant is a part with a march() of the same signature.
#include "common_camera.glsl"
#include "common_volume.glsl"
#include "common_composite.glsl"

layout(binding = ATMO_RAYCAST_ENTRY) uniform sampler2D uEntry;  // bounding-mesh depths (reversed-Z): entry 0 and
layout(binding = ATMO_RAYCAST_EXIT) uniform sampler2D uExit;   // exit 1 where the mesh does not cover the pixel
layout(binding = ATMO_RAYCAST_SURFACE) uniform sampler2D uSurface;   // G-buffer position (w = 1 on surfaces)
layout(binding = ATMO_RAYCAST_TRANSFER) uniform sampler1D uTransfer;  // linear RGB, opacity per voxel length
layout(binding = ATMO_RAYCAST_SURFACE_COLOR) uniform sampler2D uSurfaceColor;  // G-buffer colour (translucent globe)
layout(binding = ATMO_RAYCAST_PREINTEGRATED) uniform sampler2D uPreint;  // pre-integrated segments (front x, back x)
layout(binding = ATMO_RAYCAST_LEVEL_HEIGHTS) uniform sampler1D uLevelHeights;  // level j's altitude, metres (texelFetch)
layout(binding = ATMO_RAYCAST_LON_FACES) uniform sampler1D uLonFaces;  // (sin, cos) of each meridian face
layout(binding = ATMO_RAYCAST_LAT_FACES) uniform sampler1D uLatFaces;  // (sin, cos) of each parallel face
// Per brick column and layer: the nearest layer at or below, and at or above, that may hold
// something visible (0xFFFF: none).
layout(binding = ATMO_RAYCAST_NEAREST_VISIBLE) uniform usampler3D uNearestVisible;

layout(location = 0) out vec4 outColor;  // premultiplied
// x: samples taken; y: the surface was composited into the ray; z: the ray's first isosurface
// hit, metres from the camera (0: none); w: that hit's normal, octahedral, 12 bits a side.
layout(location = 1) out vec4 outStats;

float gFirstHit = 0.0;  // ISO: outStats.z and .w
vec3 gFirstNormal = vec3(0.0);

const float BRICK = float(ATMO_BRICK_SIZE);
const float SAG = 0.1;  // largest sag of a step below its chord, in uStepVoxels layers

// The value at a grid index as a transfer-function coordinate (x, 0…1 across its range) and
// its interpolated validity (y; valid where ≥ 0.5).
vec2 classifyIndex(vec3 index) {
    vec2 sv = storedValue(index);
    return vec2(transferCoordinate(sv.x, uTfMin, uTfMax), sv.y);
}


#ifdef PAPER
#include "raycast/paper.glsl"
#else
#include "raycast/adaptive.glsl"
#endif

// A pixel without volume leaves the target as cleared (zero). How it leaves was measured on
// llvmpipe (A/B of shader copies, docs/DEVELOPING.md): the adaptive march is 7-9 % faster when
// such a pixel returns, since a discarded pixel still keeps the march's loops running as far as
// its own conditions say; the paper's fixed-count loop is ~3 % faster with a discard.
#ifdef PAPER
#define NO_VOLUME discard
#else
#define NO_VOLUME return
#endif

#ifdef LAYERS
// The translucent surfaces peeled nearest first (frame::TranslucentLayers): each layer's
// premultiplied colour and its distance from the camera (0: no more layers at this pixel).
layout(binding = ATMO_RAYCAST_LAYER_COLOR) uniform sampler2DArray uLayerColor;
layout(binding = ATMO_RAYCAST_LAYER_DISTANCE) uniform sampler2DArray uLayerDistance;
uniform int uLayerCount;

// The volume over [a, b) within [tEnter, tExit), its share of the ray's `full` length.
int marchPart(vec3 d, float a, float b, float tEnter, float tExit, float full, inout vec4 acc) {
    float lo = max(a, tEnter), hi = min(b, tExit);
    return hi > lo ? march(d, lo, hi, (hi - lo) / full, acc) : 0;
}

// The ray from `from` to t1: the volume, and each layer (from `next` on) that lies before t1
// composited where the ray crosses it, in depth order; `from` and `next` move past them.
int marchLayers(vec3 d, ivec2 px, float t1, float tEnter, float tExit, float full,
                inout float from, inout int next, inout vec4 acc) {
    int samples = 0;
    for (; next < uLayerCount; ++next) {
        float tl = texelFetch(uLayerDistance, ivec3(px, next), 0).r;
        if (tl <= 0.0 || tl >= t1) break;
        samples += marchPart(d, from, tl, tEnter, tExit, full, acc);
        acc += (1.0 - acc.a) * texelFetch(uLayerColor, ivec3(px, next), 0);
        from = tl;
    }
    samples += marchPart(d, from, t1, tEnter, tExit, full, acc);
    from = max(from, t1);
    return samples;
}
#endif

void main() {
    outColor = vec4(0.0);
    outStats = vec4(0.0);
    ivec2 px = ivec2(gl_FragCoord.xy);
    // The G-buffer pixel holding this ray's centre (the march may run at reduced resolution;
    // the translucent layers are then peeled at the march's, pixel for pixel: px).
    ivec2 spx = fullResolutionPixel(gl_FragCoord.xy, textureSize(uSurface, 0));
#ifdef LAYERS
    bool layered = texelFetch(uLayerDistance, ivec3(px, 0), 0).r > 0.0;
#else
    const bool layered = false;
#endif
    float exitDepth = texelFetch(uExit, px, 0).r;
    bool volume = exitDepth < 1.0;  // the bounding mesh covers the pixel
    if (!volume && !layered) NO_VOLUME;
    float entryDepth = texelFetch(uEntry, px, 0).r;
    vec3 d = cameraRayDirection(gl_FragCoord.xy);
    // Depth z lies uNear / z along the view axis; the ray's parameter divides by d's share of it.
    float perAxis = uNear / dot(d, uCamForward);
    float tEnter = (uInside != 0 || entryDepth <= 0.0) ? 0.0 : perAxis / entryDepth;
    float tExit = perAxis / exitDepth;
    if (!volume) tEnter = tExit = 0.0;  // the layers alone
    vec4 surface = texelFetch(uSurface, spx, 0);
    float tSurface = surface.w != 0.0 ? length(surface.xyz) : 3.0e38;
    // The march works in the grid's axes (a rotated pole's turn; distances along the ray are
    // the same in both).
    d = toGrid(d);
    vec4 acc = vec4(0.0);
    int samples = 0;
    float crossed = 0.0;
#ifdef LAYERS
    float from = 0.0;
    int next = 0;
#endif
#ifndef TRANSLUCENT
    // The paper's three depth cases against an opaque surface.
    tExit = min(tExit, tSurface);          // case 2: partly hidden, exit moves to the surface
    if (!layered) {
        if (tExit <= tEnter) NO_VOLUME;      // cases 1 and 3: hidden, or not there
        samples = march(d, tEnter, tExit, 1.0, acc);
    }
#ifdef LAYERS
    else {
        // The layers all lie in front of the surface (the peel passes drop what is behind it).
        samples = marchLayers(d, px, tSurface, tEnter, tExit, max(tExit - tEnter, 1e-30), from,
                              next, acc);
    }
#endif
#else
    // A translucent globe: the surface is one more layer on the ray, composited where the ray
    // crosses it, so what lies below (ocean depths, subsurface data) shows through: the ray in
    // front of the surface, the surface, the ray behind it.
    if (tExit <= tEnter && !layered) NO_VOLUME;
    float full = max(tExit - tEnter, 1e-30);
    vec4 ground = vec4(texelFetch(uSurfaceColor, spx, 0).rgb * uSurfaceAlpha, uSurfaceAlpha);
    float cut = clamp(tSurface, tEnter, tExit);
#ifdef LAYERS
    if (layered) {
        // The surface is one layer among the others (the peel passes did not stop at it): the
        // layers and the volume in front of it, the surface, then those behind it.
        samples = marchLayers(d, px, tSurface, tEnter, tExit, full, from, next, acc);
        if (surface.w != 0.0) {
            acc += (1.0 - acc.a) * ground;
            crossed = 1.0;
            samples += marchLayers(d, px, 3.0e38, tEnter, tExit, full, from, next, acc);
        }
    } else
#endif
    {
        if (cut > tEnter) samples = march(d, tEnter, cut, (cut - tEnter) / full, acc);
        if (tSurface < tExit) {
            acc += (1.0 - acc.a) * ground;
            crossed = 1.0;
            samples += march(d, cut, tExit, (tExit - cut) / full, acc);
        }
    }
#endif
#ifdef ISO
    resolveHits(d, acc);
#endif
    outColor = acc;
    // y: the surface was composited into this ray (the present pass must not add it again).
#ifdef ISO
    outStats = vec4(float(samples), crossed, gFirstHit,
                    gFirstHit > 0.0 ? packNormal(transpose(uGridFromScene) * gFirstNormal) : 0.0);
#else
    outStats = vec4(float(samples), crossed, 0.0, 0.0);
#endif
}
