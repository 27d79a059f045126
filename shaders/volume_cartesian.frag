#version 450 core
// The Cartesian-resampling baseline (bench only): the volume resampled into a box in a local
// east/north/up frame, ray-cast as a box (slab intersection, equal steps), with the same
// transfer function, opacity correction (per data voxel length), surface cut and compositing
// as the spherical ray caster.
#include "common_camera.glsl"
#include "common_composite.glsl"
#include "common_validity.glsl"

layout(binding = ATMO_RAYCAST_SURFACE) uniform sampler2D uSurface;   // G-buffer position (w = 1 on surfaces)
layout(binding = ATMO_RAYCAST_VOLUME) uniform sampler3D uVolume;    // values in box voxels
layout(binding = ATMO_RAYCAST_VALIDITY) uniform sampler3D uValidity;  // over the validity box
layout(binding = ATMO_RAYCAST_TRANSFER) uniform sampler1D uTransfer;  // linear RGB, opacity per voxel length
uniform vec3 uBoxCornerRel;   // the box's corner minus the camera, metres
uniform mat3 uSceneToBox;     // scene axes → box axes
uniform vec3 uBoxSize;        // metres
uniform vec3 uVoxel;          // metres
uniform float uStepVoxels;    // step as a fraction of the smallest voxel side
uniform int uEarlyStop;
uniform float uTfMin;
uniform float uTfMax;
uniform vec3 uTexSize;          // box voxels per axis
uniform vec4 uValidityLo;       // the validity window (common_validity.glsl), in texture
uniform vec4 uValidityHi;       // coordinates of the box
uniform vec3 uValidityScale;    // box texture coordinate = tc · scale + offset
uniform vec3 uValidityOffset;

// The validity at texture coordinate tc, read as common_volume.glsl's validityAt() reads it:
// the same window, taken into the values' texture coordinates on the CPU, so that a sample
// costs two comparisons and one multiply-add.
float validityAt(vec3 tc) {
    if (!inValidityWindow(tc, uValidityLo, uValidityHi)) return 1.0;
    return textureLod(uValidity, tc * uValidityScale + uValidityOffset, 0.0).r;
}

layout(location = 0) out vec4 outColor;  // premultiplied
layout(location = 1) out vec4 outStats;  // x: samples taken

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    outColor = vec4(0.0);
    outStats = vec4(0.0);
    vec3 d = cameraRayDirection(gl_FragCoord.xy);
    vec3 o = uSceneToBox * (-uBoxCornerRel);  // the camera in box coordinates
    vec3 dl = uSceneToBox * d;
    vec3 inv = 1.0 / dl;
    vec3 t0 = (vec3(0.0) - o) * inv, t1 = (uBoxSize - o) * inv;
    vec3 tmin = min(t0, t1), tmax = max(t0, t1);
    float tEnter = max(max(max(tmin.x, tmin.y), tmin.z), 0.0);
    float tExit = min(min(tmax.x, tmax.y), tmax.z);
    vec4 surface = texelFetch(uSurface, px, 0);
    if (surface.w != 0.0) tExit = min(tExit, length(surface.xyz));
    if (tExit <= tEnter) return;
    // One data voxel's length along this ray: the box voxels are the data's cells.
    float voxelLength = 1.0 / dot(abs(dl), 1.0 / uVoxel);
    float dt = uStepVoxels * min(min(uVoxel.x, uVoxel.y), uVoxel.z);
    vec4 acc = vec4(0.0);
    int samples = 0;
    for (int i = 0; i < MAX_STEPS; ++i) {
        float a = tEnter + float(i) * dt;
        if (a >= tExit) break;
        float seg = min(dt, tExit - a);
        vec3 tc = (o + dl * (a + 0.5 * seg)) / uBoxSize;
        vec2 sv = vec2(texture(uVolume, tc).r, validityAt(tc));
        ++samples;
        compositeValue(uTransfer, sv, uTfMin, uTfMax, seg / voxelLength, acc);
        if (uEarlyStop != 0 && acc.a >= OPAQUE) break;
    }
    outColor = acc;
    outStats = vec4(float(samples), 0.0, 0.0, 1.0);
}
