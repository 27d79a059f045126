#version 450 core
// Pass 3: march each pixel's ray through the spherical volume texture between its entry and
// exit, stop at the G-buffer surface, composite front to back with premultiplied alpha.
#include "common_camera.glsl"
#include "common_volume.glsl"

layout(binding = 0) uniform sampler2D uEntry;
layout(binding = 1) uniform sampler2D uExit;
layout(binding = 2) uniform sampler2D uSurface;   // G-buffer position (w = 1 on surfaces)
layout(binding = 3) uniform sampler3D uVolume;    // (value, validity)
layout(binding = 4) uniform sampler3D uBricks;    // 1 = may skip one brick's smallest size
layout(binding = 5) uniform sampler1D uTransfer;  // linear RGB, opacity per voxel length
layout(binding = 6) uniform sampler3D uVolumeNext;  // the next time step, blended by uTimeFraction
uniform float uTimeFraction;

uniform int uInside;          // camera inside the volume: rays start at the camera
uniform int uMethod;          // 0 paper (N equidistant samples), 1 adaptive
uniform int uSamples;
uniform float uStepVoxels;
uniform int uSkipping;
uniform int uEarlyStop;
uniform float uTfMin;
uniform float uTfMax;
uniform int uNormalized;      // R8: value = uNormMin + stored · uNormRange
uniform float uNormMin;
uniform float uNormRange;
uniform vec3 uTexSize;
uniform vec3 uBrickCount;
layout(binding = 10) uniform sampler2D uSurfaceColor;  // G-buffer colour (translucent globe)
uniform float uSurfaceAlpha;  // 1: the surface is opaque and cuts rays

layout(location = 0) out vec4 outColor;  // premultiplied
layout(location = 1) out vec4 outStats;  // x: samples taken

const float BRICK = 8.0;
const float OPAQUE = 0.996;  // remaining light below 0.4 %: under one 8-bit step
const int MAX_STEPS = 8192;

vec3 textureCoord(vec3 uvs) {
    return (gridIndex(uvs) + 0.5) / uTexSize;
}

// Adds the sample at `uvs` standing for a segment `dt` long to `acc`. Returns false if missing.
void integrate(vec3 uvs, float dt, float voxelLength, inout vec4 acc) {
    vec3 tc = textureCoord(uvs);
    vec2 sv = texture(uVolume, tc).rg;
    if (uTimeFraction > 0.0) sv = mix(sv, texture(uVolumeNext, tc).rg, uTimeFraction);
    if (sv.g < 0.5) return;  // missing: no value reaches the transfer function
    float value = uNormalized != 0 ? uNormMin + sv.r * uNormRange : sv.r;
    float x = (value - uTfMin) / (uTfMax - uTfMin);
    if (x < 0.0 || x > 1.0) return;
    vec4 tf = texture(uTransfer, x);
    // Opacity is per voxel length: correct it for the segment this sample stands for.
    float alpha = 1.0 - pow(max(1.0 - tf.a, 0.0), dt / voxelLength);
    acc.rgb += (1.0 - acc.a) * alpha * tf.rgb;
    acc.a += (1.0 - acc.a) * alpha;
}

// Marches [tEnter, tExit) along the unit ray d into acc; returns the samples taken. The paper's
// method spreads its N samples over the whole ray; a part of it gets its share of them.
int march(vec3 d, float tEnter, float tExit, float share, inout vec4 acc) {
    int samples = 0;
    if (uMethod == 0) {
        // The paper: N equidistant samples between entry and exit, nothing skipped.
        int n = max(int(ceil(float(uSamples) * share)), 1);
        float dt = (tExit - tEnter) / float(n);
        for (int i = 0; i < n; ++i) {
            float t = tEnter + (float(i) + 0.5) * dt;
            VolumePoint pt = locate(t * d);
            if (!insideVolume(pt.uvs)) continue;
            integrate(pt.uvs, dt, voxelLengthAlong(pt, d), acc);
            ++samples;
        }
    } else {
        // Adaptive: steps of uStepVoxels voxel lengths along the ray, each sampled at its
        // midpoint, whose voxel length sets the next step. Where a step crosses the volume's
        // boundary (shell or wall) the crossing is found by bisection and only the inside part
        // is integrated: the bounding mesh is only a conservative hull, and counting a partial
        // step whole (or not at all) at a dense boundary is a first-order error.
        float t = tEnter;
        VolumePoint start = locate(t * d);
        bool inStart = insideVolume(start.uvs);
        float dt = uStepVoxels * voxelLengthAlong(start, d);
        for (int i = 0; i < MAX_STEPS && t < tExit; ++i) {
            float seg = min(dt, tExit - t);
            float tEnd = t + seg;
            VolumePoint end = locate(tEnd * d);
            // Heading into smaller cells (non-uniform axes, toward a pole), the step taken from
            // the last sample would skip over them: shorten it to the voxel length at its end.
            float endLength = uStepVoxels * voxelLengthAlong(end, d);
            if (seg > 1.5 * endLength) {
                seg = endLength;
                tEnd = t + seg;
                end = locate(tEnd * d);
            }
            bool inEnd = insideVolume(end.uvs);
            if (!inStart && !inEnd) {
                dt = uStepVoxels * voxelLengthAlong(end, d);
                t = tEnd;
                start = end;
                continue;
            }
            float a = t, b = tEnd;
            if (inStart != inEnd) {
                float lo = t, hi = tEnd;
                for (int k = 0; k < 12; ++k) {
                    float m = 0.5 * (lo + hi);
                    if (insideVolume(locate(m * d).uvs) == inStart) lo = m; else hi = m;
                }
                if (inStart) b = 0.5 * (lo + hi); else a = 0.5 * (lo + hi);
            }
            VolumePoint pt = locate(0.5 * (a + b) * d);
            float voxelLength = voxelLengthAlong(pt, d);
            ivec3 brick = ivec3(clamp(floor(gridIndex(pt.uvs) / BRICK), vec3(0.0), uBrickCount - 1.0));
            if (uSkipping != 0 && texelFetch(uBricks, brick, 0).r > 0.5) {
                // The brick and its neighbours hold nothing visible: from the midpoint, any
                // point closer than a brick's smallest side (taken two bricks poleward) lies in
                // one of them. The jump starts half a step (≤ 0.25 voxel) before it, so 0.95
                // of a brick keeps the landing inside that margin.
                vec3 size = uMinCell * metresPerUnit(pt);
                float cosHere = max(cos(pt.latitude), 1e-4);
                float cosFar = max(cos(min(abs(pt.latitude) + 2.0 * BRICK * uMinCell.y * uHeight,
                                           1.5707963)), 1e-4);
                float jump = 0.95 * BRICK * min(min(size.x / cosHere * cosFar, size.y), size.z);
                t += max(jump, seg);
                start = locate(t * d);
                inStart = insideVolume(start.uvs);
                dt = uStepVoxels * voxelLength;
                continue;
            }
            integrate(pt.uvs, b - a, voxelLength, acc);
            ++samples;
            dt = uStepVoxels * voxelLength;
            t = tEnd;
            start = end;
            inStart = inEnd;
            if (uEarlyStop != 0 && acc.a >= OPAQUE) break;
        }
    }
    return samples;
}

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    outColor = vec4(0.0);
    outStats = vec4(0.0);
    vec4 exitP = texelFetch(uExit, px, 0);
    if (exitP.w == 0.0) return;
    vec4 entryP = texelFetch(uEntry, px, 0);
    vec3 d = cameraRayDirection(gl_FragCoord.xy);
    float tEnter = (uInside != 0 || entryP.w == 0.0) ? 0.0 : dot(entryP.xyz, d);
    float tExit = dot(exitP.xyz, d);
    vec4 surface = texelFetch(uSurface, px, 0);
    float tSurface = surface.w != 0.0 ? length(surface.xyz) : 3.0e38;
    vec4 acc = vec4(0.0);
    int samples = 0;
    float crossed = 0.0;
    if (uSurfaceAlpha >= 1.0) {
        // The paper's three depth cases against an opaque surface.
        if (tSurface <= tEnter) return;        // case 1: the volume is hidden
        tExit = min(tExit, tSurface);          // case 2: partly hidden, exit moves to the surface
        if (tExit <= tEnter) return;           // case 3: not hidden
        samples = march(d, tEnter, tExit, 1.0, acc);
    } else {
        // A translucent globe: the surface is one more layer on the ray, composited where the
        // ray crosses it, so what lies below (ocean depths, subsurface data) shows through.
        if (tExit <= tEnter) return;
        float full = tExit - tEnter;
        vec4 ground = vec4(texelFetch(uSurfaceColor, px, 0).rgb * uSurfaceAlpha, uSurfaceAlpha);
        if (tSurface <= tEnter) {
            acc = ground;
            crossed = 1.0;
            samples = march(d, tEnter, tExit, 1.0, acc);
        } else if (tSurface < tExit) {
            samples = march(d, tEnter, tSurface, (tSurface - tEnter) / full, acc);
            acc += (1.0 - acc.a) * ground;
            crossed = 1.0;
            samples += march(d, tSurface, tExit, (tExit - tSurface) / full, acc);
        } else {
            samples = march(d, tEnter, tExit, 1.0, acc);
        }
    }
    outColor = acc;
    // y: the surface was composited into this ray (the present pass must not add it again).
    outStats = vec4(float(samples), crossed, 0.0, 1.0);
}